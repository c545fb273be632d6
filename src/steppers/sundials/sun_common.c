/* sun_common.c -- see sun_common.h. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sun_common.h"

/* One place for what every SUNDIALS stepper allocates the same way. */
int
ss_sun_common_init(ss_sun_common *c, const ss_system *sys, const ss_stepper_config *cfg,
		   int jac_buffer)
{
	c->sys = *sys;
	c->stop = cfg->stop;
	c->stop_data = cfg->stop_data;
	if (jac_buffer) {
		c->jbuf = malloc(sys->dim * sys->dim * sizeof(double));
		if (!c->jbuf)
			return -1;
	}
	if (ss_sun_context_create(&c->ctx) != 0)
		return -1;
	c->y = N_VNew_Serial((sunindextype)sys->dim, c->ctx);
	return c->y ? 0 : -1;
}

/* The integrator is already gone (its free needs its own API); the rest is
 * the same for all, the context last since everything was made in it. */
void
ss_sun_common_free(ss_sun_common *c)
{
	if (c->LS)
		SUNLinSolFree(c->LS);
	if (c->A)
		SUNMatDestroy(c->A);
	if (c->y)
		N_VDestroy(c->y);
	if (c->ctx)
		SUNContext_Free(&c->ctx);
	free(c->jbuf);
}

/* The route's callback: the message, not stderr, so that advance can put
 * it in its reason. */
static void
keep_msg(const char *msg, void *data)
{
	ss_sun_common *c = data;
	ss_msg(c->last_msg, sizeof c->last_msg, "%s", msg);
}

/* The route lives in c, so it outlives the integrator it is given to. */
ss_sun_route *
ss_sun_keep_errors(ss_sun_common *c)
{
	c->route.fn = keep_msg;
	c->route.data = c;
	return &c->route;
}

/* Not finite: recoverable, unless the step being tried (h = gamma/rl1) is
 * down to a few ulps of t.  Retried once more, it would round to t + h ==
 * t, which CVODE takes with a warning only, moving y but not t: when f is
 * NaN beyond some time, the run spun there to max_steps (1e7 steps) at a
 * state no longer the solution at t. */
int
ss_sun_cvode_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *data)
{
	ss_sun_common *c = data;
	if (ss_sun_poll_stop(c))
		return -1;
	int r = ss_sun_rhs_eval(c, t, y, ydot);
	if (r <= 0)
		return r;
	sunrealtype tcur, gamma = 0, rl1 = 0;
	N_Vector ypred, yn, fn, zn1;
	void *ud;
	if (CVodeGetNonlinearSystemData(c->mem, &tcur, &ypred, &yn, &fn, &gamma, &rl1, &zn1,
					&ud) == CV_SUCCESS
	    && fabs(gamma) <= 4 * DBL_EPSILON * fabs(t) * fabs(rl1))
		return -1;
	return 1;
}

/* The one advance of every SUNDIALS stepper; see sun_common.h. */
int
ss_sun_advance(ss_sun_common *c, const ss_sun_advance_api *api, double t_out, double *t,
	       double y[], const double *fail_y, const double *fail_t, char *reason, size_t len)
{
	sunrealtype tret = 0;
	c->last_msg[0] = '\0';
	c->stopped = 0;
	if (t_out == c->t_last) {   /* both refuse tout == t0 (CV_TOO_CLOSE, ARK_TOO_CLOSE) */
		memcpy(y, N_VGetArrayPointer(c->y), c->sys.dim * sizeof(double));
		*t = t_out;
		return SS_SUCCESS;
	}
	int flag = api->evolve(c->mem, t_out, c->y, &tret);
	if (flag >= 0 || !fail_y) {
		memcpy(y, N_VGetArrayPointer(c->y), c->sys.dim * sizeof(double));
		*t = tret;
	}
	if (flag >= 0) {
		c->t_last = tret;
		return flag == api->root_return ? SS_EVENT : SS_SUCCESS;
	}
	if (fail_y) {   /* the failure contract: the last accepted step */
		memcpy(y, fail_y, c->sys.dim * sizeof(double));
		*t = *fail_t;
	}
	if (c->stopped) {
		ss_msg(reason, len, "stopped by the caller at t = %.17g", *t);
		return SS_STOPPED;
	}
	ss_sun_reason(c, api->flag_name(flag), api->fallback, reason, len);
	if (flag == api->too_much_work)
		return SS_EMAXSTEPS;
	for (size_t i = 0; i < sizeof api->rhs_flags / sizeof api->rhs_flags[0]; i++)
		if (flag == api->rhs_flags[i])
			return SS_ERHS;
	return SS_ESOLVER;
}

static int
cvode_evolve(void *mem, sunrealtype t_out, N_Vector y, sunrealtype *tret)
{
	return CVode(mem, t_out, y, tret, CV_NORMAL);
}

static const ss_sun_advance_api cvode_api = {
	cvode_evolve, CVodeGetReturnFlagName, "CVODE error", CV_ROOT_RETURN, CV_TOO_MUCH_WORK,
	{ CV_RHSFUNC_FAIL, CV_UNREC_RHSFUNC_ERR, CV_REPTD_RHSFUNC_ERR, CV_FIRST_RHSFUNC_ERR,
	  CV_LSETUP_FAIL },
};

/* Both CVODE steppers' advance: output by the interpolant, and on failure
 * CVODE leaves (tret, y) at the last step it accepted, which is the
 * stepper interface's failure contract as it stands. */
int
ss_sun_cvode_advance(void *vs, double t_out, double *t, double y[], char *reason,
		     size_t len)
{
	return ss_sun_advance(vs, &cvode_api, t_out, t, y, NULL, NULL, reason, len);
}

/* What both CVODE steppers count alike; the plain one adds the
 * difference-quotient evaluations and Jacobians, the block one its own. */
void
ss_sun_cvode_counters(void *mem, ss_stepper_stats *st)
{
	long v = 0;
	sunrealtype h = 0;
	CVodeGetNumSteps(mem, &v);
	st->steps = v;
	CVodeGetNumRhsEvals(mem, &v);
	st->rhs_evals = v;
	CVodeGetNumLinSolvSetups(mem, &v);
	st->lin_setups = v;
	CVodeGetNumErrTestFails(mem, &v);
	st->err_test_fails = v;
	CVodeGetNumNonlinSolvConvFails(mem, &v);
	st->conv_fails = v;
	CVodeGetLastStep(mem, &h);
	st->last_h = h;
}

/* One wording for the failures of all SUNDIALS steppers: the flag's name,
 * then what the integrator said about it, if anything. */
void
ss_sun_reason(const ss_sun_common *c, char *name, const char *fallback, char *reason,
	      size_t len)
{
	ss_msg(reason, len, "%s%s%s", name ? name : fallback, c->last_msg[0] ? ": " : "",
	       c->last_msg);
	free(name);
}

/* SUNDIALS' dense matrix is column-major and the system's Jacobian
 * row-major, so it is copied element by element; not finite is recoverable
 * (the integrator retries with a smaller step). */
int
ss_sun_jac_dense(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *data,
		 N_Vector t1, N_Vector t2, N_Vector t3)
{
	const ss_sun_common *c = data;
	const size_t n = c->sys.dim;
	(void)fy; (void)t1; (void)t2; (void)t3;
	if (c->sys.jac(t, N_VGetArrayPointer(y), c->jbuf, NULL, c->sys.params) != SS_SUCCESS)
		return -1;
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < n; j++)
			SM_ELEMENT_D(J, (sunindextype)i, (sunindextype)j) = c->jbuf[i * n + j];
	return ss_all_finite(c->jbuf, n * n) ? 0 : 1;
}

/* A non-finite g would make the root finder's sign test meaningless: stop
 * (unrecoverable) instead. */
int
ss_sun_root(sunrealtype t, N_Vector y, sunrealtype *g, void *data)
{
	const ss_sun_common *c = data;
	g[0] = c->ev_g(t, N_VGetArrayPointer(y), c->ev_data);
	return isfinite(g[0]) ? 0 : -1;
}

/* Only stored: the root function is installed by the next reset
 * (ss_sun_setup_roots), after the integrator's (Re)Init. */
int
ss_sun_set_event(void *vs, ss_event_fn g, int direction, void *data)
{
	ss_sun_common *c = vs;
	c->ev_g = g;
	c->ev_dir = direction;
	c->ev_data = data;
	return SS_SUCCESS;
}

/* The event may have changed since the last reset: the root function is
 * removed (if one was installed) when there is none, and installed with its
 * direction otherwise; api says whose integrator c->mem is. */
int
ss_sun_setup_roots(ss_sun_common *c, const ss_sun_root_api *api)
{
	if (!c->ev_g) {
		if (c->roots_on && api->root_init(c->mem, 0, NULL) != 0)
			return SS_ESOLVER;
		c->roots_on = 0;
		return SS_SUCCESS;
	}
	int dir = c->ev_dir;
	if (api->root_init(c->mem, 1, ss_sun_root) != 0
	    || api->set_root_direction(c->mem, &dir) != 0
	    || api->set_no_inactive_root_warn(c->mem) != 0)
		return SS_ESOLVER;
	c->roots_on = 1;
	return SS_SUCCESS;
}
