/* nonsmooth_impl.h -- what the limit's analyses share (ss_nonsmooth.h):
 *   nonsmooth_orbit.c  the flow's derivative, periodic orbits
 *   nonsmooth_lyap.c   the time-average Lyapunov spectrum
 * Internal to the library (hidden symbols). */
#ifndef SS_NONSMOOTH_IMPL_H
#define SS_NONSMOOTH_IMPL_H

#include "stickslip/ss_nonsmooth.h"

/* The saltation matrix S[64] (row-major) of the switch from mode `from` to
 * `to` at (t, y): S = I + (f+ - f-) n^T / (n^T f-), n the gradient of the
 * guard that fired (nonsmooth_orbit.c says which).  S - I has rank <= 1.
 * SS_SUCCESS, or SS_ESOLVER for a tangential switch where the field jumps
 * (msg says so). */
int ss_ns_saltation_at(const ss_params *p, double t, const double y[], int from, int to,
		       double S[], char *msg, size_t len);

#endif
