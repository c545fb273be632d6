/* nonsmooth.c -- the event-driven integrator of the nonsmooth limit (the
 * "nonsmooth-dopri5" stepper type, ss_stepper_nonsmooth; the model is
 * ss_nonsmooth.h, the derivation docs/nonsmooth.md).
 *
 * In each mode (slip+, slip-, stick, free) the mode's smooth field is
 * integrated by the Dormand-Prince 5(4) pair of dopri5.c (its stages, error
 * ratio and PI controller, q = 4), with Hairer's continuous extension of
 * order 4 (Hairer, Norsett & Wanner I, Section II.6; DOPRI5's CONTD5):
 *   y(t_n + theta h) = r1 + theta (r2 + (1-theta) (r3 + theta (r4 + (1-theta) r5))),
 *   r1 = y_n, r2 = y_{n+1} - y_n, r3 = h k1 - r2, r4 = r2 - h k7 - r3,
 *   r5 = h (d1 k1 + d3 k3 + d4 k4 + d5 k5 + d6 k6 + d7 k7),
 * no evaluation beyond the step's own (d_i below: the same polynomial as
 * scipy's RK45 interpolant, checked against it to rounding when written;
 * tests/steppers/test_nonsmooth.c samples it against the Coulomb
 * oscillator's closed form while sticking).
 *
 * Switches are never looked for at step ends only.  Every guard is linear,
 * g = c.y + c0, so along the extension it is a quartic in theta, whose
 * Bernstein coefficients on [0, 1] bound it: all positive proves g > 0 on
 * the whole step; else the interval is halved (de Casteljau) until a single
 * sign change is isolated (Descartes' rule for Bernstein forms) or the
 * interval is 2^-40 wide.  The first root is refined by Illinois on the
 * quartic, then polished by Newton steps on the method's own solution
 * (a Dormand-Prince step of the needed length from t_n, as dopri5 serves
 * its events; the guard's exact slope c.f there): switch times as accurate
 * as the integration, 6 evaluations a Newton step (1-3 a switch).
 *
 * After a switch the mode is decided from the state (ss_nonsmooth_decide_
 * zero, told which guard fired); a guard of the new mode that starts at zero
 * to rounding (u after stick -> slip, N after a contact switch) is watched
 * in its divided form (g - a_0 - ... - a_{o-1} theta^{o-1}) / theta^o over
 * the first step, positive at theta = 0 by the decision, so a mode cannot
 * end at its own first instant while a true short phase (the borderline
 * stick -> slip -> stick) is still found.  More than
 * SS_NS_MAX_SWITCHES_AT_ONCE switches without time advancing stop the run
 * (SS_ESOLVER).
 *
 * The stepper's event (a section) is searched on the same extension, at 4
 * nodes a step, before the step's first switch: in time order with the
 * switches.  Its crossing is refined by Illinois on the extension and
 * polished by a Newton step on the method's solution (slope from the
 * extension): 10 evaluations a crossing.  Output times are served by the
 * extension (order 4, within the tolerance).
 *
 * Cost: 6 evaluations a step as dopri5; while sticking the field is linear
 * (V2' = 0, no stiff friction row), so the steps are those of the slow
 * dynamics: no stability-bounded steps at all.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_nonsmooth.h"
#include "stickslip/ss_section.h"   /* ss_event_component */
#include "stickslip/ss_stepper.h"
#include "stepper_impl.h"
#include "dopri5_tableau.h"

/* Hairer's dense output coefficients of DOPRI5 (CONTD5). */
static const double dd1 = -12715105075.0 / 11282082432.0, dd3 = 87487479700.0 / 32700410799.0,
		    dd4 = -10690763975.0 / 1880347072.0, dd5 = 701980252875.0 / 199316789632.0,
		    dd6 = -1453857185.0 / 822651844.0, dd7 = 69997945.0 / 29380423.0;

#define N8 SS_MODEL_DIM
/* Nodes a step at which the stepper's event is sampled: a section on V1
 * crosses about once in 30 time units and a step is 0.05..1, so 4 nodes
 * leave no room for two crossings between nodes. */
#define EV_NODES 4
/* The Bernstein subdivision stops at 2^-40 of a step: a sign change not
 * isolated by then is a dip of the quartic below 0 narrower than 1e-12 of
 * the step, smaller than the extension's own error. */
#define MAX_DEPTH 40
/* Rejected trials in a row before giving up (each cuts h by >= 10 %). */
#define MAX_REJECT 1000
/* Newton steps at a switch: from the extension's root (within ~tol of the
 * method's) two reach rounding at a crossing of any slope seen here; the
 * rest are a margin (each costs 6 evaluations). */
#define NEWTON_MAX 4

typedef struct {
	const ss_params *p;
	ss_system sys;
	ss_stepper_config cfg;
	ss_system msys[SS_NS_MODES];   /* each mode's field, for ss_dp5_stages */
	int mode, ng;
	double gc[SS_NS_MAX_GUARDS][N8], gc0[SS_NS_MAX_GUARDS];
	/* the components each guard depends on (gc[k][nzi[k][..]] != 0): the
	 * guards' polynomials along a step skip the zero terms (which add only
	 * zeros: the same sums but for the sign of an exact zero) */
	int nz[SS_NS_MAX_GUARDS], nzi[SS_NS_MAX_GUARDS][N8];
	int order[SS_NS_MAX_GUARDS];   /* for the first step after a switch */
	double t_n, *y, *k1;
	int have_k1;
	double h;                       /* the next trial step */
	ss_pi_control pi;
	/* the pending (accepted) step */
	int pending;
	double hs, *y1, *k7, *r2, *r3, *r4, *r5;
	double th_cur;                  /* how far into it the caller has been */
	int sw_found, sw_guard;
	double sw_lo, sw_th;            /* the first switch's bracket in theta */
	/* the stepper's event */
	ss_event_fn ev_g;
	int ev_dir;
	void *ev_data;
	double ev_gl;                   /* g at th_cur */
	ss_dp5_work w;
	double *tmp, *ye;
	long steps, rhs_evals, at_once;
	double last_h;
	ss_ns_counts counts;
	ss_ns_switch_fn on_switch;
	void *on_switch_data;
	double *mem;
} ns_state;

#define MODE_RHS(NAME, M)                                                        \
	static int NAME(double t, const double y[], double dydt[], void *params) \
	{                                                                        \
		(void)t;                                                         \
		return ss_nonsmooth_mode_rhs(M, params, y, dydt);                \
	}
MODE_RHS(rhs_free, SS_NS_FREE)
MODE_RHS(rhs_slip_pos, SS_NS_SLIP_POS)
MODE_RHS(rhs_slip_neg, SS_NS_SLIP_NEG)
MODE_RHS(rhs_stick, SS_NS_STICK)

static int
ns_check(const ss_stepper_type *T, const ss_stepper_config *cfg, char *msg, size_t len)
{
	return ss_check_adaptive(T->name, cfg, msg, len);
}

static void ns_free(void *state);

static void *
ns_alloc(const ss_stepper_type *T, const ss_system *sys, const ss_stepper_config *cfg,
	 char *msg, size_t len)
{
	if (sys->rhs != ss_nonsmooth_rhs || sys->dim != N8 || !sys->params) {
		ss_msg(msg, len, "%s: integrates the nonsmooth model only (ss_nonsmooth_system)",
		       T->name);
		return NULL;
	}
	ns_state *s = calloc(1, sizeof *s);
	double *m = s ? calloc(15 * N8, sizeof(double)) : NULL;
	if (!m) {
		free(s);
		ss_msg(msg, len, "%s: out of memory", T->name);
		return NULL;
	}
	s->mem = m;
	double **v[] = { &s->y, &s->k1, &s->y1, &s->k7, &s->r2, &s->r3, &s->r4, &s->r5,
			 &s->w.k2, &s->w.k3, &s->w.k4, &s->w.k5, &s->w.k6, &s->w.tmp, &s->tmp };
	for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
		*v[i] = m + i * N8;
	s->ye = NULL;
	s->p = sys->params;
	s->sys = *sys;
	s->cfg = *cfg;
	ss_rhs_fn f[SS_NS_MODES] = { rhs_free, rhs_slip_pos, rhs_slip_neg, rhs_stick };
	for (int i = 0; i < SS_NS_MODES; i++)
		s->msys[i] = (ss_system){ .rhs = f[i], .dim = N8, .params = sys->params };
	s->counts.t_last = NAN;
	return s;
}

static void
ns_free(void *state)
{
	ns_state *s = state;
	if (!s)
		return;
	free(s->mem);
	free(s);
}

static void
set_mode(ns_state *s, int m, const int order[SS_NS_MAX_GUARDS])
{
	s->mode = m;
	s->counts.mode = m;
	s->ng = ss_nonsmooth_guards(m, s->p, s->gc, s->gc0);
	for (int k = 0; k < s->ng; k++) {
		s->nz[k] = 0;
		for (int i = 0; i < N8; i++)
			if (s->gc[k][i] != 0)
				s->nzi[k][s->nz[k]++] = i;
	}
	for (int k = 0; k < SS_NS_MAX_GUARDS; k++)
		s->order[k] = order ? order[k] : 0;
	s->have_k1 = 0;
}

static double
lin(const double c[N8], double c0, const double y[])
{
	double g = c0;
	for (int i = 0; i < N8; i++)
		g += c[i] * y[i];
	return g;
}

static double
user_g(const ns_state *s, double t, const double y[])
{
	return s->ev_g ? s->ev_g(t, y, s->ev_data) : 0.0;
}

static int
ns_reset(void *state, double t0, const double y0[])
{
	ns_state *s = state;
	int order[SS_NS_MAX_GUARDS], graze = 0;
	memcpy(s->y, y0, N8 * sizeof(double));
	s->t_n = t0;
	set_mode(s, ss_nonsmooth_decide_zero(s->p, s->y, 0, order, &graze), order);
	s->h = s->cfg.h;
	ss_pi_reset(&s->pi, 4);
	s->pi.rejects = 0;
	s->pending = 0;
	s->steps = s->rhs_evals = s->at_once = 0;
	s->last_h = 0;
	memset(&s->counts, 0, sizeof s->counts);
	s->counts.t_last = NAN;
	s->counts.mode = s->mode;
	s->counts.grazings = graze;
	s->ev_gl = user_g(s, t0, s->y);
	return SS_SUCCESS;
}

static int
ns_set_event(void *state, ss_event_fn g, int direction, void *data)
{
	ns_state *s = state;
	s->ev_g = g;
	s->ev_dir = direction;
	s->ev_data = data;
	return SS_SUCCESS;
}

/* The continuous extension of the pending step at theta into out. */
static void
dense(const ns_state *s, double th, double *out)
{
	if (th >= 1.0) {
		memcpy(out, s->y1, N8 * sizeof(double));
		return;
	}
	double om = 1.0 - th;
	for (int i = 0; i < N8; i++)
		out[i] = s->y[i] + th * (s->r2[i] + om * (s->r3[i] + th * (s->r4[i] + om * s->r5[i])));
}

/* The stepper's event g on the extension at theta (y: room for the state).
 * A section on one component (ss_event_component, the sweeps' and the
 * section's) evaluates that component of the extension alone: the same
 * arithmetic as dense()'s for it, so the same value bit for bit. */
static double
ev_at(const ns_state *s, double th, double *y)
{
	if (s->ev_g == ss_event_component) {
		size_t i = *(const size_t *)s->ev_data;
		if (th >= 1.0)
			return s->y1[i];
		double om = 1.0 - th;
		return s->y[i] + th * (s->r2[i] + om * (s->r3[i] + th * (s->r4[i] + om * s->r5[i])));
	}
	dense(s, th, y);
	return user_g(s, s->t_n + th * s->hs, y);
}

/* The method's own step of length tau from (t_n, y_n) in the current mode
 * (5 evaluations; tau = 0: y_n). */
static int
partial(ns_state *s, double tau, double *out)
{
	if (!(tau > 0)) {
		memcpy(out, s->y, N8 * sizeof(double));
		return SS_SUCCESS;
	}
	int st = ss_dp5_stages(&s->msys[s->mode], s->t_n, s->y, s->k1, tau, &s->w);
	s->rhs_evals += 5;
	if (st != SS_SUCCESS)
		return st;
	ss_dp5_combine(N8, s->y, s->k1, &s->w, tau, out);
	return ss_all_finite(out, N8) ? SS_SUCCESS : SS_ENONFINITE;
}

/* ---- the first sign change of a polynomial on [0, 1] ------------------- */

static double
horner(const double *a, int n, double x)
{
	double v = a[n];
	for (int j = n - 1; j >= 0; j--)
		v = v * x + a[j];
	return v;
}

/* First bracket [lo, hi] with p(lo) > 0 >= p(hi) of the polynomial whose
 * Bernstein coefficients on [lo, hi] are b[0..n]; 1 found, 0 none. */
static int
first_change(const double *b, int n, double lo, double hi, int depth, double *blo, double *bhi)
{
	int changes = 0, allpos = 1;
	for (int i = 0; i <= n; i++) {
		allpos &= b[i] > 0;
		if (i && (b[i] > 0) != (b[i - 1] > 0))
			changes++;
	}
	if (allpos)
		return 0;
	if (!(b[0] > 0)) {
		*blo = *bhi = lo;
		return 1;
	}
	/* one sign change (then b[n] <= 0): exactly one root in (lo, hi] */
	if (changes == 1 || (depth >= MAX_DEPTH && !(b[n] > 0))) {
		*blo = lo;
		*bhi = hi;
		return 1;
	}
	if (depth >= MAX_DEPTH)
		return 0;
	/* de Casteljau at 1/2 */
	double l[5], r[5], t[5];
	memcpy(t, b, (size_t)(n + 1) * sizeof(double));
	for (int k = 0; k <= n; k++) {
		l[k] = t[0];
		r[n - k] = t[n - k];
		for (int i = 0; i < n - k; i++)
			t[i] = 0.5 * (t[i] + t[i + 1]);
	}
	double mid = 0.5 * (lo + hi);
	if (first_change(l, n, lo, mid, depth + 1, blo, bhi))
		return 1;
	return first_change(r, n, mid, hi, depth + 1, blo, bhi);
}

/* The first theta in [0, 1] where a[0] + a[1] th + ... + a[n] th^n, positive
 * at 0 unless it says otherwise, falls to <= 0: 1 with the bracket
 * [*lo, *th] refined to a few ulps (p(*th) <= 0), 0 for none. */
static int
poly_root(const double *a, int n, double *lo, double *th)
{
	/* w[n][i][j] = C(i, j) / C(n, j): the power basis to Bernstein's on
	 * [0, 1]; the quotients folded by the compiler (correctly rounded, as
	 * the division at run time was: the same coefficients bit for bit) */
	static const double w[5][5][5] = {
		{ { 1.0 / 1.0, 0, 0, 0, 0 },
		  { 0, 0, 0, 0, 0 },
		  { 0, 0, 0, 0, 0 },
		  { 0, 0, 0, 0, 0 },
		  { 0, 0, 0, 0, 0 } },
		{ { 1.0 / 1.0, 0, 0, 0, 0 },
		  { 1.0 / 1.0, 1.0 / 1.0, 0, 0, 0 },
		  { 0, 0, 0, 0, 0 },
		  { 0, 0, 0, 0, 0 },
		  { 0, 0, 0, 0, 0 } },
		{ { 1.0 / 1.0, 0, 0, 0, 0 },
		  { 1.0 / 1.0, 1.0 / 2.0, 0, 0, 0 },
		  { 1.0 / 1.0, 2.0 / 2.0, 1.0 / 1.0, 0, 0 },
		  { 0, 0, 0, 0, 0 },
		  { 0, 0, 0, 0, 0 } },
		{ { 1.0 / 1.0, 0, 0, 0, 0 },
		  { 1.0 / 1.0, 1.0 / 3.0, 0, 0, 0 },
		  { 1.0 / 1.0, 2.0 / 3.0, 1.0 / 3.0, 0, 0 },
		  { 1.0 / 1.0, 3.0 / 3.0, 3.0 / 3.0, 1.0 / 1.0, 0 },
		  { 0, 0, 0, 0, 0 } },
		{ { 1.0 / 1.0, 0, 0, 0, 0 },
		  { 1.0 / 1.0, 1.0 / 4.0, 0, 0, 0 },
		  { 1.0 / 1.0, 2.0 / 4.0, 1.0 / 6.0, 0, 0 },
		  { 1.0 / 1.0, 3.0 / 4.0, 3.0 / 6.0, 1.0 / 4.0, 0 },
		  { 1.0 / 1.0, 4.0 / 4.0, 6.0 / 6.0, 4.0 / 4.0, 1.0 / 1.0 } },
	};
	double b[5];
	/* n a constant in each branch: the loops unrolled, the same sums */
#define TO_BERNSTEIN(N)                                         \
	for (int i = 0; i <= (N); i++) {                        \
		b[i] = 0;                                       \
		for (int j = 0; j <= i; j++)                    \
			b[i] += w[(N)][i][j] * a[j];            \
	}
	switch (n) {
	case 4: TO_BERNSTEIN(4) break;
	case 3: TO_BERNSTEIN(3) break;
	case 2: TO_BERNSTEIN(2) break;
	default: TO_BERNSTEIN(n) break;
	}
#undef TO_BERNSTEIN
	double x0, x1;
	if (!first_change(b, n, 0.0, 1.0, 0, &x0, &x1))
		return 0;
	if (x1 <= x0) {
		*lo = *th = x0;
		return 1;
	}
	/* Illinois on [x0, x1]: f0 > 0 >= f1 */
	double f0 = horner(a, n, x0), f1 = horner(a, n, x1);
	int side = 0;
	for (int it = 0; it < 200 && x1 - x0 > 4 * DBL_EPSILON * x1 && f1 != 0; it++) {
		double x = x1 - f1 * (x1 - x0) / (f1 - f0);
		if (!(x > x0 && x < x1))
			x = 0.5 * (x0 + x1);
		double fx = horner(a, n, x);
		if (fx > 0) {
			x0 = x;
			f0 = fx;
			if (side == -1)
				f1 *= 0.5;
			side = -1;
		} else {
			x1 = x;
			f1 = fx;
			if (side == 1)
				f0 *= 0.5;
			side = 1;
		}
	}
	*lo = x0;
	*th = x1;
	return 1;
}

/* The first switch in the pending step (its guards on the extension). */
static void
find_switch(ns_state *s)
{
	s->sw_found = 0;
	for (int k = 0; k < s->ng; k++) {
		/* the guard along the extension, a[0] + a[1] th + ... + a[4] th^4 */
		double a[5] = { s->gc0[k], 0, 0, 0, 0 };
		for (int q = 0; q < s->nz[k]; q++) {
			int i = s->nzi[k][q];
			double c = s->gc[k][i];
			a[0] += c * s->y[i];
			a[1] += c * (s->r2[i] + s->r3[i]);
			a[2] += c * (s->r4[i] + s->r5[i] - s->r3[i]);
			a[3] += c * -(s->r4[i] + 2.0 * s->r5[i]);
			a[4] += c * s->r5[i];
		}
		int o = s->order[k];
		double lo, th;
		int found = poly_root(a + o, 4 - o, &lo, &th);
		/* g(y1) from its nonzero terms: only its sign is used */
		double g1 = s->gc0[k];
		for (int q = 0; q < s->nz[k]; q++)
			g1 += s->gc[k][s->nzi[k][q]] * s->y1[s->nzi[k][q]];
		if (!found && !(g1 > 0)) {
			/* the quartic's end and the state's differ in rounding */
			found = 1;
			lo = th = 1.0;
		}
		if (found && (!s->sw_found || th < s->sw_th)) {
			s->sw_found = 1;
			s->sw_guard = k;
			s->sw_lo = lo;
			s->sw_th = th;
		}
	}
}

/* ---- steps ------------------------------------------------------------- */

static int
f_n(ns_state *s, char *reason, size_t len)
{
	if (s->have_k1)
		return SS_SUCCESS;
	int st = s->msys[s->mode].rhs(s->t_n, s->y, s->k1, (void *)s->p);
	s->rhs_evals++;
	if (st != SS_SUCCESS)
		return ss_onestep_failed(reason, len, "the right-hand side", st);
	s->have_k1 = 1;
	return SS_SUCCESS;
}

/* The next accepted step from (t_n, y_n) in the current mode: y1, k7, the
 * extension's coefficients and the first switch in it. */
static int
take_step(ns_state *s, char *reason, size_t len)
{
	int st = f_n(s, reason, len);
	if (st != SS_SUCCESS)
		return st;
	const ss_system *ms = &s->msys[s->mode];
	for (int tries = 0;; tries++) {
		double h = s->h;
		if (s->cfg.h_max > 0 && h > s->cfg.h_max)
			h = s->cfg.h_max;
		if (tries >= MAX_REJECT || !(s->t_n + h > s->t_n)) {
			ss_msg(reason, len, "%s: step size too small (h = %g) in mode %s",
			       "nonsmooth-dopri5", h, ss_nonsmooth_mode_name(s->mode));
			return SS_ESOLVER;
		}
		if ((st = ss_dp5_stages(ms, s->t_n, s->y, s->k1, h, &s->w)) != SS_SUCCESS)
			return ss_onestep_failed(reason, len, "the right-hand side", st);
		ss_dp5_combine(N8, s->y, s->k1, &s->w, h, s->y1);
		if ((st = ms->rhs(s->t_n + h, s->y1, s->k7, ms->params)) != SS_SUCCESS)
			return ss_onestep_failed(reason, len, "the right-hand side", st);
		s->rhs_evals += 6;
		double err = ss_dp5_error(N8, s->k1, &s->w, s->k7, s->y1, h, s->cfg.rtol,
					  s->cfg.atol, NULL);
		double hn;
		int ok = ss_pi_judge(&s->pi, h, err, &hn);
		s->h = hn;
		if (ok == 1) {
			s->hs = h;
			s->last_h = h;
			break;
		}
	}
	for (int i = 0; i < N8; i++) {
		s->r2[i] = s->y1[i] - s->y[i];
		s->r3[i] = s->hs * s->k1[i] - s->r2[i];
		s->r4[i] = s->r2[i] - s->hs * s->k7[i] - s->r3[i];
		s->r5[i] = s->hs * (dd1 * s->k1[i] + dd3 * s->w.k3[i] + dd4 * s->w.k4[i]
				    + dd5 * s->w.k5[i] + dd6 * s->w.k6[i] + dd7 * s->k7[i]);
	}
	s->pending = 1;
	s->th_cur = 0.0;
	s->steps++;
	find_switch(s);
	return SS_SUCCESS;
}

/* The first crossing of the stepper's event in (th_cur, th_end] of the
 * pending step: 1 with its polished state at *te, ye; *th_far the far end of
 * its bracket on the extension (where the search goes on from). */
static int
find_event(ns_state *s, double th_end, double *te, double *ye, double *th_far, int *status)
{
	*status = SS_SUCCESS;
	if (!s->ev_g || !(th_end > s->th_cur))
		return 0;
	double tl = s->th_cur, gl = s->ev_gl, *y = s->tmp;
	for (int j = 1; j <= EV_NODES; j++) {
		double tr = j == EV_NODES ? th_end : s->th_cur + (th_end - s->th_cur) * j / EV_NODES;
		double gr = ev_at(s, tr, y);
		if (ss_event_crossed(s->ev_dir, gl, gr)) {
			/* Illinois on psi = sign * g(extension): psi(a) < 0 <= psi(b) */
			double sg = gl < 0 ? 1.0 : -1.0, a = tl, b = tr, fa = sg * gl, fb = sg * gr;
			int side = 0;
			for (int it = 0; it < 200 && b - a > 4 * DBL_EPSILON * b && fb != 0; it++) {
				double c = b - fb * (b - a) / (fb - fa);
				if (!(c > a && c < b))
					c = 0.5 * (a + b);
				double fc = sg * ev_at(s, c, y);
				if (fc >= 0) {
					b = c;
					fb = fc;
					if (side == 1)
						fa *= 0.5;
					side = 1;
				} else {
					a = c;
					fa = fc;
					if (side == -1)
						fb *= 0.5;
					side = -1;
				}
			}
			/* Newton on the method's solution, slope from the extension */
			double d = fmax(1e-7, 4 * (b - a)), ta = fmax(tl, b - d), tb = fmin(tr, b + d);
			double g0 = ev_at(s, ta, y);
			double slope = (ev_at(s, tb, y) - g0) / ((tb - ta) * s->hs);
			double tau = b * s->hs;
			int st = partial(s, tau, ye);
			if (st != SS_SUCCESS) {
				*status = st;
				return 0;
			}
			double ge = user_g(s, s->t_n + tau, ye);
			if (slope != 0 && isfinite(slope)) {
				double tau1 = tau - ge / slope;
				if (tau1 > tl * s->hs && tau1 <= tr * s->hs && tau1 != tau) {
					tau = tau1;
					if ((st = partial(s, tau, ye)) != SS_SUCCESS) {
						*status = st;
						return 0;
					}
				}
			}
			*te = s->t_n + tau;
			*th_far = b;
			return 1;
		}
		tl = tr;
		gl = gr;
	}
	return 0;
}

/* Make the switch found in the pending step: locate it on the method's
 * solution, decide the new mode, restart there. */
static int
do_switch(ns_state *s, char *reason, size_t len)
{
	int k = s->sw_guard, st;
	double tau = s->sw_th * s->hs, *ye = s->tmp;
	if ((st = partial(s, tau, ye)) != SS_SUCCESS)
		return ss_onestep_failed(reason, len, "the right-hand side", st);
	/* Newton on the method's solution with the guard's exact slope c.f,
	 * kept within the step, until the guard is zero to rounding: the
	 * extension's root is within its own error of the method's, and a
	 * shallow crossing (the borderline case) needs more than one step to
	 * bring the residual down to the rounding the decision allows. */
	for (int it = 0; it < NEWTON_MAX; it++) {
		double g = lin(s->gc[k], s->gc0[k], ye), gs = fabs(s->gc0[k]), f[N8];
		for (int i = 0; i < N8; i++)
			gs += fabs(s->gc[k][i] * ye[i]);
		if (fabs(g) <= 4 * DBL_EPSILON * gs)
			break;
		if ((st = s->msys[s->mode].rhs(s->t_n + tau, ye, f, (void *)s->p)) != SS_SUCCESS)
			return ss_onestep_failed(reason, len, "the right-hand side", st);
		s->rhs_evals++;
		double slope = lin(s->gc[k], 0.0, f);
		if (!(slope != 0) || !isfinite(slope))
			break;
		double tau1 = fmin(s->hs, fmax(0.0, tau - g / slope));
		if (tau1 == tau)
			break;
		tau = tau1;
		if ((st = partial(s, tau, ye)) != SS_SUCCESS)
			return ss_onestep_failed(reason, len, "the right-hand side", st);
	}
	/* what the guard that fired says is zero */
	unsigned zero;
	switch (s->mode) {
	case SS_NS_SLIP_POS: case SS_NS_SLIP_NEG: zero = k == 0 ? SS_NS_ZERO_U : SS_NS_ZERO_N; break;
	case SS_NS_STICK: zero = k == 0 ? SS_NS_ZERO_GP : SS_NS_ZERO_GM; break;
	default: zero = SS_NS_ZERO_N; break;
	}
	int order[SS_NS_MAX_GUARDS], graze = 0, from = s->mode;
	double t_new = s->t_n + tau;
	int m = ss_nonsmooth_decide_zero(s->p, ye, zero, order, &graze);
	memcpy(s->y, ye, N8 * sizeof(double));
	if (tau > 0 && t_new > s->t_n)
		s->at_once = 0;
	s->t_n = t_new;
	s->pending = 0;
	set_mode(s, m, order);
	s->counts.switches[from][m]++;
	s->counts.grazings += graze;
	s->counts.t_last = t_new;
	if (++s->at_once > s->counts.max_at_once)
		s->counts.max_at_once = s->at_once;
	if (s->at_once > SS_NS_MAX_SWITCHES_AT_ONCE) {
		ss_msg(reason, len, "nonsmooth-dopri5: %ld switches at one time (Zeno?), the last "
		       "%s -> %s", s->at_once, ss_nonsmooth_mode_name(from),
		       ss_nonsmooth_mode_name(m));
		return SS_ESOLVER;
	}
	s->ev_gl = user_g(s, s->t_n, s->y);
	if (s->on_switch && s->on_switch(s->t_n, s->y, from, m, s->on_switch_data) != 0) {
		ss_msg(reason, len, "stopped by the switch hook");
		return SS_STOPPED;
	}
	return SS_SUCCESS;
}

static void
commit(ns_state *s)
{
	double *p = s->y;
	s->y = s->y1;
	s->y1 = p;
	p = s->k1;
	s->k1 = s->k7;
	s->k7 = p;
	s->have_k1 = 1;
	s->t_n += s->hs;
	s->pending = 0;
	s->at_once = 0;
	for (int k = 0; k < SS_NS_MAX_GUARDS; k++)
		s->order[k] = 0;
	s->ev_gl = user_g(s, s->t_n, s->y);
}

static int
ns_advance(void *state, double t_out, double *t, double y[], char *reason, size_t len)
{
	ns_state *s = state;
	long taken = 0;
	int st;
	for (;;) {
		if (!s->pending) {
			if (t_out <= s->t_n) {
				*t = s->t_n;
				memcpy(y, s->y, N8 * sizeof(double));
				return SS_SUCCESS;
			}
			if (taken >= s->cfg.max_steps) {
				ss_msg(reason, len, "more than max_steps = %ld steps", s->cfg.max_steps);
				st = SS_EMAXSTEPS;
				goto fail;
			}
			if (s->cfg.stop && taken && taken % SS_STOP_POLL_STEPS == 0
			    && s->cfg.stop(s->cfg.stop_data)) {
				ss_msg(reason, len, "stopped by the stop hook");
				st = SS_STOPPED;
				goto fail;
			}
			if ((st = take_step(s, reason, len)) != SS_SUCCESS)
				goto fail;
			taken++;
		}
		double th_end = s->sw_found ? s->sw_th : 1.0, te, th_far;
		int est;
		if (find_event(s, th_end, &te, y, &th_far, &est) && te <= t_out) {
			*t = te;
			s->th_cur = th_far;
			double *q = s->tmp;
			dense(s, th_far, q);
			s->ev_gl = user_g(s, s->t_n + th_far * s->hs, q);
			return SS_EVENT;
		}
		if (est != SS_SUCCESS) {
			st = ss_onestep_failed(reason, len, "the right-hand side", est);
			goto fail;
		}
		double t_end = s->t_n + th_end * s->hs;
		if (t_out <= t_end && !(s->sw_found == 0 && t_out == t_end)) {
			double th = (t_out - s->t_n) / s->hs;
			dense(s, th, y);
			*t = t_out;
			if (th > s->th_cur) {
				s->th_cur = th;
				s->ev_gl = user_g(s, t_out, y);
			}
			return SS_SUCCESS;
		}
		if (s->sw_found) {
			if ((st = do_switch(s, reason, len)) != SS_SUCCESS)
				goto fail;
		} else {
			commit(s);
			if (t_out == s->t_n) {
				*t = t_out;
				memcpy(y, s->y, N8 * sizeof(double));
				return SS_SUCCESS;
			}
		}
	}
fail:
	*t = s->t_n;
	memcpy(y, s->y, N8 * sizeof(double));
	s->pending = 0;
	return st;
}

static void
ns_stats(const void *state, ss_stepper_stats *st)
{
	const ns_state *s = state;
	memset(st, 0, sizeof *st);
	st->steps = s->steps;
	st->rhs_evals = s->rhs_evals;
	st->err_test_fails = s->pi.rejects;
	st->last_h = s->last_h;
}

static const ss_stepper_type nonsmooth_type = {
	.name = "nonsmooth-dopri5",
	.summary = "event-driven Dormand-Prince 5(4) in each mode of the nonsmooth limit",
	.cost = "6 f a step (FSAL), 11 a switch",
	.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_EVENTS | SS_STEPPER_NONSMOOTH,
	.order = 5,
	.check = ns_check, .alloc = ns_alloc, .reset = ns_reset, .advance = ns_advance,
	.stats = ns_stats, .free = ns_free, .set_event = ns_set_event,
};
const ss_stepper_type *const ss_stepper_nonsmooth = &nonsmooth_type;

int
ss_nonsmooth_stepper_counts(const ss_stepper *st, ss_ns_counts *c)
{
	const ns_state *s = ss_stepper_impl(st, ss_stepper_nonsmooth);
	if (!s || !c)
		return SS_EINVAL;
	*c = s->counts;
	return SS_SUCCESS;
}

int
ss_nonsmooth_stepper_on_switch(ss_stepper *st, ss_ns_switch_fn fn, void *data)
{
	ns_state *s = ss_stepper_impl(st, ss_stepper_nonsmooth);
	if (!s)
		return SS_EINVAL;
	s->on_switch = fn;
	s->on_switch_data = data;
	return SS_SUCCESS;
}
