/* nonsmooth_search.c -- the attractor of the limit eps -> 0 found directly:
 * a stable equilibrium (steady sliding) or a stable periodic orbit, with
 * its exact exponents and error bars (ss_nonsmooth_orbit_find,
 * ss_nonsmooth.h), the limit's counterpart of ss_orbit_spectrum.
 *
 * The search is ss_orbit_find's (ss_orbit.h) on the limit: the state by
 * nonsmooth-dopri5 with the section y[index] = 0; at each crossing y_j
 * the earlier y_{j-1} .. y_{j-max_period} are compared with it, and the
 * first k with d(y_j, y_{j-k}) <= detect_tol makes y_j a candidate:
 *   1. in a slip mode, the limit's steady sliding from y_j
 *      (ss_nonsmooth_fixed_point: the root of that slip mode's field by
 *      GSL's hybridsj, the eigenvalues of its Jacobian); one in the same
 *      mode with every eigenvalue at Re < 0 and d(y_j, y*) <= basin_tol is
 *      the answer (a stable focus: the crossings go on with decaying
 *      amplitude);
 *   2. else Newton on the k-th return map (ss_nonsmooth_orbit_solve, the
 *      maps' configuration), a return allowed 100 times the candidate's
 *      k crossings' time; the answer when it converges, every multiplier but
 *      the one nearest 1 has |mu| < 1 and d(y_j, x*) <= basin_tol.
 * After the f-th failed candidate none is tried for max_period 2^(f-1)
 * crossings (at most 2^20); t_quiet ends the search as ss_orbit_find's.
 * The maps' budget spec->map_evals is ss_orbit_find's: the right-hand-side
 * evaluations of every candidate's maps (the state and the variational
 * equations, the divisor checks) summed; a Newton iteration that would go
 * beyond it is not begun, a map that goes beyond it is cut (nonsmooth_impl.h,
 * ss_ns_budget), and the search gives up (gave_up 2); res->map_evals is
 * the total.  The error-bar rerun and the distance four periods later are
 * not counted (the orbit is found), as ss_orbit_spectrum's.
 * (Not here: the "closer four periods later" check.)
 * Error bars as ss_orbit_spectrum's: periodic, |lambda_i - lambda_i'|
 * with lambda' from Newton again at 100 times looser rtol and atol (0 for
 * the -inf of a stick's multiplier); at an equilibrium 1e3 DBL_EPSILON
 * ||J||_F.  Zero bands z error + |the trivial exponent| (periodic), z
 * error (equilibrium); the classification ss_lyap_classify's.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_fixedpoint.h"
#include "stickslip/ss_nonsmooth.h"
#include "nonsmooth_impl.h"
#include "orbit_impl.h"
#include "stepper_impl.h"

#define N8 SS_MODEL_DIM

static double
section_g(double t, const double y[], void *data)
{
	(void)t;
	return y[*(const size_t *)data];
}

/* An equilibrium of mode m near y: the limit's steady sliding by
 * ss_nonsmooth_fixed_point (nonsmooth_fixed.c, the fixed-point command's)
 * from y; into r (fixed point) when it is in mode m with every Re(eig) < 0
 * and within basin_tol of y.  1: found. */
static int
try_equilibrium(const ss_params *p, int m, const double y[], const ss_orbit_spec *sp,
		ss_orbit_result *r)
{
	double x[N8], J[N8 * N8], re[N8], im[N8], res = NAN;
	long it = 0;
	int fm = -1;
	ss_fp_config fc;
	ss_fp_config_default(&fc);
	memcpy(x, y, sizeof x);
	if (ss_nonsmooth_fixed_point(p, x, &fc, &fm, &res, &it, re, im, NULL, 0) != SS_SUCCESS
	    || fm != m || ss_orbit_dist(y, x, N8) > sp->basin_tol)
		return 0;
	for (int i = 0; i < N8; i++)
		if (!(re[i] < 0))
			return 0;
	ss_nonsmooth_mode_jac(m, p, x, J);
	double fro = 0, tr = 0;
	for (int i = 0; i < N8; i++) {
		tr += J[i * N8 + i];
		for (int j = 0; j < N8; j++)
			fro += J[i * N8 + j] * J[i * N8 + j];
	}
	/* by Re decreasing (ss_jacobian_eigenvalues' order) */
	for (int i = 0; i < N8; i++) {
		r->mult_re[i] = re[i];
		r->mult_im[i] = im[i];
		r->exponents[i] = re[i];
		r->error[i] = 1e3 * DBL_EPSILON * sqrt(fro);
	}
	memcpy(r->x, x, sizeof x);
	r->kind = SS_ORBIT_FIXED_POINT;
	r->crossings = 0;
	r->period = 0;
	r->residual = res;
	r->iterations = (int)it;
	r->mean_div = tr;
	r->distance = ss_orbit_dist(y, x, N8);
	r->distance_later = NAN;
	return 1;
}

/* The multiplier nearest 1 (the flow direction's). */
static size_t
trivial_of(const ss_orbit_result *o)
{
	size_t it = 0;
	double best = INFINITY;
	for (size_t i = 0; i < o->n; i++) {
		double d = hypot(o->mult_re[i] - 1.0, o->mult_im[i]);
		if (d < best) {
			best = d;
			it = i;
		}
	}
	return it;
}

static int
stable_orbit(const ss_orbit_result *o)
{
	size_t t = trivial_of(o);
	for (size_t i = 0; i < o->n; i++)
		if (i != t && !(hypot(o->mult_re[i], o->mult_im[i]) < 1.0))
			return 0;
	return 1;
}

int
ss_nonsmooth_orbit_find(ss_params *p, const ss_stepper_config *search_cfg,
			const ss_stepper_config *map_cfg, const ss_orbit_spec *spec, double z,
			const double y0[], ss_orbit_result **out, char *msg, size_t len)
{
	if (msg && len)
		msg[0] = '\0';   /* empty on success */
	if (out)
		*out = NULL;
	if (!p || !search_cfg || !map_cfg || !spec || !y0 || !out || !(z > 0)) {
		ss_msg(msg, len, "nonsmooth: orbit search: bad arguments");
		return SS_EINVAL;
	}
	int st = ss_orbit_spec_check(spec, N8, msg, len);
	if (st != SS_SUCCESS)
		return st;
	const size_t K = (size_t)spec->max_period;
	ss_system sys = ss_nonsmooth_system(p);
	ss_stepper *s = ss_stepper_alloc(ss_stepper_nonsmooth, &sys, search_cfg, msg, len);
	ss_orbit_result *res = ss_orbit_result_alloc(N8);
	double *ring = malloc((K + 1) * (N8 + 1) * sizeof(double));   /* y and t */
	if (!s || !res || !ring) {
		st = s ? SS_ENOMEM : SS_EINVAL;
		goto fail;
	}
	res->error = calloc(N8, sizeof(double));
	res->tolerance = calloc(N8, sizeof(double));
	if (!res->error || !res->tolerance) {
		st = SS_ENOMEM;
		goto fail;
	}
	size_t index = spec->index;
	ss_stepper_set_event(s, section_g, spec->direction, &index);
	double y[N8], t = 0;
	memcpy(y, y0, sizeof y);
	if ((st = ss_stepper_reset(s, 0.0, y)) != SS_SUCCESS) {
		ss_msg(msg, len, "nonsmooth: orbit search: %s", ss_stepper_error(s));
		goto fail;
	}
	res->kind = SS_ORBIT_NONE;
	ss_ns_budget bud = { .budget = spec->map_evals };   /* the candidates' maps */
	long j = 0, failed = 0, skip_until = 0;
	double t_near = 0;
	for (;;) {
		int a = ss_stepper_advance(s, spec->t_search, &t, y);
		if (a == SS_SUCCESS)
			break;   /* t_search reached */
		if (a != SS_EVENT) {
			st = a;
			ss_msg(msg, len, "nonsmooth: orbit search: %s", ss_stepper_error(s));
			goto fail;
		}
		if (spec->progress && spec->progress(t, spec->t_search, res->candidates,
						     spec->progress_data) != 0) {
			st = SS_STOPPED;
			ss_msg(msg, len, "nonsmooth: orbit search: stopped by the caller at t = %.17g", t);
			goto fail;
		}
		double *slot = ring + (size_t)(j % (long)(K + 1)) * (N8 + 1);
		memcpy(slot, y, sizeof y);
		slot[N8] = t;
		long kfound = 0;
		for (long k = 1; k <= (long)K && k <= j; k++) {
			const double *old = ring + (size_t)((j - k) % (long)(K + 1)) * (N8 + 1);
			if (ss_orbit_dist(y, old, N8) <= spec->detect_tol) {
				kfound = k;
				break;
			}
		}
		j++;
		if (kfound)
			t_near = t;
		else if (spec->t_quiet > 0 && t - fmax(t_near, spec->t_quiet_after) > spec->t_quiet) {
			res->gave_up = 1;
			break;
		}
		if (!kfound || j <= skip_until)
			continue;
		res->candidates++;
		int mode = ss_nonsmooth_mode_of(p, y);
		if ((mode == SS_NS_SLIP_POS || mode == SS_NS_SLIP_NEG) &&
		    try_equilibrium(p, mode, y, spec, res)) {
			for (int i = 0; i < N8; i++)
				res->tolerance[i] = z * res->error[i];
			res->t_found = t;
			break;
		}
		double x[N8], tk = t - ring[(size_t)((j - 1 - kfound) % (long)(K + 1)) * (N8 + 1) + N8];
		memcpy(x, y, sizeof x);
		x[index] = 0.0;
		ss_orbit_result *o = NULL;
		char why[512];
		int so = ss_ns_orbit_solve_budget(p, map_cfg, spec, x, kfound, 100.0 * tk, &bud, &o,
						  why, sizeof why);
		if (so == SS_SUCCESS) {
			/* the orbit's own crossings: the smallest divisor d of k whose
			 * d-th return already closes it (ss_orbit.h, "Newton") */
			for (long d = 1; d < kfound; d++) {
				if (kfound % d)
					continue;
				double Pd[N8];
				if (ss_ns_nth_return(p, map_cfg, spec, o->x, d, 100.0 * tk, &bud, Pd)
				    == SS_SUCCESS && ss_orbit_dist(Pd, o->x, N8) <= 1e3 * spec->newton_tol) {
					ss_orbit_result *od = NULL;
					if (ss_ns_orbit_solve_budget(p, map_cfg, spec, o->x, d, 100.0 * tk,
								     &bud, &od, why, sizeof why)
					    == SS_SUCCESS) {
						od->stats.steps += o->stats.steps;
						ss_orbit_result_free(o);
						o = od;
						kfound = d;
					} else {
						ss_orbit_result_free(od);
					}
					break;
				}
			}
		}
		int accepted = so == SS_SUCCESS && !bud.spent && stable_orbit(o)
			       && ss_orbit_dist(y, o->x, N8) <= spec->basin_tol;
		/* the budget is spent, or cut this candidate's maps: no more
		 * candidates (ss_orbit_find's gave_up 2) */
		if (!accepted && so != SS_STOPPED && spec->map_evals > 0
		    && (bud.spent || bud.used >= spec->map_evals)) {
			if (o)
				res->stats.steps += o->stats.steps;
			ss_orbit_result_free(o);
			res->gave_up = 2;
			break;
		}
		if (accepted) {
			/* the error bars: Newton again at 100 times looser tolerances */
			ss_stepper_config loose = *map_cfg;
			loose.rtol *= 100;
			loose.atol *= 100;
			ss_orbit_result *o2 = NULL;
			int s2 = ss_nonsmooth_orbit_solve(p, &loose, spec, o->x, kfound, 100.0 * tk, &o2,
							  why, sizeof why);
			size_t tv = trivial_of(o);
			for (int i = 0; i < N8; i++) {
				double e = s2 == SS_SUCCESS ? fabs(o->exponents[i] - o2->exponents[i]) : NAN;
				if (isinf(o->exponents[i]) && s2 == SS_SUCCESS && isinf(o2->exponents[i]))
					e = 0;   /* a stick's exact zero multiplier, in both */
				res->error[i] = e;
			}
			for (int i = 0; i < N8; i++)
				res->tolerance[i] = z * res->error[i] + fabs(o->exponents[tv]);
			ss_orbit_result_free(o2);
			res->kind = SS_ORBIT_PERIODIC;
			res->crossings = o->crossings;
			res->period = o->period;
			res->residual = o->residual;
			res->iterations = o->iterations;
			res->resolution = o->resolution;
			res->unresolved = o->unresolved;
			res->mean_div = o->mean_div;
			res->stats.steps += o->stats.steps;
			memcpy(res->x, o->x, sizeof x);
			memcpy(res->mult_re, o->mult_re, N8 * sizeof(double));
			memcpy(res->mult_im, o->mult_im, N8 * sizeof(double));
			memcpy(res->exponents, o->exponents, N8 * sizeof(double));
			res->t_found = t;
			res->distance = ss_orbit_dist(y, o->x, N8);
			/* four periods later, as ss_orbit_find reports it */
			double y4[N8];
			res->distance_later = ss_ns_nth_return(p, search_cfg, spec, x, 4 * kfound,
							       400.0 * tk, NULL, y4) == SS_SUCCESS
					      ? ss_orbit_dist(y4, o->x, N8) : NAN;
			ss_orbit_result_free(o);
			break;
		}
		if (o)
			res->stats.steps += o->stats.steps;
		ss_orbit_result_free(o);
		if (so == SS_STOPPED) {
			st = SS_STOPPED;
			ss_msg(msg, len, "nonsmooth: orbit search: stopped at t = %.17g", t);
			goto fail;
		}
		failed++;
		skip_until = j + (long)K * (1L << (failed - 1 < 20 ? failed - 1 : 20));
	}
	if (res->kind != SS_ORBIT_NONE) {
		res->lyap_kind = ss_lyap_classify(res->exponents, res->tolerance, N8,
						  &res->n_positive, &res->n_zero, &res->n_negative);
		res->ky_dim = ss_kaplan_yorke(res->exponents, N8);
	}
	ss_stepper_stats sst;
	ss_stepper_get_stats(s, &sst);
	res->stats.steps += sst.steps;
	res->stats.rhs_evals += sst.rhs_evals;
	res->t_end = t;
	res->map_evals = bud.used;
	memcpy(res->y_end, y, sizeof y);
	ss_stepper_free(s);
	free(ring);
	*out = res;
	return SS_SUCCESS;
fail:
	ss_stepper_free(s);
	free(ring);
	*out = res;   /* what the search had reached (ss_orbit_find's contract) */
	if (res && st != SS_STOPPED) {
		ss_orbit_result_free(res);
		*out = NULL;
	}
	return st;
}
