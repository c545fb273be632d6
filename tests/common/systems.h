/* systems.h -- the known-answer systems of the Lyapunov tests.
 *
 * Lorenz (sigma, rho, beta) = (10, 28, 8/3): exponents 0.9056, 0, -14.5723
 * (Sprott, "Chaos and Time-Series Analysis", 2003, table 5.1; the same to
 * four decimals in Viswanath's 2004 computation and DynamicalSystems.jl's
 * ChaosTools tests); tr J = -(sigma + 1 + beta) everywhere, so the sum of
 * the three is -13.6667 exactly.
 *
 * Linear systems y' = A y: the tangent equations do not depend on y, so
 * y = 0 throughout and the exponents follow from A alone.
 */
#ifndef SS_TEST_LYAP_SYSTEMS_H
#define SS_TEST_LYAP_SYSTEMS_H

#include <math.h>
#include <string.h>
#include "stickslip/stickslip.h"
#include "../common/linear_sys.h"   /* linear_sys: y' = A y + c */

#define LORENZ_SIGMA 10.0
#define LORENZ_RHO 28.0
#define LORENZ_BETA (8.0 / 3.0)

static inline int
lorenz_rhs(double t, const double y[], double f[], void *p)
{
	(void)t;
	(void)p;
	f[0] = LORENZ_SIGMA * (y[1] - y[0]);
	f[1] = y[0] * (LORENZ_RHO - y[2]) - y[1];
	f[2] = y[0] * y[1] - LORENZ_BETA * y[2];
	return SS_SUCCESS;
}

static inline int
lorenz_jac(double t, const double y[], double *J, double dfdt[], void *p)
{
	(void)t;
	(void)p;
	const double a[9] = { -LORENZ_SIGMA, LORENZ_SIGMA, 0,
			      LORENZ_RHO - y[2], -1, -y[0],
			      y[1], y[0], -LORENZ_BETA };
	memcpy(J, a, sizeof a);
	if (dfdt)
		memset(dfdt, 0, 3 * sizeof(double));
	return SS_SUCCESS;
}

static inline ss_system
lorenz_system(void)
{
	ss_system s = { .rhs = lorenz_rhs, .jac = lorenz_jac, .dim = 3 };
	return s;
}

/* A bound on RK4's sum-rule residual for Lorenz at step h.  One RK4 step
 * maps a tangent vector by P ~ R(h J), R(z) = 1 + z + .. + z^4/24, so over
 * the step ln|det P| - h tr J = sum_i (ln R(h mu_i) - h mu_i) =
 * -sum_i (h mu_i)^5 / 120 + O(h^6): the residual per unit time is at most
 * n (h rho)^5 / (120 h), rho a bound on the spectral radius of J on the
 * attractor; a factor 2 covers the O(h^6) terms and the change of J within
 * a step.  rho <= |J|_F = sqrt(200 + (28 - z)^2 + 1 + 2 x^2 + y^2 + 64/9)
 * <= 51 for |x| <= 20, |y| <= 28, 0 <= z <= 50, the attractor's extent.
 * The quadrature of tr J is exact (it is constant). */
static inline double
lorenz_sum_rule_bound(double h)
{
	const double rho = 51;
	return 2 * 3 * pow(h * rho, 5) / (120 * h);
}

/* RK4's stability function R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24: one RK4
 * step maps a solution e^{mu t} of y' = mu y to R(h mu) times itself, so
 * the exponent RK4 computes for an eigenvalue mu is ln|R(h mu)| / h. */
static inline double
rk4_growth_re(double a, double w, double h)
{
	/* |R(z)| for z = h (a + i w), by complex Horner */
	double zr = h * a, zi = h * w;
	double pr = 1.0 / 24, pi = 0;
	const double c[4] = { 1.0 / 6, 0.5, 1.0, 1.0 };
	for (int i = 0; i < 4; i++) {
		double nr = pr * zr - pi * zi + c[i], ni = pr * zi + pi * zr;
		pr = nr;
		pi = ni;
	}
	return log(sqrt(pr * pr + pi * pi)) / h;
}

#endif
