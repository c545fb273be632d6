/* systems.h -- the test systems, run and check helpers the stepper tests share.
 *
 * test_stepper.c, test_arkode.c, test_dopri5.c and test_rodas4.c put their
 * steppers through the same problems: the linear system with a known answer,
 * the failure contract's system, the model's V1 crossings.  One copy here, so
 * that the problem a test's opening comment derives its tolerances from is
 * the same in every file.  The tolerances stay with the tests.
 */
#ifndef SS_TEST_SYSTEMS_H
#define SS_TEST_SYSTEMS_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "stickslip/stickslip.h"

#include "../common/check.h"
#include "../common/linear_sys.h"

/* ---- the linear system ----------------------------------------------- */

/* y' = A y, dim 3, A = [[-a, b, 0], [-b, -a, 0], [0, 0, -c]]: w = y1 + i y2
 * obeys w' = (-a - i b) w and y3' = -c y3, so y(T) = exp(AT) y0 is known.
 * Autonomous: lin_jac zeroes dfdt when asked for it. */
typedef struct { double a, b, c; } lin_params;

/* That A as the general linear system (../common/linear_sys.h). */
static inline linear_sys
lin_as_linear(const lin_params *p, double A[9])
{
	const double a[9] = { -p->a, p->b, 0, -p->b, -p->a, 0, 0, 0, -p->c };
	memcpy(A, a, sizeof a);
	linear_sys L = { 3, A, NULL };
	return L;
}

static inline int
lin_rhs(double t, const double y[], double f[], void *data)
{
	double A[9];
	linear_sys L = lin_as_linear(data, A);
	return linear_rhs(t, y, f, &L);
}

static inline int
lin_jac(double t, const double y[], double *J, double dfdt[], void *data)
{
	double A[9];
	linear_sys L = lin_as_linear(data, A);
	return linear_jac(t, y, J, dfdt, &L);
}

/* ---- the failure contract's system ------------------------------------ */

/* y1' = -y1, y2' = -y2/2, J = diag(-1, -1/2), failing for t > t_fail as mode
 * says: FAIL_NAN, f gives NaN; FAIL_STATUS, f returns SS_ERHS; FAIL_JAC, the
 * Jacobian returns SS_ERHS.  While armed is nonzero f returns SS_ERHS at any
 * t (test_rodas4.c's FAIL_PARTIAL sets it).  Autonomous: dfdt zeroed. */
enum { FAIL_NAN, FAIL_STATUS, FAIL_JAC, FAIL_PARTIAL };
typedef struct { double t_fail; int mode, armed; } fail_params;

static inline int
fail_rhs(double t, const double y[], double f[], void *data)
{
	const fail_params *p = data;
	if (p->armed)
		return SS_ERHS;
	if (t > p->t_fail && (p->mode == FAIL_NAN || p->mode == FAIL_STATUS)) {
		if (p->mode == FAIL_STATUS)
			return SS_ERHS;
		f[0] = f[1] = NAN;
		return SS_SUCCESS;
	}
	f[0] = -y[0];
	f[1] = -0.5 * y[1];
	return SS_SUCCESS;
}

static inline int
fail_jac(double t, const double y[], double *J, double dfdt[], void *data)
{
	const fail_params *p = data;
	(void)y;
	if (t > p->t_fail && p->mode == FAIL_JAC)
		return SS_ERHS;
	J[0] = -1;
	J[1] = 0;
	J[2] = 0;
	J[3] = -0.5;
	if (dfdt)
		dfdt[0] = dfdt[1] = 0;
	return SS_SUCCESS;
}

/* ---- running a stepper ------------------------------------------------ */

/* A stepper of type on sys with the library defaults but for these; h_max
 * 0 is unlimited (the default), max_steps <= 0 keeps the default.  NULL,
 * counted as a failed check, when alloc refuses. */
static inline ss_stepper *
make_stepper(const ss_stepper_type *type, const ss_system *sys, double h, double h_max,
	     double rtol, double atol, int jac, long max_steps)
{
	char msg[256] = "";
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.h = h;
	cfg.h_max = h_max;
	cfg.rtol = rtol;
	cfg.atol = atol;
	cfg.jac = jac;
	if (max_steps > 0)
		cfg.max_steps = max_steps;
	ss_stepper *s = ss_stepper_alloc(type, sys, &cfg, msg, sizeof msg);
	CHECK(s != NULL, "%s: alloc failed: %s", ss_stepper_type_name(type), msg);
	return s;
}

/* One advance from (0, y0) to T, y and *t out (dim n); returns the status. */
static inline int
solve(ss_stepper *s, const double *y0, size_t n, double T, double *y, double *t)
{
	memcpy(y, y0, n * sizeof(double));
	int st = ss_stepper_reset(s, 0.0, y);
	return st == SS_SUCCESS ? ss_stepper_advance(s, T, t, y) : st;
}

/* The end of the failure contract (ss_stepper.h) once an advance of s on the
 * failure system has failed at (t, y): y finite, a message naming the time,
 * and (t, y) the integrator's own accepted step: the twin tw, run from
 * (0, y0) to t_first and from there to t, ends on it, tolerance 0.  t_first
 * <= 0: the twin runs to t at once. */
static inline void
check_last_step(const ss_stepper *s, ss_stepper *tw, const double y0[2], double t_first,
		double t, const double y[2], const char *what)
{
	CHECK(isfinite(y[0]) && isfinite(y[1]), "%s: y not finite", what);
	char tstr[64];
	snprintf(tstr, sizeof tstr, "t = %.17g", t);
	CHECK(strstr(ss_stepper_error(s), tstr) != NULL, "%s: message \"%s\" lacks \"%s\"", what,
	      ss_stepper_error(s), tstr);
	double yt[2], tt = -1;
	if (t_first > 0) {
		CHECK(solve(tw, y0, 2, t_first, yt, &tt) == SS_SUCCESS, "%s: twin: %s", what,
		      ss_stepper_error(tw));
		CHECK(ss_stepper_advance(tw, t, &tt, yt) == SS_SUCCESS, "%s: twin to t: %s", what,
		      ss_stepper_error(tw));
	} else {
		CHECK(solve(tw, y0, 2, t, yt, &tt) == SS_SUCCESS, "%s: twin to t: %s", what,
		      ss_stepper_error(tw));
	}
	CHECK_SAME(what, tt, t);
	CHECK_SAME(what, yt[0], y[0]);
	CHECK_SAME(what, yt[1], y[1]);
}

/* The failure contract (ss_stepper.h) of an adaptive one-step type on the
 * failure system with mode (FAIL_NAN, FAIL_STATUS or FAIL_JAC; sys->jac is
 * fail_jac): run to t_first = 0.5, then on to 2: the status (SS_ENONFINITE
 * for NaN, else SS_ERHS), fewer than 1000 steps (no spinning), *t in
 * [t_first, t_fail] ([t_first, t_fail + h_max] for a failing Jacobian,
 * taken at the start of a step), and check_last_step.  h_max as the
 * stepper's (0: none). */
static inline void
check_failure_contract(const ss_stepper_type *type, int mode, double h_max)
{
	fail_params p = { 1.03, mode, 0 };
	ss_system sys = { .rhs = fail_rhs, .jac = fail_jac, .dim = 2, .params = &p };
	const double y0[2] = { 1.0, 2.0 }, t_first = 0.5;
	char what[96];
	snprintf(what, sizeof what, "%s failure (%s)", ss_stepper_type_name(type), mode == FAIL_NAN ? "NaN"
		 : mode == FAIL_JAC ? "Jacobian" : "status");
	ss_stepper *s = make_stepper(type, &sys, 1e-3, h_max, 1e-8, 1e-12, SS_JAC_ANALYTIC,
				     100000);
	ss_stepper *tw = make_stepper(type, &sys, 1e-3, h_max, 1e-8, 1e-12, SS_JAC_ANALYTIC,
				      100000);
	if (s && tw) {
		double y[2], t = -1;
		CHECK(solve(s, y0, 2, t_first, y, &t) == SS_SUCCESS, "%s: first call: %s", what,
		      ss_stepper_error(s));
		int st = ss_stepper_advance(s, 2.0, &t, y);
		ss_stepper_stats stats;
		ss_stepper_get_stats(s, &stats);
		printf("%s: %s at t = %.17g after %ld steps: %s\n", what, ss_status_name(st), t,
		       stats.steps, ss_stepper_error(s));
		CHECK(st == (mode == FAIL_NAN ? SS_ENONFINITE : SS_ERHS), "%s: status %s", what,
		      ss_status_name(st));
		CHECK(stats.steps < 1000, "%s: %ld steps: the run spun", what, stats.steps);
		double t_last = p.t_fail + (mode == FAIL_JAC ? h_max : 0);
		CHECK(t >= t_first && t <= t_last, "%s: t = %.17g outside [%g, %g]", what, t,
		      t_first, t_last);
		if (mode == FAIL_JAC)
			CHECK(strstr(ss_stepper_error(s), "Jacobian") != NULL, "%s: message \"%s\"",
			      what, ss_stepper_error(s));
		check_last_step(s, tw, y0, t_first, t, y, what);
	}
	ss_stepper_free(tw);
	ss_stepper_free(s);
}

/* A bad configuration c (case i of a test's list, on sys): type's check
 * gives SS_EINVAL and a message naming field; alloc refuses it with the
 * same message. */
static inline void
check_config_refused(const ss_stepper_type *type, const ss_system *sys,
		     const ss_stepper_config *c, const char *field, size_t i)
{
	char msg[256] = "", msg2[256] = "";
	int st = ss_stepper_type_check(type, c, msg, sizeof msg);
	CHECK(st == SS_EINVAL && strstr(msg, field), "bad %s (case %zu): %s \"%s\"", field, i,
	      ss_status_name(st), msg);
	ss_stepper *s = ss_stepper_alloc(type, sys, c, msg2, sizeof msg2);
	CHECK(s == NULL && strcmp(msg, msg2) == 0, "alloc with bad %s: \"%s\"", field, msg2);
	ss_stepper_free(s);
}

/* The settings every adaptive type refuses (ss_check_adaptive: rtol not in
 * (0, 1), atol not > 0, max_steps < 1, h not finite > 0, h_max not finite
 * >= 0), on the model; the defaults accepted; the type found by name. */
static inline void
check_adaptive_config(const ss_stepper_type *type)
{
	ss_params mp;
	ss_params_default(&mp);
	ss_system sys = ss_model_system(&mp);
	const char *field[] = { "rtol", "rtol", "atol", "atol", "max_steps", "h", "h", "h_max",
				"h_max" };
	for (size_t i = 0; i < sizeof field / sizeof field[0]; i++) {
		ss_stepper_config c = SS_STEPPER_CONFIG_INIT;
		switch (i) {
		case 0: c.rtol = 0; break;
		case 1: c.rtol = 1; break;
		case 2: c.atol = NAN; break;
		case 3: c.atol = 0; break;
		case 4: c.max_steps = 0; break;
		case 5: c.h = -1; break;
		case 6: c.h = INFINITY; break;
		case 7: c.h_max = -1; break;
		default: c.h_max = INFINITY; break;
		}
		check_config_refused(type, &sys, &c, field[i], i);
	}
	ss_stepper_config c = SS_STEPPER_CONFIG_INIT;
	CHECK(ss_stepper_type_check(type, &c, NULL, 0) == SS_SUCCESS, "%s: defaults refused", ss_stepper_type_name(type));
	CHECK(ss_stepper_type_by_name(ss_stepper_type_name(type)) == type, "%s not found by name", ss_stepper_type_name(type));
}

/* ---- events on the model ---------------------------------------------- */

#define MAXC 200

/* The V1 = 0 rising crossings of a run: their number n, the first MAXC
 * times, the largest |V1| found at one, the state at the end and the steps
 * taken. */
typedef struct {
	int n;
	double t[MAXC], v1max, y_end[8];
	long steps;
} crossings;

/* The model at V0 = 0.015 from zero initial conditions to tau = 2000 with
 * type at rtol, atol = 1e-2 rtol, the crossings into *c; dt_out > 0: an
 * output every dt_out as well.  Returns the final status. */
static inline int
sections(const ss_stepper_type *type, double rtol, double dt_out, crossings *c)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = 0.015;
	ss_system sys = ss_model_system(&p);
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.rtol = rtol;
	cfg.atol = 1e-2 * rtol;
	char msg[256] = "";
	ss_stepper *s = ss_stepper_alloc(type, &sys, &cfg, msg, sizeof msg);
	CHECK(s != NULL, "%s: %s", ss_stepper_type_name(type), msg);
	if (!s)
		return -1;
	size_t v1 = SS_V1;
	ss_stepper_set_event(s, ss_event_component, SS_EVENT_RISING, &v1);
	double y[8] = { 0 }, t = 0, T = 2000;
	memset(c, 0, sizeof *c);
	int st = ss_stepper_reset(s, 0.0, y);
	long k = 1;
	while (st >= 0 && t < T) {
		double target = dt_out > 0 ? fmin(T, k * dt_out) : T;
		st = ss_stepper_advance(s, target, &t, y);
		if (st == SS_EVENT) {
			if (c->n < MAXC)
				c->t[c->n] = t;
			c->n++;
			c->v1max = fmax(c->v1max, fabs(y[SS_V1]));
		} else if (st == SS_SUCCESS) {
			k++;
		}
	}
	CHECK(st == SS_SUCCESS, "%s events: %s", ss_stepper_type_name(type), ss_stepper_error(s));
	memcpy(c->y_end, y, sizeof y);
	ss_stepper_stats S;
	ss_stepper_get_stats(s, &S);
	c->steps = S.steps;
	ss_stepper_free(s);
	return st;
}

/* The model at V0 = 0.015, tau = 200 with type at rtol 1e-9, 1e-10, 1e-11
 * against rk8pd at 1e-13 (test_dopri5.c's part 3 says why): |y - y_ref| <=
 * 3 |y(r) - y(r/10)| + E_ref, the assumption E(1e-9) >= 1.5 E(1e-10), and
 * the reference 10x more accurate. */
static inline void
check_model_against_rk8pd(const ss_stepper_type *type)
{
	const double T = 200, v0 = 0.015;
	double y9[8], y10[8], y11[8], yr12[8], yr13[8];
	ss_stepper_stats st;
	int ok = 1;
	ok &= run_model(type, v0, T, 1e-3, 1e-9, 1e-11, y9, &st) == SS_SUCCESS;
	ok &= run_model(type, v0, T, 1e-3, 1e-10, 1e-12, y10, NULL) == SS_SUCCESS;
	ok &= run_model(type, v0, T, 1e-3, 1e-11, 1e-13, y11, NULL) == SS_SUCCESS;
	ok &= run_model(ss_stepper_rk8pd, v0, T, 1e-3, 1e-12, 1e-14, yr12, NULL) == SS_SUCCESS;
	ok &= run_model(ss_stepper_rk8pd, v0, T, 1e-3, 1e-13, 1e-15, yr13, NULL) == SS_SUCCESS;
	CHECK(ok, "model runs failed");
	if (!ok)
		return;
	double err = max_abs_diff(y9, yr13, 8);
	double e9 = CVODE_EST_FACTOR * max_abs_diff(y9, y10, 8);
	double e10 = CVODE_EST_FACTOR * max_abs_diff(y10, y11, 8);
	double eref = CVODE_EST_FACTOR * max_abs_diff(yr12, yr13, 8);
	printf("model V0 = %g, tau = %g: %s 1e-9 %ld steps %ld evaluations %ld Jacobians; "
	       "|y - y_ref| = %.3e <= E = %.3e + E_ref %.3e; E(1e-10) = %.3e\n", v0, T, ss_stepper_type_name(type),
	       st.steps, st.rhs_evals, st.jac_evals, err, e9, eref, e10);
	CHECK(err <= e9 + eref, "%s rtol 1e-9: |y - y_rk8pd| = %.17g > 3 |y(r) - y(r/10)| "
	      "+ E_ref = %.17g", ss_stepper_type_name(type), err, e9 + eref);
	CHECK(e9 >= CVODE_Q * e10, "tolerance proportionality: E(1e-9) = %.17g < 1.5 E(1e-10) = "
	      "%.17g", e9, CVODE_Q * e10);
	CHECK(eref < e9 / 10, "reference not 10x more accurate: E_ref %.3g, E %.3g", eref, e9);
}

/* Events on the model (V0 = 0.015, V1 = 0 rising, tau <= 2000) with type at
 * rtol 1e-10 (test_dopri5.c's part 4 says why): the count equals rk8pd's at
 * 1e-13, |V1| <= 1e-10, crossing times within 3 (|t(r) - t(r/10)| +
 * |t_ref(1e-12) - t_ref(1e-13)|), outputs every 0.37 change nothing. */
static inline void
check_model_events(const ss_stepper_type *type)
{
	static crossings d10, d11, r10, r12, dout;
	sections(type, 1e-10, 0, &d10);
	sections(type, 1e-11, 0, &d11);
	sections(ss_stepper_rk8pd, 1e-13, 0, &r10);   /* the reference */
	sections(ss_stepper_rk8pd, 1e-12, 0, &r12);
	sections(type, 1e-10, 0.37, &dout);
	printf("events: %s %d crossings (max |V1| %.3g), rk8pd %d\n", ss_stepper_type_name(type), d10.n,
	       d10.v1max, r10.n);
	CHECK(d10.n == r10.n && d10.n > 10 && d10.n <= MAXC, "%s %d crossings, rk8pd %d",
	      ss_stepper_type_name(type), d10.n, r10.n);
	CHECK(d10.v1max <= 1e-10, "|V1| = %.17g at a crossing > 1e-10", d10.v1max);
	CHECK(r12.n == r10.n, "rk8pd: %d crossings at 1e-12, %d at 1e-13", r12.n, r10.n);
	double worst = 0;
	for (int k = 0; k < d10.n && k < r10.n && k < d11.n && k < r12.n && k < MAXC; k++) {
		double bound = CVODE_EST_FACTOR * (fabs(d10.t[k] - d11.t[k])
						   + fabs(r12.t[k] - r10.t[k]));
		double d = fabs(d10.t[k] - r10.t[k]);
		worst = fmax(worst, d / bound);
		CHECK(d <= bound, "crossing %d at %.17g, rk8pd %.17g: |diff| > %.3g", k + 1,
		      d10.t[k], r10.t[k], bound);
	}
	printf("events: %s crossing times within %.2f of their bounds\n", ss_stepper_type_name(type), worst);
	CHECK(dout.n == d10.n, "outputs every 0.37 changed the crossing count: %d, %d", dout.n,
	      d10.n);
	for (int k = 0; k < dout.n && k < d10.n && k < MAXC; k++)
		CHECK_SAME("crossing time with outputs every 0.37", dout.t[k], d10.t[k]);
	for (int i = 0; i < 8; i++)
		CHECK_SAME("state at 2000 with outputs every 0.37", dout.y_end[i], d10.y_end[i]);
}

#endif
