/* test_basins.c -- basins of attraction and transient lengths
 * (ss_basins.h) on systems whose answers are known.
 *
 * 1. Two limit cycles and their analytic boundary.  In the plane, x' =
 *    -w y + x h(s), y' = w x + y h(s), s = x^2 + y^2, h(s) = -c (s - 1)(s
 *    - 4)(s - 9): r' = r h(r^2), theta' = w.  The cycles r = 1 and r = 3
 *    are stable (h' < 0 there), r = 2 unstable: the basin of r = 1 is the
 *    disc r < 2 (without the origin, an unstable focus: no grid point lies
 *    on it).  Section y = 0 rising (x > 0): each cycle is a 1-crossing
 *    cycle at (r, 0).  On the grid n x n over [-4, 4]^2:
 *    - every start is labelled by its own r: inner if r < 2, outer if r >
 *      2 (no exceptions: the grid's nearest point to r = 2 is 2e-3 away,
 *      and a start at distance e from the unstable cycle leaves it at rate
 *      h'(4) 2 r^2 = 120 c = 0.24 per unit time, while the integration's error,
 *      rtol 1e-10 over ~1e4 steps, is ~1e-6 << 2e-3);
 *    - hence the classified fraction matches the disc's area fraction
 *      pi 2^2 / (8 + g)^2 (the grid's n^2 cells of side g = 8 / (n - 1)
 *      tile the square [-4 - g/2, 4 + g/2]^2) within the cells the circle
 *      crosses: a curve of length P meets at most 4 (P / g + 1) cells of
 *      side g, each misassigning at most its area g^2;
 *    - exactly two attractors, both 1-crossing cycles, their points at r =
 *      1 and r = 3 within the settling tolerance's effect (tol / (1 -
 *      |mu|) relative, |mu| = exp(h'(r^2) 2 r^2 2 pi / w) = e^-0.6 at r =
 *      1: 2.2 tol, 3 tol = 3e-6 absolute at r = 3; bound 1e-5);
 *    - the result is bitwise the same on 1 and 2 threads.
 * 2. Two stable nodes: x' = x - x^3, y' = -y from y0 < 0 (never crossing
 *    the section y = 0): equilibria x = -1, 1, the boundary x = 0.  Every
 *    start is labelled by the sign of x0; the start (-1, -1) sits on x =
 *    -1 with y decaying: its checks every t_check = 1 move it by |y0|
 *    e^{-(m-1)} (1 - e^-1) over the max-norm 1 of the state, first <= tol
 *    = 1e-6 at m - 1 = ceil(ln(0.632 / 1e-6)) = 14, so its settle time
 *    (the start of the first quiet interval) is exactly 14 (ln(...) =
 *    13.357, far from an integer: an integration error of 1e-9 cannot
 *    move it).
 * 3. The transient statistics of exact exponential samples: the n
 *    quantiles tau_i = -ln(1 - (i + 1/2) / n) / kappa, censored at T: the
 *    censored MLE rate is kappa within the quantile sample's deviation
 *    from the law (its Kolmogorov distance 1 / (2n), here a relative
 *    error ~ 1 / sqrt(n) at most: bound 3 / sqrt(n_events)), the survival
 *    function S(tau_i) = (n - i - 1) / n exactly.
 * 4. A known escape rate: x' = kappa x (1 - x^2) with an oscillator whose
 *    radius follows 1 + x (u' = -w v + (rho^2 - u^2 - v^2) u, v' = w u +
 *    (rho^2 - u^2 - v^2) v, rho = 1 + x): from x0 uniform in (0, 1) the
 *    section points settle when x has reached a fixed x_s, so tau =
 *    ln(1 / x0^2 - 1) / (2 kappa) + const and S(t) = (1 + E)^(-1/2), E =
 *    e^{2 kappa (t - c)}: hazard kappa (1 - S^2), an exponential tail of
 *    rate kappa.  Fitted beyond the time where S = 0.2, the MLE lies
 *    within kappa S_fit^2 = 0.04 kappa below kappa (the hazard there)
 *    and the settle times being crossing times (every P = 2 pi / w, the
 *    start on the section) bias it up by at most kappa^2 P / 2 / (1 -
 *    kappa P / 2); tolerance: those plus 4 standard errors.
 * 5. A cycle with a slowly turning complex pair of multipliers, where the
 *    returns after a multiple of the period look settled first.  The
 *    planar cycle r = 1 of x' = -y + x (1 - s), y' = x + y (1 - s) (s = x^2 +
 *    y^2; period 2 pi, section y = 0 rising: one crossing a period, radial
 *    multiplier e^{-4 pi}) times a damped oscillator u' = -a u - b v, v' = b
 *    u - a v: the cycle's other multipliers are mu = e^{(-a +- i b) 2 pi},
 *    |mu| = 0.99 a return, turning theta = 131.6 degrees (the stickslip
 *    model's orbit at V0 = 0.01712 turns so).  A start off the cycle by (u,
 *    v) returns after k crossings by |1 - mu^k| |(u, v)|: 1.81 at k = 1 but
 *    0.163 at k = 11 (11 theta is 7.6 degrees past four turns; no k < 11 is
 *    below 0.47), so its 11-returns are within tol while its 1-returns are
 *    still ~11 tol away, for the 64 crossings of the settling run and ~180
 *    more.  Known answer: one attractor, a cycle of k = 1 crossing, period
 *    2 pi (to the integration's accuracy), at (1, 0, 0, 0) within the
 *    settling's tol / (1 - |mu|) = 1e-4; the start on the cycle itself
 *    (settled at k = 1 at once) and the spiralling ones share it.  Without
 *    the period check the spiralling starts are 11-crossing cycles (the
 *    premise is checked too: the 11-return is below tol first).
 * 6. The labels across k (ss_basins_classify on made records): a start
 *    whose record says k = 11 with 11 times the period and a start with k =
 *    1 on the same points are one attractor, of k = 1; k = 2 and k = 3 with
 *    the same time a crossing are two (neither divides the other).
 * Defects caught: labels by completion order (threads differ), a wrong
 * near-return (every start one attractor, or one per start), no
 * equilibrium test (nodes never settle), a settle time taken at the end of
 * the run instead of its start (case 2's 14), censoring ignored in the
 * rate (cases 3 and 4).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../common/check.h"

#define TWO_PI 6.283185307179586

/* ---- 1. two cycles ---- */
typedef struct { double w, c; } cyc_params;

static int
cycles_rhs(double t, const double y[], double f[], void *params)
{
	const cyc_params *p = params;
	(void)t;
	double s = y[0] * y[0] + y[1] * y[1];
	double h = -p->c * (s - 1) * (s - 4) * (s - 9);
	f[0] = -p->w * y[1] + y[0] * h;
	f[1] = p->w * y[0] + y[1] * h;
	return SS_SUCCESS;
}

static void
test_cycles(void)
{
	cyc_params prm = { .w = 1, .c = 0.002 };
	ss_system sys = { .rhs = cycles_rhs, .dim = 2, .params = &prm };
	double base[2] = { 0, 0 };
	const size_t n = 40;
	ss_basins_spec sp = SS_BASINS_SPEC_INIT;
	sp.sys = &sys;
	sp.type = ss_stepper_dopri5;
	sp.cfg.rtol = 1e-10;
	sp.cfg.atol = 1e-12;
	sp.base = base;
	sp.axis[0] = 0;
	sp.axis[1] = 1;
	sp.lo[0] = sp.lo[1] = -4;
	sp.hi[0] = sp.hi[1] = 4;
	sp.n[0] = sp.n[1] = n;
	sp.component = 1;
	sp.t_max = 5000;
	sp.t_check = 50;
	char msg[512];
	ss_basins_result *r1 = NULL, *r2 = NULL;
	double c0 = (double)clock() / CLOCKS_PER_SEC;
	int st = ss_basins_run(&sp, &r1, msg, sizeof msg);
	double c1 = (double)clock() / CLOCKS_PER_SEC;
	CHECK(st == SS_SUCCESS, "cycles: %s (%s)", msg, ss_status_name(st));
	if (st != SS_SUCCESS)
		return;
	sp.threads = 2;
	st = ss_basins_run(&sp, &r2, msg, sizeof msg);
	CHECK(st == SS_SUCCESS, "cycles, 2 threads: %s", msg);
	CHECK(r1->n_attractors == 2, "cycles: %zu attractors, want 2", r1->n_attractors);
	CHECK(r1->n_unsettled == 0 && r1->n_failed == 0, "cycles: %zu unsettled, %zu failed",
	      r1->n_unsettled, r1->n_failed);
	int inner = -1;
	for (size_t a = 0; a < r1->n_attractors; a++) {
		const ss_basin_attractor *at = &r1->attractors[a];
		double rr = hypot(at->point[0], at->point[1]);
		CHECK(at->kind == SS_SETTLE_CYCLE && at->k == 1, "cycles: attractor %zu is %s k = %ld",
		      a, ss_settle_kind_name(at->kind), at->k);
		CHECK(fabs(rr - 1) < 1e-5 || fabs(rr - 3) < 1e-5, "cycles: attractor %zu at r = %.17g",
		      a, rr);
		CHECK_CLOSE("cycles: period", at->period, TWO_PI / prm.w, 1e-6 * TWO_PI);
		if (fabs(rr - 1) < 1e-5)
			inner = (int)a;
	}
	size_t wrong = 0, n_in = 0;
	double dmin = INFINITY;
	for (size_t p = 0; p < r1->n_starts; p++) {
		double rr = hypot(r1->x[p], r1->y[p]);
		dmin = fmin(dmin, fabs(rr - 2));
		int want_inner = rr < 2;
		if ((r1->label[p] == inner) != want_inner)
			wrong++;
		n_in += r1->label[p] == inner;
	}
	CHECK(wrong == 0, "cycles: %zu starts on the wrong side of r = 2 (nearest %.3g away)",
	      wrong, dmin);
	double g = 8.0 / (double)(n - 1), L = 8 + g;
	double want = M_PI * 4 / (L * L), got = (double)n_in / (double)r1->n_starts;
	double tol = 4 * (2 * M_PI * 2 / g + 1) * g * g / (L * L);
	CHECK_CLOSE("cycles: the inner basin's fraction", got, want, tol);
	printf("cycles: %zu starts, inner fraction %.5f against the disc's %.5f (tol %.4f), "
	       "nearest start %.2e from r = 2, %.2f s CPU\n", r1->n_starts, got, want, tol, dmin,
	       c1 - c0);
	if (r2) {
		int same = r1->n_attractors == r2->n_attractors;
		for (size_t p = 0; same && p < r1->n_starts; p++)
			same = r1->label[p] == r2->label[p]
			       && memcmp(&r1->t_settle[p], &r2->t_settle[p], sizeof(double)) == 0
			       && memcmp(r1->y_end + 2 * p, r2->y_end + 2 * p, 2 * sizeof(double)) == 0
			       && r1->steps[p] == r2->steps[p];
		for (size_t a = 0; same && a < r1->n_attractors; a++)
			same = memcmp(r1->attractors[a].min, r2->attractors[a].min,
				      4 * 2 * sizeof(double)) == 0
			       && r1->attractors[a].count == r2->attractors[a].count;
		CHECK(same, "cycles: 1 and 2 threads differ");
	}
	ss_basins_result_free(r1);
	ss_basins_result_free(r2);
}

/* ---- 2. two nodes ---- */
static int
nodes_rhs(double t, const double y[], double f[], void *params)
{
	(void)t; (void)params;
	f[0] = y[0] - y[0] * y[0] * y[0];
	f[1] = -y[1];
	return SS_SUCCESS;
}

static void
test_nodes(void)
{
	ss_system sys = { .rhs = nodes_rhs, .dim = 2 };
	double base[2] = { 0, 0 };
	ss_basins_spec sp = SS_BASINS_SPEC_INIT;
	sp.sys = &sys;
	sp.type = ss_stepper_dopri5;
	sp.cfg.rtol = 1e-10;
	sp.cfg.atol = 1e-14;
	sp.base = base;
	sp.lo[0] = -1;
	sp.hi[0] = 3;     /* x0 = -1 + 4 i / 9: never 0 */
	sp.lo[1] = -1;
	sp.hi[1] = -0.1;
	sp.n[0] = 10;
	sp.n[1] = 3;
	sp.component = 1;
	sp.t_max = 200;
	sp.t_check = 1;
	char msg[512];
	ss_basins_result *r = NULL;
	int st = ss_basins_run(&sp, &r, msg, sizeof msg);
	CHECK(st == SS_SUCCESS, "nodes: %s", msg);
	if (st != SS_SUCCESS)
		return;
	CHECK(r->n_attractors == 2, "nodes: %zu attractors, want 2", r->n_attractors);
	for (size_t a = 0; a < r->n_attractors; a++)
		CHECK(r->attractors[a].kind == SS_SETTLE_EQUILIBRIUM
		      && fabs(fabs(r->attractors[a].point[0]) - 1) < 1e-6,
		      "nodes: attractor %zu is a %s at x = %.17g", a,
		      ss_settle_kind_name(r->attractors[a].kind), r->attractors[a].point[0]);
	size_t wrong = 0;
	for (size_t p = 0; p < r->n_starts; p++) {
		int l = r->label[p];
		if (l < 0 || (r->attractors[l].point[0] > 0) != (r->x[p] > 0))
			wrong++;
	}
	CHECK(wrong == 0, "nodes: %zu starts with the wrong equilibrium", wrong);
	/* start 0 is (-1, -1): settle time 14 (the header) */
	CHECK(r->x[0] == -1 && r->y[0] == -1, "nodes: start 0 at (%g, %g)", r->x[0], r->y[0]);
	CHECK_SAME("nodes: settle time of (-1, -1)", r->t_settle[0], 14.0);
	ss_basins_result_free(r);
}

/* ---- 3. statistics of exact quantiles ---- */
static void
test_stats_quantiles(void)
{
	const size_t n = 2000;
	const double kappa = 1e-4, T = 2e4;   /* S(T) = e^-2: 13.5% censored */
	double *tau = malloc(n * sizeof(double)), *st_t = malloc(n * sizeof(double)),
	       *st_s = malloc(n * sizeof(double));
	int *settled = malloc(n * sizeof(int));
	for (size_t i = 0; i < n; i++) {
		tau[i] = -log(1 - ((double)i + 0.5) / (double)n) / kappa;
		settled[i] = tau[i] <= T;
	}
	ss_transient_stats s;
	int st = ss_transient_stats_compute(tau, settled, n, T, 0.0, &s, st_t, st_s);
	CHECK(st == SS_SUCCESS, "stats: %s", ss_status_name(st));
	CHECK(s.n_censored == (size_t)(n * exp(-kappa * T) + 0.5),
	      "stats: %zu censored", s.n_censored);
	CHECK_CLOSE("stats: MLE rate", s.rate, kappa, 3 * kappa / sqrt((double)s.n_events));
	CHECK(fabs(s.rate - kappa) < s.rate_se, "stats: the quantiles' rate %.6g is more than "
	      "one standard error %.3g from %.6g", s.rate, s.rate_se, kappa);
	CHECK(s.ks_n < 0.5, "stats: KS sqrt(n) = %.3g for exact quantiles", s.ks_n);
	size_t bad = 0;
	for (size_t i = 0; i + 1 < n; i++)   /* distinct lengths: S = (n - i - 1) / n */
		if (st_t[i] < T && st_s[i] != (double)(n - i - 1) / (double)n)
			bad++;
	CHECK(bad == 0, "stats: %zu survival values wrong", bad);
	/* the censored block shares S = 0 after T */
	CHECK(st_s[n - 1] == 0 && st_t[n - 1] == T, "stats: the last survival point");
	/* the mean of the settled alone is biased low: the MLE mean is not */
	CHECK(s.mean < 1 / kappa && fabs(s.mle_mean - 1 / kappa) < 3 * s.mle_mean_se,
	      "stats: mean %.6g, MLE mean %.6g +- %.3g against %.6g", s.mean, s.mle_mean,
	      s.mle_mean_se, 1 / kappa);
	printf("stats: %zu quantiles, %zu censored: rate %.6g +- %.2g (want %.6g), KS sqrt(n) "
	       "%.3f\n", n, s.n_censored, s.rate, s.rate_se, kappa, s.ks_n);
	free(tau);
	free(st_t);
	free(st_s);
	free(settled);
}

/* ---- 4. a known escape rate ---- */
typedef struct { double kappa, w; } esc_params;

static int
escape_rhs(double t, const double y[], double f[], void *params)
{
	const esc_params *p = params;
	(void)t;
	double rho = 1 + y[0], g = rho * rho - y[1] * y[1] - y[2] * y[2];
	f[0] = p->kappa * y[0] * (1 - y[0] * y[0]);
	f[1] = -p->w * y[2] + g * y[1];
	f[2] = p->w * y[1] + g * y[2];
	return SS_SUCCESS;
}

static void
test_escape_rate(void)
{
	esc_params prm = { .kappa = 0.05, .w = 4 * M_PI };   /* P = 0.5 */
	ss_system sys = { .rhs = escape_rhs, .dim = 3, .params = &prm };
	double base[3] = { 0, 0, 0 };
	ss_basins_spec sp = SS_BASINS_SPEC_INIT;
	sp.sys = &sys;
	sp.type = ss_stepper_dopri5;
	sp.cfg.rtol = 1e-8;
	sp.cfg.atol = 1e-10;
	sp.base = base;
	sp.axis[0] = 0;
	sp.axis[1] = 1;
	sp.lo[0] = 0;
	sp.hi[0] = 1;
	sp.lo[1] = 0.5;
	sp.hi[1] = 1.5;
	sp.random = 1500;
	sp.seed = 17;
	sp.component = 2;
	sp.tol = 1e-5;
	sp.confirm = 16;
	sp.t_max = 180;   /* censors the starts with x0 below ~1e-3 */
	sp.t_check = 10;
	sp.threads = 2;
	char msg[512];
	ss_basins_result *r = NULL;
	double c0 = (double)clock() / CLOCKS_PER_SEC;
	int st = ss_basins_run(&sp, &r, msg, sizeof msg);
	double c1 = (double)clock() / CLOCKS_PER_SEC;
	CHECK(st == SS_SUCCESS, "escape: %s", msg);
	if (st != SS_SUCCESS)
		return;
	CHECK(r->n_attractors == 1, "escape: %zu attractors, want 1", r->n_attractors);
	int *settled = malloc(r->n_starts * sizeof(int));
	double *ts = malloc(r->n_starts * sizeof(double)), *ss = malloc(r->n_starts * sizeof(double));
	for (size_t p = 0; p < r->n_starts; p++)
		settled[p] = r->label[p] >= 0;
	/* t_fit where S = 0.2: the sorted lengths' 80% point */
	ss_transient_stats s;
	st = ss_transient_stats_compute(r->t_settle, settled, r->n_starts, sp.t_max, 0, &s, ts, ss);
	CHECK(st == SS_SUCCESS, "escape: stats %s", ss_status_name(st));
	double t_fit = ts[(size_t)(0.8 * (double)r->n_starts)];
	st = ss_transient_stats_compute(r->t_settle, settled, r->n_starts, sp.t_max, t_fit, &s,
					NULL, NULL);
	double k = prm.kappa, P = 2 * M_PI / prm.w;
	double lo = k - 0.04 * k - 4 * s.rate_se;
	double hi = k + k * k * P / 2 / (1 - k * P / 2) + 4 * s.rate_se;
	CHECK(s.rate >= lo && s.rate <= hi, "escape: rate %.6g +- %.3g outside [%.6g, %.6g] "
	      "(kappa %.6g)", s.rate, s.rate_se, lo, hi, k);
	CHECK(s.n_censored > 0, "escape: no start censored (the test of censoring is vacuous)");
	printf("escape: %zu starts, %zu censored at %g, tail from %.1f: %zu events, rate %.5f +- "
	       "%.5f (kappa %.5f, window [%.5f, %.5f]), KS sqrt(n) %.2f, %.2f s CPU\n",
	       r->n_starts, s.n_censored, sp.t_max, t_fit, s.n_events, s.rate, s.rate_se, k, lo, hi,
	       s.ks_n, c1 - c0);
	free(settled);
	free(ts);
	free(ss);
	ss_basins_result_free(r);
}

/* ---- 5. a turning pair of multipliers ---- */
typedef struct { double a, b; } rot_params;

static int
rot_rhs(double t, const double y[], double f[], void *params)
{
	const rot_params *p = params;
	(void)t;
	double h = 1 - (y[0] * y[0] + y[1] * y[1]);
	f[0] = -y[1] + y[0] * h;
	f[1] = y[0] + y[1] * h;
	f[2] = -p->a * y[2] - p->b * y[3];
	f[3] = p->b * y[2] - p->a * y[3];
	return SS_SUCCESS;
}

/* The crossing counts after which the k-returns of a run from y0 first
 * fall within tol, for k = 1 and k = 11 (the test's premise). */
static void
rot_first_returns(const ss_system *sys, const ss_stepper_config *cfg, const double *y0,
		  double tol, long *first1, long *first11)
{
	ss_stepper *s = ss_stepper_alloc(ss_stepper_dopri5, sys, cfg, NULL, 0);
	size_t comp = 1;
	double ring[12][4], t = 0, y[4];
	*first1 = *first11 = -1;
	ss_stepper_set_event(s, ss_event_component, SS_EVENT_RISING, &comp);
	ss_stepper_reset(s, 0, y0);
	for (long j = 0; j < 5000 && *first1 < 0;) {
		if (ss_stepper_advance(s, 1e9, &t, y) != SS_EVENT)
			break;
		memcpy(ring[j % 12], y, sizeof y);
		if (j >= 1 && *first1 < 0) {
			double d = 0;
			for (int c = 0; c < 4; c++)
				d = fmax(d, fabs(y[c] - ring[(j - 1) % 12][c]));
			if (d <= tol)
				*first1 = j;
		}
		if (j >= 11 && *first11 < 0) {
			double d = 0;
			for (int c = 0; c < 4; c++)
				d = fmax(d, fabs(y[c] - ring[(j - 11) % 12][c]));
			if (d <= tol)
				*first11 = j;
		}
		j++;
	}
	ss_stepper_free(s);
}

static void
test_rotating(void)
{
	const double theta = 131.6 * M_PI / 180;
	rot_params prm = { .a = -log(0.99) / TWO_PI, .b = theta / TWO_PI };
	ss_system sys = { .rhs = rot_rhs, .dim = 4, .params = &prm };
	double base[4] = { 1, 0, 0, 0 };
	ss_basins_spec sp = SS_BASINS_SPEC_INIT;
	sp.sys = &sys;
	sp.type = ss_stepper_dopri5;
	sp.cfg.rtol = 1e-11;
	sp.cfg.atol = 1e-13;
	sp.base = base;
	sp.axis[0] = 2;
	sp.axis[1] = 3;
	sp.lo[0] = sp.lo[1] = 0;
	sp.hi[0] = sp.hi[1] = 0.02;
	sp.n[0] = sp.n[1] = 3;   /* start 0: on the cycle */
	sp.component = 1;
	sp.t_max = 2e4;
	char msg[512];
	/* the premise: the 11-returns look settled long before the 1-returns */
	double y0[4] = { 1, 0, 0.02, 0.01 };
	long f1, f11;
	rot_first_returns(&sys, &sp.cfg, y0, sp.tol, &f1, &f11);
	CHECK(f11 > 0 && f1 > f11 + sp.confirm, "rotating: premise: 11-returns within tol from "
	      "crossing %ld, 1-returns from %ld (want > %ld crossings later)", f11, f1, sp.confirm);
	ss_basins_result *r1 = NULL, *r2 = NULL;
	int st = ss_basins_run(&sp, &r1, msg, sizeof msg);
	CHECK(st == SS_SUCCESS, "rotating: %s", msg);
	if (st != SS_SUCCESS)
		return;
	sp.threads = 2;
	st = ss_basins_run(&sp, &r2, msg, sizeof msg);
	CHECK(st == SS_SUCCESS, "rotating, 2 threads: %s", msg);
	CHECK(r1->n_attractors == 1 && r1->n_unsettled == 0 && r1->n_failed == 0,
	      "rotating: %zu attractors, %zu unsettled, %zu failed (want 1, 0, 0)",
	      r1->n_attractors, r1->n_unsettled, r1->n_failed);
	for (size_t p = 0; p < r1->n_starts; p++)
		CHECK(r1->label[p] == 0 && r1->k[p] == 1, "rotating: start %zu (%g, %g): label %d, "
		      "k = %ld (want 0, 1)", p, r1->x[p], r1->y[p], r1->label[p], r1->k[p]);
	if (r1->n_attractors >= 1) {
		const ss_basin_attractor *at = &r1->attractors[0];
		CHECK(at->kind == SS_SETTLE_CYCLE && at->k == 1, "rotating: the attractor is %s k = "
		      "%ld", ss_settle_kind_name(at->kind), at->k);
		/* the period: a crossing time located to ~rtol over t ~ 1e4 */
		CHECK_CLOSE("rotating: period", at->period, TWO_PI, 1e-7 * TWO_PI);
		double off = fmax(fmax(fabs(at->point[0] - 1), fabs(at->point[1])),
				  fmax(fabs(at->point[2]), fabs(at->point[3])));
		CHECK(off < sp.tol / (1 - 0.99), "rotating: the point is %.3g from (1, 0, 0, 0)", off);
	}
	if (r2) {
		int same = r1->n_attractors == r2->n_attractors;
		for (size_t p = 0; same && p < r1->n_starts; p++)
			same = r1->label[p] == r2->label[p] && r1->k[p] == r2->k[p]
			       && memcmp(&r1->t_settle[p], &r2->t_settle[p], sizeof(double)) == 0
			       && memcmp(r1->y_end + 4 * p, r2->y_end + 4 * p, 4 * sizeof(double)) == 0;
		CHECK(same, "rotating: 1 and 2 threads differ");
	}
	printf("rotating: %zu starts, premise 11-returns from crossing %ld, 1-returns from %ld; "
	       "k = %ld, period %.12g\n", r1->n_starts, f11, f1,
	       r1->n_attractors ? r1->attractors[0].k : -1,
	       r1->n_attractors ? r1->attractors[0].period : NAN);
	ss_basins_result_free(r1);
	ss_basins_result_free(r2);
}

/* ---- 6. labels across k ---- */
static void
test_labels_across_k(void)
{
	ss_system sys = { .rhs = rot_rhs, .dim = 2 };
	double base[2] = { 0, 0 };
	ss_basins_spec sp = SS_BASINS_SPEC_INIT;
	sp.sys = &sys;
	sp.type = ss_stepper_dopri5;
	sp.base = base;
	sp.n[0] = 1;
	sp.n[1] = 2;
	const size_t rl = SS_BASINS_RECORD_LEN(2);
	double rec[2 * SS_BASINS_RECORD_LEN(2)];
	const double fp[8] = { 1, 2, 1, 2, 1, 2, 1, 2 };   /* min, max, mean, point */
	const long ks[2][2] = { { 11, 1 }, { 2, 3 } };
	const size_t want_n[2] = { 1, 2 };
	const long want_k[2] = { 1, 2 };
	for (int c = 0; c < 2; c++) {
		for (size_t p = 0; p < 2; p++) {
			double *q = rec + p * rl;
			for (size_t i = 0; i < rl; i++)
				q[i] = 0;
			q[SS_BR_INDEX] = (double)p;
			q[SS_BR_KIND] = SS_SETTLE_CYCLE;
			q[SS_BR_K] = (double)ks[c][p];
			q[SS_BR_PERIOD] = 7.5 * (double)ks[c][p];
			memcpy(q + SS_BR_FP, fp, sizeof fp);
		}
		ss_basins_result *r = NULL;
		char msg[256];
		int st = ss_basins_classify(&sp, rec, &r, msg, sizeof msg);
		CHECK(st == SS_SUCCESS, "labels: %s", msg);
		if (st != SS_SUCCESS)
			continue;
		CHECK(r->n_attractors == want_n[c] && r->attractors[0].k == want_k[c]
		      && r->attractors[0].period == 7.5 * (double)want_k[c],
		      "labels: k = %ld and %ld: %zu attractors, the first k = %ld period %g (want %zu, "
		      "k = %ld)", ks[c][0], ks[c][1], r->n_attractors, r->attractors[0].k,
		      r->attractors[0].period, want_n[c], want_k[c]);
		ss_basins_result_free(r);
	}
}

/* ---- bad input and the stop hook ---- */
static int
stop_now(void *data)
{
	(void)data;
	return 1;
}

static void
test_checks(void)
{
	cyc_params prm = { .w = 1, .c = 0.02 };
	ss_system sys = { .rhs = cycles_rhs, .dim = 2, .params = &prm };
	double base[2] = { 0, 0 };
	ss_basins_spec sp = SS_BASINS_SPEC_INIT;   /* the macro against the function: test_api */
	sp.sys = &sys;
	sp.type = ss_stepper_dopri5;
	sp.base = base;
	sp.lo[0] = sp.lo[1] = -4;
	sp.hi[0] = sp.hi[1] = 4;
	sp.n[0] = sp.n[1] = 4;
	sp.component = 1;
	sp.t_max = 100;
	char msg[256];
	CHECK(ss_basins_check(&sp, msg, sizeof msg) == SS_SUCCESS, "a good spec: %s", msg);
	ss_basins_spec b = sp;
	b.axis[1] = 0;
	CHECK(ss_basins_check(&b, msg, sizeof msg) == SS_EINVAL && strstr(msg, "axes"),
	      "same axes: %s", msg);
	b = sp;
	b.tol = 1;
	CHECK(ss_basins_check(&b, msg, sizeof msg) == SS_EINVAL && strstr(msg, "tol"), "tol: %s",
	      msg);
	b = sp;
	b.type = ss_stepper_rk4;   /* has events: fine */
	CHECK(ss_basins_check(&b, msg, sizeof msg) == SS_SUCCESS, "rk4: %s", msg);
	b = sp;
	b.hi[0] = -5;
	CHECK(ss_basins_check(&b, msg, sizeof msg) == SS_EINVAL && strstr(msg, "range"),
	      "range: %s", msg);
	b = sp;
	b.stop = stop_now;
	b.threads = 2;
	ss_basins_result *r = (ss_basins_result *)&b;   /* must come back NULL */
	int st = ss_basins_run(&b, &r, msg, sizeof msg);
	CHECK(st == SS_STOPPED && r == NULL, "stop: %s, result %p", ss_status_name(st), (void *)r);
}

int
main(void)
{
	test_checks();
	test_nodes();
	test_stats_quantiles();
	test_cycles();
	test_escape_rate();
	test_rotating();
	test_labels_across_k();
	return check_done("test_basins");
}
