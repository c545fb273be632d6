/* event.c -- event location for one-step methods (stepper_impl.h).
 *
 * A one-step method's step of length tau from (t_n, y_n), tau in [0, h],
 * is a continuous extension of its solution over the step: the crossing of
 * g = 0 is located on it by the Illinois variant of regula falsi (Dowell &
 * Jarratt 1971: superlinear, and it keeps a bracket), to a bracket of a
 * few ulps of t.  The state returned is the bracket end on the far side of
 * the crossing (g >= 0 after a rising crossing), as CVODE's root finder
 * returns.
 */
#include <float.h>
#include <math.h>
#include <string.h>

#include "stepper_impl.h"

int
ss_event_crossed(int dir, double gl, double gr)
{
	int rising = gl < 0 && gr >= 0, falling = gl > 0 && gr <= 0;
	return dir > 0 ? rising : dir < 0 ? falling : rising || falling;
}

/* Locate the crossing in tau in (0, b], given phi(0) = gl, phi(b) = gr
 * (straddling zero) and y_b the state at b.  *te and ye[dim] receive the
 * far end of the final bracket; scratch[dim] is work space. */
static int
locate(ss_partial_fn partial, void *ctx, size_t dim, double tn, double b, double gl,
       double gr, const double *y_b, ss_event_fn g, void *gdata, double *scratch,
       double *te, double *ye)
{
	/* psi = sign * phi has psi(a) < 0 <= psi(b) throughout. */
	double sign = gl < 0 ? 1.0 : -1.0;
	double a = 0.0, fa = sign * gl, fb = sign * gr;
	int side = 0, st;
	memcpy(ye, y_b, dim * sizeof(double));
	/* Stop at a bracket of a few ulps of t: nothing finer is representable
	 * in the time reported.  100 iterations: Illinois needs ~10, and the
	 * bisection fallback guarantees progress in the rest. */
	double tol = 4.0 * DBL_EPSILON * (fabs(tn) + b);
	for (int it = 0; it < 100 && b - a > tol && fb != 0; it++) {
		double c = b - fb * (b - a) / (fb - fa);
		if (!(c > a && c < b))
			c = 0.5 * (a + b);
		if ((st = partial(ctx, c, scratch)) != SS_SUCCESS)
			return st;
		double fc = sign * g(tn + c, scratch, gdata);
		if (!isfinite(fc))
			return SS_ENONFINITE;
		if (fc >= 0) {
			b = c;
			fb = fc;
			memcpy(ye, scratch, dim * sizeof(double));
			if (side == 1)
				fa *= 0.5;   /* Illinois: halve the stale end */
			side = 1;
		} else {
			a = c;
			fa = fc;
			if (side == -1)
				fb *= 0.5;
			side = -1;
		}
	}
	*te = tn + b;
	return SS_SUCCESS;
}

int
ss_event_check(ss_partial_fn partial, void *ctx, size_t dim, double tn, double tau,
	       double gl, double gr, const double *y_tau, ss_event_fn g, int dir,
	       void *gdata, double *scratch, double t_cur, double slack, double *t_cur_out,
	       double *t, double y[])
{
	if (!ss_event_crossed(dir, gl, gr))
		return SS_SUCCESS;
	double te;
	int st = locate(partial, ctx, dim, tn, tau, gl, gr, y_tau, g, gdata, scratch, &te, y);
	if (st != SS_SUCCESS)
		return st;
	/* A crossing at or before t_cur was reported already: it is found again
	 * when a step is retaken after its event, or after an output inside the
	 * step; slack absorbs the locator's last-ulp differences. */
	if (te <= t_cur + slack)
		return SS_SUCCESS;
	*t = te;
	*t_cur_out = te;
	return SS_EVENT;
}
