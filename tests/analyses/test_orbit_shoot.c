/* test_orbit_shoot.c -- multiple shooting (ss_orbit_spec.segments,
 * ss_cont_config.segments) on a system with an explicit, strongly
 * hyperbolic periodic orbit of K crossings.
 *
 * The system.  z = X + iY on the circle |z| = R0 = 1 + p/2 turning at
 * theta' = 1 with the radial law r' = ALPHA r (r^2 / R0^2 - 1) (the
 * circle repels: delta r' = 2 ALPHA delta r), and a filter W' = -LAMBDA
 * (W - Im(z^K) / R0^K).  On the circle Im(z^K) / R0^K = sin(K theta), so
 * the orbit is X + iY = R0 e^(i t), W = A sin(K t - phi), A = LAMBDA /
 * sqrt(LAMBDA^2 + K^2), phi = atan2(K, LAMBDA), period T = 2 pi.  The
 * section W = 0 rising is crossed K times a period, at theta_j = (phi +
 * 2 pi j) / K; the orbit's point there (R0 cos theta_0, R0 sin theta_0,
 * 0).  Its multipliers on the section (the monodromy is triangular in
 * (r, W)): e^(2 ALPHA T) = 1e14 (ALPHA = ln(1e14) / (4 pi)) and
 * e^(-LAMBDA T) = 1.9e-3; exponents 2 ALPHA, 0, -LAMBDA.
 *
 * What is checked.
 * 1. Single shooting (segments 1) cannot converge to newton_tol: an
 *    error eps in x grows to 1e14 eps over one period, so P^K(x) - x
 *    cannot fall below ~1e14 x 1e-16 ~ 1e-2 (plus the integration's error
 *    times 1e14).  It must fail (SS_EMAXSTEPS or SS_ESOLVER) or end with a
 *    residual > newton_tol.  (If it ever converged, the test of 2. would
 *    compare against it.)
 * 2. Multiple shooting with K segments (ss_orbit_solve_shoot, every
 *    crossing's point 1e-6 off as x0) converges;
 *    each segment spans 1 / K of the period, its growth G = e^(2 ALPHA T /
 *    K) = 1e14^(1/K) = 56 at K = 8.  Tolerances: each segment's computed
 *    map has an error <= 1e3 RTOL G (rk8pd's global error ~1e3 rtol over a
 *    segment, as orbit_impl.h's TRIVIAL_SLACK reasoning, times the growth
 *    of the segment); Newton's point differs from the exact one by that
 *    times ||A^-1|| (A the block-cyclic matrix) plus newton_tol; ||A^-1||
 *    <= condition / ||A|| and the test takes the library's condition
 *    estimate over ||A|| >= 1 (the -I blocks): |x - x*| <= condition (1e3
 *    RTOL G + newton_tol).  The multiplier e^(2 ALPHA T) relative to
 *    1e3 RTOL K G (each of the K segments' monodromy relative to 1e3 RTOL
 *    times its growth, the product's errors adding); the exponents (the
 *    periodic QR, the small multiplier being below the product's
 *    resolution) within 1e-6 absolute (PQR's own statistical error, the
 *    averaging over >= 1e7 / T repetitions, ~1 / (R T) = 1e-7, times 10).
 *    The period within 1e3 RTOL T.
 * 3. The condition estimates: multiple shooting's matrix is better
 *    conditioned than single shooting's by at least 1e6 (the spread
 *    1e14 of DP against ~G^2 of the blocks: a conservative margin).
 * 4. Continuation with segments K over p in [0, 0.4], on the orbit with
 *    the multiplier 1e6 (ss_continue_orbits' first orbit maps x0 segment
 *    after segment for its guesses: at 1e14 they leave the orbit, at 1e6
 *    from x0 1e-9 off the guesses' error 1e-9 G^7 = 2e-4 is Newton's to
 *    remove, where 1e-6 grows into the cubic's blow-up): every
 *    point on the explicit orbit (R0(p)) within the tolerance of 2 (with
 *    a condition <= 1e3 and the corrector's newton_tol added), the
 *    multiplier within the same relative bound, no special point, the
 *    branch reaches the bound, b->segments = K (the file's attribute).
 *    Single shooting on the same branch runs as before (its points are
 *    printed beside).
 * 5. segments = 1 and segments = 0 are single shooting and give bitwise
 *    the same result as the default spec on a benign orbit (ALPHA < 0, the
 *    circle attracting).
 * Defects caught: the -I block in the wrong column (Newton diverges), a
 * segment's DP without the section projection (wrong multiplier), the
 * product in the wrong order (M_1 M_2 .. instead of M_S .. M_1: not the
 * monodromy, wrong multiplier), the segments' lengths not summing to K
 * (wrong period), the segments recorded wrong.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../common/check.h"

#define K 8
#define RTOL 1e-11
#define LAMBDA 1.0

typedef struct {
	double p;
	double alpha;
} pp;

/* the radial rate whose multiplier over the period 2 pi is mu */
static double
alpha_of(double mu)
{
	return log(mu) / (4 * M_PI);
}

static double
alpha_big(void)
{
	return alpha_of(1e14);
}

/* the orbit's point at crossing j (0 .. K - 1) */
static void
exact_point_j(double p, int j, double *x)
{
	double R0 = 1 + 0.5 * p, th = (atan2(K, LAMBDA) + 2 * M_PI * j) / K;
	x[0] = R0 * cos(th);
	x[1] = R0 * sin(th);
	x[2] = 0;
}

static int
sh_rhs(double t, const double y[], double f[], void *vp)
{
	(void)t;
	const pp *q = vp;
	double R0 = 1 + 0.5 * q->p, s = y[0] * y[0] + y[1] * y[1];
	double g = q->alpha * (s / (R0 * R0) - 1);
	double complex zk = cpow(y[0] + I * y[1], K);
	f[0] = g * y[0] - y[1];
	f[1] = g * y[1] + y[0];
	f[2] = -LAMBDA * (y[2] - cimag(zk) / pow(R0, K));
	return SS_SUCCESS;
}

static int
sh_jac(double t, const double y[], double *J, double dfdt[], void *vp)
{
	(void)t;
	const pp *q = vp;
	double R0 = 1 + 0.5 * q->p, s = y[0] * y[0] + y[1] * y[1];
	double a = q->alpha, g = a * (s / (R0 * R0) - 1), gs = a / (R0 * R0);
	double x = y[0], yy = y[1];
	double complex dk = K * cpow(x + I * yy, K - 1);   /* d z^K / dz */
	double sc = LAMBDA / pow(R0, K);
	const double j[9] = { g + 2 * x * x * gs, 2 * x * yy * gs - 1, 0,
			      2 * x * yy * gs + 1, g + 2 * yy * yy * gs, 0,
			      sc * cimag(dk), sc * creal(dk), -LAMBDA };
	memcpy(J, j, sizeof j);
	if (dfdt)
		memset(dfdt, 0, 3 * sizeof(double));
	return SS_SUCCESS;
}

static int
set_p(void *params, double value, void *data)
{
	(void)data;
	((pp *)params)->p = value;
	return SS_SUCCESS;
}

typedef struct {
	ss_tangent *tg;
	ss_stepper *base, *ext;
} rig;

static int
rig_make(rig *g, ss_system *sys)
{
	ss_stepper_config oc;
	ss_stepper_config_default(&oc);
	oc.rtol = RTOL;
	oc.atol = 1e-13;
	char msg[512];
	g->tg = ss_tangent_create(sys, sys->dim, NULL, msg, sizeof msg);
	g->base = g->tg ? ss_stepper_alloc(ss_stepper_rk8pd, sys, &oc, msg, sizeof msg) : NULL;
	g->ext = g->base ? ss_stepper_alloc(ss_stepper_rk8pd, ss_tangent_system(g->tg), &oc, msg,
					    sizeof msg) : NULL;
	CHECK(g->ext, "steppers: %s", msg);
	return g->ext != NULL;
}

static void
rig_free(rig *g)
{
	ss_stepper_free(g->base);
	ss_stepper_free(g->ext);
	ss_tangent_free(g->tg);
}

/* the orbit's point on the section at p */
static void
exact_point(double p, double *x)
{
	double R0 = 1 + 0.5 * p, th = atan2(K, LAMBDA) / K;
	x[0] = R0 * cos(th);
	x[1] = R0 * sin(th);
	x[2] = 0;
}

static double
xdist(const double *a, const double *b)
{
	double d = 0;
	for (int i = 0; i < 3; i++)
		d = fmax(d, fabs(a[i] - b[i]));
	return d;
}

static void
check_jacobian(ss_system *sys, const double *y)
{
	double J[9], fp[3], fm[3], yy[3];
	sys->jac(0, y, J, NULL, sys->params);
	for (int c = 0; c < 3; c++) {
		memcpy(yy, y, sizeof yy);
		yy[c] += 1e-6;
		sys->rhs(0, yy, fp, sys->params);
		yy[c] -= 2e-6;
		sys->rhs(0, yy, fm, sys->params);
		/* central differences: h^2 |f'''| ~ 1e-12 K^3 plus eps |f| / h */
		for (int i = 0; i < 3; i++)
			CHECK(fabs(J[i * 3 + c] - (fp[i] - fm[i]) / 2e-6) < 1e-7,
			      "J[%d][%d] = %g, differences %g", i, c, J[i * 3 + c],
			      (fp[i] - fm[i]) / 2e-6);
	}
}

static void
test_solve(void)
{
	pp q = { 0.0, alpha_big() };
	ss_system sys = { .rhs = sh_rhs, .jac = sh_jac, .dim = 3, .params = &q };
	const double yj[3] = { 0.9, 0.4, 0.1 };
	check_jacobian(&sys, yj);
	rig g;
	if (!rig_make(&g, &sys))
		return;
	double xs[3], x0[3];
	exact_point(0.0, xs);
	/* the guess: 1e-6 off the orbit, radially and in phase */
	x0[0] = xs[0] * (1 + 1e-6) - 1e-6 * xs[1];
	x0[1] = xs[1] * (1 + 1e-6) + 1e-6 * xs[0];
	x0[2] = 0;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = 2;
	sp.t_search = 200;
	sp.max_period = K;
	char msg[512];
	ss_orbit_result *r1 = NULL, *rm = NULL;
	clock_t c0 = clock();
	int s1 = ss_orbit_solve(g.base, g.ext, g.tg, &sp, x0, K, &r1, msg, sizeof msg);
	double cpu1 = (double)(clock() - c0) / CLOCKS_PER_SEC;
	CHECK(s1 != SS_SUCCESS || r1->residual > sp.newton_tol,
	      "single shooting converged on a 1e14 multiplier (residual %g)", r1 ? r1->residual : 0);
	printf("single shooting: status %d (%s), %d iterations, residual %.3g, condition %.3g, "
	       "%.2f s CPU\n", s1, ss_status_name(s1), r1 ? r1->iterations : -1,
	       r1 ? r1->residual : NAN, r1 ? r1->condition : NAN, cpu1);
	sp.segments = K;
	/* the guesses: every crossing's point 1e-6 off, as x0 */
	double xg[3 * K];
	for (int j = 0; j < K; j++) {
		double e[3];
		exact_point_j(0.0, j, e);
		xg[3 * j] = e[0] * (1 + 1e-6) - 1e-6 * e[1];
		xg[3 * j + 1] = e[1] * (1 + 1e-6) + 1e-6 * e[0];
		xg[3 * j + 2] = 0;
	}
	c0 = clock();
	int sm = ss_orbit_solve_shoot(g.base, g.ext, g.tg, &sp, xg, K, &rm, msg, sizeof msg);
	double cpum = (double)(clock() - c0) / CLOCKS_PER_SEC;
	CHECK(sm == SS_SUCCESS && rm && rm->kind == SS_ORBIT_PERIODIC, "multiple shooting: %s", msg);
	if (sm == SS_SUCCESS) {
		double G = exp(2 * alpha_big() * 2 * M_PI / K);
		double tol_x = rm->condition * (1e3 * RTOL * G + sp.newton_tol);
		printf("multiple shooting (%ld segments): %d iterations, residual %.3g, condition "
		       "%.3g, |x - x*| = %.3g (tol %.3g), mu_1 = %.6e, exponents %.9f %.3g %.9f, "
		       "%.2f s CPU\n", rm->segments, rm->iterations, rm->residual, rm->condition,
		       xdist(rm->x, xs), tol_x, rm->mult_re[0], rm->exponents[0], rm->exponents[1],
		       rm->exponents[2], cpum);
		CHECK(rm->segments == K && rm->crossings == K, "segments %ld, crossings %ld",
		      rm->segments, rm->crossings);
		CHECK(xdist(rm->x, xs) <= tol_x, "point off the orbit by %g > %g", xdist(rm->x, xs),
		      tol_x);
		CHECK_CLOSE("period", rm->period, 2 * M_PI, 1e3 * RTOL * 2 * M_PI);
		CHECK_CLOSE("expanding multiplier", rm->mult_re[0] / 1e14, 1.0, 1e3 * RTOL * K * G);
		CHECK_CLOSE("exponent 1", rm->exponents[0], 2 * alpha_big(), 1e-6);
		CHECK_CLOSE("exponent 2 (flow)", rm->exponents[1], 0.0, 1e-6);
		CHECK_CLOSE("exponent 3", rm->exponents[2], -LAMBDA, 1e-6);
		if (r1 && r1->condition > 0)
			CHECK(r1->condition > 1e6 * rm->condition, "conditions %g (single) vs %g",
			      r1->condition, rm->condition);
	}
	ss_orbit_result_free(r1);
	ss_orbit_result_free(rm);
	rig_free(&g);
}

#define MU_CONT 1e6
static void
test_continue(void)
{
	pp q = { 0.0, alpha_of(MU_CONT) };
	ss_system sys = { .rhs = sh_rhs, .jac = sh_jac, .dim = 3, .params = &q };
	rig g;
	if (!rig_make(&g, &sys))
		return;
	double x0[3];
	exact_point(0.0, x0);
	x0[0] *= 1 + 1e-9;   /* 4.: the chained guesses' error 1e-9 G^7 */
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = 2;
	sp.t_search = 200;
	sp.max_period = K;
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = set_p;
	cfg.p0 = 0.0;
	cfg.p_min = -0.1;
	cfg.p_max = 0.4;
	cfg.direction = 1;
	cfg.ds = 0.05;
	cfg.ds_max = 0.1;
	char msg[1024];
	ss_cont_branch *b = NULL;
	ss_cont_branch *b1 = NULL;
	int st = ss_continue_orbits(g.base, g.ext, g.tg, &sp, &cfg, x0, K, &b1, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b1 && b1->segments == 1, "single-shooting continuation: %s", msg);
	cfg.segments = K;
	st = ss_continue_orbits(g.base, g.ext, g.tg, &sp, &cfg, x0, K, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "multiple-shooting continuation: %s", msg);
	if (b) {
		double G = exp(2 * alpha_of(MU_CONT) * 2 * M_PI / K);
		/* the condition of 2. measured at p = 0 bounds it along the
		 * branch (R0 scales the orbit, the multipliers do not change);
		 * taken as 1e3 (the run gives ~50) */
		double tol_x = 1e3 * (1e3 * RTOL * G + sp.newton_tol) + cfg.newton_tol;
		CHECK(b->end == SS_CONT_END_BOUND, "ended by %s (%s)", ss_cont_end_name(b->end), msg);
		CHECK(b->segments == K && b->crossings == K && b->m == 2, "segments %ld, k %ld, m %zu",
		      b->segments, b->crossings, b->m);
		CHECK(b->n_points == 0, "%zu special points", b->n_points);
		double worst = 0;
		for (size_t i = 0; i < b->count; i++) {
			double xe[3];
			exact_point(b->p[i], xe);
			worst = fmax(worst, xdist(b->x + 3 * i, xe));
			CHECK(xdist(b->x + 3 * i, xe) <= tol_x, "point %zu (p = %g) off by %g > %g", i,
			      b->p[i], xdist(b->x + 3 * i, xe), tol_x);
			CHECK_CLOSE("branch multiplier", b->ev_re[2 * i] / MU_CONT, 1.0,
				    1e3 * RTOL * K * G);
			CHECK_CLOSE("branch period", b->period[i], 2 * M_PI, 1e3 * RTOL * 2 * M_PI);
			CHECK(b->n_unstable[i] == 1, "point %zu: %d unstable", i, b->n_unstable[i]);
		}
		printf("continuation, %d segments: %zu points to p = %g, worst |x - x*| = %.3g "
		       "(tol %.3g)\n", cfg.segments, b->count, b->p[b->count - 1], worst, tol_x);
		if (b1)
			printf("continuation, single shooting: %zu points to p = %g, ended by %s\n",
			       b1->count, b1->p[b1->count - 1], ss_cont_end_name(b1->end));
	}
	ss_cont_branch_free(b);
	ss_cont_branch_free(b1);
	rig_free(&g);
}

static void
test_single_unchanged(void)
{
	pp q = { 0.0, -0.5 };   /* the circle attracts */
	ss_system sys = { .rhs = sh_rhs, .jac = sh_jac, .dim = 3, .params = &q };
	rig g;
	if (!rig_make(&g, &sys))
		return;
	double x0[3];
	exact_point(0.0, x0);
	x0[0] *= 1.01;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = 2;
	sp.t_search = 200;
	sp.max_period = K;
	char msg[512];
	ss_orbit_result *r[3] = { NULL, NULL, NULL };
	int segs[3] = { 1, 0, 1 };
	for (int i = 0; i < 3; i++) {
		sp.segments = segs[i];   /* i = 0: the default's own 1 */
		int st = ss_orbit_solve(g.base, g.ext, g.tg, &sp, x0, K, &r[i], msg, sizeof msg);
		CHECK(st == SS_SUCCESS, "segments %d: %s", segs[i], msg);
	}
	for (int i = 1; i < 3; i++)
		if (r[0] && r[i]) {
			CHECK(memcmp(r[0]->x, r[i]->x, 3 * sizeof(double)) == 0
			      && memcmp(r[0]->mult_re, r[i]->mult_re, 3 * sizeof(double)) == 0
			      && r[0]->iterations == r[i]->iterations && r[i]->segments == 1,
			      "segments %d is not bitwise single shooting", segs[i]);
		}
	for (int i = 0; i < 3; i++)
		ss_orbit_result_free(r[i]);
	rig_free(&g);
}

int
main(void)
{
	test_solve();
	test_continue();
	test_single_unchanged();
	return check_done("test_orbit_shoot");
}
