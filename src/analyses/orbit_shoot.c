/* orbit_shoot.c -- a periodic orbit by multiple shooting on the section
 * (ss_orbit.h, "Multiple shooting"; orbit_impl.h): the k crossings cut
 * into S segments, Newton on the S starting points with the block-cyclic
 * matrix of the segments' own derivatives, and the multipliers from the
 * product of the segments' monodromy matrices.  Single shooting
 * (orbit_newton.c) is the case S = 1 and does not come here.
 *
 * Why: the Newton matrix of single shooting, DP - I, has the norm of the
 * largest multiplier and is as ill conditioned as the multipliers are
 * spread (about max(|mu_max|, 1) / min_i |mu_i - 1| times the
 * non-normality of DP); each segment's DP_i spans only its own k_i
 * crossings, its spread about the (k / k_i)-th root of the whole orbit's
 * on a uniformly hyperbolic orbit, and the block-cyclic matrix's condition
 * grows with the segments' spreads, not their product
 * (bench/multiple_shooting.py measures both on the model).  Its LU is
 * GSL's dense one: at S (n - 1) <= 700 (S <= 100 segments of the sliding
 * model's 8 - 1 section coordinates) it costs ~2/3 700^3 = 2e8 flops, a
 * fraction of a second and less than the monodromy of one segment; a
 * block-cyclic (bordered, structured) solver would be O(S n^3) but only
 * matters at far larger S. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "orbit_impl.h"

long
ss_orbit_shoot_count(int segments, long k)
{
	if (segments <= 1 || k <= 1)
		return 1;
	return (long)segments < k ? (long)segments : k;
}

long
ss_orbit_shoot_len(long k, long S, long i)
{
	return k / S + (i < k % S ? 1 : 0);
}

double
ss_orbit_shoot_rcond(const gsl_matrix *A, double *work, size_t nw)
{
	size_t N = A->size1;
	if (nw < N * N + 4 * N)
		return 0;
	gsl_matrix_view Q = gsl_matrix_view_array(work, N, N);
	gsl_vector_view tau = gsl_vector_view_array(work + N * N, N);
	gsl_vector_view wk = gsl_vector_view_array(work + N * N + N, 3 * N);
	gsl_matrix_memcpy(&Q.matrix, A);
	/* the sizes are right by construction, GSL's only error conditions
	 * here (a singular R gives rcond 0, no error) */
	double rc = 0;
	if (gsl_linalg_QR_decomp(&Q.matrix, &tau.vector) != 0
	    || gsl_linalg_QR_rcond(&Q.matrix, &rc, &wk.vector) != 0 || !(rc >= 0))
		rc = 0;
	return rc;
}

int
ss_orbit_shoot_start(ss_stepper *base, const ss_orbit_spec *sp, const double *x0, long k, long S,
		     double *xs, double *t_first, ss_orbit_result *r, char *msg, size_t len)
{
	const ss_system *sys = ss_stepper_system(base);
	size_t n = sys->dim, ix = sp->index;
	double *p = malloc(n * sizeof(double));
	if (!p)
		return SS_ENOMEM;
	memcpy(xs, x0, n * sizeof(double));
	xs[ix] = 0.0;
	double tb;
	int st = ss_orbit_return_map(base, sp, xs, 1, sp->t_search / MAP_TIME_FACTOR, &tb, p, NULL, r,
				     msg, len);
	if (st == SS_SUCCESS)
		*t_first = tb;
	for (long i = 0; i + 1 < S && st == SS_SUCCESS; i++) {
		long ki = ss_orbit_shoot_len(k, S, i);
		st = ss_orbit_return_map(base, sp, xs + (size_t)i * n, ki, *t_first * (double)ki, &tb,
					 p, NULL, r, msg, len);
		if (st == SS_SUCCESS) {
			memcpy(xs + (size_t)(i + 1) * n, p, n * sizeof(double));
			xs[(size_t)(i + 1) * n + ix] = 0.0;
		}
	}
	free(p);
	return st;
}

/* DP_i = (I - f e^T / f_ix) M restricted to the section, into D (m x m). */
static int
section_block(const ss_system *sys, size_t ix, double T, const double *P, const double *M,
	      double *f, double *D, char *msg, size_t len)
{
	size_t n = sys->dim;
	if (sys->rhs(T, P, f, sys->params) != SS_SUCCESS) {
		ss_msg(msg, len, "orbit: the right-hand side failed at a segment's end");
		return SS_ERHS;
	}
	if (f[ix] == 0) {
		ss_msg(msg, len, "orbit: the flow is tangent to the section at a segment's end");
		return SS_ESOLVER;
	}
	ss_orbit_section_dp(n, ix, M, f, D, n - 1);
	return SS_SUCCESS;
}

int
ss_orbit_shoot_newton(ss_stepper *base, ss_stepper *ext, const ss_orbit_spec *sp, double *xs,
		      long k, long S, double t_first, ss_orbit_result *r, char *msg, size_t len)
{
	const ss_system *sys = ss_stepper_system(base);
	size_t n = sys->dim, m = n - 1, ix = sp->index, N = (size_t)S * m;
	size_t nz = n * (n + 1) + 1, nw = N * N + 4 * N;
	double *P = malloc((size_t)S * n * sizeof(double)), *Ts = malloc((size_t)S * sizeof(double));
	double *Ms = malloc((size_t)S * n * n * sizeof(double)), *D = malloc(m * m * sizeof(double));
	double *f = malloc(n * sizeof(double)), *z = malloc(nz * sizeof(double));
	double *times = malloc((size_t)k * sizeof(double)), *work = malloc(nw * sizeof(double));
	double *phis = malloc((size_t)(PIECES * k) * n * n * sizeof(double));
	double *M = malloc(n * n * sizeof(double)), *Mi = malloc(n * n * sizeof(double));
	double *tmp = malloc(n * n * sizeof(double));
	gsl_matrix *A = gsl_matrix_alloc(N, N);
	gsl_vector *b = gsl_vector_alloc(N), *dx = gsl_vector_alloc(N);
	gsl_permutation *perm = gsl_permutation_alloc(N);
	int st = SS_SUCCESS;
	if (!P || !Ts || !Ms || !D || !f || !z || !times || !work || !phis || !M || !Mi || !tmp || !A
	    || !b || !dx || !perm) {
		st = SS_ENOMEM;
		goto done;
	}
	r->segments = S;
	for (long i = 0; i < S; i++)
		xs[(size_t)i * n + ix] = 0.0;
	r->residual = INFINITY;
	double prev_res = INFINITY, cost = 0;
	for (r->iterations = 0; r->iterations <= sp->max_newton; r->iterations++) {
		long e_iter = r->stats.rhs_evals;
		/* the budget as single shooting's, the estimate the last
		 * iteration's (the first is begun unbounded: the guesses' maps
		 * have just spent about a map of the whole orbit) */
		if (sp->map_evals > 0 && r->iterations > 0
		    && (double)(r->map_evals + r->stats.rhs_evals) + cost > (double)sp->map_evals) {
			ss_msg(msg, len, "orbit: the maps' budget map_evals = %ld is spent (%ld used, "
			       "an iteration needs ~%.3g)", sp->map_evals,
			       r->map_evals + r->stats.rhs_evals, cost);
			r->gave_up = 2;
			st = SS_EMAXSTEPS;
			goto done;
		}
		double res = 0;
		long off = 0;
		for (long i = 0; i < S; i++) {
			long ki = ss_orbit_shoot_len(k, S, i);
			double *xi = xs + (size_t)i * n, *xn = xs + (size_t)((i + 1) % S) * n;
			st = ss_orbit_return_map(base, sp, xi, ki, t_first * (double)ki, &Ts[i],
						 P + (size_t)i * n, times + off, r, msg, len);
			if (st != SS_SUCCESS)
				goto done;
			off += ki;
			res = fmax(res, ss_orbit_dist(P + (size_t)i * n, xn, n));
		}
		r->residual = res;
		if (!isfinite(res)) {
			st = SS_ENONFINITE;
			goto done;
		}
		if (res <= sp->newton_tol)
			break;
		/* the chord method as single shooting's: the M_i again only when
		 * an iteration reduced the residual by less than half */
		int fresh = r->iterations == 0 || res > 0.5 * prev_res;
		if (fresh) {
			for (long i = 0; i < S; i++) {
				double trint;
				st = ss_orbit_monodromy(ext, xs + (size_t)i * n, Ts[i], z,
							Ms + (size_t)i * n * n, &trint, r, msg, len);
				if (st != SS_SUCCESS)
					goto done;
			}
		}
		prev_res = res;
		if (r->iterations == sp->max_newton) {
			ss_msg(msg, len, "orbit: multiple shooting (%ld segments) did not converge in %d "
			       "iterations (residual %.3g > %.3g)", S, sp->max_newton, res,
			       sp->newton_tol);
			st = SS_EMAXSTEPS;
			goto done;
		}
		gsl_matrix_set_zero(A);
		for (long i = 0; i < S; i++) {
			st = section_block(sys, ix, Ts[i], P + (size_t)i * n, Ms + (size_t)i * n * n, f,
					   D, msg, len);
			if (st != SS_SUCCESS)
				goto done;
			size_t r0 = (size_t)i * m, c1 = (size_t)((i + 1) % S) * m;
			for (size_t a = 0; a < m; a++) {
				for (size_t c = 0; c < m; c++)
					gsl_matrix_set(A, r0 + a, r0 + c, D[a * m + c]);
				gsl_matrix_set(A, r0 + a, c1 + a, gsl_matrix_get(A, r0 + a, c1 + a) - 1.0);
			}
			const double *pi = P + (size_t)i * n, *xn = xs + (size_t)((i + 1) % S) * n;
			for (size_t j = 0, jj = 0; j < n; j++)
				if (j != ix)
					gsl_vector_set(b, r0 + jj++, xn[j] - pi[j]);
		}
		if (fresh)
			r->condition = 1.0 / ss_orbit_shoot_rcond(A, work, nw);
		int sg;
		if (gsl_linalg_LU_decomp(A, perm, &sg) != 0 || gsl_linalg_LU_sgndet(A, sg) == 0
		    || gsl_linalg_LU_solve(A, perm, b, dx) != 0) {
			ss_msg(msg, len, "orbit: a multiplier is 1 (singular multiple-shooting matrix)");
			st = SS_ESOLVER;
			goto done;
		}
		for (long i = 0; i < S; i++) {
			double *xi = xs + (size_t)i * n;
			for (size_t j = 0, jj = 0; j < n; j++)
				if (j != ix)
					xi[j] += gsl_vector_get(dx, (size_t)i * m + jj++);
		}
		double used = (double)(r->stats.rhs_evals - e_iter);
		cost = fmax(r->iterations == 0 ? 0.0 : cost, used);
	}
	/* the multipliers: M = M_S ... M_1 from each segment's own pieces
	 * (ss_orbit_segments from x_i over its k_i returns), their sequence
	 * for the periodic QR when M cannot resolve them */
	memcpy(r->x, xs, n * sizeof(double));
	r->crossings = k;
	r->period = 0;
	double trint = 0;
	memset(M, 0, n * n * sizeof(double));
	for (size_t i = 0; i < n; i++)
		M[i * n + i] = 1.0;
	long off = 0;
	for (long i = 0; i < S && st == SS_SUCCESS; i++) {
		long ki = ss_orbit_shoot_len(k, S, i);
		double tr;
		r->period += Ts[i];
		st = ss_orbit_segments(ext, xs + (size_t)i * n, times + off, ki, z,
				       phis + (size_t)(PIECES * off) * n * n, Mi, &tr, r, msg, len);
		if (st != SS_SUCCESS)
			break;
		trint += tr;
		for (size_t a = 0; a < n; a++)   /* M <- M_i M */
			for (size_t c = 0; c < n; c++) {
				double s = 0;
				for (size_t j = 0; j < n; j++)
					s += Mi[a * n + j] * M[j * n + c];
				tmp[a * n + c] = s;
			}
		memcpy(M, tmp, n * n * sizeof(double));
		off += ki;
	}
	if (st == SS_SUCCESS)
		st = ss_orbit_floquet(r, M, r->period, trint, sp->resolution, msg, len);
	if (st == SS_SUCCESS && r->unresolved > 0)
		st = ss_orbit_periodic_qr(r, phis, PIECES * k, r->period, trint, sp->resolution, msg,
					  len);
done:
	free(P);
	free(Ts);
	free(Ms);
	free(D);
	free(f);
	free(z);
	free(times);
	free(work);
	free(phis);
	free(M);
	free(Mi);
	free(tmp);
	gsl_matrix_free(A);
	gsl_vector_free(b);
	gsl_vector_free(dx);
	gsl_permutation_free(perm);
	return st;
}

int
ss_orbit_shoot_solve(ss_stepper *base, ss_stepper *ext, const ss_orbit_spec *sp, double *x,
		     long k, ss_orbit_result *r, double **xs_out, long *S_out, char *msg,
		     size_t len)
{
	size_t n = ss_stepper_system(base)->dim;
	long S = ss_orbit_shoot_count(sp->segments, k);
	double *xs = malloc((size_t)S * n * sizeof(double)), t_first = 0;
	if (!xs)
		return SS_ENOMEM;
	int st = ss_orbit_shoot_start(base, sp, x, k, S, xs, &t_first, r, msg, len);
	if (st == SS_SUCCESS)
		st = ss_orbit_shoot_newton(base, ext, sp, xs, k, S, t_first, r, msg, len);
	memcpy(x, xs, n * sizeof(double));
	if (xs_out) {
		*xs_out = xs;
		*S_out = S;
	} else {
		free(xs);
	}
	return st;
}

int
ss_orbit_solve_shoot(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
		     const ss_orbit_spec *spec, const double xs0[], long k, ss_orbit_result **out,
		     char *msg, size_t len)
{
	const ss_system *sys = ss_stepper_system(base);
	size_t n = sys->dim;
	*out = NULL;
	int st = ss_orbit_spec_check(spec, n, msg, len);
	if (st == SS_SUCCESS)
		st = ss_orbit_tangent_check(base, ext, tg, msg, len);
	long S = ss_orbit_shoot_count(spec->segments, k);
	if (st == SS_SUCCESS && (k < 1 || k > spec->max_period || S < 2)) {
		ss_msg(msg, len, "orbit: k = %ld must lie in 1..max_period = %ld and make more than "
		       "one segment (segments = %d)", k, spec->max_period, spec->segments);
		st = SS_EINVAL;
	}
	if (st != SS_SUCCESS)
		return st;
	ss_orbit_result *r = ss_orbit_result_alloc(n);
	double *xs = malloc((size_t)S * n * sizeof(double)), *p = malloc(n * sizeof(double));
	if (!r || !xs || !p) {
		ss_orbit_result_free(r);
		free(xs);
		free(p);
		return SS_ENOMEM;
	}
	memcpy(xs, xs0, (size_t)S * n * sizeof(double));
	size_t ix = spec->index;
	double t_first = 0;
	st = ss_stepper_set_event(base, ss_event_component, spec->direction, &ix);
	if (st == SS_SUCCESS) {
		xs[ix] = 0.0;
		st = ss_orbit_return_map(base, spec, xs, 1, spec->t_search / MAP_TIME_FACTOR, &t_first,
					 p, NULL, r, msg, len);
	}
	if (st == SS_SUCCESS)
		st = ss_orbit_shoot_newton(base, ext, spec, xs, k, S, t_first, r, msg, len);
	if (st != SS_SUCCESS)
		memcpy(r->x, xs, n * sizeof(double));
	ss_stepper_set_event(base, NULL, 0, NULL);
	r->kind = st == SS_SUCCESS ? SS_ORBIT_PERIODIC : SS_ORBIT_NONE;
	r->map_evals += r->stats.rhs_evals;
	free(xs);
	free(p);
	*out = r;
	return st;
}
