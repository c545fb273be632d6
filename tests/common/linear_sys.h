/* linear_sys.h -- the linear test system y' = A y + c of every C test
 * (tests/c, tests/lyap), written once: its solution exp(A t) y0 (c = 0)
 * and its Lyapunov exponents (the real parts of A's eigenvalues) are known
 * in closed form, and its Jacobian is A exactly. */
#ifndef SS_TEST_LINEAR_SYS_H
#define SS_TEST_LINEAR_SYS_H

#include <string.h>
#include "stickslip/stickslip.h"

/* y' = A y + c with A n x n row-major (c may be NULL: 0). */
typedef struct {
	size_t n;
	const double *A;
	const double *c;
} linear_sys;

static inline int
linear_rhs(double t, const double y[], double f[], void *p)
{
	const linear_sys *L = p;
	(void)t;
	for (size_t i = 0; i < L->n; i++) {
		double s = L->c ? L->c[i] : 0;
		for (size_t j = 0; j < L->n; j++)
			s += L->A[i * L->n + j] * y[j];
		f[i] = s;
	}
	return SS_SUCCESS;
}

static inline int
linear_jac(double t, const double y[], double *J, double dfdt[], void *p)
{
	const linear_sys *L = p;
	(void)t;
	(void)y;
	memcpy(J, L->A, L->n * L->n * sizeof(double));
	if (dfdt)
		memset(dfdt, 0, L->n * sizeof(double));
	return SS_SUCCESS;
}

static inline ss_system
linear_system(linear_sys *L)
{
	ss_system s = { .rhs = linear_rhs, .jac = linear_jac, .dim = L->n, .params = L };
	return s;
}

#endif
