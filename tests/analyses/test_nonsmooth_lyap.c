/* test_nonsmooth_lyap.c -- the time-average Lyapunov spectrum of the limit
 * eps -> 0 (ss_nonsmooth_lyapunov): known answers first, then the smooth
 * model at small eps.
 *
 * 1. A stable periodic orbit of the limit (V0 = 0.02, one stick phase a
 *    period), Newton's orbit (ss_nonsmooth_orbit_solve, rtol 1e-11) and its
 *    Floquet exponents against the time average started on the orbit with
 *    dt_ortho = the period: each interval's tangent map is then the
 *    monodromy matrix M, and the re-orthonormalisation is the QR iteration
 *    on M, whose leading j-dimensional subspace converges geometrically,
 *    as |mu_{j+1} / mu_j|^n, where the moduli differ.  At the pair
 *    boundaries j = 3, 5 (|mu_4 / mu_3| = e^{(lambda_4 - lambda_3) T} =
 *    0.956: 1.6e-10 after the first half of 1000 periods) and j = 7 the
 *    second half's partial sums sum_{i<=j} lambda_i are exact but for the
 *    integration: M computed at rtol 1e-9 is within ~100 rtol of the
 *    truth relative (as nonsmooth_orbit.c's resolution), so each
 *    ln|mu_i| within ~100 rtol a period, lambda_i within 100 rtol / T:
 *    tolerance j x 100 rtol / T_orbit (+ the Floquet exponents' own
 *    100 x 1e-11 / T).  (j = 1 converges at |mu_2| = 0.9946 a period: not
 *    tested alone.)  lambda_8 = -inf exactly (a projection a period).
 *    Catches: a missing projection at stick entry (lambda_8 finite, the
 *    7-volume wrong), a saltation applied to the wrong vectors, segments
 *    started at the wrong state or time.
 * 2. The limit's steady sliding at V0 = 0.05 (slip+, no switch): the
 *    exponents are the real parts of J_slip+(y*)'s eigenvalues; the same
 *    partial sums at the boundaries between distinct real parts, all 8
 *    finite (lambda_8 by the 8-dimensional rule, exactly tr J - sum of
 *    the QR's seven).  Tolerance: the tangent map over dt_ortho by rk8pd
 *    at rtol 1e-9, ~100 rtol relative per interval: j x 100 rtol /
 *    dt_ortho.
 * 3. The sum rule of the seven (docs/nonsmooth.md): sum_{i<=7} lambda_i
 *    against the adjoint's 7-volume rate, two integrations of one rk8pd
 *    system.  Each accepted step adds at most err_target = atol + rtol
 *    max|z| (|z| <= e^{max_log_spread} within an interval: the vectors
 *    start orthonormal) to either, so |residual| <= (steps / T) x
 *    err_target x 2 (the two sides).  Catches (checked by mutation): the
 *    adjoint left unchanged at stick entry (residual -0.275 at V0 = 0.02);
 *    no projection at stick entry (every check of 1 and 4 fails).
 * 4. Against the smooth model at eps = 1e-5 (dopri5-exp, the default
 *    time average) with the same window: at V0 = 0.02 (periodic; both from
 *    the limit's orbit point, T = 2e4) and V0 = 0.002 (chaotic; both from
 *    the zero state after 1e3, T = 5e4), each of lambda_1..7 within 4
 *    combined standard errors (batch means, z = 4: 7 comparisons a case,
 *    a calibrated error bar exceeds 4 sigma with probability 6e-5 each;
 *    at V0 = 0.002 the batch means are calibrated, docs/table1.md) plus
 *    the smooth model's own distance to the limit, ~150 eps |lambda|
 *    relative at eps = 1e-5 (docs/nonsmooth.md's Floquet table): 1.5e-3
 *    |lambda|.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "../common/check.h"

#define N8 SS_MODEL_DIM

static double
section_v1(double t, const double y[], void *data)
{
	(void)t;
	(void)data;
	return y[SS_V1];
}

/* The sum rule's bound (3, above) for the result r of a run at cfg. */
static double
sum_rule_bound(const ss_lyap_result *r, const ss_ns_flow_info *inf, const ss_stepper_config *cfg)
{
	double T = r->t_end - r->t_start;
	double target = cfg->atol + cfg->rtol * exp(r->max_log_spread);
	return 2.0 * (double)inf->var_steps / T * target;
}

/* V0 = 0.02's period-1 orbit of the limit, from the 60th crossing of the
 * zero state (as test_nonsmooth_floquet.c) */
static ss_orbit_result *
orbit_002(ss_params *p)
{
	ss_params_default(p);
	p->v0 = 0.02;
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.rtol = 1e-11;
	cfg.atol = 1e-13;
	ss_system sys = ss_nonsmooth_system(p);
	char msg[256] = "";
	ss_stepper *s = ss_stepper_alloc(ss_stepper_nonsmooth, &sys, &cfg, msg, sizeof msg);
	CHECK(s != NULL, "alloc %s", msg);
	if (!s)
		return NULL;
	double y[N8] = { 0 }, t = 0;
	ss_stepper_set_event(s, section_v1, SS_EVENT_RISING, NULL);
	ss_stepper_reset(s, 0.0, y);
	int st = SS_SUCCESS;
	for (int i = 0; i < 60 && st == SS_SUCCESS; i++)
		st = ss_stepper_advance(s, 1e6, &t, y) == SS_EVENT ? SS_SUCCESS : SS_ESOLVER;
	ss_stepper_free(s);
	y[SS_V1] = 0.0;
	ss_orbit_spec sp = SS_ORBIT_SPEC_INIT;
	sp.index = SS_V1;
	ss_orbit_result *r = NULL;
	st = ss_nonsmooth_orbit_solve(p, &cfg, &sp, y, 1, 1e3, &r, msg, sizeof msg);
	CHECK(st == SS_SUCCESS, "orbit at V0 = 0.02: %d %s", st, msg);
	if (st != SS_SUCCESS) {
		ss_orbit_result_free(r);
		return NULL;
	}
	return r;
}

static void
test_floquet(void)
{
	ss_params p;
	ss_orbit_result *o = orbit_002(&p);
	if (!o)
		return;
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.rtol = 1e-9;
	cfg.atol = 1e-11;
	ss_lyap_spec sp = SS_LYAP_SPEC_INIT(N8);
	sp.t_transient = 0;
	sp.dt_ortho = o->period;
	sp.t_total = 1000 * o->period;
	ss_lyap_result *r = NULL;
	ss_ns_flow_info inf;
	char msg[512] = "";
	int st = ss_nonsmooth_lyapunov(&p, &cfg, &sp, o->x, NULL, NULL, &r, &inf, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && r, "time average on the orbit: %d %s", st, msg);
	if (!r) {
		ss_orbit_result_free(o);
		return;
	}
	CHECK(inf.switches == 2000 && inf.sticks == 1000,
	      "a stick entry and exit a period: %ld switches, %ld sticks in 1000 periods",
	      inf.switches, inf.sticks);
	CHECK(isinf(r->exponents[7]) && r->exponents[7] < 0 && r->se[7] == 0,
	      "lambda_8 = %.17g must be -inf (a projection a period)", r->exponents[7]);
	const int js[3] = { 3, 5, 7 };
	for (int q = 0; q < 3; q++) {
		int j = js[q];
		double a = 0, b = 0;
		for (int i = 0; i < j; i++) {
			a += r->second_half[i];
			b += o->exponents[i];
		}
		double tol = j * 100.0 * (cfg.rtol + 1e-11) / o->period;
		CHECK_CLOSE("second half's sum lambda_1..j = Floquet's", a, b, tol);
		printf("floquet V0 = 0.02: sum_{i<=%d} %.12e (Floquet %.12e, diff %.2e, tol %.2e)\n",
		       j, a, b, a - b, tol);
	}
	double bound = sum_rule_bound(r, &inf, &cfg);
	CHECK(fabs(r->sum_residual) <= bound, "sum rule of the seven: residual %.17g > %.3g",
	      r->sum_residual, bound);
	printf("floquet V0 = 0.02: sum rule residual %.3g (bound %.3g), mean_div %.9e\n",
	       r->sum_residual, bound, r->mean_div);
	ss_lyap_result_free(r);
	ss_orbit_result_free(o);
}

/* The limit's equilibrium in slip+ at p (Newton on mode slip+'s field). */
static int
slip_equilibrium(const ss_params *p, double y[N8], double J[N8 * N8])
{
	memset(y, 0, N8 * sizeof(double));
	for (int it = 0; it < 30; it++) {
		double f[N8];
		ss_nonsmooth_mode_rhs(SS_NS_SLIP_POS, p, y, f);
		ss_nonsmooth_mode_jac(SS_NS_SLIP_POS, p, y, J);
		gsl_matrix_view A = gsl_matrix_view_array(J, N8, N8);
		gsl_matrix *LU = gsl_matrix_alloc(N8, N8);
		gsl_matrix_memcpy(LU, &A.matrix);
		gsl_permutation *pm = gsl_permutation_alloc(N8);
		gsl_vector_view b = gsl_vector_view_array(f, N8);
		gsl_vector *dx = gsl_vector_alloc(N8);
		int sg;
		gsl_linalg_LU_decomp(LU, pm, &sg);
		gsl_linalg_LU_solve(LU, pm, &b.vector, dx);
		for (int i = 0; i < N8; i++)
			y[i] -= gsl_vector_get(dx, i);
		gsl_matrix_free(LU);
		gsl_permutation_free(pm);
		gsl_vector_free(dx);
	}
	ss_nonsmooth_mode_jac(SS_NS_SLIP_POS, p, y, J);
	return ss_nonsmooth_mode_of(p, y);
}

static int
cmp_desc(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? 1 : x > y ? -1 : 0;
}

static void
test_fixed_point(void)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = 0.05;
	double y[N8], J[N8 * N8];
	int mode = slip_equilibrium(&p, y, J);
	CHECK(mode == SS_NS_SLIP_POS, "V0 = 0.05's equilibrium slips forward (mode %s)",
	      ss_nonsmooth_mode_name(mode));
	double re[N8], tr = 0;
	{
		double Jc[N8 * N8];
		memcpy(Jc, J, sizeof Jc);
		gsl_matrix_view A = gsl_matrix_view_array(Jc, N8, N8);
		gsl_vector_complex *ev = gsl_vector_complex_alloc(N8);
		gsl_eigen_nonsymm_workspace *ws = gsl_eigen_nonsymm_alloc(N8);
		gsl_eigen_nonsymm(&A.matrix, ev, ws);
		for (int i = 0; i < N8; i++)
			re[i] = GSL_REAL(gsl_vector_complex_get(ev, i));
		gsl_eigen_nonsymm_free(ws);
		gsl_vector_complex_free(ev);
		qsort(re, N8, sizeof(double), cmp_desc);
		for (int i = 0; i < N8; i++)
			tr += J[i * N8 + i];
	}
	CHECK(re[0] < 0, "a stable equilibrium (max Re = %g)", re[0]);
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.rtol = 1e-9;
	cfg.atol = 1e-11;
	ss_lyap_spec sp = SS_LYAP_SPEC_INIT(N8);
	sp.t_transient = 0;
	sp.dt_ortho = 10;
	sp.t_total = 2e4;
	ss_lyap_result *r = NULL;
	ss_ns_flow_info inf;
	char msg[512] = "";
	int st = ss_nonsmooth_lyapunov(&p, &cfg, &sp, y, NULL, NULL, &r, &inf, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && r, "time average at the equilibrium: %d %s", st, msg);
	if (!r)
		return;
	CHECK(inf.switches == 0, "steady sliding: %ld switches", inf.switches);
	CHECK(isfinite(r->exponents[7]), "no stick: lambda_8 = %g finite", r->exponents[7]);
	/* the boundaries between distinct real parts (a pair shares one) */
	double a = 0, b = 0;
	int tested = 0;
	for (int j = 1; j <= N8; j++) {
		a += r->second_half[j - 1];
		b += re[j - 1];
		if (j < N8 && fabs(re[j] - re[j - 1]) < 1e-6 * fabs(re[j - 1]))
			continue;
		double tol = j * 100.0 * cfg.rtol / sp.dt_ortho;
		CHECK_CLOSE("second half's sum lambda_1..j = sum Re(eig)", a, b, tol);
		printf("equilibrium V0 = 0.05: sum_{i<=%d} %.12e (eigenvalues %.12e, diff %.2e)\n",
		       j, a, b, a - b);
		tested++;
	}
	CHECK(tested >= 3, "%d boundaries tested", tested);
	CHECK_CLOSE("8-dimensional rule: sum of 8 = tr J", r->exponents[0] + r->exponents[1] +
		    r->exponents[2] + r->exponents[3] + r->exponents[4] + r->exponents[5] +
		    r->exponents[6] + r->exponents[7], tr, 1e-12 * fabs(tr) + 8 * 1e-15);
	double bound = sum_rule_bound(r, &inf, &cfg);
	CHECK(fabs(r->sum_residual) <= bound, "sum rule of the seven: residual %.17g > %.3g",
	      r->sum_residual, bound);
	ss_lyap_result_free(r);
}

/* |limit - smooth| <= z sqrt(se^2 + se^2) + 1.5e-3 |lambda| for lambda_1..7 */
static void
compare(const char *what, const ss_lyap_result *a, const ss_lyap_result *b)
{
	for (int i = 0; i < 7; i++) {
		double tol = 4.0 * hypot(a->se[i], b->se[i]) + 1.5e-3 * fabs(b->exponents[i]);
		CHECK(fabs(a->exponents[i] - b->exponents[i]) <= tol,
		      "%s: lambda_%d limit %.17g, smooth %.17g: differ by more than %.3g", what,
		      i + 1, a->exponents[i], b->exponents[i], tol);
		printf("%s: lambda_%d limit %+.6e +- %.1e, smooth %+.6e +- %.1e: %.2f sigma\n",
		       what, i + 1, a->exponents[i], a->se[i], b->exponents[i], b->se[i],
		       (a->exponents[i] - b->exponents[i]) / hypot(a->se[i], b->se[i]));
	}
}

static void
agreement(const char *what, double v0, const double y0[N8], double t_transient, double T)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = v0;
	p.eps = 1e-5;
	char msg[512] = "";
	ss_lyap_job job;
	ss_lyap_job_default(&job);
	job.attractor = 0;
	job.spec.t_transient = t_transient;
	job.spec.t_total = T;
	ss_lyap_result *sm = NULL, *lim = NULL;
	int st = ss_lyap_job_check(&job, msg, sizeof msg);
	if (st == SS_SUCCESS)
		st = ss_lyap_job_average(&job, &p, y0, &sm, msg, sizeof msg);
	CHECK(st == SS_SUCCESS, "%s: smooth: %d %s", what, st, msg);
	/* the limit at the smooth default's rtol */
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.rtol = job.cfg.rtol;
	cfg.atol = job.cfg.atol;
	ss_ns_flow_info inf;
	st = ss_nonsmooth_lyapunov(&p, &cfg, &job.spec, y0, NULL, NULL, &lim, &inf, msg,
				   sizeof msg);
	CHECK(st == SS_SUCCESS, "%s: limit: %d %s", what, st, msg);
	if (sm && lim) {
		compare(what, lim, sm);
		double bound = sum_rule_bound(lim, &inf, &cfg);
		CHECK(fabs(lim->sum_residual) <= bound, "%s: sum rule residual %.17g > %.3g", what,
		      lim->sum_residual, bound);
		CHECK(isinf(lim->exponents[7]) && inf.sticks > 0, "%s: lambda_8 = -inf", what);
		printf("%s: limit's sum rule residual %.3g (bound %.3g), %ld stick entries\n",
		       what, lim->sum_residual, bound, inf.sticks);
	}
	ss_lyap_result_free(sm);
	ss_lyap_result_free(lim);
}

static void
test_smooth(void)
{
	ss_params p;
	ss_orbit_result *o = orbit_002(&p);
	if (o)
		agreement("V0 = 0.02 (periodic)", 0.02, o->x, 0.0, 2e4);
	ss_orbit_result_free(o);
	const double zero[N8] = { 0 };
	agreement("V0 = 0.002 (chaotic)", 0.002, zero, 1e3, 5e4);
}

/* 5. The search (ss_nonsmooth_orbit_find) from the zero state finds what 1.
 * and 2. solved directly: at V0 = 0.02 the period-1 orbit (1 crossing,
 * period and exponents within Newton's own error bar: both are Newton on
 * the same map at rtol 1e-11, so within 1e3 newton_tol of each other in
 * the orbit point and ~100 x 1e-11 / T in the exponents), at V0 = 0.05 the
 * equilibrium (its eigenvalues' real parts to rounding: the same matrix).
 * Catches: a search that accepts an unconverged or unstable candidate, the
 * crossings not reduced to the orbit's own (26 without the divisor check). */
static void
test_search(void)
{
	ss_params p;
	ss_orbit_result *o = orbit_002(&p);
	ss_lyap_job job;
	ss_lyap_job_default(&job);
	job.type = job.tangent_type = ss_stepper_nonsmooth;
	ss_orbit_spec sp;
	ss_stepper_config sc, oc;
	ss_lyap_job_orbit(&job, &sp, &sc, &oc);
	double y0[N8] = { 0 };
	ss_orbit_result *r = NULL;
	char msg[512] = "";
	int st = ss_nonsmooth_orbit_find(&p, &sc, &oc, &sp, 3.0, y0, &r, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && r && r->kind == SS_ORBIT_PERIODIC && r->crossings == 1,
	      "V0 = 0.02: the period-1 orbit found: %d %s kind %d crossings %ld", st, msg,
	      r ? r->kind : -1, r ? r->crossings : -1L);
	if (o && r && r->kind == SS_ORBIT_PERIODIC) {
		CHECK_CLOSE("period", r->period, o->period, 1e3 * sp.newton_tol);
		for (int i = 0; i < 7; i++)
			CHECK_CLOSE("exponent", r->exponents[i], o->exponents[i], 100 * 1e-11 / o->period);
		CHECK(isinf(r->exponents[7]) && r->error[7] == 0, "lambda_8 = -inf, error bar 0");
		CHECK(r->lyap_kind == SS_LYAP_PERIODIC, "classified periodic (%d)", r->lyap_kind);
	}
	ss_orbit_result_free(r);
	ss_orbit_result_free(o);
	p.v0 = 0.05;
	double ys[N8], J[N8 * N8];
	slip_equilibrium(&p, ys, J);
	r = NULL;
	st = ss_nonsmooth_orbit_find(&p, &sc, &oc, &sp, 3.0, y0, &r, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && r && r->kind == SS_ORBIT_FIXED_POINT,
	      "V0 = 0.05: the equilibrium found: %d %s", st, msg);
	if (r && r->kind == SS_ORBIT_FIXED_POINT) {
		CHECK(ss_nonsmooth_mode_of(&p, r->x) == SS_NS_SLIP_POS, "steady sliding");
		double d = 0, tr = 0, s = 0;
		for (int i = 0; i < N8; i++) {
			d = fmax(d, fabs(r->x[i] - ys[i]));
			tr += J[i * N8 + i];
			s += r->exponents[i];
		}
		CHECK(d <= 1e-12, "the equilibrium within 1e-12 of Newton's: %.3g", d);
		CHECK_CLOSE("sum of the exponents = tr J", s, tr, 1e-12);
	}
	ss_orbit_result_free(r);
}

static int
stop_at_3(double t_done, double t_total, const double *running, size_t k, void *data)
{
	(void)t_total;
	(void)running;
	(void)k;
	(void)data;
	return t_done >= 30;
}

static void
test_arguments(void)
{
	ss_params p;
	ss_params_default(&p);
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	ss_lyap_spec sp = SS_LYAP_SPEC_INIT(N8);
	sp.t_transient = 0;
	sp.t_total = 100;
	sp.dt_ortho = 10;
	sp.n_blocks = 4;
	double y[N8] = { 0 };
	ss_lyap_result *r = NULL;
	char msg[512] = "";
	sp.target_stderr = 1e-3;
	sp.target_count = 8;   /* 7 from the QR: lambda_8 is the rule's */
	int st = ss_nonsmooth_lyapunov(&p, &cfg, &sp, y, NULL, NULL, &r, NULL, msg, sizeof msg);
	CHECK(st == SS_EINVAL && !r && strstr(msg, "target_count = 8"),
	      "target_count 8 is refused (7 from the QR): %d %s", st, msg);
	sp.target_count = 0;
	sp.target_stderr = -1;
	st = ss_nonsmooth_lyapunov(&p, &cfg, &sp, y, NULL, NULL, &r, NULL, msg, sizeof msg);
	CHECK(st == SS_EINVAL && !r && strstr(msg, "target_stderr = -1"),
	      "target_stderr < 0 is refused: %d %s", st, msg);
	sp.target_stderr = 0;
	sp.k = 0;
	st = ss_nonsmooth_lyapunov(&p, &cfg, &sp, y, NULL, NULL, &r, NULL, msg, sizeof msg);
	CHECK(st == SS_EINVAL && !r && strstr(msg, "k = 0"), "k = 0 is refused: %d %s", st, msg);
	sp.k = 3;
	st = ss_nonsmooth_lyapunov(&p, &cfg, &sp, y, stop_at_3, NULL, &r, NULL, msg, sizeof msg);
	CHECK(st == SS_STOPPED && !r, "a progress hook stops the run: %d %s", st, msg);
	st = ss_nonsmooth_lyapunov(&p, &cfg, &sp, y, NULL, NULL, &r, NULL, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && r && r->k == 3 && isnan(r->sum_residual),
	      "k = 3: three exponents, no sum rule: %d %s", st, msg);
	ss_lyap_result_free(r);
}

/* Two results bitwise the same (every array and scalar the statistics
 * give; not target_reached). */
static int
same_result(const ss_lyap_result *a, const ss_lyap_result *b)
{
	size_t k = a->k;
	if (a->k != b->k || a->n_blocks != b->n_blocks || a->n_running != b->n_running
	    || a->intervals != b->intervals)
		return 0;
#define SAME(x, cnt) (memcmp(a->x, b->x, (cnt) * sizeof(double)) == 0)
	return SAME(exponents, k) && SAME(se, k) && SAME(second_half, k) && SAME(tolerance, k)
	       && SAME(block_means, a->n_blocks * k) && SAME(block_edges, a->n_blocks + 1)
	       && SAME(running_t, a->n_running) && SAME(running, a->n_running * k)
	       && SAME(y_end, a->n) && memcmp(&a->mean_div, &b->mean_div, sizeof(double)) == 0
	       && memcmp(&a->sum_residual, &b->sum_residual, sizeof(double)) == 0
	       && memcmp(&a->t_end, &b->t_end, sizeof(double)) == 0
	       && a->stats.steps == b->stats.steps && a->kind == b->kind;
#undef SAME
}

/* 5. The stopping rule (spec->target_stderr, as ss_lyapunov_run's) at V0 =
 *    0.002 (the limit's chaotic motion from the zero state), T at most
 *    4000, the target 3e-3 on lambda_1..3, checked from 500 on: the run
 *    stops at the first check where each of the three standard errors is
 *    <= the target (1447 of the 4000 intervals on 2026-12-21's build: the
 *    test asks only that it stops before t_total and after 500), and its
 *    result is bitwise that of a run without a target whose t_total is the
 *    window's length: the state stepper advances interval by interval to
 *    the same ends, and the window's sums are added again from the kept
 *    intervals in the same order.  A target the window cannot reach (1e-5)
 *    leaves the whole t_total, bitwise the run without one.  Catches: a
 *    stop that ignores a target exponent or target_min_time, a window whose
 *    statistics include the intervals of the checks twice, running rows
 *    spread over t_total instead of the window, a target that changes the
 *    run it does not stop. */
static void
test_target(void)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = 0.002;
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	ss_lyap_spec sp = SS_LYAP_SPEC_INIT(N8);
	sp.t_transient = 200;
	sp.t_total = 4000;
	sp.dt_ortho = 1;
	sp.last_from_trace = 1;
	sp.target_stderr = 3e-3;
	sp.target_count = 3;
	sp.target_min_time = 500;
	double y[N8] = { 0 };
	ss_lyap_result *r = NULL, *f = NULL;
	char msg[512] = "";
	int st = ss_nonsmooth_lyapunov(&p, &cfg, &sp, y, NULL, NULL, &r, NULL, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && r, "the run with a target: %d %s", st, msg);
	if (!r)
		return;
	double T = r->t_end - r->t_start;
	CHECK(r->target_reached == 1, "the target 3e-3 is reached by T = 4000");
	CHECK(T >= 500 && T < 4000 && r->intervals == (long)T,
	      "the window %g (%ld intervals) lies in [500, 4000)", T, r->intervals);
	for (int i = 0; i < 3; i++)
		CHECK(r->se[i] <= 3e-3, "se[%d] = %.3g <= the target 3e-3", i, r->se[i]);
	ss_lyap_spec fx = sp;
	fx.target_stderr = 0;
	fx.target_count = 0;
	fx.target_min_time = 0;
	fx.t_total = (double)r->intervals * sp.dt_ortho;
	st = ss_nonsmooth_lyapunov(&p, &cfg, &fx, y, NULL, NULL, &f, NULL, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && f && same_result(r, f) && f->target_reached == 0,
	      "the stopped run is bitwise the run of t_total = %g without a target: %d %s",
	      fx.t_total, st, msg);
	/* one interval less: the statistics differ (the comparison can fail) */
	ss_lyap_result_free(f);
	f = NULL;
	fx.t_total -= sp.dt_ortho;
	st = ss_nonsmooth_lyapunov(&p, &cfg, &fx, y, NULL, NULL, &f, NULL, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && f && !same_result(r, f), "one interval less is another result");
	ss_lyap_result_free(f);
	ss_lyap_result_free(r);
	f = r = NULL;
	/* unreachable: the whole t_total, the run without a target */
	sp.t_total = 1000;
	sp.target_stderr = 1e-5;
	st = ss_nonsmooth_lyapunov(&p, &cfg, &sp, y, NULL, NULL, &r, NULL, msg, sizeof msg);
	fx.t_total = 1000;
	int s2 = ss_nonsmooth_lyapunov(&p, &cfg, &fx, y, NULL, NULL, &f, NULL, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && s2 == SS_SUCCESS && r && f && r->target_reached == 0
	      && r->intervals == 1000 && same_result(r, f),
	      "an unreached target: the whole t_total, bitwise the run without one");
	ss_lyap_result_free(f);
	ss_lyap_result_free(r);
}

int
main(void)
{
	test_arguments();
	test_target();
	test_floquet();
	test_fixed_point();
	test_smooth();
	test_search();
	return check_done("test_nonsmooth_lyap");
}
