/* ortho.c -- re-orthonormalisation of the tangent vectors, V = Q R
 * (ss_lyapunov.h), V n x k column-major, overwritten by Q; ln|R_ii| out.
 *
 *   cgs  classical Gram-Schmidt: r_jc = q_j . v_c with the original v_c,
 *        then v_c -= sum_j r_jc q_j (the paper's "Gram-Schmidt
 *        orthonormalization", as in Kuznetsov's and Awrejcewicz's texts).
 *        Loss of orthogonality grows like eps kappa^2 (Bjorck 1967).
 *   mgs  modified Gram-Schmidt: each projection uses the updated v_c; loss
 *        of orthogonality like eps kappa.
 *   householder  GSL's gsl_linalg_QR_decomp (Golub & Van Loan 5.2.1); Q
 *        orthogonal to rounding whatever kappa.
 * For the exponents only R_kk matters, and even the loss of orthogonality
 * of CGS does not bias them much: the part of q_c left in span(q_1..q_c-1)
 * is mapped into span(Phi q_1..Phi q_c-1) and projected out again at the
 * next step.  What does bias them is a spread of the column norms beyond
 * 1/eps (see ss_lyapunov.h).
 *
 * single_precision rounds V to float before the QR and each q_c as soon as
 * it is computed (Gram-Schmidt projects the later columns on the stored,
 * rounded q_j; Householder's Q is rounded at the end), the arithmetic
 * staying double: an emulation of a program that stores its tangent
 * vectors in single precision and computes in a wider format (as the x87
 * FPU does with Fortran REAL or Pascal "single" variables).
 * The state and the integration stay double; the rounding that matters is
 * the one of the stored vectors: once the last column has shrunk below
 * 2^-24 of the others, its residual after the projections is the rounding
 * of the stored data, and ln R_kk sticks at ~ln(2^-24) + O(1).  Rounding
 * only at the end (projecting on unrounded q_j) gives a floor near
 * 2^-36 instead: how a program stores Q matters, and this is the simplest
 * single-precision one (README, "Lyapunov spectra").
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "stickslip/ss_lyapunov.h"

static const char *const names[] = { "cgs", "mgs", "householder" };

const char *
ss_ortho_name(int method)
{
	return method >= 0 && method <= SS_ORTHO_HOUSEHOLDER ? names[method] : NULL;
}

int
ss_ortho_by_name(const char *name)
{
	for (int i = 0; i <= SS_ORTHO_HOUSEHOLDER; i++)
		if (strcmp(name, names[i]) == 0)
			return i;
	return -1;
}

/* store_float: each q_c is rounded to float as soon as it is computed, as a
 * program storing Q in single precision does, so the later columns are
 * projected on the stored (rounded) q_j. */
static int
gram_schmidt(int modified, int store_float, size_t n, size_t k, double *V, double logr[])
{
	for (size_t c = 0; c < k; c++) {
		double *v = V + c * n;
		if (modified) {
			for (size_t j = 0; j < c; j++) {
				const double *q = V + j * n;
				double r = 0;
				for (size_t i = 0; i < n; i++)
					r += q[i] * v[i];
				for (size_t i = 0; i < n; i++)
					v[i] -= r * q[i];
			}
		} else {
			double r[c > 0 ? c : 1];
			for (size_t j = 0; j < c; j++) {
				const double *q = V + j * n;
				double s = 0;
				for (size_t i = 0; i < n; i++)
					s += q[i] * v[i];
				r[j] = s;
			}
			for (size_t j = 0; j < c; j++)
				for (size_t i = 0; i < n; i++)
					v[i] -= r[j] * V[j * n + i];
		}
		double nn = 0;
		for (size_t i = 0; i < n; i++)
			nn += v[i] * v[i];
		nn = sqrt(nn);
		if (!(nn > 0) || !isfinite(nn))
			return SS_ENONFINITE;
		for (size_t i = 0; i < n; i++)
			v[i] = store_float ? (double)(float)(v[i] / nn) : v[i] / nn;
		logr[c] = log(nn);
	}
	return SS_SUCCESS;
}

static int
householder(size_t n, size_t k, double *V, double logr[])
{
	gsl_matrix *A = gsl_matrix_alloc(n, k);
	gsl_matrix *Q = gsl_matrix_alloc(n, n);
	gsl_matrix *R = gsl_matrix_alloc(n, k);
	gsl_vector *tau = gsl_vector_alloc(k < n ? k : n);
	int st = SS_SUCCESS;
	if (!A || !Q || !R || !tau) {
		st = SS_ENOMEM;
		goto out;
	}
	for (size_t c = 0; c < k; c++)
		for (size_t i = 0; i < n; i++)
			gsl_matrix_set(A, i, c, V[c * n + i]);
	/* GSL_ERROR in these two only on mismatched sizes, which the
	 * allocations above rule out: the host's GSL handler is left alone
	 * (gsl_steppers.c says why). */
	int g = gsl_linalg_QR_decomp(A, tau);
	if (g == GSL_SUCCESS)
		g = gsl_linalg_QR_unpack(A, tau, Q, R);
	if (g != GSL_SUCCESS) {
		st = SS_ENONFINITE;
		goto out;
	}
	for (size_t c = 0; c < k; c++) {
		double r = gsl_matrix_get(R, c, c);
		if (!(fabs(r) > 0) || !isfinite(r)) {
			st = SS_ENONFINITE;
			goto out;
		}
		/* The sign of R_cc is a convention; flipping q_c to make it
		 * positive keeps V continuous with the Gram-Schmidt variants. */
		double s = r > 0 ? 1.0 : -1.0;
		for (size_t i = 0; i < n; i++)
			V[c * n + i] = s * gsl_matrix_get(Q, i, c);
		logr[c] = log(fabs(r));
	}
out:
	gsl_matrix_free(A);
	gsl_matrix_free(Q);
	gsl_matrix_free(R);
	gsl_vector_free(tau);
	return st;
}

static void
round_to_float(size_t n, double *v)
{
	for (size_t i = 0; i < n; i++)
		v[i] = (float)v[i];
}

int
ss_ortho_qr(int method, int single_precision, size_t n, size_t k, double *V, double logr[])
{
	int st;
	if (k < 1 || k > n)
		return SS_EINVAL;
	if (single_precision)
		round_to_float(n * k, V);
	switch (method) {
	case SS_ORTHO_CGS:
	case SS_ORTHO_MGS:
		st = gram_schmidt(method == SS_ORTHO_MGS, single_precision, n, k, V, logr);
		break;
	case SS_ORTHO_HOUSEHOLDER:
		st = householder(n, k, V, logr);
		break;
	default:
		return SS_EINVAL;
	}
	if (single_precision && st == SS_SUCCESS && method == SS_ORTHO_HOUSEHOLDER)
		round_to_float(n * k, V);   /* Gram-Schmidt rounded each q_c as it went */
	return st;
}
