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
 * The right-hand side wrapper (ss_sun_cvode_rhs in sun_common.c, shared
 * with cvode_block.c) returns +1 (recoverable: CVODE retries with a
 * smaller step) when f is not finite -- -1 once the step tried is down to a
 * few ulps of t -- and -1 (unrecoverable) when the system itself reports an
 * error.
 */
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "stickslip/ss_lyapunov.h"   /* ss_stepper_cvode_block */
#include "stickslip/ss_stepper.h"
#include "stepper_impl.h"
#include "sun_common.h"

typedef struct {
	ss_sun_common sun;     /* first: SUNDIALS' user data is read as either */
	ss_stepper_config cfg;
	int initialised;
} cvode_state;

static const ss_sun_root_api cvode_roots = {
	CVodeRootInit, CVodeSetRootDirection, CVodeSetNoInactiveRootWarn,
};

static int
cvode_check(const ss_stepper_type *T, const ss_stepper_config *cfg, char *msg, size_t len)
{
	if (ss_check_adaptive(T->name, cfg, msg, len) != SS_SUCCESS)
		return SS_EINVAL;
	return ss_check_jac(T->name, cfg, msg, len);
}

static void
cvode_free(void *vs)
{
	cvode_state *s = vs;
	if (!s)
		return;
	CVodeFree(&s->sun.mem);
	ss_sun_common_free(&s->sun);
	free(s);
}

static void *
cvode_alloc(const ss_stepper_type *T, const ss_system *sys, const ss_stepper_config *cfg,
	    char *msg, size_t len)
{
	cvode_state *s = calloc(1, sizeof *s);
	if (!s)
		goto nomem;
	s->cfg = *cfg;
	if (cfg->jac == SS_JAC_ANALYTIC && !sys->jac) {
		ss_msg(msg, len, "%s: analytic Jacobian asked for, but the system has none", T->name);
		cvode_free(s);
		return NULL;
	}
	if (ss_sun_common_init(&s->sun, sys, cfg, 1) != 0)
		goto nomem;
	s->sun.mem = CVodeCreate(CV_BDF, s->sun.ctx);
	if (!s->sun.mem)
		goto nomem;
	ss_sun_route_errors(s->sun.ctx, s->sun.mem, ss_sun_keep_errors(&s->sun));
	return s;
nomem:
	ss_msg(msg, len, "%s: out of memory", T->name);
	cvode_free(s);
	return NULL;
}

/* Full set-up on the first reset, CVodeReInit afterwards. */
static int
cvode_reset(void *vs, double t0, const double y0[])
{
	cvode_state *s = vs;
	ss_sun_common *c = &s->sun;
	memcpy(N_VGetArrayPointer(c->y), y0, c->sys.dim * sizeof(double));
	c->t_last = t0;
	if (s->initialised)
		return CVodeReInit(c->mem, t0, c->y) == CV_SUCCESS
		       ? ss_sun_setup_roots(c, &cvode_roots) : SS_ESOLVER;
	sunindextype n = (sunindextype)c->sys.dim;
	if (CVodeInit(c->mem, ss_sun_cvode_rhs, t0, c->y) != CV_SUCCESS
	    || CVodeSetUserData(c->mem, s) != CV_SUCCESS
	    || CVodeSStolerances(c->mem, s->cfg.rtol, s->cfg.atol) != CV_SUCCESS
	    || CVodeSetMaxNumSteps(c->mem, s->cfg.max_steps) != CV_SUCCESS)
		return SS_ESOLVER;
	if (s->cfg.h_max > 0 && CVodeSetMaxStep(c->mem, s->cfg.h_max) != CV_SUCCESS)
		return SS_ESOLVER;
	/* A fixed first step: CVODE's own estimate depends on the first tout,
	 * which would make the trajectory depend on the output times (and a
	 * chaotic one visibly so). */
	if (CVodeSetInitStep(c->mem, s->cfg.h) != CV_SUCCESS)
		return SS_ESOLVER;
	c->A = SUNDenseMatrix(n, n, c->ctx);
	c->LS = SUNLinSol_Dense(c->y, c->A, c->ctx);
	if (!c->A || !c->LS)
		return SS_ENOMEM;
	if (CVodeSetLinearSolver(c->mem, c->LS, c->A) != CV_SUCCESS)
		return SS_ESOLVER;
	if (s->cfg.jac == SS_JAC_ANALYTIC && CVodeSetJacFn(c->mem, ss_sun_jac_dense) != CV_SUCCESS)
		return SS_ESOLVER;
	s->initialised = 1;
	return ss_sun_setup_roots(c, &cvode_roots);
}

static void
cvode_stats(const void *vs, ss_stepper_stats *st)
{
	const cvode_state *s = vs;
	long v = 0;
	if (!s->initialised)
		return;
	ss_sun_cvode_counters(s->sun.mem, st);
	CVodeGetNumLinRhsEvals(s->sun.mem, &v);   /* difference-quotient Jacobian */
	st->rhs_evals += v;
	CVodeGetNumJacEvals(s->sun.mem, &v);
	st->jac_evals = v;
}

static const ss_stepper_type cvode_type = {
	.name = "cvode",
	.summary = "SUNDIALS CVODE: BDF orders 1-5, Newton, dense LU",
	.cost = "1 f a Newton iteration, 1-3 iterations a step; a J and an LU every few steps",
	.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_JACOBIAN | SS_STEPPER_STIFF | SS_STEPPER_EVENTS
		 | SS_STEPPER_VARIABLE_ORDER,
	.order = 5,
	.tangent = &ss_stepper_cvode_block,   /* its block linear solver */
	.check = cvode_check, .alloc = cvode_alloc, .reset = cvode_reset,
	.advance = ss_sun_cvode_advance, .stats = cvode_stats, .free = cvode_free,
	.set_event = ss_sun_set_event,
};
const ss_stepper_type *const ss_stepper_cvode = &cvode_type;
