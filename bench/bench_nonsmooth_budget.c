/* bench_nonsmooth_budget.c -- the limit's attractor search with and without
 * the maps' budget (issue 18; ss_orbit_spec.map_evals, `lyapunov --model
 * nonsmooth --orbit-evals N`), side by side in one run.
 *
 *   build/bench/bench_nonsmooth_budget [V0 ...]     (default: Table 1's V0)
 *   build/bench/bench_nonsmooth_budget $(seq 0.0005 0.0005 0.06)
 *
 * For each V0: ss_lyap_job_search with the Lyapunov job's defaults on the
 * limit (ss_lyap_job_default, the type nonsmooth-dopri5: the program's
 * `lyapunov --model nonsmooth`), from the zero state, once with no bound
 * (orbit_evals 0) and once with the default 5e7; prints what each found,
 * why it ended, the candidates, the maps' evaluations and the CPU time
 * (clock()), and "DIFFERS" where the two answers are not the same kind at
 * the same point.  The budget changes an answer only where a candidate
 * converges after the budget (2026-12-21: V0 = 0.0125 of 0.0005 .. 0.06,
 * 9.8e7 evaluations, 21.8 s against 10.8 s).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stickslip/stickslip.h"

static const char *table1[] = { "0.001", "0.002", "0.004", "0.005", "0.01", "0.015",
				"0.02", "0.025", "0.03", "0.032", "0.04", "0.05" };

int
main(int argc, char **argv)
{
	int n = argc > 1 ? argc - 1 : (int)(sizeof table1 / sizeof table1[0]);
	const char *const *v = argc > 1 ? (const char *const *)argv + 1 : table1;
	printf("%-8s %-9s %-12s %-7s %-5s %-11s %-10s %s\n", "V0", "budget", "kind", "gave_up",
	       "cands", "map_evals", "t_found", "cpu s");
	for (int a = 0; a < n; a++) {
		int kind[2] = { 0, 0 };
		double x0[2] = { 0, 0 };
		for (int pass = 0; pass < 2; pass++) {
			ss_lyap_job job;
			ss_lyap_job_default(&job);
			job.type = job.tangent_type = ss_stepper_nonsmooth;
			if (pass == 0)
				job.orbit_evals = 0;
			ss_params p;
			ss_params_default(&p);
			p.v0 = atof(v[a]);
			double y0[SS_MODEL_DIM] = { 0 };
			ss_orbit_result *r = NULL;
			char msg[512] = "";
			clock_t c0 = clock();
			int st = ss_lyap_job_search(&job, &p, y0, &r, msg, sizeof msg);
			double cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
			if (st != SS_SUCCESS || !r) {
				printf("%-8s %-9ld failed: %s (%s)\n", v[a], job.orbit_evals, msg,
				       ss_status_name(st));
				ss_orbit_result_free(r);
				continue;
			}
			kind[pass] = r->kind;
			x0[pass] = r->x[0];
			printf("%-8s %-9ld %-12s %-7d %-5ld %-11ld %-10.6g %.2f%s\n", v[a],
			       job.orbit_evals, ss_orbit_kind_name(r->kind), r->gave_up,
			       r->candidates, r->map_evals, r->t_found, cpu,
			       pass == 1 && (kind[0] != kind[1] || memcmp(&x0[0], &x0[1],
									 sizeof x0[0]) != 0)
			       ? "  DIFFERS" : "");
			fflush(stdout);
			ss_orbit_result_free(r);
		}
	}
	return 0;
}
