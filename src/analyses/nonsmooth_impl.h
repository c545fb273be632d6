/* nonsmooth_impl.h -- what the limit's analyses share (ss_nonsmooth.h):
 *   nonsmooth_orbit.c  the flow's derivative, periodic orbits
 *   nonsmooth_lyap.c   the time-average Lyapunov spectrum
 * Internal to the library (hidden symbols). */
#ifndef SS_NONSMOOTH_IMPL_H
#define SS_NONSMOOTH_IMPL_H

#include "stickslip/ss_nonsmooth.h"

/* The switches of one nonsmooth-dopri5 run, as its switch hook reports them
 * (ss_nonsmooth_stepper_on_switch with ss_ns_log_switch and a zeroed log):
 * each switch's time, state and modes; oom when a realloc failed (the hook
 * then stopped the run).  The caller frees v. */
typedef struct {
	double t, y[SS_MODEL_DIM];
	int from, to;
} ss_ns_switch;

typedef struct {
	ss_ns_switch *v;
	size_t n, cap;
	int oom;
} ss_ns_switch_log;

/* An ss_ns_switch_fn appending to the ss_ns_switch_log data: 0, or 1 (stop)
 * when out of memory. */
int ss_ns_log_switch(double t, const double y[], int from, int to, void *data);

/* The saltation matrix S[64] (row-major) of the switch from mode `from` to
 * `to` at (t, y): S = I + (f+ - f-) n^T / (n^T f-), n the gradient of the
 * guard that fired (nonsmooth_orbit.c says which).  S - I has rank <= 1.
 * SS_SUCCESS, or SS_ESOLVER for a tangential switch where the field jumps
 * (msg says so). */
int ss_ns_saltation_at(const ss_params *p, double t, const double y[], int from, int to,
		       double S[], char *msg, size_t len);

#endif
