/* gsl_steppers.c -- GSL's adaptive explicit Runge-Kutta pairs behind the
 * stepper interface:
 *   rkck   Cash-Karp 5(4)           (gsl_odeiv2_step_rkck)
 *   rk8pd  Prince-Dormand 8(7)      (gsl_odeiv2_step_rk8pd)
 *   rkf45  Runge-Kutta-Fehlberg 4(5) (gsl_odeiv2_step_rkf45)
 * Step-size control: gsl_odeiv2_control_standard_new with epsabs = atol,
 * epsrel = rtol, a_y = 1, a_dydt = 0: the local error of each component is
 * kept below atol + rtol |y_i| (GSL's "y" control).
 *
 * The step sequence never depends on the output times: each step is taken
 * freely (gsl_odeiv2_evolve_apply towards a far target), and an output time
 * or an event inside the step [t_n, t_n+1] is served by a step of the same
 * method of the needed length from (t_n, y_n) (gsl_odeiv2_step_apply), its
 * own continuous extension.  A step that lands past t_out is kept pending
 * and committed by the next call (the loop of onestep.c, shared with
 * dopri5.c and rodas4.c).
 *
 * Stiffness: these are explicit methods; while sticking the stiff
 * eigenvalue -mu0 N / eps (|lambda| up to ~200 when N is large) bounds the
 * step by stability, h |lambda| <~ 3-5, which the error control finds by
 * itself (more steps, not wrong answers).
 *
 * GSL's error handler is the host's: this file never sets it (STYLE.md, "a
 * library leaves the process as it found it"; gsl_set_error_handler is one
 * process-wide pointer, not thread-safe).  Every failure is read from a
 * return code instead, and the calls made here reach GSL_ERROR (which calls
 * the handler, by default abort()) only on inputs that never get here:
 *   driver_alloc_standard_new  sys->dim == 0, hstart == 0, epsabs or
 *                              epsrel < 0: ss_stepper_alloc refuses dim 0,
 *                              ss_check_adaptive wants h, atol, rtol > 0;
 *   evolve_apply               h and t1 - t of opposite signs: the target is
 *                              always ahead and h stays > 0 (the control
 *                              only scales it by factors in [0.2, 5]);
 *   step_apply (rkck, rk8pd,   none: the rhs status is returned as it is.
 *   rkf45), control hadjust
 * The one exception is an allocation failure inside GSL (GSL_ENOMEM), which
 * GSL reports through the handler the host has installed, as it does for
 * the host's own GSL calls.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "stickslip/ss_stepper.h"
#include "stepper_impl.h"

typedef struct {
	ss_system sys;
	ss_stepper_config cfg;
	const ss_stepper_type *type;
	gsl_odeiv2_system gsys;
	gsl_odeiv2_step *step;
	gsl_odeiv2_control *control;
	gsl_odeiv2_evolve *evolve;
	gsl_odeiv2_driver *driver;   /* owns step, control, evolve */
	ss_onestep os;               /* the advance loop; os.t_n is the current time */
	double h;
	double *y, *ynext, *yerr, *out, *ev_y;
	int rhs_status;              /* last status of the system's rhs */
	long rhs_evals;
	double last_h;
} gsl_state;

static int
rhs_wrap(double t, const double y[], double dydt[], void *params)
{
	gsl_state *s = params;
	s->rhs_evals++;
	int st = s->sys.rhs(t, y, dydt, s->sys.params);
	s->rhs_status = st;
	if (st != SS_SUCCESS)
		return GSL_EBADFUNC;   /* evolve returns at once */
	return ss_all_finite(dydt, s->sys.dim) ? GSL_SUCCESS : GSL_FAILURE;
}

static void
gsl_free_state(void *vs)
{
	gsl_state *s = vs;
	if (!s)
		return;
	if (s->driver)
		gsl_odeiv2_driver_free(s->driver);
	free(s->y);
	free(s);
}

static int take_step(void *ctx, char *reason, size_t len);
static void commit(void *ctx);
static int partial(void *ctx, double tau, double *out);
static const ss_onestep_ops gsl_ops = {
	.take_step = take_step, .commit = commit, .partial = partial,
};

static void *
gsl_alloc_common(const ss_stepper_type *type, const gsl_odeiv2_step_type *T,
		 const ss_system *sys, const ss_stepper_config *cfg, char *msg, size_t len)
{
	gsl_state *s = calloc(1, sizeof *s);
	double *mem = calloc(5 * sys->dim, sizeof(double));
	if (!s || !mem) {
		free(s);
		free(mem);
		ss_msg(msg, len, "%s: out of memory", type->name);
		return NULL;
	}
	s->sys = *sys;
	s->cfg = *cfg;
	s->type = type;
	s->y = mem;
	s->ynext = mem + sys->dim;
	s->yerr = mem + 2 * sys->dim;
	s->out = mem + 3 * sys->dim;
	s->ev_y = mem + 4 * sys->dim;
	ss_onestep_init(&s->os, &gsl_ops, s, sys->dim, cfg, &s->y, &s->ynext, s->out,
			s->ev_y);
	s->gsys.function = rhs_wrap;
	s->gsys.jacobian = NULL;
	s->gsys.dimension = sys->dim;
	s->gsys.params = s;
	/* The driver ties step, control and evolve together (GSL 2 requires
	 * it); its own apply loop is not used. */
	s->driver = gsl_odeiv2_driver_alloc_standard_new(&s->gsys, T, cfg->h, cfg->atol,
							 cfg->rtol, 1.0, 0.0);
	if (!s->driver) {
		gsl_free_state(s);
		ss_msg(msg, len, "%s: out of memory", type->name);
		return NULL;
	}
	s->step = s->driver->s;
	s->control = s->driver->c;
	s->evolve = s->driver->e;
	return s;
}

static int
gsl_reset(void *vs, double t0, const double y0[])
{
	gsl_state *s = vs;
	s->h = s->cfg.h;   /* first trial step; the control adapts it */
	memcpy(s->y, y0, s->sys.dim * sizeof(double));
	gsl_odeiv2_evolve_reset(s->evolve);
	gsl_odeiv2_step_reset(s->step);
	ss_onestep_reset(&s->os, t0);
	return SS_SUCCESS;
}

static int
gsl_set_event(void *vs, ss_event_fn g, int direction, void *data)
{
	gsl_state *s = vs;
	ss_onestep_set_event(&s->os, g, direction, data);
	return SS_SUCCESS;
}

/* The method's step of length tau from (t_n, y_n) into out. */
static int
partial(void *ctx, double tau, double *out)
{
	gsl_state *s = ctx;
	memcpy(out, s->y, s->sys.dim * sizeof(double));
	int st = gsl_odeiv2_step_apply(s->step, s->os.t_n, tau, out, s->yerr, NULL, NULL, &s->gsys);
	if (st == GSL_EBADFUNC)
		return SS_ERHS;
	if (st != GSL_SUCCESS || !ss_all_finite(out, s->sys.dim))
		return SS_ENONFINITE;
	return SS_SUCCESS;
}

/* Take the next adaptive step into ynext / t_next. */
static int
take_step(void *ctx, char *reason, size_t len)
{
	gsl_state *s = ctx;
	double t = s->os.t_n;
	/* A far target: the step is limited by the error control only. */
	double target = s->os.t_n + 1e6 * (fabs(s->os.t_n) + 1.0);
	if (s->cfg.h_max > 0 && s->h > s->cfg.h_max)
		s->h = s->cfg.h_max;
	memcpy(s->ynext, s->y, s->sys.dim * sizeof(double));
	int st = gsl_odeiv2_evolve_apply(s->evolve, s->control, s->step, &s->gsys, &t, target,
					 &s->h, s->ynext);
	if (st == GSL_EBADFUNC) {
		ss_msg(reason, len, "the right-hand side failed (%s)", ss_status_name(s->rhs_status));
		return SS_ERHS;
	}
	if (st != GSL_SUCCESS || !ss_all_finite(s->ynext, s->sys.dim)) {
		ss_msg(reason, len, "%s could not take a step (GSL status %d: %s, h = %.3g)",
		       s->type->name, st, gsl_strerror(st), s->h);
		return st == GSL_SUCCESS ? SS_ENONFINITE : SS_ESOLVER;
	}
	s->last_h = t - s->os.t_n;
	s->os.t_next = t;
	return SS_SUCCESS;
}

/* The pending step becomes the current point. */
static void
commit(void *ctx)
{
	gsl_state *s = ctx;
	memcpy(s->y, s->ynext, s->sys.dim * sizeof(double));
}

static int
gsl_advance(void *vs, double t_out, double *t, double y[], char *reason, size_t len)
{
	gsl_state *s = vs;
	return ss_onestep_advance(&s->os, t_out, t, y, reason, len);
}

static void
gsl_stats(const void *vs, ss_stepper_stats *st)
{
	const gsl_state *s = vs;
	st->steps = s->os.steps;
	st->rhs_evals = s->rhs_evals;
	st->err_test_fails = (long)s->evolve->failed_steps;
	st->last_h = s->last_h;
}

static int
gsl_check(const ss_stepper_type *T, const ss_stepper_config *cfg, char *msg, size_t len)
{
	return ss_check_adaptive(T->name, cfg, msg, len);
}

/* One type per GSL pair: NAME is its name (GSL's own), ORDER GSL's
 * gsl_odeiv2_step_order() of it. */
#define GSL_TYPE(NAME, STEP, ORDER, SUMMARY, COST)                                 \
	static void *NAME##_alloc(const ss_stepper_type *T, const ss_system *sys,    \
				  const ss_stepper_config *cfg, char *msg, size_t len) \
	{                                                                           \
		return gsl_alloc_common(T, STEP, sys, cfg, msg, len);               \
	}                                                                           \
	static const ss_stepper_type NAME##_type = {                                \
		.name = #NAME, .summary = SUMMARY, .cost = COST,                    \
		.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_EVENTS, .order = ORDER,   \
		.check = gsl_check, .alloc = NAME##_alloc, .reset = gsl_reset,      \
		.advance = gsl_advance, .stats = gsl_stats, .free = gsl_free_state, \
		.set_event = gsl_set_event,                                         \
	};                                                                          \
	const ss_stepper_type *const ss_stepper_##NAME = &NAME##_type;

GSL_TYPE(rkck, gsl_odeiv2_step_rkck, 5, "GSL's Cash-Karp 5(4) pair, explicit", "6 f a step")
GSL_TYPE(rk8pd, gsl_odeiv2_step_rk8pd, 8, "GSL's Prince-Dormand 8(7) pair, explicit",
	 "13 f a step")
GSL_TYPE(rkf45, gsl_odeiv2_step_rkf45, 5, "GSL's Fehlberg 4(5) pair, explicit", "6 f a step")
