/* test_nonsmooth_multistable.c -- the limit's coexisting attractors at
 * V0 = 0.015 and 0.025 (issue 18: "where the limit has coexisting
 * attractors, each is found, and a run started on one stays on it").
 *
 * bench/nonsmooth_table1.py found that at these two values of Table 1 the
 * zero state of the limit reaches another attractor than the paper's
 * eps = 1e-4, and that the limit started on the eps = 1e-4 attractor stays
 * on an orbit of the same period: the limit is bistable.  Here each
 * attractor is found as a periodic orbit of k crossings of the section
 * V1 = 0 rising by Newton on the k-th return map of the limit
 * (ss_nonsmooth_orbit_solve), from
 *   A: the limit's zero state after 1000 crossings (Fig. 5's transient),
 *   B: the smooth model's zero state at eps = 1e-4 after 1000 crossings
 *      (dopri5-exp), continued in the limit for 1000 more,
 * k the smallest near-return (within 1e-3, the attractor search's
 * detect_tol) of the last crossing.  Checked:
 *   - the periods: A 10 and B 5 crossings at 0.015, A 1 and B 11 at 0.025
 *     (the section classifier's periods of bench/nonsmooth_table1.py);
 *     Newton converges (residual <= 1e-10) and the orbit's own period is
 *     k (no divisor of k closes it within 1e3 newton_tol);
 *   - the two orbits are distinct: every point of one is > 1e-3 from every
 *     point of the other (measured 4.6e-3 at 0.015, 5.4e-2 at 0.025; 1e-3
 *     is far above the runs' accuracy, ~1e-12 below);
 *   - Newton converges from a point 1e-4 off the orbit (in X1 and Z1, on
 *     the section) back to it within 1e-7: the residual <= 1e-10 times
 *     |(DP - I)^-1| <= ~1 / (1 - |mu_2|) = 140 at 0.025's A, with room;
 *   - both are attractors: the trivial multiplier is 1 and every other has
 *     |mu| < 1, each within 1e-6 (the multipliers' error: M is accurate to
 *     ~100 rtol = 1e-9 relative, an eigenvalue to that times its condition
 *     number; 1e-6 allows a condition of 1e3; the closest to 1 is
 *     |mu_2| = 0.993 of A at 0.025, 7e-3 inside);
 *   - a run started on each stays on it: from the orbit's point, 100
 *     periods (at least 1000 crossings), every crossing j within 1e-6
 *     (relative max-norm, the `basins` settle tolerance: its default
 *     --tol) of the orbit's point j mod k.  The computed motion stays
 *     within its integration error of the orbit (measured ~1e-11); an
 *     orbit with a multiplier above 1 would leave by |mu|^n;
 *   - Newton from the same point with 2 k crossings returns the orbit of
 *     k (the reduction to the orbit's own period).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../common/check.h"
#include "stickslip/ss_nonsmooth.h"

#define N8 SS_MODEL_DIM
#define SKIP 1000
#define DETECT_TOL 1e-3
#define MAX_PERIOD 32

static double
section_v1(double t, const double y[], void *data)
{
	(void)t;
	(void)data;
	return y[SS_V1];
}

/* The relative max-norm distance of a to b (ss_orbit_dist's). */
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

static double
dist_abs(const double *a, const double *b)
{
	double d = 0;
	for (int i = 0; i < N8; i++)
		d = fmax(d, fabs(a[i] - b[i]));
	return d;
}

/* n crossings of V1 = 0 rising from y (replaced by the last); pts[n][8]
 * the crossings (may be NULL).  0 on success. */
static int
crossings(const ss_stepper_type *type, ss_system *sys, const ss_stepper_config *cfg, double *y,
	  long n, double *pts)
{
	char msg[256] = "";
	ss_stepper *s = ss_stepper_alloc(type, sys, cfg, msg, sizeof msg);
	CHECK(s != NULL, "alloc %s: %s", ss_stepper_type_name(type), msg);
	if (!s)
		return -1;
	double t = 0;
	ss_stepper_set_event(s, section_v1, SS_EVENT_RISING, NULL);
	int st = ss_stepper_reset(s, 0.0, y);
	for (long j = 0; st == SS_SUCCESS && j < n; j++) {
		int a = ss_stepper_advance(s, t + 1e4, &t, y);
		if (a != SS_EVENT) {
			CHECK(0, "crossing %ld of %ld: %d %s", j + 1, n, a, ss_stepper_error(s));
			st = SS_ESOLVER;
		}
		if (pts)
			memcpy(pts + j * N8, y, N8 * sizeof(double));
	}
	ss_stepper_free(s);
	return st == SS_SUCCESS ? 0 : -1;
}

/* The smallest k <= MAX_PERIOD with the last of pts[n] within DETECT_TOL of
 * the one k before, or 0. */
static long
near_return(const double *pts, long n)
{
	for (long k = 1; k <= MAX_PERIOD && k < n; k++)
		if (dist(pts + (n - 1) * N8, pts + (n - 1 - k) * N8) <= DETECT_TOL)
			return k;
	return 0;
}

typedef struct {
	const char *name;
	ss_orbit_result *r;
	double *q;   /* [k][8] the orbit's crossings, q[k-1] = x */
	long k;
} attractor;

static void
find(ss_params *p, const ss_stepper_config *cfg, const double y[], long want, attractor *a,
     double v0)
{
	double *pts = malloc(SKIP * N8 * sizeof(double)), x[N8];
	memcpy(x, y, sizeof x);
	ss_system sys = ss_nonsmooth_system(p);
	a->r = NULL;
	a->q = NULL;
	a->k = 0;
	if (!pts || crossings(ss_stepper_nonsmooth, &sys, cfg, x, SKIP, pts) != 0) {
		free(pts);
		return;
	}
	long k = near_return(pts, SKIP);
	free(pts);
	CHECK(k == want, "V0 = %g, %s: near-return after %d crossings at k = %ld, want %ld", v0,
	      a->name, SKIP, k, want);
	if (k == 0)
		return;
	ss_orbit_spec sp = SS_ORBIT_SPEC_INIT;
	sp.index = SS_V1;
	char msg[512] = "";
	x[SS_V1] = 0.0;
	int st = ss_nonsmooth_orbit_solve(p, cfg, &sp, x, k, 1e4, &a->r, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && a->r && a->r->kind == SS_ORBIT_PERIODIC,
	      "V0 = %g, %s: Newton with k = %ld: %d %s", v0, a->name, k, st, msg);
	if (st != SS_SUCCESS)
		return;
	CHECK(a->r->crossings == want && a->r->residual <= sp.newton_tol,
	      "V0 = %g, %s: %ld crossings (want %ld), residual %.3g", v0, a->name,
	      a->r->crossings, want, a->r->residual);
	a->k = a->r->crossings;
	a->q = malloc((size_t)a->k * N8 * sizeof(double));
	memcpy(x, a->r->x, sizeof x);
	if (a->q && crossings(ss_stepper_nonsmooth, &sys, cfg, x, a->k, a->q) != 0) {
		free(a->q);
		a->q = NULL;
	}
}

static void
check_attractor(ss_params *p, const ss_stepper_config *cfg, attractor *a, double v0)
{
	ss_orbit_result *r = a->r;
	if (!r || !a->q)
		return;
	const double mtol = 1e-6;   /* the multipliers' error: see the top */
	double m1 = hypot(r->mult_re[0] - 1.0, r->mult_im[0]);
	CHECK(m1 <= mtol, "V0 = %g, %s: trivial multiplier %.17g%+.17gi", v0, a->name,
	      r->mult_re[0], r->mult_im[0]);
	double m2 = hypot(r->mult_re[1], r->mult_im[1]);
	CHECK(m2 + mtol < 1.0, "V0 = %g, %s: |mu_2| = %.17g: not an attractor", v0, a->name, m2);
	/* the orbit's own period: no divisor of k closes it */
	for (long d = 1; d < a->k; d++)
		if (a->k % d == 0)
			CHECK(dist(a->q + (d - 1) * N8, r->x) > 1e3 * 1e-10,
			      "V0 = %g, %s: P^%ld(x) = x already", v0, a->name, d);
	/* a run started on it stays on it */
	long n = 100 * a->k < 1000 ? 1000 : 100 * a->k;
	double *pts = malloc((size_t)n * N8 * sizeof(double)), x[N8], worst = 0;
	memcpy(x, r->x, sizeof x);
	ss_system sys = ss_nonsmooth_system(p);
	if (pts && crossings(ss_stepper_nonsmooth, &sys, cfg, x, n, pts) == 0) {
		for (long j = 0; j < n; j++)
			worst = fmax(worst, dist(pts + j * N8, a->q + (j % a->k) * N8));
		CHECK(worst <= 1e-6, "V0 = %g, %s: started on the orbit, %ld crossings: %.3g from it",
		      v0, a->name, n, worst);
	}
	free(pts);
	/* Newton from a point 1e-4 off it */
	{
		ss_orbit_spec sp = SS_ORBIT_SPEC_INIT;
		sp.index = SS_V1;
		ss_orbit_result *r1 = NULL;
		char msg[512] = "";
		double x0[N8];
		memcpy(x0, r->x, sizeof x0);
		x0[SS_X1] += 1e-4;
		x0[SS_Z1] -= 1e-4;
		int st = ss_nonsmooth_orbit_solve(p, cfg, &sp, x0, a->k, 1e4, &r1, msg, sizeof msg);
		double dx = r1 ? dist_abs(r1->x, r->x) : INFINITY;
		CHECK(st == SS_SUCCESS && r1->crossings == a->k && dx <= 1e-7,
		      "V0 = %g, %s: Newton from 1e-4 off: %d %s, %ld crossings, %.3g from x*", v0,
		      a->name, st, msg, r1 ? r1->crossings : -1, dx);
		printf("V0 = %g, %s: Newton from 1e-4 off the orbit: %d iterations, %.2g from x*\n",
		       v0, a->name, r1 ? r1->iterations : -1, dx);
		ss_orbit_result_free(r1);
	}
	/* Newton with twice the period returns the orbit of k */
	ss_orbit_spec sp = SS_ORBIT_SPEC_INIT;
	sp.index = SS_V1;
	ss_orbit_result *r2 = NULL;
	char msg[512] = "";
	int st = ss_nonsmooth_orbit_solve(p, cfg, &sp, r->x, 2 * a->k, 1e4, &r2, msg, sizeof msg);
	CHECK(st == SS_SUCCESS && r2->crossings == a->k && fabs(r2->period - r->period) <= 1e-8,
	      "V0 = %g, %s: Newton with 2k = %ld: %d %s, %ld crossings, T %.17g against %.17g", v0,
	      a->name, 2 * a->k, st, msg, r2 ? r2->crossings : -1, r2 ? r2->period : NAN,
	      r->period);
	ss_orbit_result_free(r2);
	printf("V0 = %g, %s: %ld crossings, T = %.10f, %d iterations, residual %.2g; started on "
	       "it, %ld crossings within %.2g\n", v0, a->name, a->k, r->period, r->iterations,
	       r->residual, n, worst);
	for (int i = 0; i < N8; i++)
		printf("  mu_%d = %+.9f %+.9fi  |mu| %.9f  lambda %.6e\n", i + 1, r->mult_re[i],
		       r->mult_im[i], hypot(r->mult_re[i], r->mult_im[i]), r->exponents[i]);
	printf("  x* =");
	for (int i = 0; i < N8; i++)
		printf(" %.12g", r->x[i]);
	printf("\n");
}

static void
test_bistable(double v0, long want_zero, long want_eps)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = v0;
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.rtol = 1e-11;
	cfg.atol = 1e-13;
	attractor A = { .name = "from the zero state" }, B = { .name = "from eps = 1e-4's" };
	double y[N8] = { 0 };
	find(&p, &cfg, y, want_zero, &A, v0);
	/* the paper's eps = 1e-4 from the zero state, its section's settings */
	ss_params q = p;
	q.eps = 1e-4;
	ss_system sm = ss_model_system(&q);
	ss_stepper_config c2 = SS_STEPPER_CONFIG_INIT;
	c2.rtol = 1e-9;
	c2.atol = 1e-11;
	double z[N8] = { 0 };
	if (crossings(ss_stepper_dopri5_exp, &sm, &c2, z, SKIP, NULL) == 0)
		find(&p, &cfg, z, want_eps, &B, v0);
	check_attractor(&p, &cfg, &A, v0);
	check_attractor(&p, &cfg, &B, v0);
	if (A.q && B.q) {
		double dmin = INFINITY;
		for (long i = 0; i < A.k; i++)
			for (long j = 0; j < B.k; j++)
				dmin = fmin(dmin, dist_abs(A.q + i * N8, B.q + j * N8));
		CHECK(dmin > 1e-3, "V0 = %g: the two orbits are %.3g apart: the same attractor", v0,
		      dmin);
		printf("V0 = %g: the two orbits' closest points %.3g apart\n", v0, dmin);
	}
	ss_orbit_result_free(A.r);
	ss_orbit_result_free(B.r);
	free(A.q);
	free(B.q);
}

int
main(void)
{
	test_bistable(0.015, 10, 5);
	test_bistable(0.025, 1, 11);
	return check_done("test_nonsmooth_multistable");
}
