/* arkode.c -- SUNDIALS ARKODE (ARKStep) behind the stepper interface: the
 * two additive Runge-Kutta peers of the work-precision study (issue 5).
 *
 *   arkode-erk     explicit Dormand-Prince 5(4), 7 stages, FSAL
 *                  (ARKODE_DORMAND_PRINCE_7_4_5; Dormand & Prince 1980),
 *                  the pair behind MATLAB's ode45 and scipy's RK45;
 *   arkode-esdirk  implicit ESDIRK 5(4), 7 stages, L-stable and stiffly
 *                  accurate (ARKODE_ESDIRK547L2SA2_7_4_5; Kennedy &
 *                  Carpenter 2019), Newton iteration with a dense direct
 *                  linear solver on I - gamma J, J the system's analytic
 *                  Jacobian or, with SS_JAC_FD, ARKODE's difference
 *                  quotients.
 *
 * Local error control: ARKODE's weighted RMS norm with weights
 * 1 / (rtol |y_i| + atol) and its default PID step controller.  The first
 * step is fixed (cfg.h, ARKStepSetInitStep), and output at t_out comes from
 * ARKODE's Hermite interpolant (ARK_NORMAL: it steps past t_out and
 * interpolates), so the step sequence never depends on the output times.
 *
 * Events: ARKODE's root finder (ARKStepRootInit, one function, with
 * ARKStepSetRootDirection) checks g after every step and locates a sign
 * change on the interpolant (Illinois), as CVODE's does.
 *
 * Failure contract (ss_stepper.h): on a negative ARKStepEvolve return,
 * ARKODE's tret is the time of the stage that failed, not of any accepted
 * state, so the last accepted step is recorded by a post-step hook
 * (ARKStepSetPostprocessStepFn, which does not alter y) and returned.  The
 * right-hand side wrapper returns +1 (recoverable: ARKODE retries with a
 * smaller step) when f is not finite, -1 when the system reports an error
 * or the step is down to a few ulps of t.  (ARKODE 6's explicit stages do
 * not recover: ERK stops with ARK_UNREC_RHSFUNC_ERR at the first NaN.)
 *
 * Newton: the maximum-order predictor and a new iteration matrix every
 * step, not ARKODE's defaults (see ark_reset for why).
 *
 * Stability: ERK's real-axis stability interval is about [-3.3, 0], so
 * while sticking (lambda ~ -mu0 N / eps, down to ~ -1350 at eps = 1e-4)
 * its steps are capped near 2.5e-3 by stability, found by the error
 * control (more steps, not wrong answers); the ESDIRK is L-stable and has
 * no such cap.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <arkode/arkode_arkstep.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "stickslip/ss_stepper.h"
#include "stepper_impl.h"
#include "sun_common.h"

typedef struct {
	ss_sun_common sun;     /* first: SUNDIALS' user data is read as either */
	const char *name;
	int implicit;
	ss_stepper_config cfg;
	double t_acc, *y_acc;  /* the last accepted step (ARKStepSetPostprocessStepFn):
				  on failure ARKODE's tret is the time of the failed
				  stage, not of its y */
	int initialised;
} ark_state;

static const ss_sun_root_api ark_roots = {
	ARKStepRootInit, ARKStepSetRootDirection, ARKStepSetNoInactiveRootWarn,
};

static int
rhs_wrap(sunrealtype t, N_Vector y, N_Vector ydot, void *data)
{
	ark_state *s = data;
	if (ss_sun_poll_stop(&s->sun))
		return -1;
	int r = ss_sun_rhs_eval(&s->sun, t, y, ydot);
	if (r <= 0)
		return r;
	/* Not finite: recoverable (a smaller step), unless the step tried is
	 * down to a few ulps of t, where ARKODE would go on cutting it and spin
	 * at a fixed t until max_steps (it did: 1e5 steps at t = 1.03 in
	 * test_arkode.c), as CVODE did before the same check in cvode.c. */
	sunrealtype h = 0;
	if (ARKStepGetCurrentStep(s->sun.mem, &h) == ARK_SUCCESS
	    && fabs(h) <= 4 * DBL_EPSILON * fabs(t))
		return -1;
	return 1;
}

static int
post_step(sunrealtype t, N_Vector y, void *data)
{
	ark_state *s = data;
	s->t_acc = t;
	memcpy(s->y_acc, N_VGetArrayPointer(y), s->sun.sys.dim * sizeof(double));
	return 0;
}

/* Both types read jac (the explicit one ignores its value). */
static int
ark_check(const ss_stepper_type *T, const ss_stepper_config *cfg, char *msg, size_t len)
{
	if (ss_check_adaptive(T->name, cfg, msg, len) != SS_SUCCESS)
		return SS_EINVAL;
	return ss_check_jac(T->name, cfg, msg, len);
}

static void
ark_free(void *vs)
{
	ark_state *s = vs;
	if (!s)
		return;
	if (s->sun.mem)
		ARKStepFree(&s->sun.mem);
	ss_sun_common_free(&s->sun);
	free(s->y_acc);
	free(s);
}

/* The implicit type is the one that uses a Jacobian. */
static void *
ark_alloc(const ss_stepper_type *T, const ss_system *sys, const ss_stepper_config *cfg,
	  char *msg, size_t len)
{
	const char *name = T->name;
	const int implicit = (T->flags & SS_STEPPER_JACOBIAN) != 0;
	ark_state *s = calloc(1, sizeof *s);
	if (!s)
		goto nomem;
	s->name = name;
	s->implicit = implicit;
	s->cfg = *cfg;
	if (implicit && cfg->jac == SS_JAC_ANALYTIC && !sys->jac) {
		ss_msg(msg, len, "%s: analytic Jacobian asked for, but the system has none", name);
		ark_free(s);
		return NULL;
	}
	s->y_acc = malloc(sys->dim * sizeof(double));
	if (!s->y_acc || ss_sun_common_init(&s->sun, sys, cfg, 1) != 0)
		goto nomem;
	return s;
nomem:
	ss_msg(msg, len, "%s: out of memory", name);
	ark_free(s);
	return NULL;
}

/* ARKStepCreate needs y0, so the integrator is made on the first reset and
 * re-initialised (ARKStepReInit: counters, step history and first step as
 * new) on later ones. */
static int
ark_reset(void *vs, double t0, const double y0[])
{
	ark_state *s = vs;
	ss_sun_common *c = &s->sun;
	memcpy(N_VGetArrayPointer(c->y), y0, c->sys.dim * sizeof(double));
	memcpy(s->y_acc, y0, c->sys.dim * sizeof(double));
	c->t_last = s->t_acc = t0;
	ARKRhsFn fe = s->implicit ? NULL : rhs_wrap, fi = s->implicit ? rhs_wrap : NULL;
	if (s->initialised) {
		if (ARKStepReInit(c->mem, fe, fi, t0, c->y) != ARK_SUCCESS
		    || ARKStepSetInitStep(c->mem, s->cfg.h) != ARK_SUCCESS)
			return SS_ESOLVER;
		return ss_sun_setup_roots(c, &ark_roots);
	}
	c->mem = ARKStepCreate(fe, fi, t0, c->y, c->ctx);
	if (!c->mem)
		return SS_ENOMEM;
	ss_sun_route_arkode_errors(c->ctx, c->mem, ss_sun_keep_errors(c));
	if (ARKStepSetUserData(c->mem, s) != ARK_SUCCESS
	    || ARKStepSStolerances(c->mem, s->cfg.rtol, s->cfg.atol) != ARK_SUCCESS
	    || ARKStepSetMaxNumSteps(c->mem, s->cfg.max_steps) != ARK_SUCCESS
	    || ARKStepSetPostprocessStepFn(c->mem, post_step) != ARK_SUCCESS
	    || ARKStepSetInitStep(c->mem, s->cfg.h) != ARK_SUCCESS)
		return SS_ESOLVER;
	if (s->cfg.h_max > 0 && ARKStepSetMaxStep(c->mem, s->cfg.h_max) != ARK_SUCCESS)
		return SS_ESOLVER;
	if (s->implicit) {
		if (ARKStepSetTableNum(c->mem, ARKODE_ESDIRK547L2SA2_7_4_5, ARKODE_ERK_NONE)
		    != ARK_SUCCESS)
			return SS_ESOLVER;
		sunindextype n = (sunindextype)c->sys.dim;
		c->A = SUNDenseMatrix(n, n, c->ctx);
		c->LS = SUNLinSol_Dense(c->y, c->A, c->ctx);
		if (!c->A || !c->LS)
			return SS_ENOMEM;
		if (ARKStepSetLinearSolver(c->mem, c->LS, c->A) != ARK_SUCCESS)
			return SS_ESOLVER;
		if (s->cfg.jac == SS_JAC_ANALYTIC
		    && ARKStepSetJacFn(c->mem, ss_sun_jac_dense) != ARK_SUCCESS)
			return SS_ESOLVER;
		/* ARKODE's defaults (trivial predictor, Newton matrix kept up to 20
		 * steps) let the modified Newton iteration stop short: on the
		 * linear oscillator of tests/steppers/test_arkode.c at rtol 1e-8 the error
		 * was 1.3e-4, 1e4 times the tolerance, and the V0 = 0.015 section
		 * drifted by 1e-4 (bench_work_precision).  The maximum-order
		 * predictor and a fresh matrix each step (the Jacobian jumps at
		 * every stick-slip transition; an 8 x 8 LU costs little) bring both
		 * to the tolerance: 2.9e-10 and 4e-11 (README, "Which integrator"). */
		if (ARKStepSetPredictorMethod(c->mem, 1) != ARK_SUCCESS
		    || ARKStepSetLSetupFrequency(c->mem, 1) != ARK_SUCCESS)
			return SS_ESOLVER;
	} else if (ARKStepSetTableNum(c->mem, ARKODE_DIRK_NONE, ARKODE_DORMAND_PRINCE_7_4_5)
		   != ARK_SUCCESS) {
		return SS_ESOLVER;
	}
	s->initialised = 1;
	return ss_sun_setup_roots(c, &ark_roots);
}

static int
ark_evolve(void *mem, sunrealtype t_out, N_Vector y, sunrealtype *tret)
{
	return ARKStepEvolve(mem, t_out, y, tret, ARK_NORMAL);
}

static const ss_sun_advance_api ark_api = {
	ark_evolve, ARKStepGetReturnFlagName, "ARKODE error", ARK_ROOT_RETURN, ARK_TOO_MUCH_WORK,
	{ ARK_RHSFUNC_FAIL, ARK_UNREC_RHSFUNC_ERR, ARK_REPTD_RHSFUNC_ERR, ARK_FIRST_RHSFUNC_ERR,
	  ARK_LSETUP_FAIL },
};

/* The failure contract: the last accepted step, as post_step saw it
 * (ARKODE's own output on failure is not it). */
static int
ark_advance(void *vs, double t_out, double *t, double y[], char *reason, size_t len)
{
	ark_state *s = vs;
	return ss_sun_advance(&s->sun, &ark_api, t_out, t, y, s->y_acc, &s->t_acc, reason, len);
}

static void
ark_stats(const void *vs, ss_stepper_stats *st)
{
	const ark_state *s = vs;
	long v = 0, fe = 0, fi = 0, lrhs = 0;
	sunrealtype h = 0;
	void *mem = s->sun.mem;
	if (!s->initialised)
		return;
	ARKStepGetNumSteps(mem, &v);
	st->steps = v;
	ARKStepGetNumRhsEvals(mem, &fe, &fi);
	if (s->implicit) {
		ARKStepGetNumLinRhsEvals(mem, &lrhs);   /* difference-quotient Jacobian */
		ARKStepGetNumJacEvals(mem, &v);
		st->jac_evals = v;
		ARKStepGetNumLinSolvSetups(mem, &v);
		st->lin_setups = v;
		ARKStepGetNumNonlinSolvConvFails(mem, &v);
		st->conv_fails = v;
	}
	st->rhs_evals = fe + fi + lrhs;
	ARKStepGetNumErrTestFails(mem, &v);
	st->err_test_fails = v;
	ARKStepGetLastStep(mem, &h);
	st->last_h = h;
}

static const ss_stepper_type erk_type = {
	.name = "arkode-erk",
	.summary = "SUNDIALS ARKODE, explicit Dormand-Prince 5(4)",
	.cost = "6 f a step",
	.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_EVENTS,
	.order = 5,
	.check = ark_check, .alloc = ark_alloc, .reset = ark_reset, .advance = ark_advance,
	.stats = ark_stats, .free = ark_free, .set_event = ss_sun_set_event,
};

static const ss_stepper_type esdirk_type = {
	.name = "arkode-esdirk",
	.summary = "ARKODE, implicit ESDIRK 5(4) (Kennedy-Carpenter 547L2SA2), Newton, dense LU",
	.cost = "7 stages (6 implicit) a step, Newton iterations of 1 f each; a J and an LU "
		"every few steps",
	.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_JACOBIAN | SS_STEPPER_STIFF | SS_STEPPER_EVENTS,
	.order = 5,
	.check = ark_check, .alloc = ark_alloc, .reset = ark_reset, .advance = ark_advance,
	.stats = ark_stats, .free = ark_free, .set_event = ss_sun_set_event,
};

const ss_stepper_type *const ss_stepper_arkode_erk = &erk_type;
const ss_stepper_type *const ss_stepper_arkode_esdirk = &esdirk_type;
