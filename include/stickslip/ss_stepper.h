/* ss_stepper.h -- one interface over the integrators.
 *
 * A stepper type is a vtable exported as a const instance, as GSL's
 * gsl_odeiv2_step_rk4.  An analysis holds an ss_stepper and never knows
 * which type is behind it.
 *
 * Types:
 *   ss_stepper_rk4    classical fourth-order Runge-Kutta with fixed step h
 *                     (Abramowitz & Stegun 25.5.10), the paper's method.
 *   ss_stepper_cvode  SUNDIALS CVODE, variable-order variable-step BDF
 *                     (orders 1-5) with Newton iteration and a dense direct
 *                     linear solver; analytic or difference-quotient Jacobian.
 *   ss_stepper_rkck   GSL's Cash-Karp 5(4) pair, adaptive, explicit;
 *   ss_stepper_rk8pd  GSL's Prince-Dormand 8(7) pair;
 *   ss_stepper_rkf45  GSL's Fehlberg 4(5) pair (rtol/atol as CVODE's).
 *   ss_stepper_dopri5 Dormand-Prince 5(4), FSAL, written out by hand
 *                     (dopri5.c): the same error norm as the GSL pairs, a PI
 *                     step controller, no driver overhead.
 *   ss_stepper_rodas4 the Rosenbrock method RODAS4 (Hairer & Wanner), order
 *                     4(3), L-stable, written out by hand (rodas4.c): one
 *                     Jacobian (analytic or differences) and one LU a step,
 *                     no Newton iteration; dopri5's error norm and
 *                     controller.
 *   ss_stepper_expo4  an exponential Runge-Kutta method of stiff order 4
 *                     (Hochbruck & Ostermann 2005, five stages) with the
 *                     linear part L = diag of the Jacobian at each step's
 *                     start, so a stiff diagonal entry (the friction row's
 *                     J88 while sticking) is integrated exactly; error by
 *                     step doubling (expo4.c).  Needs sys->jac.
 *   ss_stepper_expo5  the same with Luan & Ostermann's method of stiff
 *                     order 5 (2014, eight stages; expo4.c).  Needs sys->jac.
 *   ss_stepper_dopri5_exp  dopri5's steps while not stiff, expo5's while
 *                     stiff, switched on Hairer's stiffness estimate
 *                     (dopri5_exp.c).  Needs sys->jac.
 *   ss_stepper_arkode_erk     SUNDIALS ARKODE, explicit Dormand-Prince 5(4);
 *   ss_stepper_arkode_esdirk  ARKODE, implicit ESDIRK 5(4) (Kennedy-Carpenter
 *                     ESDIRK547L2SA2), Newton with a dense solver; analytic or
 *                     difference-quotient Jacobian (arkode.c).
 *
 * Events: ss_stepper_set_event() installs one event function g(t, y) and a
 * direction; ss_stepper_advance() then stops at each crossing of g = 0 in
 * that direction before t_out and returns SS_EVENT with the crossing time
 * and the full state there, both from the integrator's own solution (RK4:
 * partial RK4 steps from the grid point, polished by Illinois regula falsi;
 * CVODE: its root finder, CVodeRootInit, on its interpolant).  The next
 * call goes on from the crossing.  A crossing is found when g changes sign
 * over one internal step, so two crossings closer together than a step
 * (one of each direction) are not seen.
 *
 * Failure contract (as GSL's gsl_odeiv2_driver_apply): when
 * ss_stepper_advance() returns a negative status, *t and y hold the last
 * point the integrator accepted, and ss_stepper_error() says where (time,
 * state) and why.
 */
#ifndef STICKSLIP_SS_STEPPER_H
#define STICKSLIP_SS_STEPPER_H

#include "ss_system.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
	SS_JAC_ANALYTIC = 0,   /* the system's jac function */
	SS_JAC_FD = 1          /* the integrator's own difference quotients */
};

typedef struct {
	double h;          /* fixed step (rk4), first step (cvode), first trial
			      step (rkck, rk8pd, rkf45, dopri5); > 0; default 1e-3 as
			      the paper */
	double rtol;       /* relative tolerance (adaptive types); default 1e-8 */
	double atol;       /* absolute tolerance (adaptive types); default 1e-10 */
	int jac;           /* SS_JAC_ANALYTIC or SS_JAC_FD (cvode) */
	long max_steps;    /* steps allowed per advance call (adaptive types);
			      default 1e7 */
	double h_max;      /* largest step (adaptive types); 0 = unlimited */
} ss_stepper_config;

typedef struct {
	long steps;           /* accepted steps */
	long rhs_evals;       /* right-hand-side evaluations, all included */
	long jac_evals;       /* Jacobian evaluations (analytic or difference) */
	long lin_setups;      /* linear solver setups (cvode) */
	long err_test_fails;  /* local error test failures (cvode) */
	long conv_fails;      /* nonlinear convergence failures (cvode) */
	double last_h;        /* size of the last step taken */
} ss_stepper_stats;

typedef struct ss_stepper ss_stepper;

/* An event function; crossings of g = 0 are located. */
typedef double (*ss_event_fn)(double t, const double y[], void *data);

enum {
	SS_EVENT = 1,          /* ss_stepper_advance() stopped at an event */
	SS_EVENT_RISING = 1,   /* g goes from < 0 to >= 0 */
	SS_EVENT_FALLING = -1, /* g goes from > 0 to <= 0 */
	SS_EVENT_EITHER = 0
};

typedef struct {
	const char *name;
	/* Validate cfg for this type: SS_SUCCESS, or SS_EINVAL with a message
	 * naming the field and its accepted range in msg[len]. */
	int (*check)(const ss_stepper_config *cfg, char *msg, size_t len);
	void *(*alloc)(const ss_system *sys, const ss_stepper_config *cfg,
		       char *msg, size_t len);
	int (*reset)(void *state, double t0, const double y0[]);
	/* Integrate up to t_out; on return y is the solution at *t = t_out, or
	 * on error at the last accepted point; reason[len] says why. */
	int (*advance)(void *state, double t_out, double *t, double y[],
		       char *reason, size_t len);
	void (*stats)(const void *state, ss_stepper_stats *st);
	void (*free)(void *state);
	/* Install (g != NULL) or remove the event; takes effect at the next
	 * reset. */
	int (*set_event)(void *state, ss_event_fn g, int direction, void *data);
} ss_stepper_type;

SS_API extern const ss_stepper_type *const ss_stepper_rk4;
SS_API extern const ss_stepper_type *const ss_stepper_cvode;
SS_API extern const ss_stepper_type *const ss_stepper_rkck;
SS_API extern const ss_stepper_type *const ss_stepper_rk8pd;
SS_API extern const ss_stepper_type *const ss_stepper_rkf45;
SS_API extern const ss_stepper_type *const ss_stepper_dopri5;
SS_API extern const ss_stepper_type *const ss_stepper_rodas4;
SS_API extern const ss_stepper_type *const ss_stepper_expo4;
SS_API extern const ss_stepper_type *const ss_stepper_expo5;
SS_API extern const ss_stepper_type *const ss_stepper_dopri5_exp;
SS_API extern const ss_stepper_type *const ss_stepper_arkode_erk;
SS_API extern const ss_stepper_type *const ss_stepper_arkode_esdirk;

/* Look a type up by its name ("rk4", "cvode"); NULL if unknown. */
SS_API const ss_stepper_type *ss_stepper_type_by_name(const char *name);
/* NULL-terminated list of every type; transfer none. */
SS_API const ss_stepper_type *const *ss_stepper_types(void);

/* The defaults above. */
SS_API void ss_stepper_config_default(ss_stepper_config *cfg);

/* Create a stepper for sys (borrowed: it and its params must outlive the
 * stepper).  Returns NULL on a bad configuration or allocation failure;
 * then, when msg is not NULL, msg[len] says why.  Transfer full: free with
 * ss_stepper_free(). */
SS_API ss_stepper *ss_stepper_alloc(const ss_stepper_type *type, const ss_system *sys,
				    const ss_stepper_config *cfg, char *msg, size_t len);
SS_API void ss_stepper_free(ss_stepper *s);   /* accepts NULL */

/* Start (or restart) at (t0, y0[dim]).  Every y0 must be finite. */
SS_API int ss_stepper_reset(ss_stepper *s, double t0, const double y0[]);

/* Install the event g with direction SS_EVENT_RISING, _FALLING or _EITHER
 * (g = NULL removes it); call before ss_stepper_reset().  data is borrowed. */
SS_API int ss_stepper_set_event(ss_stepper *s, ss_event_fn g, int direction, void *data);

/* Advance to t_out >= the current time: SS_SUCCESS with *t = t_out, or
 * SS_EVENT with *t the crossing (< = t_out) when an event is installed.
 * See the failure contract above. */
SS_API int ss_stepper_advance(ss_stepper *s, double t_out, double *t, double y[]);

SS_API void ss_stepper_get_stats(const ss_stepper *s, ss_stepper_stats *st);
SS_API const char *ss_stepper_name(const ss_stepper *s);
SS_API const ss_system *ss_stepper_system(const ss_stepper *s);
/* Message of the last failure ("" when none): time, state and reason.
 * Transfer none; valid until the next call on s. */
SS_API const char *ss_stepper_error(const ss_stepper *s);

#ifdef __cplusplus
}
#endif
#endif
