/* ss_nonsmooth.h -- the limit eps -> 0 of eqs. (8)-(9): eq. (7) with dry
 * friction as a Filippov system (docs/nonsmooth.md).
 *
 *   u = V0 - V2,  A = X1 + phi - X2,  N = fg - (e1 Y1 - e2 phi),
 *   V2' = A + F,
 *   F = N (mu0 sign(u) - alpha u + beta u^3)   N > 0, u != 0   slip+/slip-
 *   F = -A, admissible while |A| <= mu0 N      N > 0, u = 0    stick
 *   F = 0                                      N <= 0          free
 *
 * Rows 1-3 and the kinematics of eq. (7) are the smooth model's.  Each
 * mode's vector field is smooth; every mode's guards (the conditions under
 * which it holds, each > 0 inside the mode) are linear in the state:
 *   slip+: u, N      slip-: -u, N      stick: mu0 N - A, mu0 N + A
 *   free:  -N
 * The event-driven integrator of this model is ss_stepper_nonsmooth
 * (ss_stepper.h): it integrates ss_nonsmooth_system() only.
 */
#ifndef STICKSLIP_SS_NONSMOOTH_H
#define STICKSLIP_SS_NONSMOOTH_H

#include "ss_model.h"
#include "ss_orbit.h"
#include "ss_stepper.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
	SS_NS_FREE = 0,    /* N <= 0: no friction */
	SS_NS_SLIP_POS,    /* N > 0, u > 0 */
	SS_NS_SLIP_NEG,    /* N > 0, u < 0 */
	SS_NS_STICK,       /* N > 0, u = 0, |A| <= mu0 N */
	SS_NS_MODES
};

/* The system a stepper type integrates, on p (borrowed):
 * ss_nonsmooth_system for a type with SS_STEPPER_NONSMOOTH
 * (ss_stepper_nonsmooth), else the smooth model's ss_model_system.  What
 * every analysis that builds its own system from parameters calls (the
 * sweeps), so that the type alone says which model a run is of. */
SS_API ss_system ss_model_system_for(const ss_stepper_type *type, ss_params *p);

/* "free", "slip+", "slip-", "stick"; "?" out of range.  Static. */
SS_API const char *ss_nonsmooth_mode_name(int mode);

/* The limit as a generic system (p borrowed): its rhs is
 * ss_nonsmooth_rhs, no Jacobian, no h_limit (there is no contact band). */
SS_API ss_system ss_nonsmooth_system(ss_params *p);

/* The mode the state itself says (the Filippov field's selection): free
 * for N <= 0; slip by the sign of u for u != 0; at u = 0 exactly stick when
 * |A| <= mu0 N, else the slip that A pushes into (slip- for A > mu0 N).
 * Along ss_stepper_nonsmooth's solution it is the integrator's mode, since
 * that keeps V2 = V0 bit for bit while sticking. */
SS_API int ss_nonsmooth_mode_of(const ss_params *p, const double y[]);

/* Mode m's smooth vector field at y into dydt[8]: SS_SUCCESS, SS_EINVAL
 * for m out of range. */
SS_API int ss_nonsmooth_mode_rhs(int m, const ss_params *p, const double y[], double dydt[]);
/* Mode m's Jacobian d f_m / d y at y into J[64], row-major (the field is
 * linear but for the slip modes' friction N g(u)): SS_SUCCESS, SS_EINVAL
 * for m out of range. */
SS_API int ss_nonsmooth_mode_jac(int m, const ss_params *p, const double y[], double J[]);
/* The field of ss_nonsmooth_mode_of(y): an ss_rhs_fn, params an ss_params. */
SS_API int ss_nonsmooth_rhs(double t, const double y[], double dydt[], void *params);
/* The friction force F of the state's mode (stick: -A). */
SS_API double ss_nonsmooth_friction(const ss_params *p, const double y[]);

/* Mode m's guards g_k(y) = c[k] . y + c0[k], k < count (at most
 * SS_NS_MAX_GUARDS): the mode holds while every g_k > 0.  Returns the
 * count (0 for m out of range). */
#define SS_NS_MAX_GUARDS 2
SS_API int ss_nonsmooth_guards(int m, const ss_params *p, double c[][SS_MODEL_DIM],
			       double c0[]);

/* The mode at a switch, by the transition rules of docs/nonsmooth.md, for
 * the state y reached by a located event (y may be changed: u within
 * rounding of 0 is set to 0 exactly, V2 = V0).  order[k] receives, for each
 * of the new mode's guards, how many of its leading Taylor coefficients
 * are zero at y to rounding (0: g > 0 clearly; 1: g = 0, g' > 0; 2: g =
 * g' = 0, e.g. u after stick -> slip), so that the integrator watches
 * (g(t) - ...)/t^order and the mode cannot end at its first instant.
 * *grazing (may be NULL) is set to 1 when N = N' = 0 to rounding (a grazing
 * contact). */
SS_API int ss_nonsmooth_decide(const ss_params *p, double y[], int order[SS_NS_MAX_GUARDS],
			       int *grazing);
/* The same, told which quantities the located event made zero (they are
 * then zero whatever their rounding residual, and their derivative
 * decides): the integrator's call, with the guard that fired. */
enum {
	SS_NS_ZERO_U = 1u << 0,    /* u */
	SS_NS_ZERO_N = 1u << 1,    /* N */
	SS_NS_ZERO_GP = 1u << 2,   /* mu0 N - A */
	SS_NS_ZERO_GM = 1u << 3    /* mu0 N + A */
};
SS_API int ss_nonsmooth_decide_zero(const ss_params *p, double y[], unsigned zero,
				    int order[SS_NS_MAX_GUARDS], int *grazing);

/* ---- the event-driven integrator (src/steppers/nonsmooth.c) ---------- */

/* "nonsmooth-dopri5": Dormand-Prince 5(4) in each mode, switches located on
 * its continuous extension (docs/nonsmooth.md).  Integrates
 * ss_nonsmooth_system() only (ss_stepper_alloc refuses another system);
 * adaptive (rtol, atol, h the first trial step, h_max, max_steps, stop as
 * dopri5), one event (a section) as every stepper.  Not in the registry
 * (ss_stepper_type_at): no other system can use it.  Its reset decides the
 * first mode from y0 (a u within rounding of 0 becomes 0: V2 = V0). */
SS_API extern const ss_stepper_type *const ss_stepper_nonsmooth;


/* More switches than this at one time without the time advancing stop the
 * run (SS_ESOLVER, "Zeno"): a consistent decision takes at most 2 (free ->
 * slip -> stick at a contact regained with u = 0), so 8 is far from any
 * true motion and close enough to stop a loop at once. */
#define SS_NS_MAX_SWITCHES_AT_ONCE 8

typedef struct {
	long switches[SS_NS_MODES][SS_NS_MODES];   /* [from][to], since the reset */
	long grazings;          /* contact switches with N' = 0 to rounding */
	long max_at_once;       /* most switches at one time */
	double t_last;          /* time of the last switch (NaN: none) */
	int mode;               /* the current mode */
} ss_ns_counts;

/* The counts of s, a stepper of type ss_stepper_nonsmooth: SS_SUCCESS, or
 * SS_EINVAL (another type).  Reset by ss_stepper_reset. */
SS_API int ss_nonsmooth_stepper_counts(const ss_stepper *s, ss_ns_counts *c);

/* Called at each switch, after it (the state at the switch, the mode
 * before and after); a non-zero return stops the advance (SS_STOPPED).
 * fn NULL removes it.  For tests and diagnostics. */
typedef int (*ss_ns_switch_fn)(double t, const double y[], int from, int to, void *data);
SS_API int ss_nonsmooth_stepper_on_switch(ss_stepper *s, ss_ns_switch_fn fn, void *data);

/* ---- tangent dynamics and periodic orbits (src/analyses/nonsmooth_orbit.c) */

typedef struct {
	long switches;    /* switches along the run (each with its saltation matrix) */
	long sticks;      /* of them entries into stick, and a start in stick */
	long steps;       /* nonsmooth-dopri5's steps of the state */
	long var_steps;   /* rk8pd's steps of the variational equations */
} ss_ns_flow_info;

/* The limit's flow from (0, x) and its derivative: yT[8] = y(T) and M[64]
 * (row-major) = d y(T) / d x, by the variational equations of each mode
 * between the switches (rk8pd at cfg's rtol and atol, from I) and the
 * saltation matrix S = I + (f+ - f-) n^T / (n^T f-) at each switch (n the
 * guard's gradient; entry into stick: the projection I - e_V2 e_V2^T;
 * docs/nonsmooth.md).  The state is integrated by nonsmooth-dopri5 (cfg).
 * k = 0: over [0, *T] (*T > 0 given).  k > 0: to the k-th crossing of the
 * section y[index] = 0 in direction (ss_stepper_set_event), *T on entry
 * the longest time allowed, on return the crossing's time; then M is the
 * flow's derivative over that fixed time (the return map's derivative is
 * (I - f(yT) e_index^T / f_index(yT)) M).  info may be NULL.  SS_SUCCESS;
 * SS_EINVAL (arguments); SS_ESOLVER when the crossings do not come by *T
 * or a switch is a grazing with a jump of the field (no derivative); the
 * steppers' failures.  msg says why. */
SS_API int ss_nonsmooth_flow_jacobian(ss_params *p, const ss_stepper_config *cfg,
				      const double x[], long k, size_t index, int direction,
				      double *T, double yT[], double M[], ss_ns_flow_info *info,
				      char *msg, size_t len);

/* A periodic orbit of the limit: Newton's method on P^k(x) = x restricted
 * to the section y[spec->index] = 0 (spec->direction), as ss_orbit_solve
 * (ss_orbit.h): DP = (I - f e^T / f_index) M, the step solves (DP - I) dx =
 * x - P^k(x) on the components other than index, converged when
 * d(P^k(x), x) <= spec->newton_tol, at most spec->max_newton iterations;
 * x0 on the section.  M by ss_nonsmooth_flow_jacobian (cfg), a return
 * allowed at most t_max.  When a divisor d of k already closes the orbit
 * (d(P^d(x), x) <= 1e3 newton_tol at the solution: k a multiple of the
 * orbit's own period), Newton runs again with the smallest such d, so
 * `crossings` is the orbit's own (as ss_orbit_solve; k = 1 is unaffected).
 * *out (free with ss_orbit_result_free): kind
 * SS_ORBIT_PERIODIC, x, period, crossings k, residual, iterations, the
 * multipliers (the eigenvalues of M, by decreasing modulus; a stick phase
 * makes one exactly 0: its exponent is -INFINITY) and exponents ln|mu|/T;
 * mean_div NaN (the limit's divergence is -infinity while sticking),
 * last_from_trace 0; on SS_ESOLVER (no convergence) the last iterate, kind
 * SS_ORBIT_NONE.  SS_EINVAL for bad arguments. */
SS_API int ss_nonsmooth_orbit_solve(ss_params *p, const ss_stepper_config *cfg,
				    const ss_orbit_spec *spec, const double x0[], long k,
				    double t_max, ss_orbit_result **out, char *msg, size_t len);

#ifdef __cplusplus
}
#endif
#endif
