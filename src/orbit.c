/* orbit.c -- stable fixed points and periodic orbits found directly, and
 * their exact Lyapunov exponents (ss_orbit.h).
 *
 * The return map is computed by the base stepper with the section as its
 * event (the integrator's own located crossings, ss_stepper.h), the
 * monodromy matrix by the tangent system over exactly [0, T].  Every
 * integration of the map restarts the steppers at t = 0 from the point on
 * the section, so the map does not depend on the search's history.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "stickslip/ss_fixedpoint.h"
#include "stickslip/ss_orbit.h"
#include "stickslip/ss_section.h"
#include "stepper_impl.h"

/* The trivial multiplier (the flow direction) is 1 up to the integration
 * error of M, ~1e3 rtol at the tolerances used (1e-9 .. 1e-12); one that
 * misses 1 by more than this says the "orbit" is not a closed one. */
#define TRIVIAL_SLACK 1e-4

/* Candidates are compared with the state at the same phase 4 periods
 * later: long enough for a contraction of |mu_2|^4 to show above the
 * integration error, short next to t_search. */
#define LATER_PERIODS 4

/* A map whose k crossings do not come within this factor of the time the
 * first took has left the cycle (a fixed point, an escape). */
#define MAP_TIME_FACTOR 100.0

/* The search calls spec->progress every this many time units: ~40
 * oscillations of eq. (7), a few hundredths of a second of CPU. */
#define PROGRESS_CHUNK 1000.0

const char *
ss_orbit_kind_name(int kind)
{
	switch (kind) {
	case SS_ORBIT_FIXED_POINT: return "fixed point";
	case SS_ORBIT_PERIODIC: return "periodic";
	default: return "none";
	}
}

void
ss_orbit_spec_default(ss_orbit_spec *spec)
{
	spec->index = 0;
	spec->direction = SS_EVENT_RISING;
	spec->max_period = 32;
	spec->t_search = 5000;
	spec->detect_tol = 1e-3;
	spec->basin_tol = 0.05;
	spec->newton_tol = 1e-10;
	spec->max_newton = 20;
	spec->t_quiet = 0;
	spec->t_quiet_after = 0;
	spec->resolution = 1e-9;
	spec->progress = NULL;
	spec->progress_data = NULL;
}

void
ss_orbit_result_free(ss_orbit_result *r)
{
	if (!r)
		return;
	free(r->x);
	free(r->mult_re);
	free(r->mult_im);
	free(r->exponents);
	free(r->y_end);
	free(r->error);
	free(r->tolerance);
	free(r);
}

static ss_orbit_result *
result_alloc(size_t n)
{
	ss_orbit_result *r = calloc(1, sizeof *r);
	if (!r)
		return NULL;
	r->n = n;
	r->x = calloc(n, sizeof(double));
	r->mult_re = calloc(n, sizeof(double));
	r->mult_im = calloc(n, sizeof(double));
	r->exponents = calloc(n, sizeof(double));
	r->y_end = calloc(n, sizeof(double));
	r->distance_later = NAN;
	if (!r->x || !r->mult_re || !r->mult_im || !r->exponents || !r->y_end) {
		ss_orbit_result_free(r);
		return NULL;
	}
	return r;
}

/* max_i |a_i - b_i| / max_i |b_i| */
static double
dist(const double *a, const double *b, size_t n)
{
	double d = 0, s = 0;
	for (size_t i = 0; i < n; i++) {
		d = fmax(d, fabs(a[i] - b[i]));
		s = fmax(s, fabs(b[i]));
	}
	return s > 0 ? d / s : d;
}

static int
spec_check(const ss_orbit_spec *sp, size_t n, char *msg, size_t len)
{
	if (sp->index >= n) {
		ss_msg(msg, len, "orbit: index = %zu must be < the dimension %zu", sp->index, n);
		return SS_EINVAL;
	}
	if (sp->direction < -1 || sp->direction > 1) {
		ss_msg(msg, len, "orbit: direction = %d must be -1, 0 or 1", sp->direction);
		return SS_EINVAL;
	}
	if (sp->max_period < 1 || sp->max_period > 1000) {
		ss_msg(msg, len, "orbit: max_period = %ld must lie in 1..1000", sp->max_period);
		return SS_EINVAL;
	}
	if (!(sp->t_search > 0) || !isfinite(sp->t_search)) {
		ss_msg(msg, len, "orbit: t_search = %g must be a finite number > 0", sp->t_search);
		return SS_EINVAL;
	}
	const double *tols[] = { &sp->detect_tol, &sp->basin_tol, &sp->newton_tol };
	const char *names[] = { "detect_tol", "basin_tol", "newton_tol" };
	for (int i = 0; i < 3; i++)
		if (!(*tols[i] > 0 && *tols[i] < 1)) {
			ss_msg(msg, len, "orbit: %s = %g must lie in (0, 1)", names[i], *tols[i]);
			return SS_EINVAL;
		}
	if (!(sp->t_quiet >= 0) || !isfinite(sp->t_quiet) || !(sp->t_quiet_after >= 0)
	    || !isfinite(sp->t_quiet_after)) {
		ss_msg(msg, len, "orbit: t_quiet = %g and t_quiet_after = %g must be finite "
		       "numbers >= 0", sp->t_quiet, sp->t_quiet_after);
		return SS_EINVAL;
	}
	if (!(sp->resolution > 0 && sp->resolution < 1)) {
		ss_msg(msg, len, "orbit: resolution = %g must lie in (0, 1)", sp->resolution);
		return SS_EINVAL;
	}
	if (sp->max_newton < 1) {
		ss_msg(msg, len, "orbit: max_newton = %d must be >= 1", sp->max_newton);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

static void
add_stats(ss_stepper_stats *acc, const ss_stepper *s, ss_stepper_stats *before)
{
	ss_stepper_stats st;
	ss_stepper_get_stats(s, &st);
	acc->steps += st.steps - before->steps;
	acc->rhs_evals += st.rhs_evals - before->rhs_evals;
	acc->jac_evals += st.jac_evals - before->jac_evals;
	acc->lin_setups += st.lin_setups - before->lin_setups;
	acc->err_test_fails += st.err_test_fails - before->err_test_fails;
	acc->conv_fails += st.conv_fails - before->conv_fails;
	acc->last_h = st.last_h;
}

static int
stepper_fail(ss_stepper *s, int st, char *msg, size_t len)
{
	ss_msg(msg, len, "orbit: %s: %s", ss_stepper_name(s), ss_stepper_error(s));
	return st;
}

/* P^k(x): *T and p[n].  The event must be installed on base. */
static int
return_map(ss_stepper *base, const ss_orbit_spec *sp, const double *x, long k, double t_first,
	   double *T, double *p, double *times, ss_orbit_result *r, char *msg, size_t len)
{
	const ss_system *sys = ss_stepper_system(base);
	ss_stepper_stats before;
	ss_stepper_get_stats(base, &before);
	int st = ss_stepper_reset(base, 0.0, x);
	double t = 0, t_max = MAP_TIME_FACTOR * t_first;
	memcpy(p, x, sys->dim * sizeof(double));
	long found = 0;
	while (st == SS_SUCCESS && found < k) {
		int a = ss_stepper_advance(base, t_max, &t, p);
		if (a == SS_EVENT) {
			if (times)
				times[found] = t;
			found++;
		}
		else if (a != SS_SUCCESS)
			st = stepper_fail(base, a, msg, len);
		else {
			ss_msg(msg, len, "orbit: %ld of %ld crossings within %g of the section's "
			       "point: the map left the cycle", found, k, t_max);
			st = SS_ESOLVER;
		}
	}
	add_stats(&r->stats, base, &before);
	*T = t;
	return st;
}

/* z(T) of the tangent system from (x, I, 0): M (row-major n x n) and the
 * integral of tr J. */
static int
monodromy(ss_stepper *ext, const double *x, double T, double *z, double *M, double *trint,
	  ss_orbit_result *r, char *msg, size_t len)
{
	size_t n = r->n;
	memset(z, 0, (n * (n + 1) + 1) * sizeof(double));
	memcpy(z, x, n * sizeof(double));
	for (size_t c = 0; c < n; c++)
		z[n + c * n + c] = 1.0;
	ss_stepper_stats before;
	ss_stepper_get_stats(ext, &before);
	double t = 0;
	int st = ss_stepper_reset(ext, 0.0, z);
	if (st == SS_SUCCESS)
		st = ss_stepper_advance(ext, T, &t, z);
	add_stats(&r->stats, ext, &before);
	if (st != SS_SUCCESS)
		return stepper_fail(ext, st, msg, len);
	for (size_t i = 0; i < n; i++)
		for (size_t c = 0; c < n; c++)
			M[i * n + c] = z[n + c * n + i];   /* column c is tangent vector c */
	*trint = z[n * (n + 1)];
	return SS_SUCCESS;
}


/* Each return is cut into this many pieces of equal length for the
 * periodic QR: a direction that contracts by more than the resolution
 * within one piece cannot be resolved from maps started at I (its column
 * is below the integration's error), so the pieces should be short next
 * to 1 / |lambda_i| ln(1 / resolution); 16 a return is ~1.4 time units on
 * the sliding model (returns ~22). */
#define PIECES 16

/* The maps Phi_s (row-major n x n), s = 0 .. PIECES k - 1, over the
 * pieces of the returns [times[c-1], times[c]] (times[-1] = 0) of the
 * tangent system from x, the tangent vectors reset to I at each piece's
 * start, their product into M and the trace integral. */
static int
segments(ss_stepper *ext, const double *x, const double *times, long k, double *z,
	 double *phis, double *M, double *trint, ss_orbit_result *r, char *msg, size_t len)
{
	size_t n = r->n;
	double *tmp = malloc(n * n * sizeof(double));
	if (!tmp)
		return SS_ENOMEM;
	memset(z, 0, (n * (n + 1) + 1) * sizeof(double));
	memcpy(z, x, n * sizeof(double));
	memset(M, 0, n * n * sizeof(double));
	for (size_t i = 0; i < n; i++)
		M[i * n + i] = 1.0;
	*trint = 0;
	ss_stepper_stats before;
	ss_stepper_get_stats(ext, &before);
	double t = 0;
	int st = SS_SUCCESS;
	for (long sg = 0; sg < PIECES * k && st == SS_SUCCESS; sg++) {
		memset(z + n, 0, (n * n + 1) * sizeof(double));
		for (size_t c = 0; c < n; c++)
			z[n + c * n + c] = 1.0;
		long cr = sg / PIECES, pc = sg % PIECES;
		double ta = cr == 0 ? 0.0 : times[cr - 1], tb = times[cr];
		double t_to = pc == PIECES - 1 ? tb : ta + (tb - ta) * (double)(pc + 1) / PIECES;
		st = ss_stepper_reset(ext, t, z);
		if (st == SS_SUCCESS)
			st = ss_stepper_advance(ext, t_to, &t, z);
		if (st != SS_SUCCESS)
			break;
		double *P = phis + (size_t)sg * n * n;
		for (size_t i = 0; i < n; i++)
			for (size_t c = 0; c < n; c++)
				P[i * n + c] = z[n + c * n + i];
		*trint += z[n * (n + 1)];
		for (size_t i = 0; i < n; i++)   /* M <- P M */
			for (size_t c = 0; c < n; c++) {
				double a = 0;
				for (size_t j = 0; j < n; j++)
					a += P[i * n + j] * M[j * n + c];
				tmp[i * n + c] = a;
			}
		memcpy(M, tmp, n * n * sizeof(double));
	}
	add_stats(&r->stats, ext, &before);
	free(tmp);
	if (st != SS_SUCCESS)
		return stepper_fail(ext, st, msg, len);
	return SS_SUCCESS;
}

/* Repetitions of the cycle in the periodic QR: enough for R T >= 1e7
 * time units (a complex pair's two exponents, which the QR cannot tell
 * apart, oscillate by O(1) / (R T) around their common value), at least
 * 64, and at most 2e6 / k QR steps in all. */
#define PQR_TIME 1e7
#define PQR_MIN 64
#define PQR_STEPS 2e6

/* The exponents by the periodic QR algorithm: Benettin's method on the
 * exact periodic sequence Phi_1 .. Phi_k repeated R times, n - 1 vectors,
 * averaged over the second half of the repetitions (the alignment done)
 * and lambda_n by the sum rule. */
static int
periodic_qr(ss_orbit_result *r, const double *phis, long k, double T, double trint,
	    double resolution, char *msg, size_t len)
{
	double lres = log(fmax(1e3 * DBL_EPSILON, resolution));
	size_t n = r->n, m = n - 1;
	double rr = fmax(PQR_MIN, ceil(PQR_TIME / T));
	rr = fmin(rr, fmax(2.0, floor(PQR_STEPS / (double)k)));
	long R = (long)rr;
	double *Q = calloc(n * m, sizeof(double)), *Z = malloc(n * m * sizeof(double));
	double *lr = malloc(m * sizeof(double)), *acc = calloc(m, sizeof(double));
	int *lost = calloc(m, sizeof(int));
	int st = SS_SUCCESS;
	if (!Q || !Z || !lr || !acc || !lost) {
		st = SS_ENOMEM;
		goto done;
	}
	for (size_t c = 0; c < m; c++)
		Q[c * n + c] = 1.0;
	for (long rep = 0; rep < R && st == SS_SUCCESS; rep++) {
		for (long sg = 0; sg < k; sg++) {
			const double *P = phis + (size_t)sg * n * n;
			for (size_t c = 0; c < m; c++)
				for (size_t i = 0; i < n; i++) {
					double a = 0;
					for (size_t j = 0; j < n; j++)
						a += P[i * n + j] * Q[c * n + j];
					Z[c * n + i] = a;
				}
			if ((st = ss_ortho_qr(SS_ORTHO_MGS, 0, n, m, Z, lr)) != SS_SUCCESS)
				break;
			memcpy(Q, Z, n * m * sizeof(double));
			/* a vector that shrank past the resolution against the
			 * largest within one piece is integration noise */
			if (rep == 0) {
				double top = lr[0];
				for (size_t c = 1; c < m; c++)
					top = fmax(top, lr[c]);
				for (size_t c = 0; c < m; c++)
					lost[c] |= lr[c] - top < lres;
			}
			if (rep >= R / 2)
				for (size_t c = 0; c < m; c++)
					acc[c] += lr[c];
		}
	}
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "orbit: the periodic QR degenerated (%s)", ss_status_name(st));
		goto done;
	}
	double sum = 0, Tw = (double)(R - R / 2) * T;
	for (size_t c = 0; c < m; c++) {
		r->exponents[c] = acc[c] / Tw;
		sum += r->exponents[c];
	}
	r->exponents[n - 1] = trint / T - sum;
	r->last_from_trace = 1;
	r->unresolved = 0;
	for (size_t c = 0; c < m; c++)
		r->unresolved += lost[c];
	r->qr_repetitions = R;
done:
	free(lost);
	free(Q);
	free(Z);
	free(lr);
	free(acc);
	return st;
}

typedef struct {
	double re, im, mod;
} mult;

static int
cmp_mod_desc(const void *a, const void *b)
{
	const mult *x = a, *y = b;
	if (x->mod != y->mod)
		return x->mod < y->mod ? 1 : -1;
	return x->im < y->im ? 1 : x->im > y->im ? -1 : 0;
}

/* Multipliers and exponents from M, T and the trace integral. */
static int
exponents_from_monodromy(ss_orbit_result *r, const double *M, double T, double trint,
			 double resolution, char *msg, size_t len)
{
	size_t n = r->n;
	gsl_matrix *A = gsl_matrix_alloc(n, n);
	gsl_vector_complex *ev = gsl_vector_complex_alloc(n);
	gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc(n);
	mult *m = malloc(n * sizeof *m);
	int st = SS_SUCCESS;
	if (!A || !ev || !w || !m) {
		st = SS_ENOMEM;
		goto done;
	}
	double fro = 0;
	for (size_t i = 0; i < n * n; i++)
		fro += M[i] * M[i];
	fro = sqrt(fro);
	memcpy(A->data, M, n * n * sizeof(double));   /* A is n x n, tda n */
	gsl_eigen_nonsymm_params(0, 1, w);   /* balance: M's rows differ in scale */
	if (gsl_eigen_nonsymm(A, ev, w) != 0) {
		ss_msg(msg, len, "orbit: the eigenvalues of the monodromy matrix did not converge");
		st = SS_ESOLVER;
		goto done;
	}
	for (size_t i = 0; i < n; i++) {
		gsl_complex z = gsl_vector_complex_get(ev, i);
		m[i].re = GSL_REAL(z);
		m[i].im = GSL_IMAG(z);
		m[i].mod = hypot(m[i].re, m[i].im);
	}
	qsort(m, n, sizeof *m, cmp_mod_desc);
	r->resolution = fmax(1e3 * DBL_EPSILON, resolution) * fro;
	r->unresolved = 0;
	double sum = 0;
	for (size_t i = 0; i < n; i++) {
		r->mult_re[i] = m[i].re;
		r->mult_im[i] = m[i].im;
		if (m[i].mod < r->resolution) {
			r->unresolved++;
			r->exponents[i] = log(r->resolution) / T;   /* an upper bound */
		} else
			r->exponents[i] = log(m[i].mod) / T;
		if (i + 1 < n)
			sum += r->exponents[i];
	}
	r->mean_div = trint / T;
	r->last_from_trace = 0;
	if (r->unresolved == 1 && m[n - 1].mod < r->resolution) {
		r->exponents[n - 1] = r->mean_div - sum;
		r->last_from_trace = 1;
		r->unresolved = 0;
	}
done:
	free(m);
	gsl_eigen_nonsymm_free(w);
	gsl_vector_complex_free(ev);
	gsl_matrix_free(A);
	return st;
}

/* Stable: every multiplier but the one nearest 1 inside the unit circle,
 * and that one within TRIVIAL_SLACK of 1. */
static int
orbit_stable(const ss_orbit_result *r)
{
	size_t n = r->n, triv = 0;
	double best = INFINITY;
	for (size_t i = 0; i < n; i++) {
		double d = hypot(r->mult_re[i] - 1.0, r->mult_im[i]);
		if (d < best) {
			best = d;
			triv = i;
		}
	}
	if (!(best <= TRIVIAL_SLACK))
		return 0;
	for (size_t i = 0; i < n; i++)
		if (i != triv && !(hypot(r->mult_re[i], r->mult_im[i]) < 1.0))
			return 0;
	return 1;
}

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
	{
		double tb;
		st = return_map(base, sp, x, 1, sp->t_search / MAP_TIME_FACTOR, &tb, p, NULL, r, msg,
				len);
		if (st != SS_SUCCESS)
			goto done;
		t_first = tb;
	}
	r->residual = INFINITY;
	double prev_res = INFINITY;
	for (r->iterations = 0; r->iterations <= sp->max_newton; r->iterations++) {
		st = return_map(base, sp, x, k, t_first * (double)k, &T, p, times, r, msg, len);
		if (st != SS_SUCCESS)
			goto done;
		r->residual = dist(p, x, n);
		if (!isfinite(r->residual)) {
			st = SS_ENONFINITE;
			goto done;
		}
		if (r->residual <= sp->newton_tol)
			break;
		/* the chord method: M from the first iterate, again only when
		 * an iteration reduced the residual by less than half */
		if (r->iterations == 0 || r->residual > 0.5 * prev_res) {
			st = monodromy(ext, x, T, z, M, &trint, r, msg, len);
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
		for (size_t i = 0, ii = 0; i < n; i++) {
			if (i == ix)
				continue;
			for (size_t j = 0, jj = 0; j < n; j++) {
				if (j == ix)
					continue;
				double dp = M[i * n + j] - f[i] * M[ix * n + j] / f[ix];
				gsl_matrix_set(A, ii, jj, dp - (i == j ? 1.0 : 0.0));
				jj++;
			}
			gsl_vector_set(b, ii, x[i] - p[i]);
			ii++;
		}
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
	}
	r->period = T;
	r->crossings = k;
	/* M again, now as the product of the maps between crossings: each
	 * spans one return (its columns spread by e^((lambda_1 - lambda_n) t)
	 * over a return only), so the periodic QR below can resolve what
	 * the product cannot */
	st = segments(ext, x, times, k, z, phis, M, &trint, r, msg, len);
	if (st == SS_SUCCESS)
		st = exponents_from_monodromy(r, M, T, trint, sp->resolution, msg, len);
	if (st == SS_SUCCESS && r->unresolved > 0)
		st = periodic_qr(r, phis, PIECES * k, T, trint, sp->resolution, msg, len);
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

static int
tangent_check(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg, char *msg, size_t len)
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
	const ss_system *sys = ss_stepper_system(base);
	*out = NULL;
	int st = spec_check(spec, sys->dim, msg, len);
	if (st == SS_SUCCESS)
		st = tangent_check(base, ext, tg, msg, len);
	if (st == SS_SUCCESS && (k < 1 || k > spec->max_period)) {
		ss_msg(msg, len, "orbit: k = %ld must lie in 1..max_period = %ld", k,
		       spec->max_period);
		st = SS_EINVAL;
	}
	if (st != SS_SUCCESS)
		return st;
	ss_orbit_result *r = result_alloc(sys->dim);
	if (!r)
		return SS_ENOMEM;
	memcpy(r->x, x0, sys->dim * sizeof(double));
	size_t ix = spec->index;
	st = ss_stepper_set_event(base, ss_event_component, spec->direction, &ix);
	if (st == SS_SUCCESS)
		st = newton(base, ext, spec, r->x, k, r, msg, len);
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
		int s2 = return_map(base, spec, r->x, d, r->period, &Td, pd, NULL, r, msg, len);
		double dd = s2 == SS_SUCCESS ? dist(pd, r->x, sys->dim) : INFINITY;
		free(pd);
		if (dd <= 1e3 * spec->newton_tol) {
			st = newton(base, ext, spec, r->x, d, r, msg, len);
			break;
		}
	}
	ss_stepper_set_event(base, NULL, 0, NULL);
	r->kind = st == SS_SUCCESS ? SS_ORBIT_PERIODIC : SS_ORBIT_NONE;
	*out = r;
	return st;
}

/* A stable fixed point within basin_tol of y: 1 (r filled), 0 (none), or
 * a negative status. */
static int
try_fixed_point(const ss_system *sys, const ss_orbit_spec *sp, const double *y,
		ss_orbit_result *r)
{
	size_t n = sys->dim;
	char m[256];
	double res = 0;
	long it = 0;
	ss_fp_config cfg;
	ss_fp_config_default(&cfg);
	memcpy(r->x, y, n * sizeof(double));
	if (ss_fixed_point_solve(sys, 0.0, r->x, &cfg, &res, &it, m, sizeof m) != SS_SUCCESS)
		return 0;
	if (!(dist(y, r->x, n) <= sp->basin_tol))
		return 0;
	if (ss_jacobian_eigenvalues(sys, 0.0, r->x, r->mult_re, r->mult_im, m, sizeof m)
	    != SS_SUCCESS)
		return 0;
	for (size_t i = 0; i < n; i++)
		if (!(r->mult_re[i] < 0))
			return 0;
	double *J = malloc(n * n * sizeof(double));
	if (!J)
		return SS_ENOMEM;
	double tr = 0;
	if (sys->jac(0.0, r->x, J, NULL, sys->params) == SS_SUCCESS)
		for (size_t i = 0; i < n; i++)
			tr += J[i * n + i];
	free(J);
	for (size_t i = 0; i < n; i++)
		r->exponents[i] = r->mult_re[i];   /* sorted by Re, decreasing */
	r->kind = SS_ORBIT_FIXED_POINT;
	r->distance = dist(y, r->x, n);
	r->residual = res;
	r->iterations = (int)it;
	r->mean_div = tr;
	r->crossings = 0;
	r->period = 0;
	return 1;
}

int
ss_orbit_find(ss_stepper *search, ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
	      const ss_orbit_spec *spec, double t0, const double y0[], ss_orbit_result **out,
	      char *msg, size_t len)
{
	const ss_system *sys = ss_stepper_system(base);
	size_t n = sys->dim;
	*out = NULL;
	int st = spec_check(spec, n, msg, len);
	if (st == SS_SUCCESS)
		st = tangent_check(base, ext, tg, msg, len);
	if (st == SS_SUCCESS && (ss_stepper_system(search)->dim != sys->dim
				 || ss_stepper_system(search)->rhs != sys->rhs
				 || ss_stepper_system(search)->params != sys->params)) {
		ss_msg(msg, len, "orbit: the search and base steppers must drive the same system");
		st = SS_EINVAL;
	}
	if (st == SS_SUCCESS && !sys->jac) {
		ss_msg(msg, len, "orbit: the system has no Jacobian (the fixed-point test needs it)");
		st = SS_EINVAL;
	}
	if (st != SS_SUCCESS)
		return st;
	ss_orbit_result *r = result_alloc(n);
	long L = spec->max_period + 1;   /* ring of the last L crossings */
	double *ring = malloc((size_t)L * n * sizeof(double));
	double *y = malloc(n * sizeof(double)), *cand = malloc(n * sizeof(double));
	ss_orbit_result *trial = NULL;
	if (!r || !ring || !y || !cand) {
		st = SS_ENOMEM;
		goto done;
	}
	size_t ix = spec->index;
	double t = t0, t_end = t0 + spec->t_search;
	long j = 0, next_try = 0;
	memcpy(y, y0, n * sizeof(double));
	ss_stepper_stats before;
	ss_stepper_get_stats(search, &before);
	st = ss_stepper_set_event(search, ss_event_component, spec->direction, &ix);
	if (st == SS_SUCCESS)
		st = ss_stepper_reset(search, t0, y0);
	double t_last_near = -INFINITY;
	long fails = 0;
	long k_prog = 1;   /* progress on the grid t0 + k chunk (as ss_section_run) */
	while (st == SS_SUCCESS && r->kind == SS_ORBIT_NONE && t < t_end) {
		double quiet_end = fmax(t0 + spec->t_quiet_after, t_last_near) + spec->t_quiet;
		while (t0 + (double)k_prog * PROGRESS_CHUNK <= t)   /* a candidate's check ran on */
			k_prog++;
		double t_prog = spec->progress ? t0 + (double)k_prog * PROGRESS_CHUNK : INFINITY;
		double target = spec->t_quiet > 0 ? fmin(t_end, quiet_end) : t_end;
		int at_prog = t_prog < target;
		if (at_prog)
			target = t_prog;
		int a = ss_stepper_advance(search, target, &t, y);
		if (a == SS_SUCCESS && at_prog) {
			k_prog++;
			st = spec->progress(t, t_end, r->candidates, spec->progress_data);
			continue;
		}
		if (a == SS_SUCCESS && target < t_end) {
			r->gave_up = 1;   /* no near-return for t_quiet */
			break;
		}
		if (a == SS_SUCCESS)
			break;   /* t_end */
		if (a != SS_EVENT) {
			st = stepper_fail(search, a, msg, len);
			break;
		}
		memcpy(ring + (j % L) * n, y, n * sizeof(double));
		long k = 0;
		for (long q = 1; q <= spec->max_period && q <= j; q++)
			if (dist(y, ring + ((j - q) % L) * n, n) <= spec->detect_tol) {
				k = q;
				break;
			}
		j++;
		if (k > 0)
			t_last_near = t;
		if (k == 0 || j <= next_try)
			continue;
		r->candidates++;
		/* a failure waits max_period crossings, doubled after each one:
		 * a motion that lingers near a saddle cycle makes candidates
		 * of it for a long time */
		next_try = j + spec->max_period * (1L << (fails < 20 ? fails : 20));
		fails++;
		int fp = try_fixed_point(sys, spec, y, r);
		if (fp < 0) {
			st = fp;
			break;
		}
		if (fp == 1) {
			r->t_found = t;
			break;
		}
		/* Newton from the candidate (its maps may run on the search's
		 * own stepper); the search resumes from (t, y) afterwards */
		memcpy(cand, y, n * sizeof(double));
		double t_cand = t;
		char m2[512];
		add_stats(&r->stats, search, &before);
		ss_orbit_result_free(trial);
		trial = NULL;
		int s2 = ss_orbit_solve(base, ext, tg, spec, cand, k, &trial, m2, sizeof m2);
		ss_stepper_get_stats(search, &before);
		if (trial) {
			r->stats.steps += trial->stats.steps;
			r->stats.rhs_evals += trial->stats.rhs_evals;
			r->stats.jac_evals += trial->stats.jac_evals;
			r->stats.lin_setups += trial->stats.lin_setups;
			r->stats.err_test_fails += trial->stats.err_test_fails;
			r->stats.conv_fails += trial->stats.conv_fails;
			trial->stats = r->stats;
		}
		int accepted = s2 == SS_SUCCESS && orbit_stable(trial) && trial->unresolved == 0
			       && dist(cand, trial->x, n) <= spec->basin_tol;
		/* resume the search from the candidate, with the event again */
		st = ss_stepper_set_event(search, ss_event_component, spec->direction, &ix);
		if (st == SS_SUCCESS)
			st = ss_stepper_reset(search, t_cand, cand);
		if (st != SS_SUCCESS || !accepted)
			continue;
		/* converging on it?  the same phase LATER_PERIODS periods on */
		double d0 = dist(cand, trial->x, n), tl = t_cand;
		long need = LATER_PERIODS * k, got = 0;
		while (st == SS_SUCCESS && got < need) {
			int b = ss_stepper_advance(search, t_cand + 1e3 * LATER_PERIODS * trial->period,
						   &tl, y);
			if (b == SS_EVENT)
				got++;
			else if (b != SS_SUCCESS)
				st = stepper_fail(search, b, msg, len);
			else
				break;
		}
		t = tl;
		if (st != SS_SUCCESS)
			break;
		double d1 = got == need ? dist(y, trial->x, n) : INFINITY;
		/* the ring restarts: the resumed trajectory is a new one; the
		 * wait for the next candidate keeps its length */
		next_try -= j;
		j = 0;
		if (d1 <= d0) {
			ss_stepper_stats keep = r->stats;
			long cands = r->candidates;
			ss_orbit_result *tmp = r;
			r = trial;
			trial = tmp;
			r->stats = keep;
			r->candidates = cands;
			r->kind = SS_ORBIT_PERIODIC;
			r->t_found = t_cand;
			r->distance = d0;
			r->distance_later = d1;
		}
	}
	if (st == SS_SUCCESS && r->kind == SS_ORBIT_NONE) {
		/* no crossings or no candidate: a fixed point reached without
		 * oscillating? */
		int fp = try_fixed_point(sys, spec, y, r);
		if (fp < 0)
			st = fp;
		else if (fp == 1)
			r->t_found = t;
	}
	if (r) {
		add_stats(&r->stats, search, &before);
		r->t_end = t;
		memcpy(r->y_end, y, n * sizeof(double));
	}
	ss_stepper_set_event(search, NULL, 0, NULL);
done:
	ss_orbit_result_free(trial);
	free(ring);
	free(y);
	free(cand);
	if (st != SS_SUCCESS && st != SS_ENOMEM) {
		*out = r;
		return st;
	}
	if (st == SS_ENOMEM) {
		ss_orbit_result_free(r);
		return st;
	}
	*out = r;
	return SS_SUCCESS;
}

/* |lambda_triv|: the exponent of the multiplier nearest 1 */
static double
trivial_exponent(const ss_orbit_result *r)
{
	size_t triv = 0;
	double best = INFINITY;
	for (size_t i = 0; i < r->n; i++) {
		double d = hypot(r->mult_re[i] - 1.0, r->mult_im[i]);
		if (d < best) {
			best = d;
			triv = i;
		}
	}
	return fabs(r->exponents[triv]);
}

int
ss_orbit_spectrum(const ss_system *sys, ss_tangent_fn fused, const ss_stepper_type *search_type,
		  const ss_stepper_config *search_cfg, const ss_stepper_type *orbit_type,
		  const ss_stepper_config *orbit_cfg, const ss_orbit_spec *spec, double z,
		  double t0, const double y0[], ss_orbit_result **out, char *msg, size_t len)
{
	size_t n = sys->dim;
	*out = NULL;
	if (!(z > 0) || !isfinite(z)) {
		ss_msg(msg, len, "orbit: z = %g must be a finite number > 0", z);
		return SS_EINVAL;
	}
	ss_orbit_spec spm = *spec;   /* the maps' tangents are good to ~100 rtol */
	spm.resolution = fmax(spec->resolution, 100 * orbit_cfg->rtol);
	spec = &spm;
	ss_stepper_config loose = *orbit_cfg;
	loose.rtol = fmin(0.1, 100 * orbit_cfg->rtol);
	loose.atol = 100 * orbit_cfg->atol;
	ss_tangent *tg = ss_tangent_create(sys, n, fused, msg, len);
	if (!tg)
		return SS_EINVAL;
	const ss_system *ts = ss_tangent_system(tg);
	ss_stepper *srch = NULL, *base = NULL, *ext = NULL, *base2 = NULL, *ext2 = NULL;
	ss_orbit_result *r = NULL, *r2 = NULL;
	int st = SS_EINVAL;
	if (!(srch = ss_stepper_alloc(search_type, sys, search_cfg, msg, len))
	    || !(base = ss_stepper_alloc(orbit_type, sys, orbit_cfg, msg, len))
	    || !(ext = ss_stepper_alloc(orbit_type, ts, orbit_cfg, msg, len))
	    || !(base2 = ss_stepper_alloc(orbit_type, sys, &loose, msg, len))
	    || !(ext2 = ss_stepper_alloc(orbit_type, ts, &loose, msg, len)))
		goto done;
	st = ss_orbit_find(srch, base, ext, tg, spec, t0, y0, &r, msg, len);
	if (st != SS_SUCCESS || r->kind == SS_ORBIT_NONE)
		goto done;
	r->error = calloc(n, sizeof(double));
	r->tolerance = calloc(n, sizeof(double));
	if (!r->error || !r->tolerance) {
		st = SS_ENOMEM;
		goto done;
	}
	double floor_ = 0;
	if (r->kind == SS_ORBIT_FIXED_POINT) {
		double *J = malloc(n * n * sizeof(double)), fro = 0;
		if (!J) {
			st = SS_ENOMEM;
			goto done;
		}
		if (sys->jac(t0, r->x, J, NULL, sys->params) == SS_SUCCESS)
			for (size_t i = 0; i < n * n; i++)
				fro += J[i] * J[i];
		free(J);
		for (size_t i = 0; i < n; i++)
			r->error[i] = 1e3 * DBL_EPSILON * sqrt(fro);
	} else {
		/* the looser maps are only smooth to ~their tolerance: Newton
		 * on them stops at 100 times it */
		char m2[512];
		ss_orbit_spec sp2 = *spec;
		sp2.newton_tol = fmin(0.1, fmax(spec->newton_tol, 100 * loose.rtol));
		sp2.resolution = fmin(0.1, fmax(spec->resolution, 100 * loose.rtol));
		int s2 = ss_orbit_solve(base2, ext2, tg, &sp2, r->x, r->crossings, &r2, m2, sizeof m2);
		if (s2 != SS_SUCCESS) {
			ss_msg(msg, len, "orbit: the error-bar run (rtol %g) failed: %s", loose.rtol, m2);
			st = s2;
			goto done;
		}
		for (size_t i = 0; i < n; i++)
			r->error[i] = fabs(r->exponents[i] - r2->exponents[i]);
		r->stats.steps += r2->stats.steps;
		r->stats.rhs_evals += r2->stats.rhs_evals;
		r->stats.jac_evals += r2->stats.jac_evals;
		floor_ = trivial_exponent(r);
	}
	for (size_t i = 0; i < n; i++)
		r->tolerance[i] = z * r->error[i] + floor_;
	r->lyap_kind = ss_lyap_classify(r->exponents, r->tolerance, n, &r->n_positive,
					&r->n_zero, &r->n_negative);
	r->ky_dim = ss_kaplan_yorke(r->exponents, n);
done:
	ss_orbit_result_free(r2);
	ss_stepper_free(srch);
	ss_stepper_free(base);
	ss_stepper_free(ext);
	ss_stepper_free(base2);
	ss_stepper_free(ext2);
	ss_tangent_free(tg);
	*out = r;
	return st;
}
