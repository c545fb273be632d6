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

#include "ss_continue.h"
#include "ss_fixedpoint.h"
#include "ss_lyapunov.h"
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

/* ---- Lyapunov spectra of the limit (src/analyses/nonsmooth_lyap.c) ---- */

/* The time average of the limit's Lyapunov spectrum from (0, y0), as
 * ss_lyapunov_run (ss_lyapunov.h) with the same spec and the same result,
 * statistics and error bars (batch means), the tangent vectors carried
 * across each switch by its saltation matrix (docs/nonsmooth.md, "Lyapunov
 * spectra of the limit").  The state by nonsmooth-dopri5 with cfg (over the
 * transient too), the variational equations of each mode by rk8pd at cfg's
 * rtol and atol.  At most 7 tangent vectors are integrated: a stick
 * projects the 8th direction away (det S = 0), so with k = 8 the eighth
 * exponent is the 8-dimensional sum rule's, whatever spec->last_from_trace
 * says: -INFINITY (se and zero band 0) when a stick entered in the window,
 * else finite.  With k >= 7 the seven finite exponents obey the 7-volume
 * rule: r->mean_div is the time average of int tr J_mode dt + ln|w_end|
 * per interval (w the adjoint, the normal of the 7 vectors' span),
 * r->sum_residual = sum_{i<=7} lambda_i - mean_div (an independent check,
 * as the smooth model's sum rule); with k < 7 mean_div is the
 * 8-dimensional divergence (-inf after a stick) and sum_residual NaN;
 * r->last_from_trace = lambda_8 (k = 8) or NaN.  The stopping rule
 * (spec->target_stderr, target_count of the m = min(k, 7) exponents from
 * the QR, target_min_time) is ss_lyapunov_run's: the same checks, the
 * same window, the result that of a run of t_total = the window's length
 * (r->target_reached 1 when it stopped the run).  ss_lyapunov_replicas with the type
 * ss_stepper_nonsmooth and ss_nonsmooth_system runs this for each replica.
 * progress as ss_lyapunov_run's; cfg->stop polled by both steppers.  info (may be NULL): the window's switches and
 * stick entries, the steps of both steppers.  Returns SS_SUCCESS (*out,
 * transfer full), SS_EINVAL (the spec's checks, msg "lyapunov: FIELD ..."),
 * SS_STOPPED, SS_ENONFINITE, SS_ENOMEM, a stepper's status (msg: its
 * message), SS_ESOLVER (a tangential switch with a jump of the field). */
SS_API int ss_nonsmooth_lyapunov(ss_params *p, const ss_stepper_config *cfg,
				 const ss_lyap_spec *spec, const double y0[],
				 ss_lyap_progress_fn progress, void *data, ss_lyap_result **out,
				 ss_ns_flow_info *info, char *msg, size_t len);

/* The attractor reached from (0, y0) found directly, the limit's
 * ss_orbit_spectrum (src/analyses/nonsmooth_search.c says how): a stable
 * equilibrium in a slip mode (exponents the real parts of J_mode's
 * eigenvalues) or a stable periodic orbit by ss_nonsmooth_orbit_solve
 * (Floquet exponents; a stick's zero multiplier gives -INFINITY), the
 * trajectory by nonsmooth-dopri5 with search_cfg, the return maps with
 * map_cfg; error bars, zero bands (z error bars + |trivial exponent|) and
 * the classification as ss_orbit_spectrum's.  spec's index, direction,
 * max_period, t_search, detect_tol, basin_tol, newton_tol, max_newton,
 * t_quiet, t_quiet_after, progress and map_evals (the candidates' maps'
 * budget, as ss_orbit_find's: gave_up 2 when it ended the search; the
 * result's map_evals their total) are used.  *out
 * (transfer full) also when nothing was found (kind SS_ORBIT_NONE).
 * Returns SS_SUCCESS, SS_EINVAL, SS_STOPPED (*out what was reached), a
 * stepper's status (msg says why). */
SS_API int ss_nonsmooth_orbit_find(ss_params *p, const ss_stepper_config *search_cfg,
				   const ss_stepper_config *map_cfg, const ss_orbit_spec *spec,
				   double z, const double y0[], ss_orbit_result **out, char *msg,
				   size_t len);

/* An equilibrium of the limit (steady sliding): from the guess y[8], the
 * root of the slip mode's field that V0's sign gives (slip+ for V0 > 0) by
 * ss_fixed_point_solve (cfg as there), or of the free field when that root
 * has no contact; the root must lie in the mode whose field it is
 * (ss_nonsmooth_mode_of).  *mode that mode, re[8] + i im[8] the eigenvalues
 * of its Jacobian there, sorted by decreasing real part (ss_fixedpoint.h):
 * the root is inside the mode (u = V0 != 0), so they decide its
 * stability, and at a stable one their real parts are the Lyapunov
 * exponents.  Stick has no rest point (it holds V2 = V0).  Returns
 * SS_SUCCESS, SS_EINVAL (V0 = 0 or not finite; cfg's values), SS_ESOLVER
 * (no root in its mode: y the guess again; msg says why). */
SS_API int ss_nonsmooth_fixed_point(const ss_params *p, double y[], const ss_fp_config *cfg,
				    int *mode, double *residual, long *iterations, double re[],
				    double im[], char *msg, size_t len);

/* ---- continuation of the limit (src/analyses/continue_nonsmooth.c) ---- */

/* Periodic orbits of the limit of k crossings of the section
 * y[spec->index] = 0 (spec->direction) continued in one parameter of p
 * (cc->set_param on p, e.g. ss_cont_model_param), as ss_continue_orbits
 * (ss_continue.h) for the smooth model: F = P^k(x) - x on the section,
 * DP = (I - f e^T / f_index) M with M by ss_nonsmooth_flow_jacobian (cfg:
 * nonsmooth-dopri5 for the state, rk8pd for each mode's variational
 * equations; the saltation matrix at every switch), dP/dp by central
 * differences (cc->fd_step).  The first orbit by ss_nonsmooth_orbit_solve
 * from x0 (x0[index] set to 0; spec's newton_tol, max_newton; its returns
 * allowed spec->t_search, or 1e5 when that is 0; k may come out as a
 * divisor), each map then bounded by MAP_TIME_FACTOR (100) times the
 * first orbit's period.  The multipliers are the 7 eigenvalues of DP
 * (the trivial one not among them); a stick phase makes one exactly 0.
 * Where the orbit's sequence of modes changes (a stick phase appears or
 * vanishes, a grazing) the map is only continuous: the corrector may fail
 * there, and the branch ends in a failure saying where, its message also
 * whether the orbit's switches (and entries into stick) over the k
 * crossings differ between the last point and the last try.  b->stats.steps
 * counts both steppers' steps.  Returns as ss_continue_orbits; p's
 * parameter is restored to cc->p0. */
SS_API int ss_nonsmooth_continue_orbits(ss_params *p, const ss_stepper_config *cfg,
					const ss_orbit_spec *spec, const ss_cont_config *cc,
					const double x0[], long k, ss_cont_branch **out,
					char *msg, size_t len);

/* Branch switching at a period doubling of the limit: the branch of 2k
 * crossings from special point `which` (SS_CONT_PERIOD_DOUBLING) of the
 * branch `from` (of ss_nonsmooth_continue_orbits with the same p, cfg and
 * spec), as ss_continue_orbits_pd (ss_continue.h) does for the smooth
 * model: the first point at arclength cc->ds from the point along the
 * critical eigenvector of DP (DP e = -e), then the branch with cc's
 * settings but p0 (the point's parameter).  Returns as
 * ss_continue_orbits_pd. */
SS_API int ss_nonsmooth_continue_orbits_pd(ss_params *p, const ss_stepper_config *cfg,
					   const ss_orbit_spec *spec, const ss_cont_config *cc,
					   const ss_cont_branch *from, size_t which,
					   ss_cont_branch **out, char *msg, size_t len);

/* Equilibria of the limit (steady sliding) continued in one parameter of
 * p: the first one by ss_nonsmooth_fixed_point from the guess y0 (fc as
 * there; its mode into *mode, may be NULL), then the branch of roots of
 * that mode's smooth field (ss_nonsmooth_mode_rhs, its Jacobian
 * ss_nonsmooth_mode_jac, f_p by central differences) with the eigenvalues
 * of J_mode, the folds and Hopf points located as ss_continue_equilibria's.
 * The first converged point that lies outside that mode
 * (ss_nonsmooth_mode_of: contact lost, or u = V0 - V2 through 0) ends the
 * branch before it: end SS_CONT_END_LEFT_MODE, msg naming the mode, N and
 * u there.  Returns as ss_continue_equilibria. */
SS_API int ss_nonsmooth_continue_equilibria(ss_params *p, const ss_cont_config *cc,
					    const ss_fp_config *fc, const double y0[],
					    ss_cont_branch **out, int *mode, char *msg,
					    size_t len);

#ifdef __cplusplus
}
#endif
#endif
