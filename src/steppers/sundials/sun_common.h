/* sun_common.h -- what the SUNDIALS steppers (cvode.c, cvode_block.c,
 * arkode.c) share: the state every one of them keeps, and the callbacks
 * that read only that state.
 *
 * Each stepper's state struct has an ss_sun_common as its FIRST member and
 * hands SUNDIALS a pointer to the whole struct as user data, so the
 * callbacks here (given that pointer back) read it as an ss_sun_common
 * (C11 6.7.2.1: a pointer to a struct, suitably converted, points to its
 * first member) and the stepper's own callbacks as its state.
 */
#ifndef SS_SUN_COMMON_H
#define SS_SUN_COMMON_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include "stickslip/ss_stepper.h"
#include "stepper_impl.h"
#include "sun_compat.h"

typedef struct {
	ss_system sys;          /* the system integrated */
	SUNContext ctx;
	void *mem;              /* the CVODE or ARKStep integrator */
	N_Vector y;             /* the solution at t_last */
	SUNMatrix A;            /* dense Newton matrix, or NULL */
	SUNLinearSolver LS;     /* or NULL */
	double *jbuf;           /* row-major Jacobian from the system, or NULL */
	double t_last;          /* time of the solution in y (reset or output) */
	ss_event_fn ev_g;       /* the event, or NULL */
	int ev_dir;
	void *ev_data;
	int roots_on;           /* root function installed with the current ev_g */
	ss_sun_route route;
	char last_msg[512];     /* SUNDIALS' last error message */
	int (*stop)(void *data);   /* ss_stepper_config.stop, may be NULL */
	void *stop_data;
	unsigned long evals;    /* right-hand sides since the last poll of stop */
	int stopped;            /* stop said so in this advance */
} ss_sun_common;

/* The parts of a SUNDIALS root-finding API that setup_roots calls: CVODE's
 * (CVodeRootInit, ...) and ARKStep's (ARKStepRootInit, ...) have the same
 * signatures and both return 0 on success. */
typedef int (*ss_sun_root_fn)(sunrealtype t, N_Vector y, sunrealtype *g, void *data);
typedef struct {
	int (*root_init)(void *mem, int nrtfn, ss_sun_root_fn g);
	int (*set_root_direction)(void *mem, int *dir);
	int (*set_no_inactive_root_warn)(void *mem);
} ss_sun_root_api;

/* c->sys = *sys, cfg's stop hook, a context, y of sys->dim and, with
 * jac_buffer, a buffer for the system's Jacobian; 0, or -1 when out of
 * memory (what was made is freed by ss_sun_common_free). */
int ss_sun_common_init(ss_sun_common *c, const ss_system *sys, const ss_stepper_config *cfg,
		       int jac_buffer);

/* Frees what ss_sun_common_init and the stepper put in c, but not c->mem:
 * the caller frees the integrator (CVodeFree, ARKStepFree) first. */
void ss_sun_common_free(ss_sun_common *c);

/* Keep SUNDIALS' error messages in c->last_msg: the route to pass to
 * ss_sun_route_errors or ss_sun_route_arkode_errors. */
ss_sun_route *ss_sun_keep_errors(ss_sun_common *c);

/* The system's right-hand side f(t, y) into ydot: 0, -1 when the system
 * reports an error, 1 when f is not finite (the caller decides whether that
 * is recoverable).  Inline: this is the hot path of every step. */
static inline int
ss_sun_rhs_eval(const ss_sun_common *c, sunrealtype t, N_Vector y, N_Vector ydot)
{
	double *f = N_VGetArrayPointer(ydot);
	if (c->sys.rhs(t, N_VGetArrayPointer(y), f, c->sys.params) != SS_SUCCESS)
		return -1;
	return ss_all_finite(f, c->sys.dim) ? 0 : 1;
}

/* The stop hook, polled from the right-hand side every SS_STOP_POLL_STEPS
 * evaluations (SUNDIALS takes ~1-3 of them a step; there is no other
 * callback inside CVode's or ARKStepEvolve's loop): 1 when it said stop
 * (the right-hand side then fails unrecoverably, the integrator returns with
 * its last accepted step, and ss_sun_advance says SS_STOPPED), else 0. */
static inline int
ss_sun_poll_stop(ss_sun_common *c)
{
	if (!c->stop || ++c->evals < SS_STOP_POLL_STEPS)
		return 0;
	c->evals = 0;
	if (c->stop(c->stop_data) == 0)
		return 0;
	c->stopped = 1;
	return 1;
}

/* CVODE's right-hand side (CVRhsFn) for cvode.c and cvode_block.c; data is
 * the stepper's state. */
int ss_sun_cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *data);

/* One advance of a SUNDIALS integrator to t_out, for every SUNDIALS
 * stepper: output by the interpolant, SS_SUCCESS or SS_EVENT at a root;
 * on failure (*t, y[]) the last accepted step -- the integrator's own
 * output when fail_y is NULL (CVODE leaves it there), else (*fail_t,
 * fail_y) (ARKODE's, kept by its post-step hook) -- and the error with
 * the reason.  api: the integrator's evolve call and its flags. */
typedef struct {
	int (*evolve)(void *mem, sunrealtype t_out, N_Vector y, sunrealtype *tret);
	char *(*flag_name)(long flag);   /* malloc'ed name (freed by ss_sun_reason) */
	const char *fallback;            /* when it has none */
	int root_return;                 /* CV_ROOT_RETURN, ARK_ROOT_RETURN */
	int too_much_work;               /* -> SS_EMAXSTEPS */
	int rhs_flags[5];                /* -> SS_ERHS: the right-hand side or linear setup failed */
} ss_sun_advance_api;
int ss_sun_advance(ss_sun_common *c, const ss_sun_advance_api *api, double t_out, double *t,
		   double y[], const double *fail_y, const double *fail_t, char *reason,
		   size_t len);

/* The stepper interface's advance for cvode.c and cvode_block.c (vs is the
 * stepper's state): CVode to t_out into (*t, y[]); SS_SUCCESS, SS_EVENT at
 * a root, or an error with the reason. */
int ss_sun_cvode_advance(void *vs, double t_out, double *t, double y[], char *reason,
			 size_t len);

/* CVODE's counters since its last (re)initialisation into st: steps,
 * rhs_evals (CVODE's own, not the difference quotients'), lin_setups,
 * err_test_fails, conv_fails and last_h; the rest of st is left alone. */
void ss_sun_cvode_counters(void *mem, ss_stepper_stats *st);

/* "NAME: message" of a failed integrator call into reason; name is the
 * malloc'ed flag name from SUNDIALS (freed here), or NULL for fallback. */
void ss_sun_reason(const ss_sun_common *c, char *name, const char *fallback, char *reason,
		   size_t len);

/* The dense Jacobian (CVLsJacFn, ARKLsJacFn): the system's row-major one
 * copied into J.  Needs c->jbuf. */
int ss_sun_jac_dense(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *data,
		     N_Vector t1, N_Vector t2, N_Vector t3);

/* The root function (CVRootFn, ARKRootFn): the one event. */
int ss_sun_root(sunrealtype t, N_Vector y, sunrealtype *g, void *data);

/* The stepper interface's set_event (vs is the stepper's state). */
int ss_sun_set_event(void *vs, ss_event_fn g, int direction, void *data);

/* (Re)install the root function after the integrator's (Re)Init, as the
 * event says; SS_SUCCESS or SS_ESOLVER. */
int ss_sun_setup_roots(ss_sun_common *c, const ss_sun_root_api *api);

#endif
