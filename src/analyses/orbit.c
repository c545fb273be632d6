/* orbit.c -- stable fixed points and periodic orbits found directly, and
 * their exact Lyapunov exponents (ss_orbit.h): the result, the spec and
 * the helpers the parts share; the parts are listed in orbit_impl.h.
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

#include "orbit_impl.h"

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
	*spec = (ss_orbit_spec)SS_ORBIT_SPEC_INIT;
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

ss_orbit_result *
ss_orbit_result_alloc(size_t n)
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
	r->segments = 1;
	if (!r->x || !r->mult_re || !r->mult_im || !r->exponents || !r->y_end) {
		ss_orbit_result_free(r);
		return NULL;
	}
	return r;
}

/* max_i |a_i - b_i| / max_i |b_i| */
double
ss_orbit_dist(const double *a, const double *b, size_t n)
{
	double d = 0, s = 0;
	for (size_t i = 0; i < n; i++) {
		d = fmax(d, fabs(a[i] - b[i]));
		s = fmax(s, fabs(b[i]));
	}
	return s > 0 ? d / s : d;
}

int
ss_orbit_spec_check(const ss_orbit_spec *sp, size_t n, char *msg, size_t len)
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
	if (sp->map_evals < 0) {
		ss_msg(msg, len, "orbit: map_evals = %ld must be >= 0 (0: no bound)", sp->map_evals);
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
	if (sp->segments < 0 || sp->segments > 1000) {
		ss_msg(msg, len, "orbit: segments = %d must lie in 0..1000 (0 or 1: single shooting)",
		       sp->segments);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

void
ss_orbit_add_stats(ss_stepper_stats *acc, const ss_stepper *s, ss_stepper_stats *before)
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

int
ss_orbit_stepper_fail(ss_stepper *s, int st, char *msg, size_t len)
{
	ss_msg(msg, len, "orbit: %s: %s", ss_stepper_name(s), ss_stepper_error(s));
	return st;
}
