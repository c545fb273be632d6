/* cvode.c -- SUNDIALS CVODE behind the stepper interface.
 *
 * Method: variable-order (1-5), variable-step BDF (CV_BDF) with Newton
 * iteration and a dense direct linear solver (SUNLinSol_Dense), the
 * iteration matrix I - gamma J built from the system's analytic Jacobian or,
 * with SS_JAC_FD, from CVODE's own difference quotients.  Local error is
 * controlled in CVODE's weighted RMS norm with weights 1/(rtol |y_i| + atol).
 *
 * Output at t_out comes from CVODE's interpolating polynomial (CV_NORMAL):
 * the integrator steps past t_out and interpolates, and the first step is
 * fixed (cfg.h, CVodeSetInitStep), so output times do not perturb the step
 * sequence.
 *
 * Events: CVODE's root finder (CVodeRootInit, one function, with
 * CVodeSetRootDirection) checks g at every step and locates a sign change
 * on the interpolant by a modified secant method (Illinois), to a time
 * tolerance of 100 uround (|t| + |h|); CVode then returns CV_ROOT_RETURN
 * with the interpolated state at the root.
 *
 * The right-hand side wrapper returns +1 (recoverable: CVODE retries with a
 * smaller step) when f is not finite -- -1 once the step tried is down to a
 * few ulps of t -- and -1 (unrecoverable) when the system itself reports an
 * error.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "stickslip/ss_stepper.h"
#include "stepper_impl.h"
#include "sun_compat.h"

typedef struct {
	ss_system sys;
	ss_stepper_config cfg;
	SUNContext ctx;
	void *mem;
	N_Vector y;
	SUNMatrix A;
	SUNLinearSolver LS;
	double *jbuf;          /* row-major Jacobian from the system */
	ss_sun_route route;
	char last_msg[512];    /* CVODE's last error message */
	double t_last;         /* time of the solution in y (reset or output) */
	int initialised;
	ss_event_fn ev_g;
	int ev_dir;
	void *ev_data;
	int roots_on;          /* CVodeRootInit done with the current ev_g */
} cvode_state;

static int
rhs_wrap(sunrealtype t, N_Vector y, N_Vector ydot, void *data)
{
	cvode_state *s = data;
	double *f = N_VGetArrayPointer(ydot);
	if (s->sys.rhs(t, N_VGetArrayPointer(y), f, s->sys.params) != SS_SUCCESS)
		return -1;
	if (ss_all_finite(f, s->sys.dim))
		return 0;
	/* Not finite: recoverable, unless the step being tried (h = gamma/rl1)
	 * is down to a few ulps of t.  Retried once more, it would round to
	 * t + h == t, which CVODE takes with a warning only, moving y but not
	 * t: when f is NaN beyond some time, the run spun there to max_steps
	 * (1e7 steps) at a state no longer the solution at t. */
	sunrealtype tcur, gamma = 0, rl1 = 0;
	N_Vector ypred, yn, fn, zn1;
	void *ud;
	if (CVodeGetNonlinearSystemData(s->mem, &tcur, &ypred, &yn, &fn, &gamma, &rl1, &zn1,
					&ud) == CV_SUCCESS
	    && fabs(gamma) <= 4 * DBL_EPSILON * fabs(t) * fabs(rl1))
		return -1;
	return 1;
}

static int
jac_wrap(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *data,
	 N_Vector t1, N_Vector t2, N_Vector t3)
{
	cvode_state *s = data;
	const size_t n = s->sys.dim;
	(void)fy; (void)t1; (void)t2; (void)t3;
	if (s->sys.jac(t, N_VGetArrayPointer(y), s->jbuf, NULL, s->sys.params) != SS_SUCCESS)
		return -1;
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < n; j++)
			SM_ELEMENT_D(J, (sunindextype)i, (sunindextype)j) = s->jbuf[i * n + j];
	return ss_all_finite(s->jbuf, n * n) ? 0 : 1;
}

static int
root_wrap(sunrealtype t, N_Vector y, sunrealtype *g, void *data)
{
	cvode_state *s = data;
	g[0] = s->ev_g(t, N_VGetArrayPointer(y), s->ev_data);
	return isfinite(g[0]) ? 0 : -1;
}

static int
cvode_set_event(void *vs, ss_event_fn g, int direction, void *data)
{
	cvode_state *s = vs;
	s->ev_g = g;
	s->ev_dir = direction;
	s->ev_data = data;
	return SS_SUCCESS;
}

/* (Re)install the root function after CVodeInit/ReInit, as the event says. */
static int
setup_roots(cvode_state *s)
{
	if (!s->ev_g) {
		if (s->roots_on && CVodeRootInit(s->mem, 0, NULL) != CV_SUCCESS)
			return SS_ESOLVER;
		s->roots_on = 0;
		return SS_SUCCESS;
	}
	int dir = s->ev_dir;
	if (CVodeRootInit(s->mem, 1, root_wrap) != CV_SUCCESS
	    || CVodeSetRootDirection(s->mem, &dir) != CV_SUCCESS
	    || CVodeSetNoInactiveRootWarn(s->mem) != CV_SUCCESS)
		return SS_ESOLVER;
	s->roots_on = 1;
	return SS_SUCCESS;
}

static void
keep_msg(const char *msg, void *data)
{
	cvode_state *s = data;
	ss_msg(s->last_msg, sizeof s->last_msg, "%s", msg);
}

static int
cvode_check(const ss_stepper_config *cfg, char *msg, size_t len)
{
	if (ss_check_adaptive("cvode", cfg, msg, len) != SS_SUCCESS)
		return SS_EINVAL;
	return ss_check_jac("cvode", cfg, msg, len);
}

static void
cvode_free(void *vs)
{
	cvode_state *s = vs;
	if (!s)
		return;
	CVodeFree(&s->mem);
	if (s->LS)
		SUNLinSolFree(s->LS);
	if (s->A)
		SUNMatDestroy(s->A);
	if (s->y)
		N_VDestroy(s->y);
	if (s->ctx)
		SUNContext_Free(&s->ctx);
	free(s->jbuf);
	free(s);
}

static void *
cvode_alloc(const ss_system *sys, const ss_stepper_config *cfg, char *msg, size_t len)
{
	cvode_state *s = calloc(1, sizeof *s);
	if (!s)
		goto nomem;
	s->sys = *sys;
	s->cfg = *cfg;
	if (cfg->jac == SS_JAC_ANALYTIC && !sys->jac) {
		ss_msg(msg, len, "cvode: analytic Jacobian asked for, but the system has none");
		cvode_free(s);
		return NULL;
	}
	s->jbuf = malloc(sys->dim * sys->dim * sizeof(double));
	if (!s->jbuf || ss_sun_context_create(&s->ctx) != 0)
		goto nomem;
	s->y = N_VNew_Serial((sunindextype)sys->dim, s->ctx);
	s->mem = CVodeCreate(CV_BDF, s->ctx);
	if (!s->y || !s->mem)
		goto nomem;
	s->route.fn = keep_msg;
	s->route.data = s;
	ss_sun_route_errors(s->ctx, s->mem, &s->route);
	return s;
nomem:
	ss_msg(msg, len, "cvode: out of memory");
	cvode_free(s);
	return NULL;
}

/* Full set-up on the first reset, CVodeReInit afterwards. */
static int
cvode_reset(void *vs, double t0, const double y0[])
{
	cvode_state *s = vs;
	memcpy(N_VGetArrayPointer(s->y), y0, s->sys.dim * sizeof(double));
	s->t_last = t0;
	if (s->initialised)
		return CVodeReInit(s->mem, t0, s->y) == CV_SUCCESS ? setup_roots(s) : SS_ESOLVER;
	sunindextype n = (sunindextype)s->sys.dim;
	if (CVodeInit(s->mem, rhs_wrap, t0, s->y) != CV_SUCCESS
	    || CVodeSetUserData(s->mem, s) != CV_SUCCESS
	    || CVodeSStolerances(s->mem, s->cfg.rtol, s->cfg.atol) != CV_SUCCESS
	    || CVodeSetMaxNumSteps(s->mem, s->cfg.max_steps) != CV_SUCCESS)
		return SS_ESOLVER;
	if (s->cfg.h_max > 0 && CVodeSetMaxStep(s->mem, s->cfg.h_max) != CV_SUCCESS)
		return SS_ESOLVER;
	/* A fixed first step: CVODE's own estimate depends on the first tout,
	 * which would make the trajectory depend on the output times (and a
	 * chaotic one visibly so). */
	if (CVodeSetInitStep(s->mem, s->cfg.h) != CV_SUCCESS)
		return SS_ESOLVER;
	s->A = SUNDenseMatrix(n, n, s->ctx);
	s->LS = SUNLinSol_Dense(s->y, s->A, s->ctx);
	if (!s->A || !s->LS)
		return SS_ENOMEM;
	if (CVodeSetLinearSolver(s->mem, s->LS, s->A) != CV_SUCCESS)
		return SS_ESOLVER;
	if (s->cfg.jac == SS_JAC_ANALYTIC && CVodeSetJacFn(s->mem, jac_wrap) != CV_SUCCESS)
		return SS_ESOLVER;
	s->initialised = 1;
	return setup_roots(s);
}

static int
cvode_advance(void *vs, double t_out, double *t, double y[], char *reason, size_t len)
{
	cvode_state *s = vs;
	sunrealtype tret = 0;
	s->last_msg[0] = '\0';
	if (t_out == s->t_last) {   /* CVode refuses tout == t0 (CV_TOO_CLOSE) */
		memcpy(y, N_VGetArrayPointer(s->y), s->sys.dim * sizeof(double));
		*t = t_out;
		return SS_SUCCESS;
	}
	int flag = CVode(s->mem, t_out, s->y, &tret, CV_NORMAL);
	memcpy(y, N_VGetArrayPointer(s->y), s->sys.dim * sizeof(double));
	*t = tret;
	if (flag >= 0) {
		s->t_last = tret;
		return flag == CV_ROOT_RETURN ? SS_EVENT : SS_SUCCESS;
	}
	/* On failure CVODE leaves (tret, y) at the last step it accepted. */
	char *name = CVodeGetReturnFlagName(flag);   /* malloc'ed by SUNDIALS */
	ss_msg(reason, len, "%s%s%s", name ? name : "CVODE error",
	       s->last_msg[0] ? ": " : "", s->last_msg);
	free(name);
	switch (flag) {
	case CV_TOO_MUCH_WORK:
		return SS_EMAXSTEPS;
	case CV_RHSFUNC_FAIL:
	case CV_UNREC_RHSFUNC_ERR:
	case CV_REPTD_RHSFUNC_ERR:
	case CV_FIRST_RHSFUNC_ERR:
	case CV_LSETUP_FAIL:
		return SS_ERHS;
	default:
		return SS_ESOLVER;
	}
}

static void
cvode_stats(const void *vs, ss_stepper_stats *st)
{
	const cvode_state *s = vs;
	long v = 0, lrhs = 0;
	sunrealtype h = 0;
	if (!s->initialised)
		return;
	CVodeGetNumSteps(s->mem, &v);
	st->steps = v;
	CVodeGetNumRhsEvals(s->mem, &v);
	CVodeGetNumLinRhsEvals(s->mem, &lrhs);   /* difference-quotient Jacobian */
	st->rhs_evals = v + lrhs;
	CVodeGetNumJacEvals(s->mem, &v);
	st->jac_evals = v;
	CVodeGetNumLinSolvSetups(s->mem, &v);
	st->lin_setups = v;
	CVodeGetNumErrTestFails(s->mem, &v);
	st->err_test_fails = v;
	CVodeGetNumNonlinSolvConvFails(s->mem, &v);
	st->conv_fails = v;
	CVodeGetLastStep(s->mem, &h);
	st->last_h = h;
}

const ss_stepper_type ss_cvode_type = {
	"cvode", cvode_check, cvode_alloc, cvode_reset, cvode_advance, cvode_stats,
	cvode_free, cvode_set_event,
};

const ss_stepper_type *const ss_stepper_cvode = &ss_cvode_type;
