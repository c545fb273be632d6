/* cvode_block.c -- SUNDIALS CVODE for tangent systems (ss_tangent_create)
 * with a block-diagonal linear solver.
 *
 * The extended system z = (y, v_1 .. v_k, q) of dimension N = n (1 + k) + 1
 * has the Newton matrix M = I - gamma J_ext.  With the block-diagonal
 * J_ext of tangent.c (J in every n x n block, 0 for q), M is k + 1 copies of
 * the n x n matrix I - gamma J(y) and a 1 for q: one n x n LU serves all
 * blocks.  A dense N x N factorisation (the plain cvode stepper) costs
 * N^3 / 3 = 1e5 flops for n = 8, k = 8 and N^2 = 5e3 per solve; here it is
 * n^3 / 3 = 170 and (k + 1) n^2 = 600.  Measured on the sliding model
 * (bench/bench_lyapunov.c), this is what makes BDF pay for the tangent.
 *
 * The linear solver is SUNDIALS' "matrix-embedded" kind, which forms and
 * solves its system at each solve: J at CVODE's predicted state, I -
 * gamma J with the current gamma, one LU, reused by the later Newton
 * iterations of the same step (see ls_solve).  The Newton
 * matrix is thus never stale; the second-derivative blocks d(J v)/dy are
 * left out (see tangent.c): the state block is exact, the tangent blocks
 * converge one Newton iteration behind it.
 *
 * Everything else is the cvode stepper's: BDF orders 1-5, weighted RMS
 * error control over all N components (each tangent vector relative to its
 * own norm, see ewt_fn), a fixed first step cfg.h after
 * every reset, output by CVODE's interpolant, the same failure contract.
 * The counters are summed over resets (CVodeReInit zeroes CVODE's).
 * Events are not supported (the tangent analyses need none).
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>

#include "stickslip/ss_lyapunov.h"
#include "stepper_impl.h"
#include "nvector_fast.h"
#include "sun_common.h"
#include "tangent_impl.h"

typedef struct {
	ss_sun_common sun;      /* first: SUNDIALS' user data is read as either;
				   sun.sys is the extended system, sun.LS the
				   block solver below, no sun.A, jbuf or event */
	const ss_system *base;
	size_t n, k;
	ss_stepper_config cfg;
	double *J;              /* n x n base Jacobian at ypred of the last solve */
	double *LU;             /* n x n factors of I - gamma J */
	size_t *piv;
	double *ypred_last;     /* the state J and LU were made at */
	double gamma_last;      /* ... and gamma; NAN: none yet */
	long jac_evals;
	ss_stepper_stats acc;   /* counters of the runs before the last reset */
	int initialised;
} cvb_state;

/* LU with partial pivoting of the n x n row-major A in place; 0, or -1
 * when a pivot is 0 (singular).  Instantiated for the sliding model's
 * n = 8 (constant trip counts: gcc unrolls them; the solves are a fifth of
 * a run's instructions otherwise) and for any n. */
#define LU_BODY(n)                                                              \
	for (size_t c = 0; c < (n); c++) {                                      \
		size_t p = c;                                                   \
		for (size_t i = c + 1; i < (n); i++)                            \
			if (fabs(A[i * (n) + c]) > fabs(A[p * (n) + c]))        \
				p = i;                                          \
		piv[c] = p;                                                     \
		if (A[p * (n) + c] == 0)                                        \
			return -1;                                              \
		if (p != c)                                                     \
			for (size_t j = 0; j < (n); j++) {                      \
				double t = A[c * (n) + j];                      \
				A[c * (n) + j] = A[p * (n) + j];                \
				A[p * (n) + j] = t;                             \
			}                                                       \
		for (size_t i = c + 1; i < (n); i++) {                          \
			double l = A[i * (n) + c] /= A[c * (n) + c];            \
			for (size_t j = c + 1; j < (n); j++)                    \
				A[i * (n) + j] -= l * A[c * (n) + j];           \
		}                                                               \
	}                                                                       \
	return 0;

#define SOLVE_BODY(n)                                                           \
	for (size_t c = 0; c < (n); c++) {                                      \
		if (piv[c] != c) {                                              \
			double t = b[c];                                        \
			b[c] = b[piv[c]];                                       \
			b[piv[c]] = t;                                          \
		}                                                               \
		for (size_t i = c + 1; i < (n); i++)                            \
			b[i] -= LU[i * (n) + c] * b[c];                         \
	}                                                                       \
	for (size_t c = (n); c-- > 0;) {                                        \
		for (size_t j = c + 1; j < (n); j++)                            \
			b[c] -= LU[c * (n) + j] * b[j];                         \
		b[c] /= LU[c * (n) + c];                                        \
	}

static int lu_factor8(double *A, size_t *piv) { LU_BODY(8) }
static int lu_factor_n(size_t n, double *A, size_t *piv) { LU_BODY(n) }
static void lu_solve8(const double *LU, const size_t *piv, double *b) { SOLVE_BODY(8) }
static void lu_solve_n(size_t n, const double *LU, const size_t *piv, double *b) { SOLVE_BODY(n) }

static int
lu_factor(size_t n, double *A, size_t *piv)
{
	return n == 8 ? lu_factor8(A, piv) : lu_factor_n(n, A, piv);
}

static void
lu_solve(size_t n, const double *LU, const size_t *piv, double *b)
{
	if (n == 8)
		lu_solve8(LU, piv, b);
	else
		lu_solve_n(n, LU, piv, b);
}

static SUNLinearSolver_Type
ls_type(SUNLinearSolver S)
{
	(void)S;
	return SUNLINEARSOLVER_MATRIX_EMBEDDED;
}

/* Every solve: J at CVODE's predicted state (CVodeGetNonlinearSystemData),
 * I - gamma J with the current gamma, its LU, and the k + 1 block solves.
 * (CVODE never calls the setup of a matrix-embedded solver without a
 * preconditioner: lsetup is switched off for it, so the solve is where the
 * Jacobian has to be formed.  It costs one base Jacobian and 170 flops per
 * Newton iteration, against the N-dimensional right-hand side that the
 * iteration evaluates anyway.) */
static int
ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, sunrealtype tol)
{
	cvb_state *s = S->content;
	const size_t n = s->n;
	sunrealtype tcur, gamma, rl1;
	N_Vector ypred, yn, fn, zn1;
	void *ud;
	(void)A;
	(void)tol;
	if (CVodeGetNonlinearSystemData(s->sun.mem, &tcur, &ypred, &yn, &fn, &gamma, &rl1, &zn1,
					&ud) != CV_SUCCESS)
		return -1;
	/* The Newton iterations of one step share ypred and gamma: factor
	 * once per step (a memcmp of n doubles against n^3/3 flops and a
	 * Jacobian) -- bitwise the same solves. */
	const double *yp = N_VGetArrayPointer(ypred);
	if (gamma != s->gamma_last || memcmp(yp, s->ypred_last, n * sizeof(double)) != 0) {
		if (s->base->jac(tcur, yp, s->J, NULL, s->base->params) != SS_SUCCESS)
			return -1;
		s->jac_evals++;
		s->gamma_last = NAN;
		double sum = 0;   /* NaN and inf propagate; |J| ~ 1e3 cannot overflow */
		for (size_t i = 0; i < n * n; i++)
			sum += s->J[i];
		if (!isfinite(sum))
			return 1;   /* recoverable: CVODE retries with a smaller step */
		for (size_t i = 0; i < n * n; i++)
			s->LU[i] = -gamma * s->J[i];
		for (size_t i = 0; i < n; i++)
			s->LU[i * n + i] += 1.0;
		if (lu_factor(n, s->LU, s->piv) != 0)
			return 1;
		memcpy(s->ypred_last, yp, n * sizeof(double));
		s->gamma_last = gamma;
	}
	double *xb = N_VGetArrayPointer(x);
	memcpy(xb, N_VGetArrayPointer(b), s->sun.sys.dim * sizeof(double));
	for (size_t blk = 0; blk <= s->k; blk++)
		lu_solve(n, s->LU, s->piv, xb + blk * n);
	/* q has a zero row in J_ext: M = 1 there, x = b */
	return 0;
}

static int
ls_free(SUNLinearSolver S)
{
	SUNLinSolFreeEmpty(S);
	return 0;
}

static int
cvb_check(const ss_stepper_type *T, const ss_stepper_config *cfg, char *msg, size_t len)
{
	if (ss_check_adaptive(T->name, cfg, msg, len) != SS_SUCCESS)
		return SS_EINVAL;
	if (cfg->jac != SS_JAC_ANALYTIC) {
		ss_msg(msg, len, "%s: the Jacobian must be analytic (its blocks are the base "
		       "system's jac)", T->name);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

static void
cvb_free(void *vs)
{
	cvb_state *s = vs;
	if (!s)
		return;
	CVodeFree(&s->sun.mem);
	ss_sun_common_free(&s->sun);
	free(s->J);
	free(s->LU);
	free(s->piv);
	free(s->ypred_last);
	free(s);
}

static void *
cvb_alloc(const ss_stepper_type *T, const ss_system *sys, const ss_stepper_config *cfg,
	  char *msg, size_t len)
{
	const ss_tangent *tg = ss_tangent_of_system(sys);
	if (!tg) {
		ss_msg(msg, len, "%s: integrates only systems made by ss_tangent_create", T->name);
		return NULL;
	}
	cvb_state *s = calloc(1, sizeof *s);
	if (!s)
		goto nomem;
	s->base = ss_tangent_base(tg);
	s->n = s->base->dim;
	s->k = ss_tangent_k(tg);
	s->cfg = *cfg;
	s->J = calloc(s->n * s->n, sizeof(double));
	s->LU = malloc(s->n * s->n * sizeof(double));
	s->piv = malloc(s->n * sizeof(size_t));
	s->ypred_last = calloc(s->n, sizeof(double));
	s->gamma_last = NAN;
	if (!s->J || !s->LU || !s->piv || !s->ypred_last
	    || ss_sun_common_init(&s->sun, sys, cfg, 0) != 0)
		goto nomem;
	s->sun.mem = CVodeCreate(CV_BDF, s->sun.ctx);
	s->sun.LS = SUNLinSolNewEmpty(s->sun.ctx);
	if (!s->sun.mem || !s->sun.LS)
		goto nomem;
	ss_nvector_fast(s->sun.y);   /* before CVodeInit clones it */
	s->sun.LS->content = s;
	s->sun.LS->ops->gettype = ls_type;
	s->sun.LS->ops->solve = ls_solve;
	s->sun.LS->ops->free = ls_free;
	ss_sun_route_errors(s->sun.ctx, s->sun.mem, ss_sun_keep_errors(&s->sun));
	return s;
nomem:
	ss_msg(msg, len, "%s: out of memory", T->name);
	cvb_free(s);
	return NULL;
}

static void cvb_stats_now(const cvb_state *s, ss_stepper_stats *st);

/* Error weights (CVodeWFtolerances, recomputed by CVODE at every step):
 * 1 / (rtol |z_i| + atol) for the state and q, as CVODE's own; for each
 * tangent vector v_c, 1 / (f rtol |v_c|_inf) for all its components, f =
 * TANGENT_RTOL_FACTOR below: the error of a tangent vector is measured
 * relative to the vector's own size.  Componentwise weights would either hold every decayed, tiny
 * component of a vector to atol absolute (with atol = 1e-10 that costs ~2x
 * the steps on the sliding model, bench/bench_lyapunov.c, for nothing) or,
 * with an absolute tolerance of order 1, let a vector that shrinks within
 * an interval (by exp(lambda_k dt_ortho): e^-31 for lambda_7 at V0 = 0.05
 * and dt = 50) lose all its digits -- which biased lambda_7 there by 0.6 %
 * before these weights.  The exponents depend on each vector's direction
 * and relative growth, which is what a norm-relative error controls.
 *
 * The tangent vectors' relative tolerance is this times rtol.  Measured on
 * the sliding model at rtol 1e-8: at V0 = 0.02 and 0.03 (T = 1e4) factors
 * 1, 10, 100 give exponents equal to 2e-5 (log2 units; the zero bands are
 * ~1e-3 at this T, ~1e-5 at the paper's) and cost 1 : 0.91 : 0.74 -- the
 * state's accuracy is what moves them there (rtol 1e-7 shifts lambda_2 at
 * V0 = 0.03 by 6e-4 whatever the factor); but at the fixed point V0 = 0.05
 * (T = 1e5) factor 100 splits the fast conjugate pair, -0.61566 / -0.61633
 * against -0.61598 / -0.61601 with RK4 (their sum is right to 1e-6), 4 zero
 * bands off, while factor 10 gives -0.61593 / -0.61606, within them.  So
 * 10.  bench/bench_lyapunov.c checks every row against the paper's method
 * at the paper's T. */
#define TANGENT_RTOL_FACTOR 10.0

static int
ewt_fn(N_Vector z, N_Vector w, void *data)
{
	cvb_state *s = data;
	const double *zd = N_VGetArrayPointer(z);
	double *wd = N_VGetArrayPointer(w);
	const size_t n = s->n, dim = s->sun.sys.dim;
	const double rtol = s->cfg.rtol, atol = s->cfg.atol;
	for (size_t i = 0; i < n; i++)
		wd[i] = 1.0 / (rtol * fabs(zd[i]) + atol);
	for (size_t c = 0; c < s->k; c++) {
		const double *v = zd + n + c * n;
		double m = 0;
		for (size_t i = 0; i < n; i++)
			m = fmax(m, fabs(v[i]));
		/* m > 0: a linear flow does not zero a re-orthonormalised vector;
		 * the floor only keeps an underflow from dividing by 0 */
		double wc = 1.0 / fmax(TANGENT_RTOL_FACTOR * rtol * m, DBL_MIN);
		for (size_t i = 0; i < n; i++)
			wd[n + c * n + i] = wc;
	}
	wd[dim - 1] = 1.0 / (rtol * fabs(zd[dim - 1]) + atol);
	return 0;
}

static int
cvb_reset(void *vs, double t0, const double y0[])
{
	cvb_state *s = vs;
	ss_sun_common *c = &s->sun;
	memcpy(N_VGetArrayPointer(c->y), y0, c->sys.dim * sizeof(double));
	c->t_last = t0;
	if (s->initialised) {
		ss_stepper_stats now;
		cvb_stats_now(s, &now);
		s->acc.steps += now.steps;
		s->acc.rhs_evals += now.rhs_evals;
		s->acc.lin_setups += now.lin_setups;
		s->acc.err_test_fails += now.err_test_fails;
		s->acc.conv_fails += now.conv_fails;
		return CVodeReInit(c->mem, t0, c->y) == CV_SUCCESS ? SS_SUCCESS : SS_ESOLVER;
	}
	if (CVodeInit(c->mem, ss_sun_cvode_rhs, t0, c->y) != CV_SUCCESS
	    || CVodeSetUserData(c->mem, s) != CV_SUCCESS
	    || CVodeWFtolerances(c->mem, ewt_fn) != CV_SUCCESS
	    || CVodeSetMaxNumSteps(c->mem, s->cfg.max_steps) != CV_SUCCESS
	    || CVodeSetInitStep(c->mem, s->cfg.h) != CV_SUCCESS
	    || CVodeSetLinearSolver(c->mem, c->LS, NULL) != CV_SUCCESS)
		return SS_ESOLVER;
	if (s->cfg.h_max > 0 && CVodeSetMaxStep(c->mem, s->cfg.h_max) != CV_SUCCESS)
		return SS_ESOLVER;
	s->initialised = 1;
	return SS_SUCCESS;
}

/* CVODE's counters since the last (re)initialisation. */
static void
cvb_stats_now(const cvb_state *s, ss_stepper_stats *st)
{
	memset(st, 0, sizeof *st);
	if (s->initialised)
		ss_sun_cvode_counters(s->sun.mem, st);
}

static void
cvb_stats(const void *vs, ss_stepper_stats *st)
{
	const cvb_state *s = vs;
	cvb_stats_now(s, st);
	st->steps += s->acc.steps;
	st->rhs_evals += s->acc.rhs_evals;
	st->lin_setups += s->acc.lin_setups;
	st->err_test_fails += s->acc.err_test_fails;
	st->conv_fails += s->acc.conv_fails;
	st->jac_evals = s->jac_evals;
}

/* No set_event: the tangent runs have no events (ss_stepper_set_event
 * refuses one). */
static const ss_stepper_type cvb_type = {
	.name = "cvode-block",
	.summary = "CVODE BDF for tangent systems, one n x n LU for all k + 1 blocks",
	.cost = "as cvode, the Newton matrix's LU n^3 instead of ((k + 1) n)^3",
	.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_NEEDS_JAC | SS_STEPPER_STIFF
		 | SS_STEPPER_VARIABLE_ORDER | SS_STEPPER_TANGENT_ONLY,
	.order = 5,
	.check = cvb_check, .alloc = cvb_alloc, .reset = cvb_reset,
	.advance = ss_sun_cvode_advance, .stats = cvb_stats, .free = cvb_free,
};

const ss_stepper_type *const ss_stepper_cvode_block = &cvb_type;
