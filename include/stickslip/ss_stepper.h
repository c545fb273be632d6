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
	/* May be NULL (the default).  The one-step types (rk4, dopri5,
	 * rodas4, expo4, expo5, dopri5-exp and GSL's pairs) call it every
	 * SS_STOP_POLL_STEPS steps inside one advance call, the SUNDIALS types
	 * (cvode, cvode-block, arkode-*) every SS_STOP_POLL_STEPS right-hand
	 * sides (~100-250 steps); a non-zero return
	 * ends the call with SS_STOPPED (ss_common.h, "Hooks"), t and y at
	 * the last accepted step (as on any failure), ss_stepper_error()
	 * saying where.  How a caller stops a single advance that takes
	 * millions of tiny steps (a Ctrl-C in a program); an analysis driving
	 * the stepper then returns SS_STOPPED too. */
	int (*stop)(void *data);
	void *stop_data;
} ss_stepper_config;

/* Steps between two calls of ss_stepper_config.stop: 256 steps of an
 * explicit pair on eq. (7) cost ~0.1 ms here, so a stop is seen within a
 * millisecond and the check costs nothing measurable. */
#define SS_STOP_POLL_STEPS 256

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

/* Directions; ss_stepper_advance() returns SS_EVENT (ss_common.h) at a
 * crossing. */
enum {
	SS_EVENT_RISING = 1,   /* g goes from < 0 to >= 0 */
	SS_EVENT_FALLING = -1, /* g goes from > 0 to <= 0 */
	SS_EVENT_EITHER = 0
};

/* A stepper type: opaque, one static instance per method (GSL's
 * gsl_odeiv2_step_rk4), reached through the exported pointers below, the
 * registry (ss_stepper_type_at, _by_name) and queried with the functions
 * below.  Its layout is private (src/stepper_impl.h), so a type can gain a
 * method or a capability without breaking callers. */
typedef struct ss_stepper_type ss_stepper_type;

/* Capabilities of a type (ss_stepper_type_flags): ask the type, never its
 * name. */
enum {
	SS_STEPPER_FIXED_STEP = 1u << 0,   /* steps of exactly cfg->h (rtol, atol,
					      max_steps, h_max unused) */
	SS_STEPPER_ADAPTIVE = 1u << 1,     /* error control by rtol and atol;
					      cfg->h the first trial step;
					      max_steps and h_max honoured */
	SS_STEPPER_JACOBIAN = 1u << 2,     /* uses a Jacobian, analytic or its own
					      difference quotients as cfg->jac
					      says (implicit types) */
	SS_STEPPER_NEEDS_JAC = 1u << 3,    /* needs sys->jac: always the analytic
					      Jacobian */
	SS_STEPPER_STIFF = 1u << 4,        /* made for stiff systems (implicit,
					      Rosenbrock or exponential) */
	SS_STEPPER_EVENTS = 1u << 5,       /* ss_stepper_set_event() is supported */
	SS_STEPPER_H_LIMIT = 1u << 6,      /* each trial step is capped by
					      sys->h_limit */
	SS_STEPPER_VARIABLE_ORDER = 1u << 7,   /* the order changes; _order() is
						  the highest */
	SS_STEPPER_TANGENT_ONLY = 1u << 8, /* integrates ss_tangent_system()'s
					      extended systems only */
	SS_STEPPER_NONSMOOTH = 1u << 9     /* integrates ss_nonsmooth_system()
					      only (ss_nonsmooth.h): the
					      type says which model a run is of */
};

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

/* The registry: every type, in a fixed order.  ss_stepper_type_at(i) for
 * i < ss_stepper_type_count(), NULL past the end; transfer none (static). */
SS_API size_t ss_stepper_type_count(void);
SS_API const ss_stepper_type *ss_stepper_type_at(size_t i);
/* Look a type up by its name ("rk4", "cvode"); NULL if unknown. */
SS_API const ss_stepper_type *ss_stepper_type_by_name(const char *name);

/* What a type is (never NULL for a valid type; static strings). */
SS_API const char *ss_stepper_type_name(const ss_stepper_type *type);
SS_API const char *ss_stepper_type_summary(const ss_stepper_type *type);  /* one line */
SS_API const char *ss_stepper_type_cost(const ss_stepper_type *type);     /* a step's cost */
SS_API unsigned ss_stepper_type_flags(const ss_stepper_type *type);      /* SS_STEPPER_* */
/* 1 when the type has every capability in flags, else 0. */
SS_API int ss_stepper_type_has(const ss_stepper_type *type, unsigned flags);
/* Order of accuracy of the solution it propagates (the highest when
 * SS_STEPPER_VARIABLE_ORDER). */
SS_API int ss_stepper_type_order(const ss_stepper_type *type);
/* The type to integrate a tangent system (ss_tangent_system) with when this
 * one drives the base system: ss_stepper_cvode_block for cvode (its block
 * linear solver), the type itself for the others. */
SS_API const ss_stepper_type *ss_stepper_type_tangent(const ss_stepper_type *type);
/* Validate cfg for type: SS_SUCCESS, or SS_EINVAL with "NAME: FIELD = ...
 * must ..." in msg[len] (msg may be NULL). */
SS_API int ss_stepper_type_check(const ss_stepper_type *type, const ss_stepper_config *cfg,
				 char *msg, size_t len);

/* The defaults above, as a designated initialiser and as a function (the
 * same values; the test suite checks that they agree).  Callers start from
 * one of them and set what they change by name, so that a field added at
 * the end (docs/c-api.md, "Growing a struct") keeps its default:
 *   ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
 *   cfg.rtol = 1e-10; */
#define SS_STEPPER_CONFIG_INIT                                                  \
	{ .h = 1e-3, .rtol = 1e-8, .atol = 1e-10, .jac = SS_JAC_ANALYTIC,       \
	  .max_steps = 10000000L, .h_max = 0.0 }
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
SS_API const ss_stepper_type *ss_stepper_get_type(const ss_stepper *s);
SS_API const ss_system *ss_stepper_system(const ss_stepper *s);
/* Message of the last failure ("" when none): time, state and reason.
 * Transfer none; valid until the next call on s. */
SS_API const char *ss_stepper_error(const ss_stepper *s);

#ifdef __cplusplus
}
#endif
#endif
