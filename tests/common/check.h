/* check.h -- the few helpers the C tests share.
 *
 * A failed check prints where, what and the values with 17 significant
 * digits (enough to reproduce any double), counts the failure and lets the
 * test go on, so that one run shows every broken property; check_done()
 * turns the count into the exit status meson test reads.
 */
#ifndef SS_TEST_CHECK_H
#define SS_TEST_CHECK_H

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "stickslip/stickslip.h"

static int check_failures;

static inline void
check_report(const char *file, int line, const char *fmt, ...)
{
	va_list ap;
	check_failures++;
	fprintf(stderr, "%s:%d: FAIL: ", file, line);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
}

/* CHECK(condition, printf-style explanation...) */
#define CHECK(cond, ...) \
	do { if (!(cond)) check_report(__FILE__, __LINE__, __VA_ARGS__); } while (0)

/* |got - want| <= tol, NaN failing.  Returns 1 on success. */
static inline int
check_close_at(const char *file, int line, const char *what, double got, double want,
	       double tol)
{
	double d = fabs(got - want);
	if (d <= tol)
		return 1;
	check_report(file, line, "%s: got %.17g, want %.17g, |diff| = %.17g > tol %.17g",
		     what, got, want, d, tol);
	return 0;
}
#define CHECK_CLOSE(what, got, want, tol) \
	check_close_at(__FILE__, __LINE__, (what), (got), (want), (tol))

/* Bitwise-equal doubles (tolerance 0; NaN never equals). */
#define CHECK_SAME(what, got, want) \
	check_close_at(__FILE__, __LINE__, (what), (got), (want), 0.0)

static inline int
check_done(const char *name)
{
	if (check_failures)
		fprintf(stderr, "%s: %d check(s) failed\n", name, check_failures);
	else
		printf("%s: all checks passed\n", name);
	return check_failures ? 1 : 0;
}

/* Largest |a_i - b_i|, the norm every test here uses for states: the
 * components are all O(1e-3 .. 1e-1) in the sliding model, so a plain
 * max-norm weighs them alike without a scale table. */
static inline double
max_abs_diff(const double *a, const double *b, size_t n)
{
	double m = 0;
	for (size_t i = 0; i < n; i++) {
		double d = fabs(a[i] - b[i]);
		if (!(d <= m))   /* also propagates NaN */
			m = d;
	}
	return m;
}

static inline double
cpu_seconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CVODE's error estimate from tolerance proportionality (derived in
 * test_agreement.c): if the global error falls by at least a factor q when
 * rtol and atol fall by 10, then err(r) <= |y(r) - y(r/10)| q/(q - 1).
 * q = 1.5 is below every per-decade factor measured on the sliding model
 * (V0 = 0.015 and 0.002, tau = 200, atol = 1e-5 rtol, rtol 1e-6 .. 1e-14:
 * 16 factors from 1.77 to 55); q/(q - 1) = 3. */
#define CVODE_Q 1.5
#define CVODE_EST_FACTOR (CVODE_Q / (CVODE_Q - 1))

/* The sliding model at belt velocity v0 from zero initial conditions (the
 * paper's Section 4 set-up) integrated to t_end in one advance; y[8] out.
 * Returns the stepper status; on failure prints ss_stepper_error().  h is
 * rk4's step and cvode's first step, rtol and atol are cvode's. */
static inline int
run_model(const ss_stepper_type *type, double v0, double t_end, double h, double rtol,
	  double atol, double y[SS_MODEL_DIM], ss_stepper_stats *stats)
{
	char msg[256] = "";
	ss_params p;
	ss_params_default(&p);
	p.v0 = v0;
	ss_system sys = ss_model_system(&p);
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.h = h;
	cfg.rtol = rtol;
	cfg.atol = atol;
	if (stats)
		memset(stats, 0, sizeof *stats);
	ss_stepper *s = ss_stepper_alloc(type, &sys, &cfg, msg, sizeof msg);
	if (!s) {
		fprintf(stderr, "run_model: %s\n", msg);
		return SS_EINVAL;
	}
	double t = 0;
	for (int i = 0; i < SS_MODEL_DIM; i++)
		y[i] = 0;
	int st = ss_stepper_reset(s, 0.0, y);
	if (st == SS_SUCCESS)
		st = ss_stepper_advance(s, t_end, &t, y);
	if (st != SS_SUCCESS)
		fprintf(stderr, "run_model: %s\n", ss_stepper_error(s));
	if (stats)
		ss_stepper_get_stats(s, stats);
	ss_stepper_free(s);
	return st;
}

#endif
