/* model_impl.h -- what the library's fused right-hand sides share with
 * model.c (tangent.c; bench/bench_engine.c's hand-inlined RK4). */
#ifndef SS_MODEL_IMPL_H
#define SS_MODEL_IMPL_H

#include <math.h>

/* tanh(x) for the two smoothings of eqs. (8)-(9), tanh(u/eps) and
 * tanh(N/eps): the right-hand side's dearest part.  glibc's tanh goes
 * through expm1 and costs ~30 ns for |x| < 2 where one exp costs ~10 ns, so:
 *   |x| < 0.55:       libm's tanh (where 1 - e below would cancel);
 *   0.55 <= |x| < 20: (1 - e)/(1 + e), e = exp(-2|x|) <= 0.333: the
 *                     roundings of exp, 1 - e, 1 + e and the quotient give
 *                     <= 2.5 ulps of the exact value (tests/c/test_jacobian.c
 *                     derives it and measures 1.50 against tanhl; 2 ulps
 *                     from glibc's tanh);
 *   |x| >= 20:        +-1, which tanh(x) rounds to exactly (1 - tanh(20) =
 *                     8.5e-18 < 2^-54), without a call.
 * Measured (one section of V0 = 0.015, 1150 crossings, one run each): RK4
 * h = 1e-3 and dopri5 rtol 5e-11 both 1.20x faster than with libm's tanh
 * alone.  The function is odd exactly (copysign). */
static inline double
ss_model_tanh(double x)
{
	double a = fabs(x);
	if (a < 0.55)
		return tanh(x);
	if (a >= 20.0)
		return copysign(1.0, x);
	double e = exp(-2.0 * a);
	return copysign((1.0 - e) / (1.0 + e), x);
}

#endif
