/* nonsmooth_fixed.c -- an equilibrium of the limit eps -> 0 (ss_nonsmooth.h):
 * ss_nonsmooth_fixed_point.
 *
 * At an equilibrium the velocities vanish, so V2 = 0 and u = V0: for V0 != 0
 * the only mode with a rest point inside it is a slip mode (slip+ for V0 > 0)
 * while in contact, or free when the root of that slip field has N <= 0.
 * Each mode's field is smooth (ss_nonsmooth_mode_rhs, _jac), so its root is
 * found by the smooth model's root finder (ss_fixed_point_solve on the mode's
 * field as a system) and its eigenvalues are those of the mode's Jacobian:
 * the root lies strictly inside the mode (u = V0 != 0; N > 0 or N < 0), so
 * near it the limit's flow is that field's and these eigenvalues decide its
 * stability.  Stick (u = 0) holds V2 = V0 != 0: no rest point.  V0 = 0 has
 * none strictly inside a slip mode and is refused.
 */
#include <math.h>
#include <string.h>

#include "stickslip/ss_fixedpoint.h"
#include "stickslip/ss_nonsmooth.h"
#include "nonsmooth_impl.h"
#include "stepper_impl.h"   /* ss_msg */

/* nonsmooth_impl.h */
int
ss_ns_mode_rhs(double t, const double y[], double dydt[], void *data)
{
	const ss_ns_mode_ctx *c = data;
	(void)t;
	return ss_nonsmooth_mode_rhs(c->m, c->p, y, dydt);
}

/* nonsmooth_impl.h */
int
ss_ns_mode_jac(double t, const double y[], double *dfdy, double dfdt[], void *data)
{
	const ss_ns_mode_ctx *c = data;
	(void)t;
	if (dfdt)
		memset(dfdt, 0, SS_MODEL_DIM * sizeof(double));
	return ss_nonsmooth_mode_jac(c->m, c->p, y, dfdy);
}

int
ss_nonsmooth_fixed_point(const ss_params *p, double y[], const ss_fp_config *cfg, int *mode,
			 double *residual, long *iterations, double re[], double im[], char *msg,
			 size_t len)
{
	if (!(p->v0 != 0) || !isfinite(p->v0)) {
		ss_msg(msg, len, "fixed point of the limit: V0 = %g: expected V0 != 0 (at V0 = 0 "
		       "the belt is at rest: no rest point inside a slip mode)", p->v0);
		return SS_EINVAL;
	}
	const int slip = p->v0 > 0 ? SS_NS_SLIP_POS : SS_NS_SLIP_NEG;
	const int tries[2] = { slip, SS_NS_FREE };
	double guess[SS_MODEL_DIM];
	memcpy(guess, y, sizeof guess);
	char why[512] = "";
	int st = SS_ESOLVER, found = -1;
	for (int i = 0; i < 2 && found < 0; i++) {
		ss_ns_mode_ctx c = { p, tries[i] };
		ss_system sys = { .rhs = ss_ns_mode_rhs, .jac = ss_ns_mode_jac, .dim = SS_MODEL_DIM,
				  .params = &c };
		memcpy(y, guess, sizeof guess);
		st = ss_fixed_point_solve(&sys, 0.0, y, cfg, residual, iterations, why, sizeof why);
		if (st == SS_SUCCESS && ss_nonsmooth_mode_of(p, y) == tries[i])
			found = tries[i];
		else if (st == SS_SUCCESS)   /* the root of this field lies outside its mode */
			st = SS_ESOLVER;
		if (st == SS_EINVAL)
			break;
	}
	if (found < 0) {
		if (st == SS_ESOLVER && why[0] == '\0')
			ss_msg(msg, len, "fixed point of the limit: the roots of the %s and free "
			       "fields lie outside their modes", ss_nonsmooth_mode_name(slip));
		else
			ss_msg(msg, len, "fixed point of the limit: %s", why);
		memcpy(y, guess, sizeof guess);
		return st == SS_SUCCESS ? SS_ESOLVER : st;
	}
	*mode = found;
	ss_ns_mode_ctx c = { p, found };
	ss_system sys = { .rhs = ss_ns_mode_rhs, .jac = ss_ns_mode_jac, .dim = SS_MODEL_DIM,
			  .params = &c };
	st = ss_jacobian_eigenvalues(&sys, 0.0, y, re, im, why, sizeof why);
	if (st != SS_SUCCESS)
		ss_msg(msg, len, "fixed point of the limit: %s", why);
	return st;
}
