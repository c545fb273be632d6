/* test_cont_equilibria.c -- continuation of equilibria (ss_continue.h) on
 * a system with an analytic fold and an analytic Hopf point, and on the
 * sliding model against `fixed-point`'s solver.
 *
 * 1. x' = p - x^2,  y' = (x - 1/2) y - 2 z,  z' = 2 y + (x - 1/2) z.
 *    Equilibria (x, 0, 0) with x = +-sqrt(p); eigenvalues -2x and
 *    (x - 1/2) +- 2i.  From p = 1 (x = 1) with p decreasing: a Hopf point
 *    at x = 1/2 (p = 1/4, the pair's real part through 0, frequency 2),
 *    the fold at p = 0 (x = 0, -2x through 0 and p turning), then the
 *    lower branch x = -sqrt(p) back up to the bound p = 1, with no further
 *    special point (x - 1/2 < 0 there).  Checked: exactly these two points,
 *    their type, order and location; every branch point on the curve;
 *    the eigenvalues; the stability (stable only for 0 < x < 1/2); the end
 *    on the bound, the last point exactly on it.
 *    Tolerance of a located p: the true crossing lies in the final
 *    bracket of arclength locate_tol, |dp/ds| <= 1 on a unit tangent, and
 *    the corrector's last step is <= newton_tol (Newton is quadratic there,
 *    so the error after it is far smaller): |p - p*| <= locate_tol +
 *    newton_tol.  The state there: |x - x*| <= the same (|dx/ds| <= 1).
 *    On the branch: each point's |x^2 - p| <= 4 newton_tol (the error of
 *    x and p within newton_tol^2 after a step of newton_tol, times
 *    |d(x^2 - p)| <= 2|x| + 1 <= 3, rounded up).
 *    The eigenvalues: -2x and x - 1/2 of the branch's own x, within
 *    1e-12 (QR's backward error on entries of size <= 2: ~10 eps 2, times
 *    the well-conditioned 3 x 3 eigenproblem's condition <= 10, rounded up).
 * 2. Not vacuous: the fine run (locate_tol 1e-7) must find p within
 *    1e-7 + 1e-9 of 1/4, while a location that returned a bracket's end
 *    (the last branch point before the crossing, a step of up to
 *    ds_max = 0.05 away) misses by far more; the coarse run (locate_tol
 *    1e-3) is held to its own looser bound, and it ends with a real
 *    bracket (the secant does not land on 1/4 exactly: 1.5e-6 off).
 * 3. The sliding model from V0 = 0.05 down to 0.005: at sampled points
 *    the branch's state solves f = 0 (ss_fixed_point_solve from it moves
 *    it by < 1e-9 relative: the corrector's newton_tol) and its
 *    eigenvalues are ss_jacobian_eigenvalues' at that state (the
 *    `fixed-point` command's numbers) within 1e-9 (same state within
 *    newton_tol; compared at the branch's own state they agree to
 *    rounding: 1e-12, ~100 eps of |lambda|max ~ 1).  The loss of
 *    stability is known in closed form: at the equilibrium V2 = 0, and
 *    V2 appears in eq. (7) only in fk(V0 - V2), so the Jacobian is
 *    [[0, I], [K, D]] with D zero but D_V2V2 = -fk'(V0) N fn(N); fk'(V0) =
 *    (mu0/eps) sech^2(V0/eps) - alpha + 3 beta V0^2, whose sech^2 term is
 *    e^-700 at V0 / eps ~ 350 (below double precision).  At fk'(V0) = 0,
 *    V0* = sqrt(alpha / (3 beta)), the damping vanishes and the
 *    linearisation [[0, I], [K, 0]] has the eigenvalues +-sqrt(eig K),
 *    all imaginary (K's eigenvalues are real and negative there, as the
 *    run shows): all four pairs cross at once.  So the first special
 *    point is a Hopf point with changes = 8 at V0* within locate_tol +
 *    newton_tol (the bound of part 1); stable before it, 8 unstable after.
 * 4. stop_at_instability on the system of part 1.  (a) From p = 1 down the
 *    branch starts unstable (the pair's real part x - 1/2 = 1/2 > 0),
 *    gains stability at the Hopf point and loses it at the fold (-2x > 0
 *    on the lower half): it must run past the Hopf point and end at the
 *    fold, end SS_CONT_END_UNSTABLE, both points located within the
 *    bound of part 1, the last point the first unstable one (x < 0, one
 *    unstable eigenvalue), every point before it from the Hopf point on
 *    stable.  (b) From p = 0.2 (x = sqrt(0.2) < 1/2: stable) upwards: it
 *    ends at the Hopf point p = 1/4, the only special point, its last
 *    point past it with the pair unstable (2), all before it stable; the
 *    same start without the stop runs to the bound p = 1.  (c)
 *    stop_at_instability = 2 is refused, naming the field.
 * 5. max_halvings on x' = H(p) - x, H the step 0 (p < 1/2), 1 (p >= 1/2):
 *    the branch x = 0 ends at the jump, where no step of any length
 *    converges onto it (Newton jumps to x = 1, a distance 1 from the
 *    predictor: the corrector's divergence test), and where f_p's central
 *    difference (step h = fd_step (1 + p)) straddles the jump the tangent
 *    turns to the x axis.  From p = 0 up, f_p = 0 and the tangent is (0, 1)
 *    exactly, so each step moves p by ds: a try fails exactly when
 *    p + ds + h >= 1/2, and the steps creep up to 1/2 - h halving ever
 *    more (each step grows 1.5 x, fails, halves).  (a) max_halvings = 0
 *    (no cap): the branch ends below ds_min, so its last point p has
 *    p + h < 1/2 <= p + h + 2 ds_min (the last try, at a length < 2
 *    ds_min, failed); the message says ds_min.  (b) the default 4: it ends in a
 *    failure whose message names max_halvings, with fewer right-hand
 *    sides than (a), its points (a) 's first ones bit for bit (the same
 *    tries until the cap), the last below 1/2.  Both runs' number of
 *    points is that of the rule replayed on p alone (a try from p at ds
 *    converges iff p + ds + h < 1/2; grow 1.5 x to ds_max after each
 *    point, the corrector taking one iteration), and the last p within
 *    1e-12 of the replay's (the corrector's rounding moves p by ~1e-17 a
 *    point).  A cap counted per step (reset by a step that converged only
 *    after halving) ends 2 points later: the replay catches it.  Also (c)
 *    max_halvings = 1001 refused, naming the field.  The default's
 *    halvings that separate the model's eight crossings at its Hopf point
 *    (part 3, ~10 of them) do not count: part 3 runs with the default.
 * Defects caught: a wrong orientation (the branch runs the wrong way), a
 * location that returns a bracket end, folds confused with Hopf points,
 * a fold missed by the unstable count, a corrector that drifts off the
 * curve, a bound overshot, the parameter not restored; a stop that fires
 * at a gain of stability or at an unstable start, that ends before the
 * special point is located, or that keeps going past the loss.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../common/check.h"

typedef struct {
	double p;
} fh_params;

static int
fh_rhs(double t, const double y[], double f[], void *vp)
{
	(void)t;
	const fh_params *q = vp;
	double a = y[0] - 0.5;
	f[0] = q->p - y[0] * y[0];
	f[1] = a * y[1] - 2 * y[2];
	f[2] = 2 * y[1] + a * y[2];
	return SS_SUCCESS;
}

static int
fh_jac(double t, const double y[], double *J, double dfdt[], void *vp)
{
	(void)t;
	(void)vp;
	double a = y[0] - 0.5;
	const double j[9] = { -2 * y[0], 0, 0, y[1], a, -2, y[2], 2, a };
	memcpy(J, j, sizeof j);
	if (dfdt)
		memset(dfdt, 0, 3 * sizeof(double));
	return SS_SUCCESS;
}

static int
fh_set(void *params, double value, void *data)
{
	(void)data;
	((fh_params *)params)->p = value;
	return SS_SUCCESS;
}

static void
test_fold_hopf(double locate_tol)
{
	fh_params q = { 1.0 };
	ss_system sys = { .rhs = fh_rhs, .jac = fh_jac, .dim = 3, .params = &q };
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	ss_cont_config def;
	ss_cont_config_default(&def);
	CHECK(cfg.direction == def.direction && cfg.ds == def.ds && cfg.ds_min == def.ds_min
	      && cfg.ds_max == def.ds_max && cfg.max_points == def.max_points
	      && cfg.newton_tol == def.newton_tol && cfg.max_newton == def.max_newton
	      && cfg.locate_tol == def.locate_tol && cfg.fd_step == def.fd_step
	      && cfg.max_period == def.max_period && !def.set_param && !def.progress,
	      "SS_CONT_CONFIG_INIT != ss_cont_config_default");
	cfg.set_param = fh_set;
	cfg.p0 = 1.0;
	cfg.p_min = -1.0;
	cfg.p_max = 1.0;
	cfg.direction = -1;
	cfg.ds = 0.01;
	cfg.ds_max = 0.05;
	cfg.locate_tol = locate_tol;
	double y0[3] = { 0.9, 0.01, -0.01 };
	ss_cont_branch *b = NULL;
	char msg[512];
	int st = ss_continue_equilibria(&sys, &cfg, NULL, y0, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "fold/Hopf: %s", msg);
	if (!b)
		return;
	CHECK(q.p == 1.0, "the parameter was not restored: %g", q.p);
	CHECK(b->end == SS_CONT_END_BOUND, "ended by %s, want the bound (%s)",
	      ss_cont_end_name(b->end), msg);
	CHECK(b->count > 20, "only %zu points", b->count);
	double tol = cfg.locate_tol + cfg.newton_tol;
	CHECK(b->n_points == 2, "%zu special points, want 2 (Hopf, fold)", b->n_points);
	if (b->n_points >= 2) {
		const ss_cont_point *h = &b->points[0], *f = &b->points[1];
		CHECK(h->type == SS_CONT_HOPF, "first point is a %s", ss_cont_point_name(h->type));
		CHECK_CLOSE("Hopf p", h->p, 0.25, tol);
		CHECK_CLOSE("Hopf x", h->x[0], 0.5, tol);
		CHECK_CLOSE("Hopf frequency", fabs(h->ev_im), 2.0, 1e-12);
		CHECK(f->type == SS_CONT_FOLD, "second point is a %s", ss_cont_point_name(f->type));
		CHECK_CLOSE("fold p", f->p, 0.0, tol);
		/* x at a fold: p - p* = -(x - x*)^2 on the curve, so |x - x*| <=
		 * the arclength bracket plus the corrector error */
		CHECK_CLOSE("fold x", f->x[0], 0.0, tol);
		CHECK(h->after < f->after, "points out of branch order");
	}
	/* the branch on the curve, its eigenvalues and stability */
	int turned = 0;
	for (size_t i = 0; i < b->count; i++) {
		double p = b->p[i], x = b->x[3 * i];
		CHECK(fabs(x * x - p) <= 4 * cfg.newton_tol, "point %zu: x^2 - p = %g", i, x * x - p);
		CHECK(fabs(b->x[3 * i + 1]) <= cfg.newton_tol && fabs(b->x[3 * i + 2]) <= cfg.newton_tol,
		      "point %zu: y, z off 0", i);
		CHECK(p >= cfg.p_min && p <= cfg.p_max, "point %zu: p = %g out of bounds", i, p);
		if (x < 0)
			turned = 1;
		/* sorted by Re decreasing: the pair x - 1/2 and -2x */
		const double *re = b->ev_re + 3 * i, *im = b->ev_im + 3 * i;
		double pr = x - 0.5, rr = -2 * x;
		int npair = 0;
		for (int k = 0; k < 3; k++) {
			if (fabs(im[k]) > 1) {
				npair++;
				CHECK_CLOSE("pair real part", re[k], pr, 1e-12);
				CHECK_CLOSE("pair |Im|", fabs(im[k]), 2.0, 1e-12);
			} else
				CHECK_CLOSE("real eigenvalue", re[k], rr, 1e-12);
		}
		CHECK(npair == 2, "point %zu: %d eigenvalues of the pair", i, npair);
		int want_nu = (pr > 0 ? 2 : 0) + (rr > 0 ? 1 : 0);
		/* exactly at a crossing the count is the rounding's: skip
		 * points within newton_tol of one */
		if (fabs(pr) > 1e-8 && fabs(rr) > 1e-8)
			CHECK(b->n_unstable[i] == want_nu, "point %zu (p = %g, x = %g): %d unstable, "
			      "want %d", i, p, x, b->n_unstable[i], want_nu);
	}
	CHECK(turned, "the branch never reached the lower half x < 0");
	CHECK_CLOSE("last p on the bound", b->p[b->count - 1], 1.0, 0.0);
	CHECK_CLOSE("last x", b->x[3 * (b->count - 1)], -1.0, 4 * cfg.newton_tol);
	printf("fold/Hopf (locate_tol %g): %zu points, Hopf at p = %.12f (want 0.25), "
	       "fold at p = %.3e (want 0)\n", locate_tol, b->count,
	       b->n_points > 0 ? b->points[0].p : NAN, b->n_points > 1 ? b->points[1].p : NAN);
	ss_cont_branch_free(b);
}

static ss_cont_branch *
stop_run(double p0, int direction, int stop, fh_params *q)
{
	ss_system sys = { .rhs = fh_rhs, .jac = fh_jac, .dim = 3, .params = q };
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = fh_set;
	cfg.p0 = p0;
	cfg.p_min = -1.0;
	cfg.p_max = 1.0;
	cfg.direction = direction;
	cfg.ds = 0.01;
	cfg.ds_max = 0.05;
	cfg.stop_at_instability = stop;
	q->p = p0;
	double y0[3] = { sqrt(p0) + 0.01, 0.01, -0.01 };
	ss_cont_branch *b = NULL;
	char msg[512] = "";
	int st = ss_continue_equilibria(&sys, &cfg, NULL, y0, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "stop run from p = %g: %d %s", p0, st, msg);
	CHECK(q->p == p0, "the parameter was not restored: %g", q->p);
	return b;
}

static void
test_stop_at_instability(void)
{
	fh_params q = { 1.0 };
	const double tol = 1e-7 + 1e-9;   /* part 1's bound: locate_tol + newton_tol */
	/* (a) unstable start: past the Hopf point (a gain), ends at the fold */
	ss_cont_branch *b = stop_run(1.0, -1, 1, &q);
	if (b) {
		CHECK(b->end == SS_CONT_END_UNSTABLE, "(a) ended by %s, want lost stability",
		      ss_cont_end_name(b->end));
		CHECK(strcmp(ss_cont_end_name(b->end), "lost stability") == 0, "(a) end name '%s'",
		      ss_cont_end_name(b->end));
		CHECK(b->n_points == 2, "(a) %zu special points, want 2 (Hopf, fold)", b->n_points);
		if (b->n_points == 2) {
			CHECK(b->points[0].type == SS_CONT_HOPF && b->points[1].type == SS_CONT_FOLD,
			      "(a) points %s, %s", ss_cont_point_name(b->points[0].type),
			      ss_cont_point_name(b->points[1].type));
			CHECK_CLOSE("(a) Hopf p", b->points[0].p, 0.25, tol);
			CHECK_CLOSE("(a) fold p", b->points[1].p, 0.0, tol);
			CHECK(b->points[1].after == b->count - 2,
			      "(a) the fold lies after point %zu of %zu, want the last step",
			      b->points[1].after, b->count);
		}
		size_t last = b->count - 1;
		CHECK(b->n_unstable[last] == 1 && b->x[3 * last] < 0,
		      "(a) last point: %d unstable at x = %g, want 1 at x < 0", b->n_unstable[last],
		      b->x[3 * last]);
		for (size_t i = b->n_points ? b->points[0].after + 1 : 0; i < last; i++)
			CHECK(b->n_unstable[i] == 0, "(a) point %zu (p = %g) unstable before the end",
			      i, b->p[i]);
		printf("stop_at_instability (a): %zu points, ends at p = %.3e after the fold\n",
		       b->count, b->p[last]);
		ss_cont_branch_free(b);
	}
	/* (b) stable start upwards: ends at the Hopf point */
	b = stop_run(0.2, 1, 1, &q);
	if (b) {
		CHECK(b->end == SS_CONT_END_UNSTABLE, "(b) ended by %s, want lost stability",
		      ss_cont_end_name(b->end));
		CHECK(b->n_points == 1 && b->points[0].type == SS_CONT_HOPF,
		      "(b) %zu special points, the first a %s; want one Hopf point", b->n_points,
		      b->n_points ? ss_cont_point_name(b->points[0].type) : "-");
		if (b->n_points)
			CHECK_CLOSE("(b) Hopf p", b->points[0].p, 0.25, tol);
		size_t last = b->count - 1;
		CHECK(b->n_unstable[last] == 2 && b->p[last] > 0.25 && b->p[last] < 1.0,
		      "(b) last point: %d unstable at p = %g, want 2 just past 1/4",
		      b->n_unstable[last], b->p[last]);
		for (size_t i = 0; i < last; i++)
			CHECK(b->n_unstable[i] == 0, "(b) point %zu (p = %g) unstable", i, b->p[i]);
		ss_cont_branch_free(b);
	}
	/* the same start without the stop: on to the bound */
	b = stop_run(0.2, 1, 0, &q);
	if (b) {
		CHECK(b->end == SS_CONT_END_BOUND && b->p[b->count - 1] == 1.0,
		      "(b) without the stop: ended by %s at p = %g, want the bound 1",
		      ss_cont_end_name(b->end), b->p[b->count - 1]);
		ss_cont_branch_free(b);
	}
	/* (c) */
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = fh_set;
	cfg.p0 = 0.5;
	cfg.p_min = 0;
	cfg.p_max = 1;
	cfg.stop_at_instability = 2;
	char msg[512] = "";
	CHECK(ss_cont_config_check(&cfg, msg, sizeof msg) == SS_EINVAL
	      && strstr(msg, "stop_at_instability"), "(c) stop_at_instability = 2: '%s'", msg);
}

typedef struct {
	double p;
	long rhs;   /* right-hand sides evaluated */
} jump_params;

static int
jump_rhs(double t, const double y[], double f[], void *vp)
{
	(void)t;
	jump_params *q = vp;
	q->rhs++;
	f[0] = (q->p < 0.5 ? 0.0 : 1.0) - y[0];
	return SS_SUCCESS;
}

static int
jump_jac(double t, const double y[], double *J, double dfdt[], void *vp)
{
	(void)t;
	(void)y;
	(void)vp;
	J[0] = -1.0;
	if (dfdt)
		dfdt[0] = 0;
	return SS_SUCCESS;
}

static int
jump_set(void *params, double value, void *data)
{
	(void)data;
	((jump_params *)params)->p = value;
	return SS_SUCCESS;
}

static ss_cont_branch *
jump_run(int max_halvings, long *rhs, char *msg, size_t len)
{
	jump_params q = { 0.0, 0 };
	ss_system sys = { .rhs = jump_rhs, .jac = jump_jac, .dim = 1, .params = &q };
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = jump_set;
	cfg.p0 = 0.0;
	cfg.p_min = 0.0;
	cfg.p_max = 1.0;
	cfg.direction = 1;
	cfg.ds = 0.01;
	cfg.ds_max = 0.05;
	cfg.max_halvings = max_halvings;
	double y0[1] = { 0.1 };
	ss_cont_branch *b = NULL;
	int st = ss_continue_equilibria(&sys, &cfg, NULL, y0, &b, msg, len);
	CHECK(st == SS_SUCCESS && b, "jump run (max_halvings %d): %d %s", max_halvings, st, msg);
	*rhs = q.rhs;
	return b;
}

/* The rule of ss_cont_run replayed on the jump system's p alone: the
 * number of points and the last p. */
static size_t
jump_replay(int cap, const ss_cont_config *c, double *last)
{
	double p = 0.0, ds = 0.01;
	size_t count = 1;
	int halvings = 0;
	for (;;) {
		int fails = 0;
		double v;
		for (;;) {
			v = p + ds;
			if (v + c->fd_step * (1.0 + fabs(v)) < 0.5)
				break;
			ds *= 0.5;
			if (ds < c->ds_min || (cap > 0 && (fails++, ++halvings > cap))) {
				*last = p;
				return count;
			}
		}
		if (fails == 0)
			halvings = 0;
		p = v;
		count++;
		ds = fmin(1.5 * ds, 0.05);
	}
}

static void
test_max_halvings(void)
{
	ss_cont_config def = SS_CONT_CONFIG_INIT;
	CHECK(def.max_halvings == 4, "default max_halvings %d, want 4", def.max_halvings);
	char ma[1024] = "", mb[1024] = "";
	long ra = 0, rb = 0;
	ss_cont_branch *a = jump_run(0, &ra, ma, sizeof ma);
	ss_cont_branch *b = jump_run(def.max_halvings, &rb, mb, sizeof mb);
	double la = NAN, lb = NAN;
	size_t na = jump_replay(0, &def, &la), nb = jump_replay(def.max_halvings, &def, &lb);
	if (a)
		CHECK(a->count == na && fabs(a->p[a->count - 1] - la) < 1e-12, "(a) %zu points to "
		      "%.17g, the replay %zu to %.17g", a->count, a->p[a->count - 1], na, la);
	if (b)
		CHECK(b->count == nb && fabs(b->p[b->count - 1] - lb) < 1e-12, "(b) %zu points to "
		      "%.17g, the replay %zu to %.17g", b->count, b->p[b->count - 1], nb, lb);
	if (a) {
		double last = a->p[a->count - 1];
		CHECK(a->end == SS_CONT_END_FAILURE && strstr(ma, "ds_min")
		      && !strstr(ma, "max_halvings"), "(a) ended by %s: '%s'",
		      ss_cont_end_name(a->end), ma);
		double h = def.fd_step * (1.0 + last);
		CHECK(last + h < 0.5 && 0.5 <= last + h + 2 * def.ds_min, "(a) last p = %.17g, want "
		      "within 2 ds_min below 1/2 - h = %.17g", last, 0.5 - h);
		for (size_t i = 0; i < a->count; i++)
			CHECK(a->x[i] == 0.0, "(a) point %zu off the branch x = 0: %g", i, a->x[i]);
	}
	if (b) {
		double last = b->p[b->count - 1];
		CHECK(b->end == SS_CONT_END_FAILURE && strstr(mb, "max_halvings = 4"),
		      "(b) ended by %s: '%s'", ss_cont_end_name(b->end), mb);
		CHECK(last < 0.5 - 2 * def.ds_min, "(b) last p = %.17g: not before (a)'s end", last);
		CHECK(rb < ra, "(b) %ld right-hand sides, (a) %ld: the cap saved nothing", rb, ra);
		if (a) {
			CHECK(b->count < a->count, "(b) %zu points, (a) %zu", b->count, a->count);
			for (size_t i = 0; i < b->count && i < a->count; i++)
				CHECK(b->p[i] == a->p[i], "(b) point %zu p = %.17g, (a) %.17g", i, b->p[i],
				      a->p[i]);
		}
		printf("max_halvings: no cap %zu points to p = 0.5 - %.3g, %ld rhs; cap 4: %zu "
		       "points to 0.5 - %.3g, %ld rhs\n", a ? a->count : 0,
		       a ? 0.5 - a->p[a->count - 1] : NAN, ra, b->count, 0.5 - last, rb);
	}
	ss_cont_branch_free(a);
	ss_cont_branch_free(b);
	/* (c) */
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = jump_set;
	cfg.p0 = 0.5;
	cfg.p_min = 0;
	cfg.p_max = 1;
	cfg.max_halvings = 1001;
	char msg[512] = "";
	CHECK(ss_cont_config_check(&cfg, msg, sizeof msg) == SS_EINVAL
	      && strstr(msg, "max_halvings"), "(c) max_halvings = 1001: '%s'", msg);
}

static void
test_bad_config(void)
{
	fh_params q = { 1.0 };
	ss_system sys = { .rhs = fh_rhs, .jac = fh_jac, .dim = 3, .params = &q };
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = fh_set;
	cfg.p0 = 1.0;
	cfg.p_min = 2.0;
	cfg.p_max = 3.0;
	double y0[3] = { 1, 0, 0 };
	ss_cont_branch *b = NULL;
	char msg[512] = "";
	int st = ss_continue_equilibria(&sys, &cfg, NULL, y0, &b, msg, sizeof msg);
	CHECK(st == SS_EINVAL && !b && strstr(msg, "p0"), "p0 outside bounds: %d '%s'", st, msg);
	cfg.p_min = 0;
	cfg.p_max = 2;
	cfg.ds = 1.0;   /* > ds_max */
	st = ss_continue_equilibria(&sys, &cfg, NULL, y0, &b, msg, sizeof msg);
	CHECK(st == SS_EINVAL && !b && strstr(msg, "ds"), "ds > ds_max: %d '%s'", st, msg);
	/* no equilibrium at p0 < 0 */
	ss_cont_config_default(&cfg);
	cfg.set_param = fh_set;
	cfg.p0 = -0.5;
	cfg.p_min = -1;
	cfg.p_max = 1;
	st = ss_continue_equilibria(&sys, &cfg, NULL, y0, &b, msg, sizeof msg);
	CHECK(st < 0 && !b && strstr(msg, "first equilibrium"), "no root at p0: %d '%s'", st, msg);
}

static void
test_model(void)
{
	ss_params p;
	ss_params_default(&p);
	ss_params_set(&p, "v0", 0.05);
	ss_system sys = ss_model_system(&p);
	ss_cont_config cfg = SS_CONT_CONFIG_INIT;
	cfg.set_param = ss_cont_model_param;
	cfg.set_data = (void *)"v0";
	cfg.p0 = 0.05;
	cfg.p_min = 0.005;
	cfg.p_max = 0.05;
	cfg.direction = -1;
	double y0[SS_MODEL_DIM] = { 0 };
	ss_cont_branch *b = NULL;
	char msg[512];
	int st = ss_continue_equilibria(&sys, &cfg, NULL, y0, &b, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && b, "model: %s", msg);
	if (!b)
		return;
	CHECK(p.v0 == 0.05, "v0 not restored: %g", p.v0);
	CHECK(b->end == SS_CONT_END_BOUND, "model branch ended by %s: %s", ss_cont_end_name(b->end),
	      msg);
	size_t n = SS_MODEL_DIM;
	for (size_t i = 0; i < b->count; i += b->count / 7 + 1) {
		double y[SS_MODEL_DIM], re[SS_MODEL_DIM], im[SS_MODEL_DIM];
		memcpy(y, b->x + i * n, sizeof y);
		ss_params_set(&p, "v0", b->p[i]);
		double res;
		st = ss_fixed_point_solve(&sys, 0, y, NULL, &res, NULL, msg, sizeof msg);
		CHECK(st == SS_SUCCESS, "fixed point at v0 = %g: %s", b->p[i], msg);
		for (size_t k = 0; k < n; k++)
			CHECK(fabs(y[k] - b->x[i * n + k]) <= cfg.newton_tol,
			      "v0 = %g: component %zu moved by %g", b->p[i], k,
			      fabs(y[k] - b->x[i * n + k]));
		memcpy(y, b->x + i * n, sizeof y);
		st = ss_jacobian_eigenvalues(&sys, 0, y, re, im, msg, sizeof msg);
		CHECK(st == SS_SUCCESS, "eigenvalues: %s", msg);
		for (size_t k = 0; k < n; k++) {
			CHECK_CLOSE("model eigenvalue re", b->ev_re[i * n + k], re[k], 1e-12);
			CHECK_CLOSE("model eigenvalue im", b->ev_im[i * n + k], im[k], 1e-12);
		}
	}
	ss_params_set(&p, "v0", 0.05);
	CHECK(b->n_points >= 1, "no special point between 0.05 and 0.005");
	if (b->n_points >= 1) {
		const ss_cont_point *h = &b->points[0];
		CHECK(h->type == SS_CONT_HOPF, "first special point is a %s",
		      ss_cont_point_name(h->type));
		double vstar = sqrt(p.alpha / (3 * p.beta));
		CHECK_CLOSE("model Hopf V0 = sqrt(alpha/(3 beta))", h->p, vstar,
			    cfg.locate_tol + cfg.newton_tol);
		CHECK(h->changes == 8, "%d eigenvalues crossed at the Hopf point, want 8", h->changes);
		CHECK(fabs(h->ev_re) < 1e-9, "crossing pair's Re = %g at the Hopf point", h->ev_re);
		for (size_t i = 0; i <= h->after; i++)
			CHECK(b->n_unstable[i] == 0, "point %zu before the Hopf point unstable", i);
		for (size_t i = h->after + 1; i < b->count; i++)
			CHECK(b->n_unstable[i] == 8, "point %zu after the Hopf point: %d unstable", i,
			      b->n_unstable[i]);
		printf("model: %zu points from V0 = 0.05 to 0.005, %zu special points; first Hopf "
		       "at V0 = %.13f (sqrt(alpha/(3 beta)) = %.13f), %d eigenvalues crossing\n",
		       b->count, b->n_points, h->p, sqrt(p.alpha / (3 * p.beta)), h->changes);
		for (size_t k = 0; k < b->n_points; k++)
			printf("  %-16s V0 = %.10f  ev = %+.3e %+.6fi\n",
			       ss_cont_point_name(b->points[k].type), b->points[k].p, b->points[k].ev_re,
			       b->points[k].ev_im);
	}
	ss_cont_branch_free(b);
}

int
main(void)
{
	test_fold_hopf(1e-7);
	test_fold_hopf(1e-3);
	test_stop_at_instability();
	test_max_halvings();
	test_bad_config();
	test_model();
	return check_done("test_cont_equilibria");
}
