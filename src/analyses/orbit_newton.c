/* orbit_newton.c -- a periodic orbit as a zero of P^k(x) - x, Newton's
 * method on the section's coordinates (orbit_impl.h), and ss_orbit_solve
 * (ss_orbit.h): the orbit from a guess, its exponents. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "orbit_impl.h"

static int
newton(ss_stepper *base, ss_stepper *ext, const ss_orbit_spec *sp, double *x, long k,
       ss_orbit_result *r, char *msg, size_t len)
{
	const ss_system *sys = ss_stepper_system(base);
	size_t n = sys->dim, m = n - 1, ix = sp->index;
	size_t nz = n * (n + 1) + 1;
	double *p = malloc(n * sizeof(double)), *f = malloc(n * sizeof(double));
	double *z = malloc(nz * sizeof(double)), *M = malloc(n * n * sizeof(double));
	double *times = malloc((size_t)k * sizeof(double));
	double *phis = malloc((size_t)(PIECES * k) * n * n * sizeof(double));
	gsl_matrix *A = gsl_matrix_alloc(m > 0 ? m : 1, m > 0 ? m : 1);
	gsl_vector *b = gsl_vector_alloc(m > 0 ? m : 1), *dx = gsl_vector_alloc(m > 0 ? m : 1);
	gsl_permutation *perm = gsl_permutation_alloc(m > 0 ? m : 1);
	int st = SS_SUCCESS;
	if (!p || !f || !z || !M || !times || !phis || !A || !b || !dx || !perm || m == 0) {
		st = m == 0 ? SS_EINVAL : SS_ENOMEM;
		goto done;
	}
	x[ix] = 0.0;   /* exactly on the section */
	double T = 0, t_first = INFINITY, trint = 0;
	/* The first crossing's time sets the bound for the maps: any finite
	 * bound would do for a cycle, none for a motion that stopped
	 * crossing; the first may take up to t_search / 100. */
	long e_first = r->stats.rhs_evals;
	{
		double tb;
		st = ss_orbit_return_map(base, sp, x, 1, sp->t_search / MAP_TIME_FACTOR, &tb, p, NULL, r, msg,
				len);
		if (st != SS_SUCCESS)
			goto done;
		t_first = tb;
	}
	e_first = r->stats.rhs_evals - e_first;
	r->residual = INFINITY;
	double prev_res = INFINITY, prev_res_fresh = INFINITY;
	/* the budget (spec->map_evals; r->stats counts the maps alone): an
	 * iteration is begun when the evaluations used (r->map_evals holds
	 * those of the caller's earlier candidates) and its cost, estimated
	 * by the last iteration's (the first by k maps to the first crossing
	 * for the return map and as many, times the tangent system's n + 1
	 * blocks, for the monodromy), fit */
	double cost = (double)k * (double)e_first * (2.0 + (double)n);
	for (r->iterations = 0; r->iterations <= sp->max_newton; r->iterations++) {
		long e_iter = r->stats.rhs_evals;
		if (sp->map_evals > 0
		    && (double)(r->map_evals + r->stats.rhs_evals) + cost > (double)sp->map_evals) {
			ss_msg(msg, len, "orbit: the maps' budget map_evals = %ld is spent (%ld used, "
			       "an iteration needs ~%.3g)", sp->map_evals,
			       r->map_evals + r->stats.rhs_evals, cost);
			r->gave_up = 2;
			st = SS_EMAXSTEPS;
			goto done;
		}
		st = ss_orbit_return_map(base, sp, x, k, t_first * (double)k, &T, p, times, r, msg, len);
		if (st != SS_SUCCESS)
			goto done;
		r->residual = ss_orbit_dist(p, x, n);
		if (!isfinite(r->residual)) {
			st = SS_ENONFINITE;
			goto done;
		}
		if (r->residual <= sp->newton_tol)
			break;
		/* the chord method: M from the first iterate, again only when
		 * an iteration reduced the residual by less than half */
		if (r->iterations == 0 || r->residual > 0.5 * prev_res) {
			st = ss_orbit_monodromy(ext, x, T, z, M, &trint, r, msg, len);
			if (st != SS_SUCCESS)
				goto done;
		}
		prev_res = r->residual;
		if (r->iterations == sp->max_newton) {
			ss_msg(msg, len, "orbit: Newton did not converge in %d iterations "
			       "(residual %.3g > %.3g)", sp->max_newton, r->residual, sp->newton_tol);
			st = SS_EMAXSTEPS;
			goto done;
		}
		if ((st = sys->rhs(T, p, f, sys->params)) != SS_SUCCESS) {
			st = SS_ERHS;
			goto done;
		}
		if (f[ix] == 0) {
			ss_msg(msg, len, "orbit: the flow is tangent to the section at the return");
			st = SS_ESOLVER;
			goto done;
		}
		/* (DP - I) on the components other than ix */
		ss_orbit_section_dp(n, ix, M, f, A->data, A->tda);
		for (size_t i = 0, ii = 0; i < n; i++) {
			if (i == ix)
				continue;
			A->data[ii * A->tda + ii] -= 1.0;
			gsl_vector_set(b, ii, x[i] - p[i]);
			ii++;
		}
		if (r->iterations == 0 || r->residual > 0.5 * prev_res_fresh) {
			double wk[(n - 1) * (n - 1) + 4 * (n - 1)];
			r->condition = 1.0 / ss_orbit_shoot_rcond(A, wk, sizeof wk / sizeof wk[0]);
		}
		prev_res_fresh = r->residual;
		/* A zero pivot is tested before LU_solve, which would report it
		 * through GSL_ERROR, i.e. the host's GSL handler (by default
		 * abort()); sgndet is 0 exactly when a pivot is 0. */
		int sg;
		if (gsl_linalg_LU_decomp(A, perm, &sg) != 0 || gsl_linalg_LU_sgndet(A, sg) == 0
		    || gsl_linalg_LU_solve(A, perm, b, dx) != 0) {
			ss_msg(msg, len, "orbit: a multiplier is 1 (singular Newton matrix)");
			st = SS_ESOLVER;
			goto done;
		}
		for (size_t i = 0, ii = 0; i < n; i++)
			if (i != ix)
				x[i] += gsl_vector_get(dx, ii++);
		/* the next iteration's cost: this one's, with its monodromy (the
		 * chord method may skip it, the estimate does not) */
		double used = (double)(r->stats.rhs_evals - e_iter);
		cost = fmax(cost * (r->iterations == 0 ? 0.0 : 1.0), used);
	}
	r->period = T;
	r->crossings = k;
	/* M again, now as the product of the maps between crossings: each
	 * spans one return (its columns spread by e^((lambda_1 - lambda_n) t)
	 * over a return only), so the periodic QR below can resolve what
	 * the product cannot */
	st = ss_orbit_segments(ext, x, times, k, z, phis, M, &trint, r, msg, len);
	if (st == SS_SUCCESS)
		st = ss_orbit_floquet(r, M, T, trint, sp->resolution, msg, len);
	if (st == SS_SUCCESS && r->unresolved > 0)
		st = ss_orbit_periodic_qr(r, phis, PIECES * k, T, trint, sp->resolution, msg, len);
done:
	free(times);
	free(phis);
	free(p);
	free(f);
	free(z);
	free(M);
	gsl_matrix_free(A);
	gsl_vector_free(b);
	gsl_vector_free(dx);
	gsl_permutation_free(perm);
	return st;
}

int
ss_orbit_tangent_check(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg, char *msg, size_t len)
{
	const ss_system *sys = ss_stepper_system(base);
	const ss_system *es = ss_stepper_system(ext), *ts = tg ? ss_tangent_system(tg) : NULL;
	if (!tg || ss_tangent_k(tg) != sys->dim || ss_tangent_base(tg)->dim != sys->dim
	    || es->dim != ts->dim || es->rhs != ts->rhs || es->params != ts->params) {
		ss_msg(msg, len, "orbit: ext must drive the tangent system of the base system "
		       "with all %zu vectors", sys->dim);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

int
ss_orbit_solve(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
	       const ss_orbit_spec *spec, const double x0[], long k, ss_orbit_result **out,
	       char *msg, size_t len)
{
	return ss_orbit_solve_from(base, ext, tg, spec, x0, k, 0, out, msg, len);
}

int
ss_orbit_solve_from(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
		    const ss_orbit_spec *spec, const double x0[], long k, long used,
		    ss_orbit_result **out, char *msg, size_t len)
{
	return ss_orbit_solve_xs(base, ext, tg, spec, x0, k, used, out, NULL, NULL, msg, len);
}

/* Newton of k crossings from x (in/out) into r: single shooting, or
 * multiple shooting when spec->segments makes more than one segment
 * (orbit_shoot.c; its points into *xs_out, replacing what was there). */
static int
solve_k(ss_stepper *base, ss_stepper *ext, const ss_orbit_spec *sp, double *x, long k,
	ss_orbit_result *r, double **xs_out, long *S_out, char *msg, size_t len)
{
	if (ss_orbit_shoot_count(sp->segments, k) == 1) {
		r->segments = 1;
		if (xs_out) {
			free(*xs_out);
			*xs_out = NULL;
			*S_out = 1;
		}
		return newton(base, ext, sp, x, k, r, msg, len);
	}
	double *xs = NULL;
	long S = 1;
	int st = ss_orbit_shoot_solve(base, ext, sp, x, k, r, xs_out ? &xs : NULL, &S, msg, len);
	if (xs_out) {
		free(*xs_out);
		*xs_out = xs;
		*S_out = S;
	}
	return st;
}

int
ss_orbit_solve_xs(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
		  const ss_orbit_spec *spec, const double x0[], long k, long used,
		  ss_orbit_result **out, double **xs_out, long *S_out, char *msg, size_t len)
{
	if (xs_out) {
		*xs_out = NULL;
		*S_out = 1;
	}
	const ss_system *sys = ss_stepper_system(base);
	*out = NULL;
	int st = ss_orbit_spec_check(spec, sys->dim, msg, len);
	if (st == SS_SUCCESS)
		st = ss_orbit_tangent_check(base, ext, tg, msg, len);
	if (st == SS_SUCCESS && (k < 1 || k > spec->max_period)) {
		ss_msg(msg, len, "orbit: k = %ld must lie in 1..max_period = %ld", k,
		       spec->max_period);
		st = SS_EINVAL;
	}
	if (st != SS_SUCCESS)
		return st;
	ss_orbit_result *r = ss_orbit_result_alloc(sys->dim);
	if (!r)
		return SS_ENOMEM;
	memcpy(r->x, x0, sys->dim * sizeof(double));
	r->map_evals = used;   /* while Newton runs: the evaluations before it */
	size_t ix = spec->index;
	st = ss_stepper_set_event(base, ss_event_component, spec->direction, &ix);
	if (st == SS_SUCCESS)
		st = solve_k(base, ext, spec, r->x, k, r, xs_out, S_out, msg, len);
	/* The orbit traversed more than once (a multiplier near -1 makes the
	 * returns after 2 periods closer than after 1): the smallest d | k
	 * whose map already closes within 1e3 newton_tol is the period. */
	for (long d = 1; st == SS_SUCCESS && d < k; d++) {
		if (k % d != 0)
			continue;
		double Td, *pd = malloc(sys->dim * sizeof(double));
		if (!pd) {
			st = SS_ENOMEM;
			break;
		}
		int s2 = ss_orbit_return_map(base, spec, r->x, d, r->period, &Td, pd, NULL, r, msg, len);
		double dd = s2 == SS_SUCCESS ? ss_orbit_dist(pd, r->x, sys->dim) : INFINITY;
		free(pd);
		if (s2 == SS_STOPPED) {
			st = s2;
			break;
		}
		if (dd <= 1e3 * spec->newton_tol) {
			st = solve_k(base, ext, spec, r->x, d, r, xs_out, S_out, msg, len);
			break;
		}
	}
	ss_stepper_set_event(base, NULL, 0, NULL);
	r->kind = st == SS_SUCCESS ? SS_ORBIT_PERIODIC : SS_ORBIT_NONE;
	r->map_evals += r->stats.rhs_evals;   /* r->stats: the maps alone */
	*out = r;
	return st;
}
