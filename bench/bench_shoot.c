/* bench_shoot.c -- single against multiple shooting on the sliding model's
 * long orbits (issue 17): at each V0 the attractor search (as `continue
 * --branch orbit` starts: rkck rtol 1e-9, search_time 1e5, 400 crossings;
 * maps rk8pd at rtol 1e-11, newton_tol 1e-8) finds the orbit of k
 * crossings; then, side by side in one run, ss_orbit_solve from the
 * orbit's point pushed 1e-6 off (relative, every component) with segments
 * 1 and each S given: Newton's iterations, its residual, the condition
 * estimate of its matrix, the two leading nontrivial multipliers, CPU
 * seconds; then the continuation up and down in V0 (the job's defaults:
 * ds 1e-4, ds_max 1e-3, max_halvings 4; --points N, default 8; ~4 s CPU a
 * point at 88 crossings) with each S: points, where it ended and why, the
 * special points, CPU.
 *   build/bench/bench_shoot [V0 ...] [--segments S,S,...] [--points N]
 * default V0 = 0.03 0.032, segments 8,22. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stickslip/stickslip.h"

static double
cpu(void)
{
	return (double)clock() / CLOCKS_PER_SEC;
}

int
main(int argc, char **argv)
{
	double v0s[16];
	int nv = 0, segs[16] = { 1, 8, 22 }, ns = 3, points = 8;
	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
			printf("Usage: bench_shoot [V0 ...] [--segments S,S,...] [--points N]\n"
			       "Single against multiple shooting side by side at each V0 (default\n"
			       "0.03 0.032; segments 1 and 8,22; 8 continuation points each way).\n");
			return 0;
		}
		if (!strcmp(argv[i], "--points") && i + 1 < argc) {
			points = atoi(argv[++i]);
		} else if (!strcmp(argv[i], "--segments") && i + 1 < argc) {
			ns = 1;
			segs[0] = 1;
			for (char *t = strtok(argv[++i], ","); t && ns < 16; t = strtok(NULL, ","))
				segs[ns++] = atoi(t);
		} else if (nv < 16) {
			char *end;
			v0s[nv] = strtod(argv[i], &end);
			if (*end || !(v0s[nv] > 0)) {
				fprintf(stderr, "bench_shoot: V0 '%s' must be a number > 0 (--help)\n",
					argv[i]);
				return 2;
			}
			nv++;
		}
	}
	if (nv == 0) {
		v0s[0] = 0.03;
		v0s[1] = 0.032;
		nv = 2;
	}
	char msg[2048];
	setvbuf(stdout, NULL, _IOLBF, 0);   /* a line at a time into a file too */
	for (int iv = 0; iv < nv; iv++) {
		ss_cont_job job;
		ss_cont_job_default(&job, SS_CONT_PERIODIC);
		ss_params p;
		ss_params_default(&p);
		ss_params_set(&p, "v0", v0s[iv]);
		ss_system sys = ss_model_system(&p);
		ss_stepper_config mc;
		ss_cont_job_maps(&job, &mc);
		ss_tangent *tg = ss_tangent_create(&sys, SS_MODEL_DIM, ss_model_tangent, msg, sizeof msg);
		ss_stepper *srch = ss_stepper_alloc(ss_stepper_rkck, &sys, &job.search, msg, sizeof msg);
		ss_stepper *base = ss_stepper_alloc(ss_stepper_rk8pd, &sys, &mc, msg, sizeof msg);
		ss_stepper *ext = ss_stepper_alloc(ss_stepper_rk8pd, ss_tangent_system(tg), &mc, msg,
						   sizeof msg);
		ss_orbit_spec sp;
		ss_orbit_spec_default(&sp);
		sp.index = SS_V1;
		sp.max_period = job.search_crossings;
		sp.t_search = job.search_time;
		sp.newton_tol = job.cont.newton_tol;
		double y0[SS_MODEL_DIM] = { 0 };
		ss_orbit_result *r = NULL;
		double c0 = cpu();
		int st = ss_orbit_find(srch, base, ext, tg, &sp, 0.0, y0, &r, msg, sizeof msg);
		if (st != SS_SUCCESS || r->kind != SS_ORBIT_PERIODIC) {
			printf("V0 = %g: no orbit (%s)\n", v0s[iv], msg);
			return 1;
		}
		long k = r->crossings;
		printf("V0 = %g: orbit of %ld crossings, period %.6f, |mu_1| = %.9f (search %.1f s CPU)\n",
		       v0s[iv], k, r->period, hypot(r->mult_re[0], r->mult_im[0]), cpu() - c0);
		printf("  %-9s %5s %10s %11s  %-26s %-26s %8s\n", "segments", "iters", "residual",
		       "condition", "mu_1 (nontrivial)", "mu_2", "CPU s");
		double xg[SS_MODEL_DIM];
		for (int i = 0; i < SS_MODEL_DIM; i++)
			xg[i] = r->x[i] * (1 + 1e-6);
		for (int is = 0; is < ns; is++) {
			sp.segments = segs[is];
			ss_orbit_result *q = NULL;
			c0 = cpu();
			st = ss_orbit_solve(base, ext, tg, &sp, xg, k, &q, msg, sizeof msg);
			double dt = cpu() - c0;
			if (st != SS_SUCCESS) {
				printf("  %-9d failed after %d iterations (%.1f s CPU): %s\n", segs[is],
				       q ? q->iterations : -1, dt, msg);
			} else {
				/* the two leading multipliers but the trivial one (nearest 1) */
				int tr = 0, a = -1, c = -1;
				for (int i = 1; i < SS_MODEL_DIM; i++)
					if (hypot(q->mult_re[i] - 1, q->mult_im[i])
					    < hypot(q->mult_re[tr] - 1, q->mult_im[tr]))
						tr = i;
				for (int i = 0; i < SS_MODEL_DIM; i++)
					if (i != tr) {
						if (a < 0)
							a = i;
						else if (c < 0)
							c = i;
					}
				printf("  %-9ld %5d %10.3g %11.3g  %+.9f%+.9fi %+.9f%+.9fi %8.2f\n",
				       q->segments, q->iterations, q->residual, q->condition, q->mult_re[a],
				       q->mult_im[a], q->mult_re[c], q->mult_im[c], dt);
			}
			ss_orbit_result_free(q);
		}
		for (int dir = 1; dir >= -1; dir -= 2)
		for (int is = 0; is < ns; is++) {
			ss_cont_config cfg = job.cont;
			cfg.set_param = ss_cont_model_param;
			cfg.set_data = (void *)"v0";
			cfg.p0 = v0s[iv];
			cfg.p_min = 0.001;
			cfg.p_max = 0.05;
			cfg.direction = dir;
			cfg.max_points = points;
			cfg.segments = segs[is];
			ss_cont_branch *b = NULL;
			sp.segments = 1;
			c0 = cpu();
			st = ss_continue_orbits(base, ext, tg, &sp, &cfg, r->x, k, &b, msg, sizeof msg);
			double dt = cpu() - c0;
			if (!b)
				printf("  continuation, segments %d: no branch (%s), %.1f s CPU\n", segs[is],
				       msg, dt);
			else
				printf("  continuation %s, segments %d: %zu points, V0 %.8f .. %.8f, ended by "
				       "%s, %.1f s CPU%s%s\n", dir > 0 ? "up" : "down", segs[is], b->count,
				       b->p[0], b->p[b->count - 1], ss_cont_end_name(b->end), dt,
				       b->end == SS_CONT_END_FAILURE ? ": " : "",
				       b->end == SS_CONT_END_FAILURE ? msg : "");
			for (size_t j = 0; b && j < b->n_points; j++)
				printf("    %s at V0 = %.10f, mu = %+.6f%+.6fi\n",
				       ss_cont_point_name(b->points[j].type), b->points[j].p,
				       b->points[j].ev_re, b->points[j].ev_im);
			ss_cont_branch_free(b);
		}
		ss_orbit_result_free(r);
		ss_stepper_free(srch);
		ss_stepper_free(base);
		ss_stepper_free(ext);
		ss_tangent_free(tg);
	}
	return 0;
}
