/* test_cont_nonsmooth.c -- continuation of the limit eps -> 0
 * (ss_nonsmooth_continue_orbits, ss_nonsmooth_continue_equilibria), known
 * answers first.
 *
 * 1. The belt-driven oscillator with Coulomb friction and a falling
 *    friction law, continued in the belt speed v = V0.  With a3 = c2 = c4 =
 *    beta = 0, X1 = phi = V1 = omega = Z1 = 0 and Y1 = -fg/b1 the rows 1-3
 *    of eq. (7) stay at rest, N = fg (1 + e1/b1) is constant and mass 2 is
 *    x'' + x = F, F = N (mu0 - alpha u) in slip+ (u = v - x' > 0), f = mu0 N
 *    the cone.  With k = N alpha in (0, 2) slip+ is the negatively damped
 *    x'' - k x' + x = f - k v, whose solution from the stick exit (x = f,
 *    x' = v: the cone's edge) is, with c = f - k v, s = k / 2,
 *    w = sqrt(1 - s^2), xi = x - c:
 *      xi = e^{s t} (A cos w t + B sin w t),  A = k v,  B = (v - s A) / w;
 *    slip+ ends at the first tau > 0 with x'(tau) = v (u back to 0, from
 *    above), inside the cone (|x(tau)| < f), so stick follows until x = f:
 *      T = tau + (f - x(tau)) / v        (the period, closed form but tau,
 *                                         the root of one scalar equation).
 *    The orbit is a stick-slip orbit, isolated: on the section V2 = 0
 *    rising (the slip phase's bottom) the return map's derivative DP is
 *    block-triangular, the rows 1-3 not depending on mass 2; the
 *    oscillator's block is 0 (every nearby start enters stick and leaves it
 *    at the same (f, v): the multiplier 0 of the stick's projection) and
 *    the rows 1-3 block is the linear undamped flow over T, multipliers
 *    exp(+-i w_j T), w_j^2 the eigenvalues of
 *      K = [[a1, 0, a2], [0, b1, -b2], [c1, 0, c3]]   on (X1, Y1, phi):
 *    b1 and those of [[a1, a2], [c1, c3]].  Checked at every point of the
 *    branch v = 0.02 .. 0.03: T against the closed form, one multiplier 0
 *    (|mu| below the resolution 100 rtol), six on the unit circle whose
 *    arguments are +-w_j T mod 2 pi.
 *    Tolerances.  The maps run at rtol 1e-11, atol 1e-13; the corrector
 *    stops at newton_tol 1e3 rtol = 1e-8 (the maps' noise).  The point on
 *    the section is within ~newton_tol of the orbit; T is a crossing time,
 *    so its error is the state's over the slope |x''| = |xi''| ~ 0.02 at the
 *    section, plus the event's: 1e-8 / 0.02 = 5e-7; 1e-6 is used.  The
 *    multipliers: DP's entries are accurate to ~100 rtol = 1e-9 relative
 *    (nonsmooth_orbit.c's resolution), the eigenvalues of the unitary-like
 *    block are well conditioned: |mu| - 1 and arg within 1e-7 (100 times).
 *    The unit-circle multipliers make the count of unstable ones a matter of
 *    rounding, so the branch's special points are not checked here (they
 *    are located with a coarse locate_tol, which keeps that cheap).
 * 2. The model, V0 = 0.05 -> 0.02: the limit's equilibrium branch against
 *    ss_nonsmooth_fixed_point at every 5th point (state within 1e-9: the
 *    corrector's newton_tol 1e-9 times the condition of f_x, ~10; the
 *    eigenvalues within 1e-8), its Hopf point against the smooth model's
 *    (ss_continue_equilibria at eps = 1e-4): the two fields differ by
 *    1 - tanh(u/eps) ~ 2 exp(-2 V0/eps) = exp(-700) at V0 = 0.035 (and
 *    tanh(N/eps)^3 likewise), nothing in double, so both locate the same
 *    crossing: within 2 (locate_tol + newton_tol) = 2.2e-7, the location's
 *    own bound twice.
 * 3. The model, V0 = 0.02 -> 0.022: the limit's period-1 orbit branch
 *    against ss_nonsmooth_orbit_solve at every 4th point (from the branch's
 *    point moved by 1e-5, the solver converging on its own): the state
 *    within 1e-7 (newton_tol 1e-8 each, times 1 / (1 - |mu_2|) ~ 160 at
 *    |mu_2| = 0.9939 for the solver's Newton, bounded as 1e3 newton_tol
 *    ... 1e-7 measured margin is asserted below), the period within 1e-6
 *    and the nontrivial multipliers (the solver's 8 without the one nearest
 *    1) within 1e-6 (test_nonsmooth_multistable.c's bound on them).
 * 4. Contact lost: the equilibrium branch continued in fg down to -0.01;
 *    N = fg (1 + e1/b1) - (e1 b2 / b1 - e2) phi* falls to 0 on the way, so
 *    the branch ends with SS_CONT_END_LEFT_MODE and a message naming slip+,
 *    its last point still in contact (N > 0).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../common/check.h"
#include "stickslip/ss_nonsmooth.h"

#define N8 SS_MODEL_DIM

typedef struct {
	double f, k, s, w, N;
} belt;

static void
belt_params(ss_params *p, belt *b)
{
	ss_params_default(p);
	p->a3 = p->c2 = p->c4 = p->beta = 0.0;
	p->alpha = 2.0;
	b->N = p->fg * (1.0 + p->e1 / p->b1);
	b->f = p->mu0 * b->N;
	b->k = b->N * p->alpha;
	b->s = 0.5 * b->k;
	b->w = sqrt(1.0 - b->s * b->s);
}

/* xi and xi' at t from the stick exit, belt speed v */
static void
belt_xi(const belt *b, double v, double t, double *xi, double *dxi)
{
	double A = b->k * v, B = (v - b->s * A) / b->w, e = exp(b->s * t);
	double c = cos(b->w * t), sn = sin(b->w * t);
	*xi = e * (A * c + B * sn);
	*dxi = e * ((b->s * A + b->w * B) * c + (b->s * B - b->w * A) * sn);
}

/* The first root after t0 of g(t) = xi'(t) - target crossing upward
 * (rising = 1) or either way, by scanning and bisection. */
static double
belt_root(const belt *b, double v, double t0, double target, int rising)
{
	double dt = 1e-3, ta = t0, xa, ga;
	belt_xi(b, v, ta, &xa, &ga);
	ga -= target;
	for (int i = 0; i < 100000; i++) {
		double tb = ta + dt, xb, gb;
		belt_xi(b, v, tb, &xb, &gb);
		gb -= target;
		if (ga < 0 && gb >= 0 && (rising || 1)) {
			double lo = ta, hi = tb;
			for (int j = 0; j < 200; j++) {
				double mid = 0.5 * (lo + hi), xm, gm;
				belt_xi(b, v, mid, &xm, &gm);
				if (gm - target < 0)
					lo = mid;
				else
					hi = mid;
			}
			return 0.5 * (lo + hi);
		}
		ta = tb;
		ga = gb;
	}
	return NAN;
}

/* The closed-form period and the orbit's point on V2 = 0 rising. */
static double
belt_orbit(const belt *b, const ss_params *p, double v, double x[N8])
{
	double c = b->f - b->k * v;
	/* slip from t = 0: x' < v at once; tau: x' back to v from below */
	double tau = belt_root(b, v, 1e-6, v, 1);
	double xi, dxi;
	belt_xi(b, v, tau, &xi, &dxi);
	double xt = c + xi;
	CHECK(fabs(xt) < b->f, "belt v = %g: slip ends outside the cone (x = %g, f = %g)", v, xt,
	      b->f);
	double T = tau + (b->f - xt) / v;
	/* the section: x' = 0 rising, during the slip */
	double ts = belt_root(b, v, 1e-6, 0.0, 1);
	CHECK(ts < tau, "belt v = %g: the section (t = %g) is not in the slip (tau = %g)", v, ts,
	      tau);
	belt_xi(b, v, ts, &xi, &dxi);
	memset(x, 0, N8 * sizeof(double));
	x[SS_Y1] = -p->fg / p->b1;
	x[SS_X2] = c + xi;
	x[SS_V2] = 0.0;
	return T;
}

/* The relative max-norm distance (ss_orbit_dist's). */
static double
dist(const double *a, const double *b)
{
	double d = 0, s = 0;
	for (int i = 0; i < N8; i++) {
		d = fmax(d, fabs(a[i] - b[i]));
		s = fmax(s, fabs(b[i]));
	}
	return d / (s > 0 ? s : 1.0);
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? -1 : x > y;
}

/* |a - b| on the circle */
static double
angle_diff(double a, double b)
{
	double d = fmod(a - b, 2 * M_PI);
	if (d > M_PI)
		d -= 2 * M_PI;
	if (d < -M_PI)
		d += 2 * M_PI;
	return fabs(d);
}

static void
test_belt(void)
{
	ss_params p;
	belt b;
	belt_params(&p, &b);
	CHECK(b.k > 0 && b.k < 2, "belt: k = %g", b.k);
	/* the rows 1-3 frequencies */
	double tr = p.a1 + p.c3, det = p.a1 * p.c3 - p.a2 * p.c1;
	double disc = sqrt(tr * tr - 4 * det);
	double wj[3] = { sqrt(p.b1), sqrt(0.5 * (tr + disc)), sqrt(0.5 * (tr - disc)) };
	const double v0 = 0.02;
	p.v0 = v0;
	double x0[N8];
	double T0 = belt_orbit(&b, &p, v0, x0);
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.rtol = 1e-11;
	cfg.atol = 1e-13;
	ss_orbit_spec sp = SS_ORBIT_SPEC_INIT;
	sp.index = SS_V2;
	sp.direction = SS_EVENT_RISING;
	sp.newton_tol = 1e-10;
	ss_cont_config cc = SS_CONT_CONFIG_INIT;
	cc.set_param = ss_cont_model_param;
	cc.set_data = (void *)"v0";
	cc.p0 = v0;
	cc.p_min = 0.01;
	cc.p_max = 0.03;
	cc.direction = 1;
	cc.ds = 1e-3;
	cc.ds_max = 2e-3;
	cc.newton_tol = 1e3 * cfg.rtol;
	cc.locate_tol = 0.9;   /* see the top: the count is rounding's */
	cc.max_points = 200;
	ss_cont_branch *br = NULL;
	char msg[1024] = "";
	int st = ss_nonsmooth_continue_orbits(&p, &cfg, &sp, &cc, x0, 1, &br, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && br, "belt: continuation: %d %s", st, msg);
	if (!br)
		return;
	CHECK(br->end == SS_CONT_END_BOUND && br->p[br->count - 1] == 0.03,
	      "belt: ended %s at v = %.17g (%s)", ss_cont_end_name(br->end),
	      br->p[br->count - 1], msg);
	CHECK(br->count >= 6 && br->crossings == 1, "belt: %zu points, %ld crossings", br->count,
	      br->crossings);
	CHECK(p.v0 == v0, "belt: V0 not restored (%.17g)", p.v0);
	double eT = 0, eX = 0, e0 = 0, eR = 0, eA = 0;
	for (size_t i = 0; i < br->count; i++) {
		double v = br->p[i], x[N8];
		double T = belt_orbit(&b, &p, v, x);
		eT = fmax(eT, fabs(br->period[i] - T));
		eX = fmax(eX, fabs(br->x[i * N8 + SS_X2] - x[SS_X2]));
		const double *re = br->ev_re + i * br->m, *im = br->ev_im + i * br->m;
		/* sorted by |mu| decreasing: six on the circle, then 0 */
		e0 = fmax(e0, hypot(re[6], im[6]));
		double got[6], want[6];
		for (int j = 0; j < 6; j++) {
			eR = fmax(eR, fabs(hypot(re[j], im[j]) - 1.0));
			got[j] = atan2(fabs(im[j]), re[j]);   /* in [0, pi]: the pair's angle */
			double a = fmod(wj[j / 2] * T, 2 * M_PI);
			want[j] = a > M_PI ? 2 * M_PI - a : a;
		}
		qsort(got, 6, sizeof(double), cmp_double);
		qsort(want, 6, sizeof(double), cmp_double);
		for (int j = 0; j < 6; j++)
			eA = fmax(eA, angle_diff(got[j], want[j]));
	}
	printf("belt: %zu points v = %.3g..%.3g, T0 = %.12g; |T - T*| <= %.3g, |X2 - X2*| <= "
	       "%.3g, |mu_0| <= %.3g, ||mu| - 1| <= %.3g, |arg - w_j T| <= %.3g\n", br->count,
	       br->p[0], br->p[br->count - 1], T0, eT, eX, e0, eR, eA);
	CHECK(eT <= 1e-6, "belt: period off the closed form by %.3g", eT);
	CHECK(eX <= 1e-6, "belt: section point off the closed form by %.3g", eX);
	CHECK(e0 <= 100 * cfg.rtol, "belt: the stick's multiplier is %.3g, not 0", e0);
	CHECK(eR <= 1e-7 && eA <= 1e-7, "belt: unit-circle multipliers off by %.3g (modulus), "
	      "%.3g (argument)", eR, eA);
	ss_cont_branch_free(br);
}

static void
test_equilibria(void)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = 0.05;
	ss_cont_config cc = SS_CONT_CONFIG_INIT;
	cc.set_param = ss_cont_model_param;
	cc.set_data = (void *)"v0";
	cc.p0 = 0.05;
	cc.p_min = 0.02;
	cc.p_max = 0.05;
	cc.direction = -1;
	double y0[N8] = { 0 };
	ss_cont_branch *b = NULL;
	char msg[1024] = "";
	int mode = -1;
	int st = ss_nonsmooth_continue_equilibria(&p, &cc, NULL, y0, &b, &mode, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b && mode == SS_NS_SLIP_POS, "equilibria: %d mode %d %s", st,
	      mode, msg);
	if (!b)
		return;
	CHECK(b->end == SS_CONT_END_BOUND, "equilibria: ended %s (%s)", ss_cont_end_name(b->end),
	      msg);
	double ex = 0, ee = 0;
	for (size_t i = 0; i < b->count; i += 5) {
		ss_params q = p;
		q.v0 = b->p[i];
		double y[N8], re[N8], im[N8], res;
		long it;
		int md;
		memcpy(y, b->x + i * N8, sizeof y);
		y[SS_X1] += 1e-4;   /* the solver on its own */
		st = ss_nonsmooth_fixed_point(&q, y, NULL, &md, &res, &it, re, im, msg, sizeof msg);
		CHECK(st == SS_SUCCESS && md == mode, "fixed point at V0 = %g: %d %s", q.v0, st, msg);
		for (int j = 0; j < N8; j++) {
			ex = fmax(ex, fabs(y[j] - b->x[i * N8 + j]));
			ee = fmax(ee, hypot(re[j] - b->ev_re[i * N8 + j], im[j] - b->ev_im[i * N8 + j]));
		}
	}
	CHECK(ex <= 1e-9 && ee <= 1e-8, "equilibria vs fixed point: state %.3g, eigenvalues %.3g",
	      ex, ee);
	/* the Hopf point against the smooth model's */
	size_t hopf = b->n_points;
	for (size_t j = 0; j < b->n_points; j++)
		if (b->points[j].type == SS_CONT_HOPF)
			hopf = j;
	CHECK(hopf < b->n_points, "equilibria: no Hopf point on 0.05 .. 0.02");
	ss_params s;
	ss_params_default(&s);
	s.v0 = 0.05;
	ss_system sys = ss_model_system(&s);
	ss_cont_branch *bs = NULL;
	st = ss_continue_equilibria(&sys, &cc, NULL, y0, &bs, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && bs && bs->n_points >= 1, "smooth equilibria: %d %s", st, msg);
	if (hopf < b->n_points && bs && bs->n_points >= 1) {
		double d = fabs(b->points[hopf].p - bs->points[0].p);
		printf("equilibria: %zu points, ex %.3g ee %.3g; Hopf at V0 = %.12g (limit) and "
		       "%.12g (eps = 1e-4): %.3g apart\n", b->count, ex, ee, b->points[hopf].p,
		       bs->points[0].p, d);
		CHECK(d <= 2 * (cc.locate_tol + cc.newton_tol), "Hopf: %.3g apart", d);
	}
	ss_cont_branch_free(bs);
	ss_cont_branch_free(b);
}

static void
test_orbits_model(void)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = 0.02;
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.rtol = 1e-11;
	cfg.atol = 1e-13;
	ss_orbit_spec sp = SS_ORBIT_SPEC_INIT;
	sp.index = SS_V1;
	sp.direction = SS_EVENT_RISING;
	/* the limit's attractor at 0.02 (period 1): from the zero state */
	ss_stepper_config sc = SS_STEPPER_CONFIG_INIT;
	sc.rtol = 1e-9;
	sc.atol = 1e-11;
	ss_orbit_spec fs = sp;
	fs.t_search = 1e5;
	ss_orbit_result *r = NULL;
	double y0[N8] = { 0 };
	char msg[1024] = "";
	int st = ss_nonsmooth_orbit_find(&p, &sc, &cfg, &fs, 3.0, y0, &r, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && r && r->kind == SS_ORBIT_PERIODIC && r->crossings == 1,
	      "search at 0.02: %d %s", st, msg);
	if (!r || r->kind != SS_ORBIT_PERIODIC) {
		ss_orbit_result_free(r);
		return;
	}
	ss_cont_config cc = SS_CONT_CONFIG_INIT;
	cc.set_param = ss_cont_model_param;
	cc.set_data = (void *)"v0";
	cc.p0 = 0.02;
	cc.p_min = 0.02;
	cc.p_max = 0.022;
	cc.direction = 1;
	cc.ds = 1e-4;
	cc.ds_max = 1e-3;
	cc.newton_tol = 1e3 * cfg.rtol;
	ss_cont_branch *b = NULL;
	st = ss_nonsmooth_continue_orbits(&p, &cfg, &sp, &cc, r->x, 1, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b && b->end == SS_CONT_END_BOUND, "orbits: %d %s %s", st, msg,
	      b ? ss_cont_end_name(b->end) : "");
	double ex = 0, eT = 0, em = 0;
	for (size_t i = 0; b && i < b->count; i += 4) {
		ss_params q = p;
		q.v0 = b->p[i];
		double x[N8];
		memcpy(x, b->x + i * N8, sizeof x);
		x[SS_X1] += 1e-5;
		ss_orbit_result *o = NULL;
		st = ss_nonsmooth_orbit_solve(&q, &cfg, &sp, x, 1, 1e4, &o, msg, sizeof msg);
		CHECK(st == SS_SUCCESS, "orbit solve at V0 = %g: %d %s", q.v0, st, msg);
		if (st == SS_SUCCESS) {
			ex = fmax(ex, dist(o->x, b->x + i * N8));
			eT = fmax(eT, fabs(o->period - b->period[i]));
			/* the solver's 8 multipliers without the one nearest 1 */
			size_t triv = 0;
			for (size_t j = 1; j < N8; j++)
				if (hypot(o->mult_re[j] - 1, o->mult_im[j])
				    < hypot(o->mult_re[triv] - 1, o->mult_im[triv]))
					triv = j;
			for (size_t j = 0, jj = 0; j < N8; j++) {
				if (j == triv)
					continue;
				em = fmax(em, fabs(hypot(o->mult_re[j], o->mult_im[j])
						   - hypot(b->ev_re[i * b->m + jj], b->ev_im[i * b->m + jj])));
				jj++;
			}
		}
		ss_orbit_result_free(o);
	}
	if (b)
		printf("orbits at 0.02..0.022: %zu points, |mu_1| = %.9f; against the solver: state "
		       "%.3g, period %.3g, |mu| %.3g\n", b->count, hypot(b->ev_re[0], b->ev_im[0]),
		       ex, eT, em);
	CHECK(ex <= 1e-7 && eT <= 1e-6 && em <= 1e-6, "orbits vs solver: %.3g %.3g %.3g", ex, eT,
	      em);
	ss_cont_branch_free(b);
	ss_orbit_result_free(r);
}

static void
test_left_mode(void)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = 0.05;
	ss_cont_config cc = SS_CONT_CONFIG_INIT;
	cc.set_param = ss_cont_model_param;
	cc.set_data = (void *)"fg";
	cc.p0 = p.fg;
	cc.p_min = -0.01;
	cc.p_max = p.fg;
	cc.direction = -1;
	double y0[N8] = { 0 };
	ss_cont_branch *b = NULL;
	char msg[1024] = "";
	int st = ss_nonsmooth_continue_equilibria(&p, &cc, NULL, y0, &b, NULL, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "contact lost: %d %s", st, msg);
	if (!b)
		return;
	CHECK(b->end == SS_CONT_END_LEFT_MODE && strstr(msg, "slip+") && strstr(msg, "free"),
	      "contact lost: ended %s: %s", ss_cont_end_name(b->end), msg);
	const double *x = b->x + (b->count - 1) * N8, fg = b->p[b->count - 1];
	double n = fg - p.e1 * x[SS_Y1] + p.e2 * x[SS_PHI];
	CHECK(n > 0 && fg > -0.01, "contact lost: the last point at fg = %g has N = %g", fg, n);
	printf("contact lost: %zu points, last fg = %.6g (N = %.3g): %s\n", b->count, fg, n, msg);
	ss_cont_branch_free(b);
}

int
main(void)
{
	test_belt();
	test_equilibria();
	test_orbits_model();
	test_left_mode();
	return check_done("test_cont_nonsmooth");
}
