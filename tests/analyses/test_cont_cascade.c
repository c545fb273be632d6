/* test_cont_cascade.c -- the period-doubling cascade
 * (ss_continue_orbits_cascade) on a flow whose return map is the Henon
 * map, whose first two doublings are explicit.
 *
 * The flow (a suspension).  State (X, Y, x, z): the circle R = 1 of (X,
 * Y), theta' = 1, R' = g (1 - R) (g = 0.5), carries the plane (x, z).  A
 * bump phi1 = C max(sin theta, 0)^10 drives the shear (x, z)' = phi1 (0,
 * 1 - a x^2) in the first half turn, phi2 = C max(-sin theta, 0)^10 the
 * linear field (x, z)' = phi2 A (x, z) in the second, C = 256 / (63 pi)
 * (the integral of sin^10 over a half turn is 63 pi / 256), so each half
 * integrates its field for unit time exactly: the shear adds 1 - a x^2 to
 * z (x is constant in it), the linear part maps by exp(A) = L = [[0, 1],
 * [b, 0]], A = log(sqrt(beta)) I + (pi/2) K, K = [[0, 1/sqrt(beta)],
 * [-sqrt(beta), 0]] (K^2 = -I, so exp(A) = sqrt(beta) K = L; beta = -b > 0:
 * det L > 0, the map is isotopic to the identity).  On the section Y = 0
 * rising (theta = 0, X = R) the return map is (R, x, z) -> (1 + (R - 1)
 * e^(-2 pi g), 1 - a x^2 + z, b x): the Henon map times a contraction, the
 * period 2 pi a turn exactly.  b = -0.3, the parameter a.
 * Known answers.  Fixed points x = (-(1-b) + sqrt((1-b)^2 + 4a)) / (2a),
 * z = b x, multipliers l^2 + 2 a x l - b = 0 and e^(-2 pi g): l = -1 at
 * a1 = 3 (1-b)^2 / 4 = 1.2675.  The 2-cycle: x1 + x2 = S = (1-b)/a, x1 x2 =
 * P = ((1-b)^2 - a)/a^2, z1 = b x2, z2 = b x1, its map's Jacobian J(x2)
 * J(x1) with trace 4 a^2 P + 2 b and determinant b^2: the multiplier -1
 * at a2 = (1-b)^2 + (1+b)^2 / 4 = 1.8125; its branch starts at a1 (where
 * x1 = x2) and is stable between a1 and a2.  The 4-cycle doubles at a3,
 * found here on the Henon map itself (Newton on H^4 - I, the multiplier
 * of DH^4 through -1 by bisection to 1e-13; no flow involved).
 * From a = 0.5 to 1.93, depth 2: three branches (k = 1, 2, 4), the second
 * from the first's doubling, the third from the second's; the 4-cycle's
 * own doubling at a3 listed as a skipped switch (the depth bound); the
 * second branch's points the explicit 2-cycle (period 4 pi, both Henon
 * multipliers and e^(-4 pi g)).  Depth 1: two branches, the second's
 * doubling skipped.  max_crossings 2: the 2-cycle's doubling skipped
 * (4 > 2); max_branches 1: the same; max_period 3 pi: the start branch's
 * doubling (2T = 4 pi) skipped.  Bad bounds refused with the field named.
 * Tolerances.  The maps and monodromy by rk8pd at rtol 1e-11: M good to
 * ~1e3 rtol = 1e-8 a turn (test_cont_orbits.c), grown by the map's
 * expansion over k turns (|DH| <= 2 a |x| + 1 < 4 on these orbits, the
 * error of the product over k = 4 turns ~ 4 x 1e-8 relative): MU_ERR =
 * 1e-7 on a multiplier.  A located a: the bracket (locate_tol, |da/ds| <=
 * 1) plus the corrector's step (newton_tol) plus MU_ERR over |dmu/da| at
 * the crossing (1.10 at a1: dl/da = -2 l d(ax)/da / (2 l + 2 a x), ax =
 * (1-b)/2, d(ax)/da = 1/(2 ax + 1 - b); 4.40 at a2: dmu/da = mu dtr/da /
 * (2 mu - tr), dtr/da = -4; a3: larger than 4 by the bisection's own
 * slope, checked by the test): |a - a*| <= locate_tol + newton_tol +
 * MU_ERR / |dmu/da|.  On the second branch: the section's point within
 * 10 (newton_tol + MU_ERR) / (1 - |mu_1|) of the explicit cycle (the
 * residual over the smallest singular value of DP^2 - I) where |mu_1|
 * <= 0.9 (near a1 and a2 the cycle is ill-conditioned), its multipliers
 * within 10 MU_ERR.
 * Defects caught: a switch only at the first doubling (the third branch
 * missing), a doubled branch's doubling not followed (depth ignored),
 * parents wrong (the third branch's parent is the second), a bound not
 * applied, the cascade's switch started from the wrong point (a2 wrong).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../common/check.h"

#define RTOL 1e-11
#define MU_ERR 1e-7
#define HB (-0.3)          /* Henon's b */
#define GR 0.5             /* the radial contraction */
#define BUMP (256.0 / (63.0 * M_PI))

typedef struct {
	double a;
} hp;

static int
set_a(void *params, double value, void *data)
{
	(void)data;
	((hp *)params)->a = value;
	return SS_SUCCESS;
}

static void
lin_A(double A[4])
{
	double be = -HB, sb = sqrt(be), l = 0.5 * log(be), h = 0.5 * M_PI;
	A[0] = l;
	A[1] = h / sb;
	A[2] = -h * sb;
	A[3] = l;
}

/* the bumps and their derivatives in s = sin theta */
static void
bumps(double s, double *p1, double *d1, double *p2, double *d2)
{
	*p1 = *d1 = *p2 = *d2 = 0;
	if (s > 0) {
		*p1 = BUMP * pow(s, 10);
		*d1 = 10 * BUMP * pow(s, 9);
	} else if (s < 0) {
		*p2 = BUMP * pow(-s, 10);
		*d2 = -10 * BUMP * pow(-s, 9);
	}
}

static int
hs_rhs(double t, const double y[], double f[], void *vp)
{
	(void)t;
	double a = ((hp *)vp)->a, A[4];
	lin_A(A);
	double R = hypot(y[0], y[1]), s = y[1] / R, p1, d1, p2, d2;
	bumps(s, &p1, &d1, &p2, &d2);
	f[0] = -y[1] + GR * (y[0] / R - y[0]);
	f[1] = y[0] + GR * (y[1] / R - y[1]);
	f[2] = p2 * (A[0] * y[2] + A[1] * y[3]);
	f[3] = p1 * (1 - a * y[2] * y[2]) + p2 * (A[2] * y[2] + A[3] * y[3]);
	return SS_SUCCESS;
}

static int
hs_jac(double t, const double y[], double *J, double dfdt[], void *vp)
{
	(void)t;
	double a = ((hp *)vp)->a, A[4];
	lin_A(A);
	double X = y[0], Y = y[1], x = y[2], z = y[3];
	double R = hypot(X, Y), R3 = R * R * R, s = Y / R, p1, d1, p2, d2;
	bumps(s, &p1, &d1, &p2, &d2);
	double sX = -X * Y / R3, sY = X * X / R3;
	double lx = A[0] * x + A[1] * z, lz = A[2] * x + A[3] * z, sh = 1 - a * x * x;
	const double j[16] = {
		GR * (Y * Y / R3 - 1), -1 - GR * X * Y / R3, 0, 0,
		1 - GR * X * Y / R3, GR * (X * X / R3 - 1), 0, 0,
		d2 * sX * lx, d2 * sY * lx, p2 * A[0], p2 * A[1],
		d1 * sX * sh + d2 * sX * lz, d1 * sY * sh + d2 * sY * lz, -2 * a * x * p1 + p2 * A[2],
		p2 * A[3] };
	memcpy(J, j, sizeof j);
	if (dfdt)
		memset(dfdt, 0, 4 * sizeof(double));
	return SS_SUCCESS;
}

/* the analytic Jacobian against central differences (h = 1e-6: error
 * h^2 |f'''| ~ 1e-11 plus eps |f| / h ~ 1e-10) */
static void
check_jacobian(ss_system *sys, const double *y)
{
	double J[16], fp[4], fm[4], yy[4];
	sys->jac(0, y, J, NULL, sys->params);
	for (int q = 0; q < 4; q++) {
		memcpy(yy, y, sizeof yy);
		yy[q] += 1e-6;
		sys->rhs(0, yy, fp, sys->params);
		yy[q] -= 2e-6;
		sys->rhs(0, yy, fm, sys->params);
		for (int i = 0; i < 4; i++)
			CHECK(fabs(J[i * 4 + q] - (fp[i] - fm[i]) / 2e-6) < 1e-8,
			      "henon flow: J[%d][%d] = %g, differences %g", i, q, J[i * 4 + q],
			      (fp[i] - fm[i]) / 2e-6);
	}
}

/* ---- the Henon map itself: a3, the 4-cycle's doubling ---------------- */

static void
henon_n(double a, int n, const double v[2], double w[2], double D[4])
{
	double x = v[0], z = v[1], M[4] = { 1, 0, 0, 1 };
	for (int i = 0; i < n; i++) {
		/* DH = [[-2 a x, 1], [b, 0]] */
		double m0 = -2 * a * x * M[0] + M[2], m1 = -2 * a * x * M[1] + M[3];
		double m2 = HB * M[0], m3 = HB * M[1];
		M[0] = m0;
		M[1] = m1;
		M[2] = m2;
		M[3] = m3;
		double xn = 1 - a * x * x + z;
		z = HB * x;
		x = xn;
	}
	w[0] = x;
	w[1] = z;
	memcpy(D, M, sizeof M);
}

/* Newton on H^4 - I from v (updated); the smaller real eigenvalue of
 * DH^4 (the one that goes to -1), or the pair's real part */
static double
cycle4(double a, double v[2])
{
	double w[2], D[4];
	for (int it = 0; it < 50; it++) {
		henon_n(a, 4, v, w, D);
		double r0 = w[0] - v[0], r1 = w[1] - v[1];
		double a00 = D[0] - 1, a01 = D[1], a10 = D[2], a11 = D[3] - 1;
		double det = a00 * a11 - a01 * a10;
		double d0 = (a11 * r0 - a01 * r1) / det, d1 = (-a10 * r0 + a00 * r1) / det;
		v[0] -= d0;
		v[1] -= d1;
		if (fabs(d0) + fabs(d1) < 1e-15)
			break;
	}
	henon_n(a, 4, v, w, D);
	double tr = D[0] + D[3], det = D[0] * D[3] - D[1] * D[2], disc = tr * tr - 4 * det;
	return disc >= 0 ? 0.5 * (tr - sqrt(disc)) : 0.5 * tr;
}

/* a3 by bisection of mu4 + 1 between lo and hi (a sign change checked:
 * else NAN), the 4-cycle from v4 (the section's x, z at lo) */
static double
henon_a3(double lo, double hi, double v4[2])
{
	double v[2] = { v4[0], v4[1] }, vh[2] = { v4[0], v4[1] };
	double mlo = cycle4(lo, v);
	if ((mlo + 1) * (cycle4(hi, vh) + 1) > 0)
		return NAN;
	double vl[2] = { v[0], v[1] };
	for (int i = 0; i < 100 && hi - lo > 1e-13; i++) {
		double mid = 0.5 * (lo + hi), vm[2] = { vl[0], vl[1] };
		double mm = cycle4(mid, vm);
		if ((mm + 1) * (mlo + 1) > 0) {
			lo = mid;
			mlo = mm;
			vl[0] = vm[0];
			vl[1] = vm[1];
		} else {
			hi = mid;
		}
	}
	return 0.5 * (lo + hi);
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

/* the first period doubling of branch b, or NULL */
static const ss_cont_point *
first_pd(const ss_cont_branch *b)
{
	for (size_t i = 0; i < b->n_points; i++)
		if (b->points[i].type == SS_CONT_PERIOD_DOUBLING)
			return &b->points[i];
	return NULL;
}

static void
check_two_cycle(const ss_cont_branch *b, double ntol)
{
	const double a1 = 0.75 * (1 - HB) * (1 - HB);
	size_t checked = 0;
	for (size_t i = 0; i < b->count; i++) {
		double a = b->p[i], S = (1 - HB) / a, P = ((1 - HB) * (1 - HB) - a) / (a * a);
		const double *y = b->x + 4 * i;
		CHECK(a > a1 - 1e-6, "2-cycle point %zu at a = %.12g, before a1", i, a);
		CHECK_CLOSE("2-cycle period", b->period[i], 4 * M_PI, 1e3 * RTOL * 4 * M_PI);
		double tr = 4 * a * a * P + 2 * HB, det = HB * HB, disc = tr * tr - 4 * det;
		if (!(disc > 0))
			continue;
		double mu[2] = { 0.5 * (tr - sqrt(disc)), 0.5 * (tr + sqrt(disc)) };
		double m1 = fmax(fabs(mu[0]), fabs(mu[1]));
		if (m1 > 0.9 || S * S - 4 * P <= 0)
			continue;
		double x1 = 0.5 * (S + sqrt(S * S - 4 * P)), x2 = S - x1;
		/* either of the cycle's two points */
		double e1 = fmax(fabs(y[2] - x1), fabs(y[3] - HB * x2));
		double e2 = fmax(fabs(y[2] - x2), fabs(y[3] - HB * x1));
		double tol = 10 * (ntol + MU_ERR) / (1 - m1);
		CHECK(fmin(e1, e2) <= tol, "2-cycle point %zu (a = %.12g): off the explicit cycle "
		      "by %.3g (tol %.2g)", i, a, fmin(e1, e2), tol);
		CHECK(fabs(y[0] - 1) <= tol && y[1] == 0, "2-cycle point %zu: R = %.12g, Y = %g", i,
		      y[0], y[1]);
		/* the multipliers by modulus: the Henon pair, then e^(-4 pi g) */
		double h0 = fabs(mu[0]) > fabs(mu[1]) ? mu[0] : mu[1];
		double h1 = fabs(mu[0]) > fabs(mu[1]) ? mu[1] : mu[0];
		double mr = exp(-4 * M_PI * GR), want[3];
		/* sort |.| decreasing */
		double v3[3] = { h0, h1, mr };
		for (int p = 0; p < 3; p++)
			for (int q = p + 1; q < 3; q++)
				if (fabs(v3[q]) > fabs(v3[p])) {
					double t = v3[p];
					v3[p] = v3[q];
					v3[q] = t;
				}
		memcpy(want, v3, sizeof want);
		for (int q = 0; q < 3; q++)
			CHECK_CLOSE("2-cycle multiplier", b->ev_re[3 * i + q], want[q], 10 * MU_ERR);
		checked++;
	}
	CHECK(checked >= 3, "only %zu 2-cycle points checked", checked);
}

static void
test_cascade(void)
{
	hp q = { 0.5 };
	ss_system sys = { .rhs = hs_rhs, .jac = hs_jac, .dim = 4, .params = &q };
	const double yj[4] = { 0.9, 0.3, 0.4, -0.2 }, yk[4] = { 1.1, -0.4, -0.3, 0.25 };
	check_jacobian(&sys, yj);
	check_jacobian(&sys, yk);
	rig g;
	if (!rig_make(&g, &sys))
		return;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = 1;
	sp.t_search = 200;
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = set_a;
	cfg.p0 = 0.5;
	cfg.p_min = 0.4;
	cfg.p_max = 1.93;
	cfg.direction = 1;
	cfg.ds = 0.01;
	cfg.ds_max = 0.02;
	const double b = HB, a0 = 0.5;
	double xs = (-(1 - b) + sqrt((1 - b) * (1 - b) + 4 * a0)) / (2 * a0);
	double x0[4] = { 1.0, 0.0, xs + 0.01, b * xs };
	ss_cont_branch *b0 = NULL;
	char msg[1024];
	int st = ss_continue_orbits(g.base, g.ext, g.tg, &sp, &cfg, x0, 1, &b0, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b0, "henon flow: %s", msg);
	if (!b0) {
		rig_free(&g);
		return;
	}
	CHECK(b0->end == SS_CONT_END_BOUND, "start branch ended by %s (%s)",
	      ss_cont_end_name(b0->end), msg);
	const double a1 = 0.75 * (1 - b) * (1 - b), a2 = (1 - b) * (1 - b) + 0.25 * (1 + b) * (1 + b);
	const double tol1 = cfg.locate_tol + cfg.newton_tol + MU_ERR / 1.10;
	const double tol2 = cfg.locate_tol + cfg.newton_tol + MU_ERR / 4.40;
	const ss_cont_point *pd0 = first_pd(b0);
	CHECK(pd0 != NULL, "no period doubling on the start branch (%zu special points)",
	      b0->n_points);
	if (pd0)
		CHECK(fabs(pd0->p - a1) <= tol1, "a1 = %.12f, want %.12f (tol %.2g)", pd0->p, a1,
		      tol1);

	/* bad bounds */
	ss_cont_cascade *cas = NULL;
	ss_cont_cascade_config cc = SS_CONT_CASCADE_INIT;
	cc.depth = 0;
	st = ss_continue_orbits_cascade(g.base, g.ext, &sp, &cfg, &cc, b0, &cas, msg, sizeof msg);
	CHECK(st == SS_EINVAL && !cas && strstr(msg, "depth"), "depth 0: %d '%s'", st, msg);
	cc = (ss_cont_cascade_config)SS_CONT_CASCADE_INIT;
	cc.max_crossings = 1;
	st = ss_continue_orbits_cascade(g.base, g.ext, &sp, &cfg, &cc, b0, &cas, msg, sizeof msg);
	CHECK(st == SS_EINVAL && !cas && strstr(msg, "max_crossings"), "max_crossings 1: %d '%s'",
	      st, msg);

	/* max_crossings 2 at k = 1: the switch to k = 2 is allowed, its own to 4 not */
	cc = (ss_cont_cascade_config)SS_CONT_CASCADE_INIT;
	cc.depth = 3;
	cc.max_crossings = 2;
	st = ss_continue_orbits_cascade(g.base, g.ext, &sp, &cfg, &cc, b0, &cas, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && cas, "max_crossings 2: %s", msg);
	if (cas) {
		CHECK(cas->count == 2 && cas->n_switches == 2 && cas->switches[1].skipped
		      && strstr(cas->switches[1].msg, "max_crossings"),
		      "max_crossings 2: %zu branches, %zu switches", cas->count, cas->n_switches);
		ss_cont_cascade_free(cas);
		cas = NULL;
	}

	/* depth 2: k = 1, 2, 4 */
	cc = (ss_cont_cascade_config)SS_CONT_CASCADE_INIT;
	cc.depth = 2;
	st = ss_continue_orbits_cascade(g.base, g.ext, &sp, &cfg, &cc, b0, &cas, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && cas, "depth 2: %s", msg);
	CHECK(q.a == cfg.p0, "a not restored: %g", q.a);
	if (cas) {
		CHECK(cas->count == 3, "depth 2: %zu branches, want 3", cas->count);
		CHECK(cas->branch[0] == b0 && cas->parent[0] == -1, "branch 0 is not the start");
		for (size_t i = 0; i < cas->n_switches; i++) {
			const ss_cont_switch *w = &cas->switches[i];
			printf("switch %zu: branch %zu point %zu (a = %.12f) -> %ld%s%s\n", i, w->parent,
			       w->point, cas->branch[w->parent]->points[w->point].p, w->branch,
			       w->skipped ? ", skipped: " : " ", w->msg);
		}
		if (cas->count == 3) {
			const ss_cont_branch *b1 = cas->branch[1], *b2 = cas->branch[2];
			CHECK(cas->parent[1] == 0 && cas->parent[2] == 1 && cas->depth[2] == 2,
			      "parents %ld %ld, depth %d", cas->parent[1], cas->parent[2],
			      cas->depth[2]);
			CHECK(b1->crossings == 2 && b2->crossings == 4, "crossings %ld %ld",
			      b1->crossings, b2->crossings);
			CHECK(b0->points + cas->parent_point[1] == pd0, "branch 1 not from a1");
			check_two_cycle(b1, cfg.newton_tol);
			const ss_cont_point *pd1 = first_pd(b1), *pd2 = first_pd(b2);
			CHECK(pd1 && fabs(pd1->p - a2) <= tol2, "a2 = %.12f, want %.12f (tol %.2g)",
			      pd1 ? pd1->p : NAN, a2, tol2);
			CHECK(pd1 && b1->points + cas->parent_point[2] == pd1,
			      "branch 2 not from the doubling at a2");
			CHECK(fabs(b2->p[0] - a2) < 2 * cfg.ds && b2->p[0] > a2 - tol2,
			      "branch 2 starts at a = %.12g, not past a2", b2->p[0]);
			for (size_t i = 0; i < b2->count; i++)
				CHECK_CLOSE("4-cycle period", b2->period[i], 8 * M_PI,
					    1e3 * RTOL * 8 * M_PI);
			if (pd2) {
				/* the bracket [1.90, 1.93] (a scan of the map: mu4 ~
				 * -0.57 and -1.15 there), the cycle from the
				 * branch's point nearest 1.90 */
				size_t i0 = 0;
				for (size_t i = 0; i < b2->count; i++)
					if (fabs(b2->p[i] - 1.90) < fabs(b2->p[i0] - 1.90))
						i0 = i;
				double v4[2] = { b2->x[4 * i0 + 2], b2->x[4 * i0 + 3] };
				double a3 = henon_a3(1.90, 1.93, v4);
				/* |dmu4/da| at a3 from the map: the slope of its own
				 * bisection's multiplier, by differences */
				double va[2] = { v4[0], v4[1] }, vb[2] = { v4[0], v4[1] };
				double ma = cycle4(a3 - 1e-4, va), mb = cycle4(a3 + 1e-4, vb);
				double slope = fabs(mb - ma) / 2e-4;
				double tol3 = cfg.locate_tol + cfg.newton_tol + MU_ERR / slope;
				CHECK(fabs(pd2->p - a3) <= tol3, "a3 = %.12f, the Henon map's %.12f "
				      "(tol %.2g)", pd2->p, a3, tol3);
				printf("henon flow: a1 %.10f (error %.1e, tol %.1e), a2 %.10f (error "
				       "%.1e, tol %.1e), a3 %.10f (error %.1e, tol %.1e): delta ~ "
				       "(a2 - a1) / (a3 - a2) = %.3f\n", pd0->p, fabs(pd0->p - a1), tol1,
				       pd1->p, fabs(pd1->p - a2), tol2, pd2->p, fabs(pd2->p - a3), tol3,
				       (pd1->p - pd0->p) / (pd2->p - pd1->p));
			} else {
				CHECK(0, "no period doubling on the 4-cycle branch up to a = 1.93");
			}
			/* the 4-cycle's doubling listed, not followed */
			int skipped = 0;
			for (size_t i = 0; i < cas->n_switches; i++)
				if (cas->switches[i].parent == 2 && cas->switches[i].skipped
				    && strstr(cas->switches[i].msg, "depth"))
					skipped++;
			CHECK(skipped >= 1, "the 4-cycle's doubling not listed as skipped by depth");
		}
		ss_cont_cascade_free(cas);
		cas = NULL;
	}

	/* max_branches 1 at depth 2: the 2-cycle's doubling skipped by it */
	cc.depth = 2;
	cc.max_branches = 1;
	st = ss_continue_orbits_cascade(g.base, g.ext, &sp, &cfg, &cc, b0, &cas, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && cas && cas->count == 2 && cas->n_switches == 2
	      && cas->switches[1].skipped && strstr(cas->switches[1].msg, "max_branches"),
	      "max_branches 1: %zu branches", cas ? cas->count : 0);
	ss_cont_cascade_free(cas);
	cas = NULL;
	cc.max_branches = 64;
	/* max_period 3 pi: the start branch (T = 2 pi) runs, its doubling (2T =
	 * 4 pi) is skipped */
	ss_cont_config cfg_t = cfg;
	cfg_t.max_period = 3 * M_PI;
	st = ss_continue_orbits_cascade(g.base, g.ext, &sp, &cfg_t, &cc, b0, &cas, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && cas && cas->count == 1 && cas->n_switches == 1
	      && cas->switches[0].skipped && strstr(cas->switches[0].msg, "max_period"),
	      "max_period 3 pi: %zu branches", cas ? cas->count : 0);
	ss_cont_cascade_free(cas);
	cas = NULL;

	/* depth 1: the 2-cycle's doubling is not followed */
	cc.depth = 1;
	st = ss_continue_orbits_cascade(g.base, g.ext, &sp, &cfg, &cc, b0, &cas, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && cas && cas->count == 2, "depth 1: %zu branches",
	      cas ? cas->count : 0);
	ss_cont_cascade_free(cas);
	ss_cont_branch_free(b0);
	rig_free(&g);
}

int
main(void)
{
	test_cascade();
	return check_done("test_cont_cascade");
}
