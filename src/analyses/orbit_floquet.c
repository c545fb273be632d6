/* orbit_floquet.c -- Floquet multipliers and exponents of a periodic orbit
 * (orbit_impl.h): from the monodromy matrix M (its eigenvalues), or by the
 * periodic QR algorithm on the pieces of the cycle where M's eigenvalues
 * span too many orders of magnitude; stability from the multipliers. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "orbit_impl.h"

/* Repetitions of the cycle in the periodic QR: enough for R T >= 1e7
 * time units (a complex pair's two exponents, which the QR cannot tell
 * apart, oscillate by O(1) / (R T) around their common value), at least
 * 64, and at most 2e6 / k QR steps in all. */
#define PQR_TIME 1e7
#define PQR_MIN 64
#define PQR_STEPS 2e6

/* One step of the periodic QR for the model's n = 8, m = 7 (the sizes
 * known to the compiler, so that it unrolls the loops and keeps Q in
 * registers): Z = P Q, then modified Gram-Schmidt on Z with ln|R_cc| into
 * lr.  The operations of the generic step below (the product, then
 * ss_ortho_qr's MGS) in the same order, so the same bits: the fixed sizes
 * only change the code, not the arithmetic.  Measured: the periodic QR at
 * V0 = 0.03 (88 crossings, 16 pieces each, 1420 repetitions: 2.0e6 steps)
 * was ~40 % of that row's CPU (perf). */
#define PQR_N 8
#define PQR_M 7
static int
pqr_step8(const double *P, const double *Q, double *Z, double *lr)
{
	for (size_t c = 0; c < PQR_M; c++)
		for (size_t i = 0; i < PQR_N; i++) {
			double a = 0;
			for (size_t j = 0; j < PQR_N; j++)
				a += P[i * PQR_N + j] * Q[c * PQR_N + j];
			Z[c * PQR_N + i] = a;
		}
	/* MGS right-looking: q_j normalised, then projected out of every later
	 * column at once.  Each column still gets its projections j = 0, 1, ..
	 * in order, each on the column as the previous one left it (the
	 * left-looking loop of ss_ortho_qr, the same bits), but the columns'
	 * projections no longer wait on each other: the loop's critical path
	 * is m normalisations instead of m (m - 1) / 2 projections. */
	for (size_t j = 0; j < PQR_M; j++) {
		double *q = Z + j * PQR_N;
		double nn = 0;
		for (size_t i = 0; i < PQR_N; i++)
			nn += q[i] * q[i];
		nn = sqrt(nn);
		if (!(nn > 0) || !isfinite(nn))
			return SS_ENONFINITE;
		for (size_t i = 0; i < PQR_N; i++)
			q[i] = q[i] / nn;
		lr[j] = nn;
		for (size_t c = j + 1; c < PQR_M; c++) {
			double *v = Z + c * PQR_N;
			double r = 0;
			for (size_t i = 0; i < PQR_N; i++)
				r += q[i] * v[i];
			for (size_t i = 0; i < PQR_N; i++)
				v[i] -= r * q[i];
		}
	}
	for (size_t j = 0; j < PQR_M; j++)
		lr[j] = log(lr[j]);
	return SS_SUCCESS;
}

/* The exponents by the periodic QR algorithm: Benettin's method on the
 * exact periodic sequence Phi_1 .. Phi_k repeated R times, n - 1 vectors,
 * averaged over the second half of the repetitions (the alignment done)
 * and lambda_n by the sum rule. */
int
ss_orbit_periodic_qr(ss_orbit_result *r, const double *phis, long k, double T, double trint,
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
			if (n == PQR_N) {
				if ((st = pqr_step8(P, Q, Z, lr)) != SS_SUCCESS)
					break;
			} else {
				for (size_t c = 0; c < m; c++)
					for (size_t i = 0; i < n; i++) {
						double a = 0;
						for (size_t j = 0; j < n; j++)
							a += P[i * n + j] * Q[c * n + j];
						Z[c * n + i] = a;
					}
				if ((st = ss_ortho_qr(SS_ORTHO_MGS, 0, n, m, Z, lr)) != SS_SUCCESS)
					break;
			}
			double *sw = Q;   /* Z is the next Q */
			Q = Z;
			Z = sw;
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
int
ss_orbit_floquet(ss_orbit_result *r, const double *M, double T, double trint,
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
int
ss_orbit_stable(const ss_orbit_result *r)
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
