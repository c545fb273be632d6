/* nonsmooth_impl.h -- what the limit's analyses share (ss_nonsmooth.h):
 *   nonsmooth_orbit.c  the flow's derivative, periodic orbits, the maps' budget
 *   nonsmooth_search.c the attractor search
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

/* Mode m's smooth field as a generic system: params an ss_ns_mode_ctx
 * (nonsmooth_fixed.c; the root finder's and the equilibria's continuation). */
typedef struct {
	const ss_params *p;
	int m;
} ss_ns_mode_ctx;
int ss_ns_mode_rhs(double t, const double y[], double dydt[], void *data);
int ss_ns_mode_jac(double t, const double y[], double *dfdy, double dfdt[], void *data);

/* An ss_ns_switch_fn appending to the ss_ns_switch_log data: 0, or 1 (stop)
 * when out of memory. */
int ss_ns_log_switch(double t, const double y[], int from, int to, void *data);

/* The maps' budget of the limit's search (ss_orbit_spec.map_evals, the
 * smooth search's: orbit_spectrum.c, orbit_newton.c): the right-hand-side
 * evaluations of every map a candidate costs (the state by nonsmooth-dopri5
 * and the variational equations by rk8pd, one evaluation each), summed over
 * the candidates.  budget 0: counted, not bounded (no hook: the runs are
 * those without a budget).  budget > 0: a map's steppers get the stop hook
 * ss_ns_budget_stop (the caller's own stop asked first), polled every
 * SS_STOP_POLL_STEPS steps inside an advance, and the budget is checked
 * again between the segments and crossings of a map and before each
 * Newton iteration (estimated by the last one's cost); a map cut by it
 * returns SS_EMAXSTEPS with spent set and msg "orbit: the maps' budget
 * map_evals = ... is spent (...)".  Zero it before use (budget set). */
typedef struct {
	long budget;           /* > 0: the bound; 0: none */
	long used;             /* the evaluations of the maps finished */
	ss_stepper *live[2];   /* the steppers of the map running (NULL: none) */
	int spent;             /* the budget cut a map */
	int (*user)(void *);   /* the caller's stop hook (the maps' cfg) */
	void *user_data;
} ss_ns_budget;

/* ss_nonsmooth_orbit_solve with the maps counted in (and bounded by) b
 * (NULL: neither); on SS_EMAXSTEPS with b->spent the budget cut it. */
int ss_ns_orbit_solve_budget(ss_params *p, const ss_stepper_config *cfg,
			     const ss_orbit_spec *spec, const double x0[], long k, double t_max,
			     ss_ns_budget *b, ss_orbit_result **out, char *msg, size_t len);

/* The k-th crossing of the section (spec's index and direction) from
 * (0, x) into P[8] by nonsmooth-dopri5 (cfg), by t_max; counted in b
 * (may be NULL).  SS_SUCCESS, SS_ESOLVER (not by t_max), SS_EMAXSTEPS (the
 * budget), the stepper's failure. */
int ss_ns_nth_return(ss_params *p, const ss_stepper_config *cfg, const ss_orbit_spec *spec,
		     const double x[], long k, double t_max, ss_ns_budget *b, double P[]);

/* The saltation matrix S[64] (row-major) of the switch from mode `from` to
 * `to` at (t, y): S = I + (f+ - f-) n^T / (n^T f-), n the gradient of the
 * guard that fired (nonsmooth_orbit.c says which).  S - I has rank <= 1.
 * SS_SUCCESS, or SS_ESOLVER for a tangential switch where the field jumps
 * (msg says so). */
int ss_ns_saltation_at(const ss_params *p, double t, const double y[], int from, int to,
		       double S[], char *msg, size_t len);

#endif
