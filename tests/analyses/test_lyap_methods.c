/* test_lyap_methods.c -- RK4 and CVODE give the same exponents within error
 * bars, on the sliding model, for a periodic V0 (0.025: Table 1's
 * "periodic") and a chaotic one (0.002: "chaotic").  And the structured
 * tangent (ss_model_tangent) equals the dense one.
 *
 * Runs: zero initial conditions, transient 2000, T = 2000, dt = 2,
 * lambda_8 from the trace (7 vectors; at dt = 2 the 8th would saturate,
 * test_lyap_sumrule.c).  RK4 at the paper's h = 0.001 (dt / h whole);
 * CVODE with the block solver at rtol 1e-8.
 * - chaotic: after the transient the two trajectories are unrelated
 *   samples of the attractor, so lambda_i^rk4 - lambda_i^cvode has
 *   standard error sqrt(se_a^2 + se_b^2); tolerance 3 times that.
 * - periodic: both runs settle on the same orbit, from the same initial
 *   tangent vectors, so their O(1/T) biases are nearly the same and cancel
 *   in the difference; what is left is bounded by the two zero bands
 *   (3 se + the half-window change): tolerance sqrt(tol_a^2 + tol_b^2).
 * Both would miss a defect shared by the two paths; the known-answer tests
 * (linear, Lorenz, fixed points) cover those.  What this catches: the
 * CVODE path integrating another flow (a wrong tangent layout or error
 * weights that let the vectors drift), the transient, reset or counter
 * handling differing between stepper types.  A poor Newton matrix in the
 * block solver is not caught: CVODE's error test still holds the result,
 * the run only takes more steps (a mutant that skips the tangent blocks
 * passes, 3x slower): bench/bench_lyapunov.c is where that shows.
 *
 * Structured vs dense: V0 = 0.025, T = 100 after 100, RK4: the same
 * arithmetic up to the order of the sums, on an orbit that does not
 * amplify differences (lambda_1 <= 0), so they agree to rounding:
 * (S + M)(n + 2) eps / T, 10x that (test_lyap_linear.c).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "../common/check.h"

#define N SS_MODEL_DIM

static ss_lyap_result *
run(double v0, const ss_stepper_type *base, const ss_stepper_type *ext, int dense, double t_tr,
    double T, double dt)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = v0;
	ss_system sys = ss_model_system(&p);
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	ss_lyap_spec sp = SS_LYAP_SPEC_INIT(N);
	sp.t_transient = t_tr;
	sp.t_total = T;
	sp.dt_ortho = dt;
	sp.last_from_trace = 1;
	double y0[N] = { 0 };
	ss_lyap_result *r = NULL;
	char msg[2048];
	int st = ss_lyapunov_compute(base, ext, &cfg, &sys, dense ? NULL : ss_model_tangent, &sp, 0,
				     y0, NULL, NULL, &r, msg, sizeof msg);
	CHECK(st == SS_SUCCESS, "V0 = %g, %s: %s", v0, ss_stepper_type_name(ext), msg);
	return r;
}

static void
compare(double v0, int chaotic)
{
	ss_lyap_result *a = run(v0, ss_stepper_rk4, ss_stepper_rk4, 0, 2000, 2000, 2);
	ss_lyap_result *b = run(v0, ss_stepper_cvode, ss_stepper_cvode_block, 0, 2000, 2000, 2);
	if (!a || !b)
		goto out;
	for (int i = 0; i < N; i++) {
		double tol = chaotic ? 3 * hypot(a->se[i], b->se[i])
				     : hypot(a->tolerance[i], b->tolerance[i]);
		char what[96];
		snprintf(what, sizeof what, "V0 = %g: lambda_%d rk4 vs cvode", v0, i + 1);
		CHECK_CLOSE(what, a->exponents[i], b->exponents[i], tol);
	}
	/* Signs: a periodic orbit has no positive exponent at any T.  (That
	 * lambda_1 > 0 at V0 = 0.002 is not asserted: at T = 2000 its zero
	 * band, ~3 x 0.0035 + the half-window change, is as large as lambda_1
	 * = 0.015 itself; resolving it takes T ~ 1e4, the reproduce scene's
	 * job, not a test's.) */
	if (!chaotic)
		CHECK(a->n_positive == 0 && b->n_positive == 0,
		      "V0 = %g: a positive exponent on a periodic orbit (rk4 %d, cvode %d)", v0,
		      a->n_positive, b->n_positive);
out:
	ss_lyap_result_free(a);
	ss_lyap_result_free(b);
}

/* The default time average of `lyapunov` (ss_lyap_job_default: dopri5-exp
 * on the tangent system at rtol 1e-8, 7 vectors, lambda_8 by the sum rule,
 * Gram-Schmidt every 10) against the paper's method (ss_lyap_job_paper: RK4
 * h = 0.001, every 0.5 on all 8 vectors) at two chaotic rows of Table 1, the
 * same window (T = 2000 after 2000; the paper's T = 1e5 is
 * bench/bench_lyapunov's, docs/table1.md): after the transient the two
 * trajectories are unrelated samples of one attractor, so lambda_1..7 and
 * the mean trace of the Jacobian <tr J> (a statistic of the trajectory
 * alone: a wrong trajectory shows there before the exponents, as CVODE at
 * rtol 1e-8 did, issue 16) differ by less than 3 combined standard errors.
 * lambda_8 is not compared: the paper's is the QR's, a rounding floor
 * (docs/table1.md).  Catches a default whose trajectory or tangent
 * dynamics are not the paper's. */
static void
default_vs_paper(double v0)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = v0;
	ss_lyap_job jobs[2];
	ss_lyap_result *r[2] = { NULL, NULL };
	double y0[N] = { 0 };
	char msg[2048];
	for (int j = 0; j < 2; j++) {
		ss_lyap_job_default(&jobs[j]);
		if (j == 1)
			ss_lyap_job_paper(&jobs[j], 0);
		jobs[j].attractor = 0;
		jobs[j].spec.t_transient = 2000;
		jobs[j].spec.t_total = 2000;
		int st = ss_lyap_job_check(&jobs[j], msg, sizeof msg);
		if (st == SS_SUCCESS)
			st = ss_lyap_job_average(&jobs[j], &p, y0, &r[j], msg, sizeof msg);
		CHECK(st == SS_SUCCESS, "V0 = %g, %s method: %s", v0, j ? "paper's" : "default",
		      msg);
	}
	if (r[0] && r[1]) {
		for (int i = 0; i + 1 < N; i++) {
			char what[96];
			snprintf(what, sizeof what, "V0 = %g: lambda_%d default vs paper's method", v0,
				 i + 1);
			CHECK_CLOSE(what, r[0]->exponents[i], r[1]->exponents[i],
				    3 * hypot(r[0]->se[i], r[1]->se[i]));
		}
		char what[96];
		snprintf(what, sizeof what, "V0 = %g: <tr J> default vs paper's method", v0);
		CHECK_CLOSE(what, r[0]->mean_div, r[1]->mean_div,
			    3 * hypot(r[0]->mean_div_se, r[1]->mean_div_se));
	}
	ss_lyap_result_free(r[0]);
	ss_lyap_result_free(r[1]);
}

static void
structured_vs_dense(void)
{
	const double T = 100, h = 1e-3;
	ss_lyap_result *a = run(0.025, ss_stepper_rk4, ss_stepper_rk4, 0, 100, T, 0.5);
	ss_lyap_result *b = run(0.025, ss_stepper_rk4, ss_stepper_rk4, 1, 100, T, 0.5);
	if (a && b) {
		double tol = 10 * (T / h + (double)a->intervals) * (N + 2) * DBL_EPSILON / T;
		for (int i = 0; i + 1 < N; i++)
			CHECK_CLOSE("structured vs dense tangent", a->exponents[i], b->exponents[i],
				    tol);
		/* lambda_8 from the trace: <tr J> is O(100), relative rounding */
		CHECK_CLOSE("structured vs dense tangent (lambda_8)", a->exponents[N - 1],
			    b->exponents[N - 1], tol * fabs(a->exponents[N - 1]));
	}
	ss_lyap_result_free(a);
	ss_lyap_result_free(b);
}

int
main(void)
{
	structured_vs_dense();
	compare(0.025, 0);
	compare(0.002, 1);
	default_vs_paper(0.002);
	default_vs_paper(0.01);
	return check_done("test_lyap_methods");
}
