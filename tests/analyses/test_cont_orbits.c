/* test_cont_orbits.c -- continuation of periodic orbits on the return map
 * (ss_continue_orbits) on systems with explicit orbits whose multiplier
 * crosses -1 and +1 at known parameters.
 *
 * 1. Period doubling (a Moebius band).  Around the circle R = R0(p) =
 *    1 + p/2, Z = 0 (R, theta cylindrical coordinates of (X, Y), theta' =
 *    w = 1 + p/4) the transverse (u, v) = (R - R0, Z) evolve in a frame
 *    turning by theta/2: (a, b) = Rot(-theta/2)(u, v), a' = l1 a, b' = l2 b,
 *    l1 = p - 0.3, l2 = -1.  In (u, v) that is the single-valued field
 *    (u, v)' = (al I + be S(theta)) (u, v) + (w/2) (-v, u), al = (l1+l2)/2,
 *    be = (l1-l2)/2, S = [[cos, sin], [sin, -cos]].  One turn takes T =
 *    2 pi / w and turns the frame by pi, so on the section Y = 0 rising
 *    DP = -diag(e^(l1 T), e^(l2 T)): multipliers -e^(2 pi (p - 0.3) / w)
 *    and -e^(-2 pi / w), a period doubling at p = 0.3 exactly.  From p = 0
 *    to 0.6: one special point, a period doubling, at 0.3; the orbit's
 *    point (R0(p), 0, 0), period 2 pi / w and both multipliers along it.
 * 1b. Branch switching at the period doubling (ss_continue_orbits_pd).
 *    The band of part 1 with a saturation: (u, v)' gains -(u^2 + v^2)
 *    (u, v), invariant under the frame's rotation, so in the turning
 *    frame a' = a (l1 - a^2 - b^2), b' = b (l2 - a^2 - b^2).  For p > 0.3
 *    the frame's fixed point a* = sqrt(p - 0.3), b = 0 is an orbit of two
 *    turns (the frame turns by pi a turn: u = a* cos(theta/2), v = a*
 *    sin(theta/2)), period 2 (2 pi / w) exactly, through the section at
 *    X = R0 +- a*, Z = 0; the multipliers of P^2 there (the frame back
 *    after two turns): e^(-2 l1 2T) (from a' linearised, l1 - 3 a*^2 =
 *    -2 l1) and e^(2 (l2 - l1) T), both < 1: a supercritical doubling.
 *    The base branch of part 1 is unchanged (the term is cubic); from its
 *    located doubling the doubled branch must have k = 2, every point
 *    past p = 0.3 with period 2T, a^2 = p - 0.3 (within the map's error
 *    over the smallest eigenvalue of DP^2 - I, 1 - e^(-4 l1 T), times
 *    2 a), both multipliers, stable, no special point, ending at the
 *    bound p = 0.6; asking for a point that is no doubling is refused.  A
 *    switch that stays on the base branch (a = 0, period T) or starts
 *    along p fails every check.
 * 2. A fold of cycles.  x' = x g - y, y' = y g + x, z' = -z, g = p + 2 s -
 *    s^2, s = x^2 + y^2: cycles r^2 = s = 1 +- sqrt(1 + p), period 2 pi,
 *    nontrivial multipliers e^(2 pi 4 s (1 - s)) (d(r g)/dr = 4 s (1 - s)
 *    on a cycle) and e^(-2 pi).  From the outer cycle at p = 0 (s = 2),
 *    p decreasing: the fold at p = -1 (s = 1, the multiplier through +1,
 *    p turning), then the inner cycles up to the bound p = -0.2.
 * Tolerances.  The maps and monodromy by rk8pd at rtol 1e-11: M is good
 * to ~1e3 rtol = 1e-8 (orbit_impl.h's TRIVIAL_SLACK reasoning), DP is
 * diagonal in these coordinates (condition 1), so each multiplier is
 * within 1e-8 (checked within 1e-7: the maps' error grows over the
 * period by the contraction's e^(|l| T) <= e^4).  A located p: the
 * bracket's arclength (locate_tol, |dp/ds| <= 1), the corrector's last
 * step (newton_tol), and the multiplier's error 1e-8 over |dmu/dp| at the
 * crossing (2 pi / w >= 5 for the doubling; for the fold the crossing is
 * in s, |dmu/ds| = 8 pi, and p - p* = (s - s*)^2 adds nothing):
 * |p - p*| <= locate_tol + newton_tol + 1e-8 / 5.  On the branch: the
 * point within newton_tol + 1e-8 (the map's error) of the explicit orbit,
 * times the curve's slope <= 2 where a residual is checked.
 * 2b. A Neimark-Sacker point (a product system).  A planar limit cycle
 *    (the Hopf normal form) x' = x g - w y, y' = y g + w x, g = R0^2 - s,
 *    s = x^2 + y^2, R0 = 1 + p/2, w = 1 + p/4 (the cycle r = R0, T =
 *    2 pi / w; its transverse multiplier e^(-2 R0^2 T)), times a linear
 *    oscillator u' = d u - W v, v' = W u + d v, d = p - 0.3, W = 1.3, that
 *    the cycle does not drive: (u, v) = 0 on the orbit, and one turn maps
 *    them by e^(d T) Rot(W T).  On the section y = 0 rising the orbit's
 *    point is (R0, 0, 0, 0) and its multipliers e^(d T) e^(+-i W T) and
 *    e^(-2 R0^2 T): the complex pair crosses the unit circle at p = 0.3
 *    exactly, at the angle W T = 2 pi 1.3 / 1.075 (75 degrees mod 2 pi:
 *    no strong resonance).  From p = 0 to 0.6: one special point, a
 *    Neimark-Sacker, at 0.3; |d|mu|/dp| = T >= 5.4 there, so the
 *    multipliers' error MU_ERR moves the located p by < MU_ERR / 5:
 *    |p - p*| <= locate_tol + newton_tol + MU_ERR / 5, as for the doubling.
 * 3. The sliding model: the period-1 orbit at V0 = 0.02 found by the
 *    attractor search (ss_orbit_find, the `--attractor` route), continued
 *    down to V0 = 0.015.  It must lose stability once, at a
 *    Neimark-Sacker point (a complex pair |mu| = 1 within 1e-6: the
 *    location's bracket times |d|mu|/dV0| ~ 2 plus the maps' error)
 *    between 0.015 and 0.02 (the run finds 0.01576).  The Poincare
 *    section of a plain trajectory (what the Fig. 5 sweep records) is
 *    checked against it on both sides, from the paper's initial state
 *    y = 0 at V0 = 0.02 and from the neighbouring branch point near the
 *    NS point (from y = 0 the motion goes to another attractor there,
 *    V0 = 0.0171: the stable orbit coexists with it):
 *    at the branch's stable point nearest the NS point with |mu_1| <=
 *    0.998 (closer, the transient outlasts any test) and at its start
 *    (V0 = 0.02) the crossings after the transient lie on the
 *    branch's point, within 10 * 0.1 |mu_1|^skip (the initial distance
 *    <= 0.1 contracted by the leading multiplier over the skipped
 *    returns, a factor 10 for the spiral's eigenvector conditioning)
 *    + 1e-6 (the trajectory's rkck at rtol 1e-9, accumulated over the
 *    run); with skip chosen from the branch's own |mu_1| so that this is
 *    <= 1e-5, and the branch's point at a neighbouring V0 must lie
 *    outside it (not vacuous); on the unstable side (V0 = 0.015) the
 *    crossings from the neighbouring point end farther from the orbit
 *    than they started.
 * Defects caught: the trivial multiplier counted (it would sit at +1 and
 * make every point a fold), DP without the section projection (wrong
 * multipliers), a period doubling called a fold or Neimark-Sacker, a
 * fold not passed (the branch does not come back on the inner cycles),
 * a wrong F_p sign (the branch runs the wrong way).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../common/check.h"

#define RTOL 1e-11
#define MU_ERR 1e-8

typedef struct {
	double p;
	int cubic;   /* the Moebius band with the saturation of part 1b */
} pp;

static int
set_p(void *params, double value, void *data)
{
	(void)data;
	((pp *)params)->p = value;
	return SS_SUCCESS;
}

/* 1. the Moebius band */
#define P_PD 0.3
static void
mb_coef(double p, double *al, double *be, double *w, double *R0)
{
	double l1 = p - P_PD, l2 = -1.0;
	*al = 0.5 * (l1 + l2);
	*be = 0.5 * (l1 - l2);
	*w = 1.0 + 0.25 * p;
	*R0 = 1.0 + 0.5 * p;
}

static int
mb_rhs(double t, const double y[], double f[], void *vp)
{
	(void)t;
	double al, be, w, R0;
	mb_coef(((pp *)vp)->p, &al, &be, &w, &R0);
	double R = hypot(y[0], y[1]), c = y[0] / R, s = y[1] / R;
	double u = R - R0, v = y[2];
	double du = al * u + be * (c * u + s * v) - 0.5 * w * v;
	double dv = al * v + be * (s * u - c * v) + 0.5 * w * u;
	if (((pp *)vp)->cubic) {
		double n2 = u * u + v * v;
		du -= n2 * u;
		dv -= n2 * v;
	}
	f[0] = du * c - w * y[1];
	f[1] = du * s + w * y[0];
	f[2] = dv;
	return SS_SUCCESS;
}

static int
mb_jac(double t, const double y[], double *J, double dfdt[], void *vp)
{
	(void)t;
	double al, be, w, R0;
	mb_coef(((pp *)vp)->p, &al, &be, &w, &R0);
	double R = hypot(y[0], y[1]), c = y[0] / R, s = y[1] / R;
	double u = R - R0, v = y[2];
	double du = al * u + be * (c * u + s * v) - 0.5 * w * v;
	const int cubic = ((pp *)vp)->cubic;
	double n2 = u * u + v * v;
	if (cubic)
		du -= n2 * u;
	/* d/dX, d/dY, d/dZ of the pieces */
	double dU[3] = { c, s, 0 }, dV[3] = { 0, 0, 1 };
	double dc[3] = { s * s / R, -c * s / R, 0 }, ds[3] = { -c * s / R, c * c / R, 0 };
	for (int q = 0; q < 3; q++) {
		double ddu = (al + be * c) * dU[q] + be * u * dc[q] + be * v * ds[q]
			     + (be * s - 0.5 * w) * dV[q];
		double ddv = (al - be * c) * dV[q] + be * u * ds[q] - be * v * dc[q]
			     + (be * s + 0.5 * w) * dU[q];
		if (cubic) {
			double dn2 = 2 * u * dU[q] + 2 * v * dV[q];
			ddu -= dn2 * u + n2 * dU[q];
			ddv -= dn2 * v + n2 * dV[q];
		}
		J[0 * 3 + q] = c * ddu + du * dc[q] - (q == 1 ? w : 0);
		J[1 * 3 + q] = s * ddu + du * ds[q] + (q == 0 ? w : 0);
		J[2 * 3 + q] = ddv;
	}
	if (dfdt)
		memset(dfdt, 0, 3 * sizeof(double));
	return SS_SUCCESS;
}

/* 2. the fold of cycles */
static int
fc_rhs(double t, const double y[], double f[], void *vp)
{
	(void)t;
	double p = ((pp *)vp)->p, s = y[0] * y[0] + y[1] * y[1], g = p + 2 * s - s * s;
	f[0] = y[0] * g - y[1];
	f[1] = y[1] * g + y[0];
	f[2] = -y[2];
	return SS_SUCCESS;
}

static int
fc_jac(double t, const double y[], double *J, double dfdt[], void *vp)
{
	(void)t;
	double p = ((pp *)vp)->p, s = y[0] * y[0] + y[1] * y[1], g = p + 2 * s - s * s;
	double gs = 2 - 2 * s, x = y[0], yy = y[1];
	const double j[9] = { g + 2 * x * x * gs, 2 * x * yy * gs - 1, 0,
			      2 * x * yy * gs + 1, g + 2 * yy * yy * gs, 0,
			      0, 0, -1 };
	memcpy(J, j, sizeof j);
	if (dfdt)
		memset(dfdt, 0, 3 * sizeof(double));
	return SS_SUCCESS;
}

/* The analytic Jacobians against central differences (h = 1e-6: error
 * h^2 |f'''| ~ 1e-12 plus eps |f| / h ~ 1e-10). */
static void
check_jacobian(const char *name, ss_system *sys, const double *y)
{
	double J[9], fp[3], fm[3], yy[3];
	sys->jac(0, y, J, NULL, sys->params);
	for (int q = 0; q < 3; q++) {
		memcpy(yy, y, sizeof yy);
		yy[q] += 1e-6;
		sys->rhs(0, yy, fp, sys->params);
		yy[q] -= 2e-6;
		sys->rhs(0, yy, fm, sys->params);
		for (int i = 0; i < 3; i++)
			CHECK(fabs(J[i * 3 + q] - (fp[i] - fm[i]) / 2e-6) < 1e-8,
			      "%s: J[%d][%d] = %g, differences %g", name, i, q, J[i * 3 + q],
			      (fp[i] - fm[i]) / 2e-6);
	}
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

static void
test_period_doubling(void)
{
	pp q = { 0.0, 0 };
	ss_system sys = { .rhs = mb_rhs, .jac = mb_jac, .dim = 3, .params = &q };
	const double yj[3] = { 1.1, 0.3, -0.05 };
	check_jacobian("moebius", &sys, yj);
	rig g;
	if (!rig_make(&g, &sys))
		return;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = 1;
	sp.t_search = 200;
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = set_p;
	cfg.p0 = 0.0;
	cfg.p_min = -0.1;
	cfg.p_max = 0.6;
	cfg.direction = 1;
	cfg.ds = 0.02;
	cfg.ds_max = 0.05;
	double x0[3] = { 1.02, 0, 0.01 };
	ss_cont_branch *b = NULL;
	char msg[1024];
	int st = ss_continue_orbits(g.base, g.ext, g.tg, &sp, &cfg, x0, 1, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "moebius: %s", msg);
	if (b) {
		CHECK(q.p == 0.0, "p not restored: %g", q.p);
		CHECK(b->end == SS_CONT_END_BOUND, "moebius ended by %s (%s)", ss_cont_end_name(b->end),
		      msg);
		CHECK(b->m == 2 && b->crossings == 1, "m = %zu, k = %ld", b->m, b->crossings);
		for (size_t i = 0; i < b->count; i++) {
			double p = b->p[i], w = 1 + 0.25 * p, T = 2 * M_PI / w;
			const double *x = b->x + 3 * i;
			CHECK(fabs(x[0] - (1 + 0.5 * p)) <= cfg.newton_tol + MU_ERR && x[1] == 0
			      && fabs(x[2]) <= cfg.newton_tol + MU_ERR,
			      "point %zu (p = %g): (%g, %g, %g), want (%g, 0, 0)", i, p, x[0], x[1],
			      x[2], 1 + 0.5 * p);
			CHECK_CLOSE("moebius period", b->period[i], T, 1e3 * RTOL * T);
			double m1 = -exp((p - P_PD) * T), m2 = -exp(-T);
			/* sorted by modulus: m1 first (|m1| >= e^-0.4 T > |m2|) */
			CHECK_CLOSE("moebius multiplier 1", b->ev_re[2 * i], m1, 10 * MU_ERR);
			CHECK_CLOSE("moebius multiplier 2", b->ev_re[2 * i + 1], m2, 10 * MU_ERR);
			CHECK(b->ev_im[2 * i] == 0 && b->ev_im[2 * i + 1] == 0, "complex multipliers");
			if (fabs(p - P_PD) > 1e-6)
				CHECK(b->n_unstable[i] == (p > P_PD), "point %zu (p = %g): %d unstable", i,
				      p, b->n_unstable[i]);
		}
		CHECK(b->n_points == 1, "%zu special points, want 1", b->n_points);
		if (b->n_points >= 1) {
			const ss_cont_point *pt = &b->points[0];
			CHECK(pt->type == SS_CONT_PERIOD_DOUBLING, "a %s, want a period doubling",
			      ss_cont_point_name(pt->type));
			CHECK_CLOSE("period doubling p", pt->p, P_PD,
				    cfg.locate_tol + cfg.newton_tol + MU_ERR / 5);
			CHECK_CLOSE("multiplier there", pt->ev_re, -1.0, 1e-6);
			printf("moebius: %zu points, period doubling at p = %.12f (want 0.3), "
			       "mu = %.9f, %ld steps\n", b->count, pt->p, pt->ev_re, b->stats.steps);
		}
	}
	ss_cont_branch_free(b);
	rig_free(&g);
}

static void
test_switch_pd(void)
{
	pp q = { 0.0, 1 };
	ss_system sys = { .rhs = mb_rhs, .jac = mb_jac, .dim = 3, .params = &q };
	const double yj[3] = { 1.1, 0.3, -0.05 };
	check_jacobian("moebius, saturated", &sys, yj);
	rig g;
	if (!rig_make(&g, &sys))
		return;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = 1;
	sp.t_search = 200;
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = set_p;
	cfg.p0 = 0.0;
	cfg.p_min = -0.1;
	cfg.p_max = 0.6;
	cfg.direction = 1;
	cfg.ds = 0.02;
	cfg.ds_max = 0.05;
	double x0[3] = { 1.02, 0, 0.01 };
	ss_cont_branch *b = NULL, *b2 = NULL;
	char msg[1024];
	int st = ss_continue_orbits(g.base, g.ext, g.tg, &sp, &cfg, x0, 1, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "moebius, saturated: %s", msg);
	if (b)
		CHECK(b->n_points == 1 && b->points[0].type == SS_CONT_PERIOD_DOUBLING,
		      "saturated: %zu special points, the first a %s", b->n_points,
		      b->n_points ? ss_cont_point_name(b->points[0].type) : "-");
	if (!b || b->n_points != 1) {
		ss_cont_branch_free(b);
		rig_free(&g);
		return;
	}
	/* not a period doubling: refused */
	st = ss_continue_orbits_pd(g.base, g.ext, &sp, &cfg, b, 1, &b2, msg, sizeof msg);
	CHECK(st == SS_EINVAL && !b2 && strstr(msg, "period doubling"), "point 1: %d '%s'", st,
	      msg);
	st = ss_continue_orbits_pd(g.base, g.ext, &sp, &cfg, b, 0, &b2, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b2, "doubled branch: %s", msg);
	CHECK(q.p == 0.0, "p not restored: %g", q.p);
	if (b2) {
		CHECK(b2->end == SS_CONT_END_BOUND && b2->p[b2->count - 1] == cfg.p_max,
		      "doubled branch ended by %s at p = %g (%s)", ss_cont_end_name(b2->end),
		      b2->p[b2->count - 1], msg);
		CHECK(b2->crossings == 2 && b2->count >= 5, "doubled: k = %ld, %zu points",
		      b2->crossings, b2->count);
		double worst = 0;
		for (size_t i = 0; i < b2->count; i++) {
			double p = b2->p[i], w = 1 + 0.25 * p, T = 2 * M_PI / w, l1 = p - P_PD;
			const double *x = b2->x + 3 * i;
			double a = x[0] - (1 + 0.5 * p);
			CHECK(p > P_PD, "doubled point %zu at p = %.12g, not past the doubling", i, p);
			CHECK_CLOSE("doubled period", b2->period[i], 2 * T, 1e3 * RTOL * 2 * T);
			CHECK(x[1] == 0 && fabs(x[2]) <= 10 * (cfg.newton_tol + MU_ERR),
			      "doubled point %zu: (%g, %g, %g)", i, x[0], x[1], x[2]);
			/* the section's point is R0 +- sqrt(p - 0.3): the residual of
			 * a^2 = l1 within the map's error over DP^2 - 1's smallest
			 * eigenvalue, e^(-4 l1 T) - 1 ~ -4 l1 T, times 2 a */
			double tol = 2 * fabs(a) * 10 * (cfg.newton_tol + MU_ERR)
				     / (1 - exp(-4 * l1 * T));
			CHECK(fabs(a * a - l1) <= tol, "doubled point %zu (p = %.12g): a^2 = %.12g, "
			      "want %.12g (tol %.2g)", i, p, a * a, l1, tol);
			worst = fmax(worst, fabs(a * a - l1));
			/* multipliers of P^2 there: e^(-4 l1 T), e^(2 (l2 - l1) T) */
			double m1 = exp(-4 * l1 * T), m2 = exp(2 * (-1.0 - l1) * T);
			CHECK_CLOSE("doubled multiplier 1", b2->ev_re[2 * i], m1, 10 * MU_ERR);
			CHECK_CLOSE("doubled multiplier 2", b2->ev_re[2 * i + 1], m2, 10 * MU_ERR);
			CHECK(b2->n_unstable[i] == 0, "doubled point %zu unstable", i);
		}
		CHECK(b2->n_points == 0, "doubled branch: %zu special points", b2->n_points);
		printf("doubled branch: %zu points from p = %.9f to %.3f, k = %ld, period at the "
		       "end %.9f (2 x %.9f), max |a^2 - (p - 0.3)| = %.2e\n", b2->count, b2->p[0],
		       b2->p[b2->count - 1], b2->crossings, b2->period[b2->count - 1],
		       2 * M_PI / (1 + 0.25 * b2->p[b2->count - 1]), worst);
	}
	ss_cont_branch_free(b);
	ss_cont_branch_free(b2);
	rig_free(&g);
}

static void
test_fold_cycles(void)
{
	pp q = { -0.2, 0 };
	ss_system sys = { .rhs = fc_rhs, .jac = fc_jac, .dim = 3, .params = &q };
	const double yj[3] = { 1.1, 0.3, -0.05 };
	check_jacobian("fold", &sys, yj);
	rig g;
	if (!rig_make(&g, &sys))
		return;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = 1;
	sp.t_search = 200;
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = set_p;
	/* from p = -0.2 and back to it on the inner cycle (s = 0.106; at p = 0
	 * the inner cycle shrinks onto the equilibrium) */
	cfg.p0 = -0.2;
	cfg.p_min = -2.0;
	cfg.p_max = -0.2;
	cfg.direction = -1;
	cfg.ds = 0.02;
	cfg.ds_max = 0.05;
	double x0[3] = { 1.38, 0, 0.02 };
	ss_cont_branch *b = NULL;
	char msg[1024];
	int st = ss_continue_orbits(g.base, g.ext, g.tg, &sp, &cfg, x0, 1, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "fold: %s", msg);
	if (b) {
		CHECK(b->end == SS_CONT_END_BOUND, "fold ended by %s (%s)", ss_cont_end_name(b->end), msg);
		int inner = 0;
		for (size_t i = 0; i < b->count; i++) {
			double p = b->p[i], s = b->x[3 * i] * b->x[3 * i];
			CHECK(fabs(p + 2 * s - s * s) <= 4 * (cfg.newton_tol + MU_ERR),
			      "point %zu: p + 2s - s^2 = %g", i, p + 2 * s - s * s);
			CHECK_CLOSE("fold period", b->period[i], 2 * M_PI, 1e3 * RTOL * 2 * M_PI);
			/* the two multipliers e^(8 pi s (1 - s)) and e^(-2 pi), in
			 * either order (by modulus) */
			double want = exp(2 * M_PI * 4 * s * (1 - s)), w2 = exp(-2 * M_PI);
			const double *mr = b->ev_re + 2 * i;
			int direct = fabs(mr[0] - want) <= fabs(mr[1] - want);
			CHECK_CLOSE("fold multiplier", mr[direct ? 0 : 1], want, 10 * MU_ERR * fmax(1, want));
			CHECK_CLOSE("z multiplier", mr[direct ? 1 : 0], w2, 10 * MU_ERR);
			if (s < 1 - 1e-3)
				inner = 1;
			if (fabs(s - 1) > 1e-6)
				CHECK(b->n_unstable[i] == (s < 1), "point %zu (s = %g): %d unstable", i, s,
				      b->n_unstable[i]);
		}
		CHECK(inner, "the branch did not pass the fold onto the inner cycles");
		CHECK_CLOSE("last p on the bound", b->p[b->count - 1], -0.2, 0.0);
		CHECK(b->n_points == 1, "%zu special points, want 1", b->n_points);
		if (b->n_points >= 1) {
			const ss_cont_point *pt = &b->points[0];
			CHECK(pt->type == SS_CONT_FOLD, "a %s, want a fold", ss_cont_point_name(pt->type));
			CHECK_CLOSE("fold p", pt->p, -1.0, cfg.locate_tol + cfg.newton_tol + MU_ERR / 5);
			CHECK_CLOSE("fold multiplier", pt->ev_re, 1.0, 1e-6);
			printf("fold of cycles: %zu points, fold at p = %.12f (want -1), r = %.9f "
			       "(want 1)\n", b->count, pt->p, pt->x[0]);
		}
	}
	ss_cont_branch_free(b);
	rig_free(&g);
}

/* 2c. A fold beside a multiplier near -1 that does not cross.  The fold of
 *    cycles of part 2 (x, y; theta' = 1, T = 2 pi) with, instead of z, the
 *    Moebius transverse (u, v) of part 1 in the frame turning by theta / 2:
 *    (u, v)' = (al I + be S(theta)) (u, v) + (1/2) (-v, u), al = (l1 +
 *    l2) / 2, be = (l1 - l2) / 2, S as in part 1 with cos theta = x / r,
 *    sin theta = y / r, l1 = -FB_EPS / (2 pi), l2 = -1: multipliers
 *    -e^(2 pi l1) = -(1 - ~FB_EPS) (within FB_EPS of the unit circle at
 *    every p, never crossing) and -e^(-2 pi), beside the fold's
 *    e^(8 pi s (1 - s)).  With locate_tol 1e-5 the final bracket's ends lie
 *    ~|dmu/ds| 1e-5 ~ 1e-4 from the fold's crossing, far farther from the
 *    circle than the -1 multiplier's FB_EPS = 1e-8 (which is still 100x the
 *    linear (u, v) part's map error, ~rtol 1e-11 times the period): the
 *    point must still be a fold at p = -1 named by its +1 multiplier, not
 *    a period doubling named by the -1 one (the nearest to the circle).
 *    The fold within locate_tol + newton_tol + MU_ERR / 5 as in part 2. */
#define FB_EPS 1e-8
static void
fb_coef(double *al, double *be)
{
	double l1 = -FB_EPS / (2 * M_PI), l2 = -1.0;
	*al = 0.5 * (l1 + l2);
	*be = 0.5 * (l1 - l2);
}

static int
fb_rhs(double t, const double y[], double f[], void *vp)
{
	(void)t;
	double p = ((pp *)vp)->p, s = y[0] * y[0] + y[1] * y[1], g = p + 2 * s - s * s;
	double r = sqrt(s), c = y[0] / r, sn = y[1] / r, al, be;
	fb_coef(&al, &be);
	f[0] = y[0] * g - y[1];
	f[1] = y[1] * g + y[0];
	f[2] = al * y[2] + be * (c * y[2] + sn * y[3]) - 0.5 * y[3];
	f[3] = al * y[3] + be * (sn * y[2] - c * y[3]) + 0.5 * y[2];
	return SS_SUCCESS;
}

static int
fb_jac(double t, const double y[], double *J, double dfdt[], void *vp)
{
	(void)t;
	double p = ((pp *)vp)->p, x = y[0], yy = y[1], u = y[2], v = y[3];
	double s = x * x + yy * yy, g = p + 2 * s - s * s, gs = 2 - 2 * s;
	double r = sqrt(s), r3 = s * r, c = x / r, sn = yy / r, al, be;
	fb_coef(&al, &be);
	/* d cos / dx = y^2 / r^3, d cos / dy = -x y / r^3, d sin / dx = -x y /
	 * r^3, d sin / dy = x^2 / r^3 */
	double cx = yy * yy / r3, cy = -x * yy / r3, sx = -x * yy / r3, sy = x * x / r3;
	const double j[16] = {
		g + 2 * x * x * gs, 2 * x * yy * gs - 1, 0, 0,
		2 * x * yy * gs + 1, g + 2 * yy * yy * gs, 0, 0,
		be * (cx * u + sx * v), be * (cy * u + sy * v), al + be * c, be * sn - 0.5,
		be * (sx * u - cx * v), be * (sy * u - cy * v), be * sn + 0.5, al - be * c };
	memcpy(J, j, sizeof j);
	if (dfdt)
		memset(dfdt, 0, 4 * sizeof(double));
	return SS_SUCCESS;
}

static void
test_fold_beside_pd(void)
{
	pp q = { -0.2, 0 };
	ss_system sys = { .rhs = fb_rhs, .jac = fb_jac, .dim = 4, .params = &q };
	/* the Jacobian against central differences (h = 1e-6, as check_jacobian) */
	const double yj[4] = { 1.1, 0.3, -0.05, 0.07 };
	double J[16], fp[4], fm[4], yv[4];
	fb_jac(0, yj, J, NULL, &q);
	for (int c = 0; c < 4; c++) {
		memcpy(yv, yj, sizeof yv);
		yv[c] += 1e-6;
		fb_rhs(0, yv, fp, &q);
		yv[c] -= 2e-6;
		fb_rhs(0, yv, fm, &q);
		for (int i = 0; i < 4; i++)
			CHECK(fabs(J[i * 4 + c] - (fp[i] - fm[i]) / 2e-6) < 1e-8,
			      "fold beside -1: J[%d][%d] = %g, differences %g", i, c, J[i * 4 + c],
			      (fp[i] - fm[i]) / 2e-6);
	}
	rig g;
	if (!rig_make(&g, &sys))
		return;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = 1;
	sp.t_search = 200;
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = set_p;
	cfg.p0 = -0.2;
	cfg.p_min = -2.0;
	cfg.p_max = -0.2;
	cfg.direction = -1;
	cfg.ds = 0.02;
	cfg.ds_max = 0.05;
	cfg.locate_tol = 1e-5;
	double x0[4] = { 1.38, 0, 0, 0 };
	ss_cont_branch *b = NULL;
	char msg[1024];
	int st = ss_continue_orbits(g.base, g.ext, g.tg, &sp, &cfg, x0, 1, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "fold beside -1: %s", msg);
	if (b) {
		CHECK(b->end == SS_CONT_END_BOUND, "fold beside -1 ended by %s (%s)",
		      ss_cont_end_name(b->end), msg);
		/* the premise: the -1 multiplier within 2 FB_EPS of the circle at
		 * every point, inside it */
		for (size_t i = 0; i < b->count; i++) {
			double dmin = INFINITY;
			for (size_t k = 0; k < 3; k++) {
				double re = b->ev_re[3 * i + k], im = b->ev_im[3 * i + k];
				if (re < 0)
					dmin = fmin(dmin, 1.0 - hypot(re, im));
			}
			CHECK(dmin > 0 && dmin < 2 * FB_EPS, "point %zu: the -1 multiplier %g from "
			      "the circle", i, dmin);
		}
		CHECK(b->n_points == 1, "fold beside -1: %zu special points, want 1", b->n_points);
		if (b->n_points >= 1) {
			const ss_cont_point *pt = &b->points[0];
			CHECK(pt->type == SS_CONT_FOLD, "fold beside -1: a %s (eigenvalue %g%+gi), "
			      "want a fold", ss_cont_point_name(pt->type), pt->ev_re, pt->ev_im);
			CHECK_CLOSE("fold beside -1: p", pt->p, -1.0,
				    cfg.locate_tol + cfg.newton_tol + MU_ERR / 5);
			/* the bracket's end lies within ~|dmu/ds| locate_tol of mu = 1 */
			CHECK_CLOSE("fold beside -1: multiplier", pt->ev_re, 1.0, 1e3 * cfg.locate_tol);
			printf("fold beside a multiplier %.0e inside -1: a %s at p = %.9f, mu = %.9f\n",
			       FB_EPS, ss_cont_point_name(pt->type), pt->p, pt->ev_re);
		}
	}
	ss_cont_branch_free(b);
	rig_free(&g);
}

/* 2b. the Neimark-Sacker product system */
#define P_NS 0.3
#define NS_W 1.3
static void
ns_coef(double p, double *R0, double *w, double *d)
{
	*R0 = 1.0 + 0.5 * p;
	*w = 1.0 + 0.25 * p;
	*d = p - P_NS;
}

static int
ns_rhs(double t, const double y[], double f[], void *vp)
{
	(void)t;
	double R0, w, d;
	ns_coef(((pp *)vp)->p, &R0, &w, &d);
	double g = R0 * R0 - (y[0] * y[0] + y[1] * y[1]);
	f[0] = y[0] * g - w * y[1];
	f[1] = y[1] * g + w * y[0];
	f[2] = d * y[2] - NS_W * y[3];
	f[3] = NS_W * y[2] + d * y[3];
	return SS_SUCCESS;
}

static int
ns_jac(double t, const double y[], double *J, double dfdt[], void *vp)
{
	(void)t;
	double R0, w, d;
	ns_coef(((pp *)vp)->p, &R0, &w, &d);
	double x = y[0], yy = y[1], g = R0 * R0 - (x * x + yy * yy);
	const double j[16] = { g - 2 * x * x, -2 * x * yy - w, 0, 0,
			       -2 * x * yy + w, g - 2 * yy * yy, 0, 0,
			       0, 0, d, -NS_W,
			       0, 0, NS_W, d };
	memcpy(J, j, sizeof j);
	if (dfdt)
		memset(dfdt, 0, 4 * sizeof(double));
	return SS_SUCCESS;
}

static void
test_neimark_sacker(void)
{
	pp q = { 0.0, 0 };
	ss_system sys = { .rhs = ns_rhs, .jac = ns_jac, .dim = 4, .params = &q };
	/* the analytic Jacobian against central differences (as check_jacobian,
	 * in 4 dimensions) */
	{
		const double yj[4] = { 1.1, 0.3, -0.05, 0.2 };
		double J[16], fp[4], fm[4], yy[4];
		sys.jac(0, yj, J, NULL, sys.params);
		for (int c = 0; c < 4; c++) {
			memcpy(yy, yj, sizeof yy);
			yy[c] += 1e-6;
			sys.rhs(0, yy, fp, sys.params);
			yy[c] -= 2e-6;
			sys.rhs(0, yy, fm, sys.params);
			for (int i = 0; i < 4; i++)
				CHECK(fabs(J[i * 4 + c] - (fp[i] - fm[i]) / 2e-6) < 1e-8,
				      "ns: J[%d][%d] = %g, differences %g", i, c, J[i * 4 + c],
				      (fp[i] - fm[i]) / 2e-6);
		}
	}
	rig g;
	if (!rig_make(&g, &sys))
		return;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = 1;
	sp.t_search = 200;
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = set_p;
	cfg.p0 = 0.0;
	cfg.p_min = -0.1;
	cfg.p_max = 0.6;
	cfg.direction = 1;
	cfg.ds = 0.02;
	cfg.ds_max = 0.05;
	double x0[4] = { 1.02, 0, 0.01, -0.01 };
	ss_cont_branch *b = NULL;
	char msg[1024];
	int st = ss_continue_orbits(g.base, g.ext, g.tg, &sp, &cfg, x0, 1, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "ns: %s", msg);
	if (b) {
		CHECK(q.p == 0.0, "p not restored: %g", q.p);
		CHECK(b->end == SS_CONT_END_BOUND, "ns ended by %s (%s)", ss_cont_end_name(b->end), msg);
		CHECK(b->m == 3 && b->crossings == 1, "m = %zu, k = %ld", b->m, b->crossings);
		for (size_t i = 0; i < b->count; i++) {
			double p = b->p[i], R0, w, d;
			ns_coef(p, &R0, &w, &d);
			double T = 2 * M_PI / w;
			const double *x = b->x + 4 * i;
			CHECK(fabs(x[0] - R0) <= cfg.newton_tol + MU_ERR && x[1] == 0
			      && fabs(x[2]) <= cfg.newton_tol + MU_ERR
			      && fabs(x[3]) <= cfg.newton_tol + MU_ERR,
			      "point %zu (p = %g): (%g, %g, %g, %g), want (%g, 0, 0, 0)", i, p, x[0],
			      x[1], x[2], x[3], R0);
			CHECK_CLOSE("ns period", b->period[i], T, 1e3 * RTOL * T);
			/* by modulus: the pair first (e^(d T) >= e^(-0.4 T) > e^(-2 R0^2 T)),
			 * in either order of the imaginary parts' signs */
			double mr = exp(d * T) * cos(NS_W * T), mi = exp(d * T) * sin(NS_W * T);
			const double *re = b->ev_re + 3 * i, *im = b->ev_im + 3 * i;
			int up = im[0] > 0;
			CHECK(hypot(re[0] - mr, im[0] - (up ? 1 : -1) * fabs(mi)) <= 10 * MU_ERR
			      && hypot(re[1] - mr, im[1] + (up ? 1 : -1) * fabs(mi)) <= 10 * MU_ERR,
			      "point %zu (p = %g): pair %g%+gi, %g%+gi, want %g +- %gi", i, p, re[0],
			      im[0], re[1], im[1], mr, fabs(mi));
			CHECK_CLOSE("ns transverse multiplier", re[2], exp(-2 * R0 * R0 * T),
				    10 * MU_ERR);
			CHECK(im[2] == 0, "point %zu: the real multiplier has im %g", i, im[2]);
			if (fabs(p - P_NS) > 1e-6)
				CHECK(b->n_unstable[i] == 2 * (p > P_NS), "point %zu (p = %g): %d unstable",
				      i, p, b->n_unstable[i]);
		}
		CHECK(b->n_points == 1, "%zu special points, want 1", b->n_points);
		if (b->n_points >= 1) {
			const ss_cont_point *pt = &b->points[0];
			CHECK(pt->type == SS_CONT_NEIMARK_SACKER, "a %s, want a Neimark-Sacker point",
			      ss_cont_point_name(pt->type));
			CHECK_CLOSE("Neimark-Sacker p", pt->p, P_NS,
				    cfg.locate_tol + cfg.newton_tol + MU_ERR / 5);
			double w = 1 + 0.25 * P_NS, T = 2 * M_PI / w;
			CHECK_CLOSE("|mu| there", hypot(pt->ev_re, pt->ev_im), 1.0, 1e-6);
			CHECK_CLOSE("its angle", fabs(atan2(pt->ev_im, pt->ev_re)),
				    fabs(atan2(sin(NS_W * T), cos(NS_W * T))), 1e-6);
			CHECK(pt->changes == 2, "%d changes, want 2 (a pair)", pt->changes);
			printf("neimark-sacker: %zu points, NS at p = %.12f (want 0.3), mu = %.9f%+.9fi, "
			       "|mu| = %.12f\n", b->count, pt->p, pt->ev_re, pt->ev_im,
			       hypot(pt->ev_re, pt->ev_im));
		}
	}
	ss_cont_branch_free(b);
	rig_free(&g);
}

typedef struct {
	double *y;
	long n;
} sect_buf;

static int
sect_sink(long k, double t, const double y[], void *data)
{
	(void)t;
	sect_buf *b = data;
	memcpy(b->y + k * SS_MODEL_DIM, y, SS_MODEL_DIM * sizeof(double));
	b->n = k + 1;
	return 0;
}

/* The largest distance of the kept section crossings at v0 from x (max-norm). */
static double
section_distance(ss_params *p, double v0, const double *start, const double *x, long skip,
		 long keep)
{
	ss_params_set(p, "v0", v0);
	ss_system sys = ss_model_system(p);
	ss_stepper_config sc;
	ss_stepper_config_default(&sc);
	sc.rtol = 1e-9;
	sc.atol = 1e-11;
	char msg[512];
	ss_stepper *s = ss_stepper_alloc(ss_stepper_rkck, &sys, &sc, msg, sizeof msg);
	size_t v1 = SS_V1;
	ss_section_spec spec = { .g = ss_event_component, .direction = SS_EVENT_RISING,
				 .g_data = &v1, .skip = skip, .keep = keep, .t_max = 1e6 };
	sect_buf b = { malloc((size_t)keep * SS_MODEL_DIM * sizeof(double)), 0 };
	double d = NAN;
	ss_section_result res;
	int st = s && b.y ? ss_section_run(s, 0.0, start, &spec, sect_sink, &b, &res, NULL) : SS_ENOMEM;
	CHECK(st == SS_SUCCESS && b.n == keep, "section at V0 = %g: %d, %ld crossings", v0, st, b.n);
	if (st == SS_SUCCESS)
		d = 0;
	for (long k = 0; k < b.n; k++)
		d = fmax(d, max_abs_diff(b.y + k * SS_MODEL_DIM, x, SS_MODEL_DIM));
	free(b.y);
	ss_stepper_free(s);
	return d;
}

static void
test_model(void)
{
	ss_params p;
	ss_params_default(&p);
	ss_params_set(&p, "v0", 0.02);
	ss_system sys = ss_model_system(&p);
	ss_stepper_config sc, oc;
	ss_stepper_config_default(&sc);
	sc.rtol = 1e-9;
	sc.atol = 1e-11;
	oc = sc;
	oc.rtol = RTOL;
	oc.atol = 1e-13;
	char msg[2048] = "";
	ss_tangent *tg = ss_tangent_create(&sys, SS_MODEL_DIM, ss_model_tangent, msg, sizeof msg);
	ss_stepper *srch = ss_stepper_alloc(ss_stepper_rkck, &sys, &sc, msg, sizeof msg);
	ss_stepper *base = ss_stepper_alloc(ss_stepper_rk8pd, &sys, &oc, msg, sizeof msg);
	ss_stepper *ext = tg ? ss_stepper_alloc(ss_stepper_rk8pd, ss_tangent_system(tg), &oc, msg,
						sizeof msg) : NULL;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = SS_V1;
	sp.t_search = 1e5;
	double y0[SS_MODEL_DIM] = { 0 };
	ss_orbit_result *r = NULL;
	int st = srch && base && ext ? ss_orbit_find(srch, base, ext, tg, &sp, 0, y0, &r, msg,
						     sizeof msg) : SS_ENOMEM;
	CHECK(st == SS_SUCCESS && r && r->kind == SS_ORBIT_PERIODIC && r->crossings == 1,
	      "the attractor at V0 = 0.02: %d %s", st, msg);
	ss_cont_branch *b = NULL;
	if (st == SS_SUCCESS && r && r->kind == SS_ORBIT_PERIODIC) {
		ss_cont_config cfg = SS_CONT_CONFIG_INIT;
		cfg.set_param = ss_cont_model_param;
		cfg.set_data = (void *)"v0";
		cfg.p0 = 0.02;
		cfg.p_min = 0.015;
		cfg.p_max = 0.02;
		cfg.direction = -1;
		cfg.ds = 1e-4;
		cfg.ds_max = 1e-3;
		cfg.newton_tol = 1e-8;   /* the maps' noise ~1e3 rtol = 1e-8 */
		st = ss_continue_orbits(base, ext, tg, &sp, &cfg, r->x, r->crossings, &b, msg,
					sizeof msg);
		CHECK(st == SS_SUCCESS && b && b->end == SS_CONT_END_BOUND, "model orbits: %d %s", st,
		      msg);
	}
	if (b) {
		CHECK(b->n_points == 1, "%zu special points between 0.02 and 0.015, want 1 (NS)",
		      b->n_points);
		const size_t m = b->m, n = SS_MODEL_DIM;
		if (b->n_points >= 1) {
			const ss_cont_point *ns = &b->points[0];
			CHECK(ns->type == SS_CONT_NEIMARK_SACKER, "a %s", ss_cont_point_name(ns->type));
			CHECK(fabs(hypot(ns->ev_re, ns->ev_im) - 1) < 1e-6, "|mu| = %.9f there",
			      hypot(ns->ev_re, ns->ev_im));
			printf("model: %zu points from V0 = 0.02 to 0.015, Neimark-Sacker at V0 = %.9f "
			       "(mu = %.6f %+.6fi, period %.6f)\n", b->count, ns->p, ns->ev_re, ns->ev_im,
			       ns->period);
			size_t last = ns->after;   /* the last stable point */
			CHECK(last >= 1 && b->n_unstable[last] == 0 && b->n_unstable[last + 1] == 2,
			      "stability around the NS point");
			/* the stable point nearest the NS point whose transient is
			 * short enough to run out: |mu_1| <= 0.998 (~5000 returns) */
			while (last > 0 && hypot(b->ev_re[last * m], b->ev_im[last * m]) > 0.998)
				last--;
			size_t idx[2] = { 0, last };
			const double zero[SS_MODEL_DIM] = { 0 };
			for (int j = 0; j < 2 && last >= 1; j++) {
				size_t i = idx[j];
				size_t nb = i == 0 ? 1 : i - 1;
				double mu1 = hypot(b->ev_re[i * m], b->ev_im[i * m]);
				long skip = (long)ceil(log(1e-6 / 0.1) / log(mu1));   /* 0.1 mu1^skip = 1e-6 */
				double tol = 10 * 0.1 * pow(mu1, (double)skip) + 1e-6;
				/* V0 = 0.02: from the paper's y = 0 (the Fig. 5 sweep's
				 * start); near the NS point from the neighbouring branch
				 * point (y = 0 goes to another attractor there) */
				const double *start = j == 0 ? zero : b->x + nb * n;
				double d = section_distance(&p, b->p[i], start, b->x + i * n, skip, 20);
				CHECK(d <= tol, "V0 = %.6f: section %.3g from the branch's point > %.3g", b->p[i],
				      d, tol);
				double dn = max_abs_diff(b->x + nb * n, b->x + i * n, n);
				CHECK(dn > tol, "not vacuous: the neighbour's point %.3g away, within %.3g",
				      dn, tol);
				printf("  V0 = %.6f, |mu1| = %.6f: from %s, %ld returns skipped, section %.2e "
				       "from the branch (tol %.2e; neighbour %.2e)\n", b->p[i], mu1,
				       j == 0 ? "y = 0" : "the neighbour", skip, d, tol, dn);
			}
			/* unstable side: the end of the branch, V0 = 0.015, from its
			 * neighbour: the crossings leave the orbit */
			size_t e = b->count - 1;
			double d0 = max_abs_diff(b->x + (e - 1) * n, b->x + e * n, n);
			double d = section_distance(&p, b->p[e], b->x + (e - 1) * n, b->x + e * n, 2000, 20);
			CHECK(d > d0, "V0 = %g (unstable orbit): the section came closer (%.3g < %.3g)",
			      b->p[e], d, d0);
			printf("  V0 = %.6f (unstable): from %.2e away, section %.2e from the branch\n",
			       b->p[e], d0, d);
			/* where y = 0 goes at the stable point near NS (information:
			 * a coexisting attractor when far) */
			double dz = section_distance(&p, b->p[last], zero, b->x + last * n, 2000, 20);
			printf("  V0 = %.6f: from y = 0 the section is %.2e from the stable orbit\n",
			       b->p[last], dz);
		}
	}
	ss_cont_branch_free(b);
	ss_orbit_result_free(r);
	ss_stepper_free(srch);
	ss_stepper_free(base);
	ss_stepper_free(ext);
	ss_tangent_free(tg);
}

int
main(void)
{
	test_period_doubling();
	test_switch_pd();
	test_fold_cycles();
	test_fold_beside_pd();
	test_neimark_sacker();
	test_model();
	return check_done("test_cont_orbits");
}
