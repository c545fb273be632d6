/* nvector_fast.c -- compiled replacements for the serial N_Vector kernels
 * CVODE spends its time in.
 *
 * Debian 12's libsundials 6.4.1 is built without optimisation: its
 * N_VWSqrSumLocal_Serial keeps every variable on the stack (objdump shows
 * ~20 instructions per element where an optimised loop needs 2-3).  Under
 * callgrind these kernels were half of a Lyapunov run's instructions with
 * the block solver (N_VLinearSum 32 %, N_VWSqrSum 20 %).  The serial
 * vector's ops table is public (SUNDIALS' way to supply an implementation),
 * so the hot entries are pointed at the loops below; N_VClone copies the
 * table, so every vector CVODE clones from y gets them.  The arithmetic is
 * nvector_serial.c's, element by element and in the same order, except
 * that its special cases of N_VLinearSum with a = +-b compute a (x +- y)
 * where this computes a x + b y: results agree to rounding, not bitwise.
 *
 * Used by cvode_block.c only; the plain cvode stepper could call
 * ss_nvector_fast() on its vector too (one line), with the same effect.
 */
#include <math.h>

#include <nvector/nvector_serial.h>

#include "nvector_fast.h"

#define LEN(v) ((size_t)NV_LENGTH_S(v))

/* z may be x or y (CVODE updates in place) but never overlaps them
 * partially, so an element depends only on the same element of the
 * inputs: tell gcc, which otherwise keeps these loops scalar. */
#if defined(__GNUC__) && !defined(__clang__)
#define SS_IVDEP _Pragma("GCC ivdep")
/* -O2's "very cheap" vectoriser declines loops of unknown length; these
 * are the loops worth vectorising (65 elements, millions of calls). */
#pragma GCC optimize("tree-vectorize")
#else
#define SS_IVDEP
#endif
#define DATA(v) NV_DATA_S(v)

static void
f_linearsum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
	const sunrealtype *xd = DATA(x), *yd = DATA(y);
	sunrealtype *zd = DATA(z);
	const size_t n = LEN(x);
	SS_IVDEP
	for (size_t i = 0; i < n; i++)
		zd[i] = a * xd[i] + b * yd[i];
}

static void
f_const(sunrealtype c, N_Vector z)
{
	sunrealtype *zd = DATA(z);
	const size_t n = LEN(z);
	SS_IVDEP
	for (size_t i = 0; i < n; i++)
		zd[i] = c;
}

static void
f_prod(N_Vector x, N_Vector y, N_Vector z)
{
	const sunrealtype *xd = DATA(x), *yd = DATA(y);
	sunrealtype *zd = DATA(z);
	const size_t n = LEN(x);
	SS_IVDEP
	for (size_t i = 0; i < n; i++)
		zd[i] = xd[i] * yd[i];
}

static void
f_scale(sunrealtype c, N_Vector x, N_Vector z)
{
	const sunrealtype *xd = DATA(x);
	sunrealtype *zd = DATA(z);
	const size_t n = LEN(x);
	SS_IVDEP
	for (size_t i = 0; i < n; i++)
		zd[i] = c * xd[i];
}

static void
f_abs(N_Vector x, N_Vector z)
{
	const sunrealtype *xd = DATA(x);
	sunrealtype *zd = DATA(z);
	const size_t n = LEN(x);
	SS_IVDEP
	for (size_t i = 0; i < n; i++)
		zd[i] = fabs(xd[i]);
}

static void
f_inv(N_Vector x, N_Vector z)
{
	const sunrealtype *xd = DATA(x);
	sunrealtype *zd = DATA(z);
	const size_t n = LEN(x);
	SS_IVDEP
	for (size_t i = 0; i < n; i++)
		zd[i] = 1.0 / xd[i];
}

static void
f_addconst(N_Vector x, sunrealtype b, N_Vector z)
{
	const sunrealtype *xd = DATA(x);
	sunrealtype *zd = DATA(z);
	const size_t n = LEN(x);
	SS_IVDEP
	for (size_t i = 0; i < n; i++)
		zd[i] = xd[i] + b;
}

static sunrealtype
f_wsqrsumlocal(N_Vector x, N_Vector w)
{
	const sunrealtype *xd = DATA(x), *wd = DATA(w);
	const size_t n = LEN(x);
	sunrealtype s = 0;
	for (size_t i = 0; i < n; i++) {
		sunrealtype p = xd[i] * wd[i];
		s += p * p;
	}
	return s;
}

static sunrealtype
f_wrmsnorm(N_Vector x, N_Vector w)
{
	return sqrt(f_wsqrsumlocal(x, w) / (sunrealtype)LEN(x));
}

static sunrealtype
f_maxnorm(N_Vector x)
{
	const sunrealtype *xd = DATA(x);
	const size_t n = LEN(x);
	sunrealtype m = 0;
	for (size_t i = 0; i < n; i++)
		if (fabs(xd[i]) > m)
			m = fabs(xd[i]);
	return m;
}

/* z = sum_j c[j] X[j] */
static int
f_linearcombination(int nv, sunrealtype *c, N_Vector *X, N_Vector z)
{
	sunrealtype *zd = DATA(z);
	const size_t n = LEN(z);
	if (nv < 1)
		return -1;
	if (X[0] == z) {
		/* in place: z = c0 z + sum_{j>0} c_j X_j, in nvector_serial's order */
		const sunrealtype c0 = c[0];
		if (c0 != 1.0)
			for (size_t i = 0; i < n; i++)
				zd[i] *= c0;
		for (int j = 1; j < nv; j++) {
			const sunrealtype *xd = DATA(X[j]), cj = c[j];
			SS_IVDEP
			for (size_t i = 0; i < n; i++)
				zd[i] += cj * xd[i];
		}
		return 0;
	}
	const sunrealtype *x0 = DATA(X[0]), c0 = c[0];
	SS_IVDEP
	for (size_t i = 0; i < n; i++)
		zd[i] = c0 * x0[i];
	for (int j = 1; j < nv; j++) {
		const sunrealtype *xd = DATA(X[j]), cj = c[j];
		SS_IVDEP
		for (size_t i = 0; i < n; i++)
			zd[i] += cj * xd[i];
	}
	return 0;
}

/* Z[j] = a[j] x + Y[j] */
static int
f_scaleaddmulti(int nv, sunrealtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
	const sunrealtype *xd = DATA(x);
	const size_t n = LEN(x);
	for (int j = 0; j < nv; j++) {
		const sunrealtype *yd = DATA(Y[j]), aj = a[j];
		sunrealtype *zd = DATA(Z[j]);
		SS_IVDEP
		for (size_t i = 0; i < n; i++)
			zd[i] = aj * xd[i] + yd[i];
	}
	return 0;
}

void
ss_nvector_fast(N_Vector v)
{
	struct _generic_N_Vector_Ops *o = v->ops;
	o->nvlinearsum = f_linearsum;
	o->nvconst = f_const;
	o->nvprod = f_prod;
	o->nvscale = f_scale;
	o->nvabs = f_abs;
	o->nvinv = f_inv;
	o->nvaddconst = f_addconst;
	o->nvwrmsnorm = f_wrmsnorm;
	o->nvwsqrsumlocal = f_wsqrsumlocal;
	o->nvmaxnorm = f_maxnorm;
	o->nvmaxnormlocal = f_maxnorm;
	o->nvlinearcombination = f_linearcombination;
	o->nvscaleaddmulti = f_scaleaddmulti;
}
