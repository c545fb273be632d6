/* expo4.c -- explicit exponential Runge-Kutta methods of stiff order 4 and
 * 5 with a diagonal linear part (the "expo4" and "expo5" stepper types).
 *
 * Why: while the body sticks, the friction row's own derivative
 * J88 = dV2'/dV2 = -G(N) fk'(V0 - V2) is large (mu0 N / eps, up to ~1e3)
 * and every other entry of the Jacobian is O(1).  Explicit methods then
 * lose accuracy on V2 (their stage order is 1) and dopri5 takes 83 % of
 * its steps there at h ~ 3e-3 (bench_sections, part 3).  An exponential
 * integrator treats the stiff linear part exactly: with
 *   y' = L y + g(y),   L = diag(J(y_n)) frozen over the step,
 *   g(y) = f(y) - L y,
 * Hochbruck & Ostermann's method (SIAM J. Numer. Anal. 43 (2005) 1069,
 * eq. (5.19); stiff order 4, five stages, c = 0, 1/2, 1/2, 1, 1/2) is, in
 * terms of D_j = g(Y_j) - g(y_n) = f(Y_j) - f(y_n) - L (Y_j - y_n) and
 * phi_k = phi_k(h L), phi_k' = phi_k(h L / 2), applied per component
 * (L is diagonal, so every phi is a scalar function):
 *   Y2 = y_n + h (phi_1'/2 f_n)
 *   Y3 = y_n + h (phi_1'/2 f_n + phi_2' D2)
 *   Y4 = y_n + h (phi_1 f_n + phi_2 (D2 + D3))
 *   Y5 = y_n + h (phi_1'/2 f_n + a52 (D2 + D3) + a54 D4)
 *        a52 = phi_2'/2 - phi_3 + phi_2/4 - phi_3'/2,  a54 = phi_2'/4 - a52
 *   y_{n+1} = y_n + h (phi_1 f_n + (4 phi_3 - phi_2) D4 + (4 phi_2 - 8 phi_3) D5)
 * The embedded solution uses Y2 and Y3 in place of Y5 (weights
 * 2 phi_2 - 4 phi_3 each, Y4's unchanged); it satisfies the stiff order-3
 * conditions of Hochbruck & Ostermann's Table 5.1 (sum b = phi_1,
 * sum b c = phi_2, sum b c^2 / 2 = phi_3, sum b psi_2 = 0), so
 *   err = h (2 phi_2 - 4 phi_3) (2 D5 - D2 - D3)
 * is of order 3.  With L = 0 the method is a classical explicit RK of
 * order 4(3).
 *
 * Error estimate: step doubling, not that embedded pair.  Both solutions
 * above use the abscissae 0, 1/2, 1 and the same stages but Y5, so when the
 * solution changes on a time scale close to h -- the relative velocity
 * passing through zero without sticking, u/eps from +14 to -10 in 0.1 --
 * both make the same quadrature error, and their distance misses it:
 * measured (one step from points of an accurate trajectory, V0 = 0.015,
 * tau ~ 1002.57, h = 2.5e-3): true local error 9.3e-10, estimate 8.1e-13;
 * with it as the controller's estimate the sections at rtol 1e-10 were
 * 1.7e-7 off (dopri5's at 1e-10: 9.6e-11).  So a step of length h is two
 * steps of h/2 (the solution kept), and the same step of length h once;
 *   err = |y_(h/2, h/2) - y_(h)| / (2^3 - 1)
 * (Richardson, assuming order >= 3: the stiff order of an exponential
 * method with a frozen linear part can fall below 4 where L varies within
 * the step; measured ~3.3 while sticking), and the controller is
 * ss_pi_control with q = 3.  The two halves freeze L at y_n (one Jacobian
 * a step).
 *
 * Cost a step: 14 evaluations of f (f(y_n), 4 for the step h, 4 + 1 + 4
 * for the halves), one Jacobian, and for each component with L_ii != 0
 * the phis at h L_ii, h L_ii / 2 and h L_ii / 4 from at most one exp
 * (phis3).  In this model only L_88 != 0, and the time goes to f: at
 * V0 = 0.015 (dopri5-exp, rtol 1e-10) f with its tanh takes ~50 % of the
 * run, the phis ~4 % (perf; four exp a trial before phis3: 3 % more).
 *
 * expo5: Luan & Ostermann's method of stiff order 5 with eight stages
 * (J. Comput. Appl. Math. 256 (2014) 168; c = 0, 1/2, 1/2, 1/4, 1/2, 1/5,
 * 2/3, 1; coefficients in coef5_one, checked against a Python transcription:
 * order 5 at L = 0 and on test_expo4's problem, part 1) in the same frame:
 * the same L, D_j, step doubling (23 evaluations a step: f(y_n), 7, 7 + 1
 * + 7) and the same err = |y_(h/2, h/2) - y_(h)| / 7 with q = 3 (the
 * asymptotic 1 / 31 of order 5 let sections at rtol 1e-10 go 5e-7 off
 * while sticking; 1 / 15 gave 3e-9).  Why: at equal evaluations it is far
 * more accurate while sticking, so its steps there are ~2.6x longer
 * (bench_sections part 3, dopri5-exp at rtol 1e-10: mean exponential step
 * 0.040 against 0.015, 579 evaluations per unit of tau against 905); alone
 * at rtol 1e-10 the V0 = 0.015 section is 1.1e-10 off against expo4's
 * 3.1e-9 for the same CPU time.
 *
 * Error norm, step controller, output times and events: as dopri5.c (GSL's
 * "y" norm, the PI controller of onestep.c, partial steps of the method
 * from (t_n, y_n) for output times and events, the onestep.c loop).
 * Needs the system's Jacobian (sys->jac).
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_lyapunov.h"
#include "stickslip/ss_stepper.h"
#include "stepper_impl.h"
#include "tangent_impl.h"

#define EX4_RICH (1.0 / 7.0)   /* 1 / (2^q - 1), q = 3: see the opening comment */
#define EX4_Q 3

typedef struct {
	double p1, p1h, p2, p2h, a52, a54, b4, b5;
} ex4_coef;

/* Luan & Ostermann's expRK5s8: c = 0, 1/2, 1/2, 1/4, 1/2, 1/5, 2/3, 1;
 * p1c = c phi_1(c z) for c = 1/2 (h), 1/4 (q), 1/5 (f), 2/3 (t), 1. */
typedef struct {
	double p1, p1h, p1q, p1f, p1t;
	double a32, a43, a53, a54, a64, a65, a74, a75, a76, a85, a86, a87, b6, b7, b8;
} ex5_coef;

/* The method's work space and linear part (stepper_impl.h). */
struct ss_ex4_work {
	size_t n;
	double *lam, *tmp, *k, *d2, *d3, *d4, *d5, *d6, *d7, *d8, *yfull, *ymid, *fmid, *jac;
	int order;                     /* 4: Hochbruck & Ostermann; 5: Luan & Ostermann */
	ex4_coef *co_full, *co_half;   /* per component, for the lengths co_full_h, co_half_h */
	ex5_coef *c5_full, *c5_half;   /* the same for order 5 */
	ex5_coef zero5;
	unsigned char *z5_full, *z5_half;   /* 1 where c5_full, c5_half hold zero5 */
	double co_full_h, co_half_h, c5_full_h, c5_half_h;
	ex4_coef zero;                 /* the coefficients where L_ii = 0 */
	long rhs_evals, jac_evals;
};

/* inv_fact[k] = 1/(k+3)!, k = 0..17 (each factorial exact in a double, so
 * each entry the correctly rounded reciprocal) */
static const double inv_fact[] = {
	1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0, 1.0 / 720.0, 1.0 / 5040.0,
	1.0 / 40320.0, 1.0 / 362880.0, 1.0 / 3628800.0, 1.0 / 39916800.0,
	1.0 / 479001600.0, 1.0 / 6227020800.0, 1.0 / 87178291200.0,
	1.0 / 1307674368000.0, 1.0 / 20922789888000.0,
	1.0 / 355687428096000.0, 1.0 / 6402373705728000.0,
	1.0 / 121645100408832000.0, 1.0 / 2432902008176640000.0,
};

/* phi_1..phi_3 of z: Taylor for |z| < 1 (phi_3 by Horner, the others by
 * phi_{k-1} = 1/(k-1)! + z phi_k, no cancellation), else from e = exp(z)
 * (the recurrence phi_k = (phi_{k-1} - 1/(k-1)!) / z loses at most ~2 bits
 * at |z| = 1); e is not read when |z| < 1. */
static void
phis(double z, double e, double *p1, double *p2, double *p3)
{
	if (fabs(z) < 1.0) {
		/* phi_3 = sum_{k>=0} z^k / (k+3)!; 17 terms: |z|^17/20! < 5e-19 */
		double s = inv_fact[16];   /* 1/19! */
		for (int k = 15; k >= 0; k--)
			s = inv_fact[k] + z * s;
		*p3 = s;
		*p2 = 0.5 + z * s;
		*p1 = 1.0 + z * *p2;
		return;
	}
	*p1 = (e - 1.0) / z;
	*p2 = (*p1 - 1.0) / z;
	*p3 = (*p2 - 0.5) / z;
}

typedef struct {
	double p1, p2, p3;
} ex4_phis;

/* The coefficients of a step of length h from the phis at h L_ii (a) and
 * h L_ii / 2 (b). */
static void
coef_from(const ex4_phis *a, const ex4_phis *b, ex4_coef *c)
{
	c->p1 = a->p1;
	c->p1h = 0.5 * b->p1;
	c->p2 = a->p2;
	c->p2h = b->p2;
	c->a52 = 0.5 * b->p2 - a->p3 + 0.25 * a->p2 - 0.5 * b->p3;
	c->a54 = 0.25 * b->p2 - c->a52;
	c->b4 = 4.0 * a->p3 - a->p2;
	c->b5 = 4.0 * a->p2 - 8.0 * a->p3;
}

/* The phis at z, z/2 and z/4 (the step h and its halves need all three)
 * from one exp: exp(z/2) = exp(z/4)^2, exp(z) = exp(z/2)^2 where the
 * Taylor branch does not serve (each squaring doubles the relative error:
 * ~2.5 ulps of exp(z) at most, far below phis's ~2 bits lost at |z| = 1). */
static void
phis3(double z, ex4_phis ph[3])
{
	double e[3] = { 0, 0, 0 };
	if (fabs(0.25 * z) >= 1.0)
		e[2] = exp(0.25 * z);
	if (fabs(0.5 * z) >= 1.0)
		e[1] = e[2] != 0 ? e[2] * e[2] : exp(0.5 * z);
	if (fabs(z) >= 1.0)
		e[0] = e[1] != 0 ? e[1] * e[1] : exp(z);
	for (int k = 0; k < 3; k++) {
		double zk = k == 0 ? z : k == 1 ? 0.5 * z : 0.25 * z;
		phis(zk, e[k], &ph[k].p1, &ph[k].p2, &ph[k].p3);
	}
}

static void
coef_one(double z, ex4_coef *c)
{
	ex4_phis ph[3];
	phis3(z, ph);
	coef_from(&ph[0], &ph[1], c);
}

/* phi_1..phi_4 of z, as phis() (phi_4's recurrence from exp loses ~3
 * bits more at |z| = 1). */
static void
phis4(double z, double p[4])
{
	if (fabs(z) < 1.0) {
		/* phi_4 = sum_{k>=0} z^k / (k+4)!; 17 terms: |z|^17/21! < 2e-20 */
		double s = inv_fact[17];   /* 1/20! */
		for (int k = 15; k >= 0; k--)
			s = inv_fact[k + 1] + z * s;
		p[3] = s;
		p[2] = 1.0 / 6.0 + z * p[3];
		p[1] = 0.5 + z * p[2];
		p[0] = 1.0 + z * p[1];
		return;
	}
	double e = exp(z);
	p[0] = (e - 1.0) / z;
	p[1] = (p[0] - 1.0) / z;
	p[2] = (p[1] - 0.5) / z;
	p[3] = (p[2] - 1.0 / 6.0) / z;
}

/* expRK5s8's coefficients for z = h L_ii (Luan & Ostermann, J. Comput.
 * Appl. Math. 256 (2014) 168, the method of stiff order 5 with 8 stages),
 * with pt(k, c) = c^k phi_k(c z). */
static void
coef5_one(double z, ex5_coef *c)
{
	static const double cs[5] = { 1.0, 0.5, 0.25, 0.2, 2.0 / 3.0 };
	double pt[5][5];   /* pt[m][k] = cs[m]^k phi_k(cs[m] z), k = 1..4 */
	for (int m = 0; m < 5; m++) {
		double p[4], ck = cs[m];
		phis4(cs[m] * z, p);
		for (int k = 1; k <= 4; k++) {
			pt[m][k] = ck * p[k - 1];
			ck *= cs[m];
		}
	}
	const double *P = pt[0], *H = pt[1], *Q = pt[2], *F = pt[3], *T = pt[4];
	c->p1 = P[1];
	c->p1h = H[1];
	c->p1q = Q[1];
	c->p1f = F[1];
	c->p1t = T[1];
	c->a32 = 2 * H[2];
	c->a43 = 2 * Q[2];
	c->a53 = -2 * H[2] + 16 * H[3];
	c->a54 = 8 * H[2] - 32 * H[3];
	c->a64 = 8 * F[2] - 32 * F[3];
	c->a65 = -2 * F[2] + 16 * F[3];
	c->a74 = -(125.0 / 162.0) * c->a64;
	c->a75 = (125.0 / 1944.0) * c->a64 - (4.0 / 3.0) * T[2] + (40.0 / 3.0) * T[3];
	c->a76 = (3125.0 / 3888.0) * c->a64 + (25.0 / 3.0) * T[2] - (100.0 / 3.0) * T[3];
	double ph = (5.0 / 32.0) * c->a64 - (25.0 / 28.0) * F[2] + (81.0 / 175.0) * T[2]
		    - (162.0 / 25.0) * T[3] + (150.0 / 7.0) * F[4] + (972.0 / 35.0) * T[4]
		    + 6 * P[4];
	c->a85 = -(16.0 / 3.0) * P[2] + (208.0 / 3.0) * P[3] - 40 * ph;
	c->a86 = (250.0 / 21.0) * P[2] - (250.0 / 3.0) * P[3] + (250.0 / 7.0) * ph;
	c->a87 = (27.0 / 14.0) * P[2] - 27 * P[3] + (135.0 / 7.0) * ph;
	c->b6 = (125.0 / 14.0) * P[2] - (625.0 / 14.0) * P[3] + (1125.0 / 14.0) * P[4];
	c->b7 = -(27.0 / 14.0) * P[2] + (162.0 / 7.0) * P[3] - (405.0 / 7.0) * P[4];
	c->b8 = 0.5 * P[2] - 6.5 * P[3] + 22.5 * P[4];
}

/* The coefficient tables below are computed once per distinct L_ii: a
 * component whose L_ii equals the last nonzero one's copies its
 * coefficients (the same function of the same argument, so the same
 * bits).  On a tangent system (ss_tangent_create) L repeats the base
 * system's diagonal in every block, and the sliding model's only nonzero
 * L_88 would otherwise cost k + 1 evaluations of the phis (with k = 7:
 * 15 % of a Lyapunov run's time, perf). */
/* zero[i] says co[i] holds zero5 already: the coefficients at L_ii = 0 do
 * not depend on h, so they are written once, not at every step (the copies
 * of the 20 coefficients into the 56 of 64 components of a tangent system
 * whose L_ii are 0 were ~5 % of a Lyapunov run, perf). */
static void
coefs5(ss_ex4_work *w, ex5_coef *co, unsigned char *zero, double *co_h, double h)
{
	if (h == *co_h)
		return;
	size_t last = SIZE_MAX;
	for (size_t i = 0; i < w->n; i++) {
		if (w->lam[i] == 0) {
			if (!zero[i])
				co[i] = w->zero5;
			zero[i] = 1;
			continue;
		}
		zero[i] = 0;
		if (last != SIZE_MAX && w->lam[i] == w->lam[last]) {
			co[i] = co[last];
		} else {
			coef5_one(h * w->lam[i], &co[i]);
			last = i;
		}
	}
	*co_h = h;
}

static void
coefs(ss_ex4_work *w, ex4_coef *co, double *co_h, double h)
{
	if (h == *co_h)
		return;
	size_t last = SIZE_MAX;
	for (size_t i = 0; i < w->n; i++) {
		if (w->lam[i] == 0) {
			co[i] = w->zero;
		} else if (last != SIZE_MAX && w->lam[i] == w->lam[last]) {
			co[i] = co[last];
		} else {
			coef_one(h * w->lam[i], &co[i]);
			last = i;
		}
	}
	*co_h = h;
}

/* Both caches for a trial of length h (the step h and its halves): three
 * phis and at most one exp per component with L_ii != 0, where coefs() for
 * each would take four phis. */
static void
coefs_both(ss_ex4_work *w, double h)
{
	if (h == w->co_full_h && 0.5 * h == w->co_half_h)
		return;
	size_t last = SIZE_MAX;
	for (size_t i = 0; i < w->n; i++) {
		if (w->lam[i] == 0) {
			w->co_full[i] = w->co_half[i] = w->zero;
		} else if (last != SIZE_MAX && w->lam[i] == w->lam[last]) {
			w->co_full[i] = w->co_full[last];
			w->co_half[i] = w->co_half[last];
		} else {
			ex4_phis ph[3];
			phis3(h * w->lam[i], ph);
			coef_from(&ph[0], &ph[1], &w->co_full[i]);
			coef_from(&ph[1], &ph[2], &w->co_half[i]);
			last = i;
		}
	}
	w->co_full_h = h;
	w->co_half_h = 0.5 * h;
}

ss_ex4_work *
ss_ex4_work_new(size_t n, int order)
{
	ss_ex4_work *w = calloc(1, sizeof *w);
	double *mem = calloc(13 * n + n * n, sizeof(double));
	ex4_coef *co = calloc(2 * n, sizeof *co);
	ex5_coef *c5 = calloc(2 * n, sizeof *c5);
	unsigned char *z5 = calloc(2 * n, 1);
	if (!w || !mem || !co || !c5 || !z5) {
		free(w);
		free(mem);
		free(co);
		free(c5);
		free(z5);
		return NULL;
	}
	w->z5_full = z5;
	w->z5_half = z5 + n;
	w->n = n;
	w->order = order;
	double **v[] = { &w->lam, &w->tmp, &w->k, &w->d2, &w->d3, &w->d4, &w->d5, &w->d6,
			 &w->d7, &w->d8, &w->yfull, &w->ymid, &w->fmid };
	for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
		*v[i] = mem + i * n;
	w->jac = mem + 13 * n;
	w->c5_full = c5;
	w->c5_half = c5 + n;
	coef5_one(0.0, &w->zero5);
	w->co_full = co;
	w->co_half = co + n;
	coef_one(0.0, &w->zero);
	return w;
}

void
ss_ex4_work_free(ss_ex4_work *w)
{
	if (!w)
		return;
	free(w->lam);
	free(w->co_full);
	free(w->c5_full);
	free(w->z5_full);
	free(w);
}

int
ss_ex4_linear_part(ss_ex4_work *w, const ss_system *sys, double t, const double *y)
{
	const size_t n = w->n;
	const ss_tangent *tg = ss_tangent_of_system(sys);
	if (tg) {
		/* The diagonal of a tangent system's Jacobian (tangent.c's
		 * ext_jac: the base J in each of the k + 1 blocks, 0 for q) from
		 * the base Jacobian alone: the same values without the dense
		 * (n (1 + k) + 1)^2 matrix. */
		const ss_system *base = ss_tangent_base(tg);
		const size_t nb = base->dim;
		int st = base->jac(t, y, w->jac, NULL, base->params);
		if (st != SS_SUCCESS)
			return st;
		w->jac_evals++;
		for (size_t i = 0; i < nb; i++)
			w->lam[i] = isfinite(w->jac[i * nb + i]) ? w->jac[i * nb + i] : 0.0;
		for (size_t i = nb; i + 1 < n; i++)
			w->lam[i] = w->lam[i % nb];
		w->lam[n - 1] = 0.0;
		w->co_full_h = w->co_half_h = 0;
		w->c5_full_h = w->c5_half_h = 0;
		return SS_SUCCESS;
	}
	int st = sys->jac(t, y, w->jac, NULL, sys->params);
	if (st != SS_SUCCESS)
		return st;
	w->jac_evals++;
	for (size_t i = 0; i < n; i++)
		w->lam[i] = isfinite(w->jac[i * n + i]) ? w->jac[i * n + i] : 0.0;
	w->co_full_h = w->co_half_h = 0;
	w->c5_full_h = w->c5_half_h = 0;
	return SS_SUCCESS;
}

double
ss_ex4_lambda_max(const ss_ex4_work *w)
{
	double m = 0;
	for (size_t i = 0; i < w->n; i++)
		m = fmax(m, fabs(w->lam[i]));
	return m;
}

void
ss_ex4_counts(const ss_ex4_work *w, long *rhs_evals, long *jac_evals)
{
	*rhs_evals = w->rhs_evals;
	*jac_evals = w->jac_evals;
}

/* d = f(Y) - f0 - lam (Y - y0), f(Y) into k. */
static int
stage_d(ss_ex4_work *w, const ss_system *sys, double t, const double *Y, const double *y0,
	const double *f0, double *d)
{
	const size_t n = sys->dim;   /* w->n, or the base of a tangent system's (trial) */
	int st = sys->rhs(t, Y, w->k, sys->params);
	if (st != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		d[i] = w->k[i] - f0[i] - w->lam[i] * (Y[i] - y0[i]);
	return SS_SUCCESS;
}

/* One step of the method of length h from (t, y, f = f(y)) with the
 * coefficients c (for h), the order-4 solution into out. */
static int
one_step(ss_ex4_work *w, const ss_system *sys, const ex4_coef *c, double t, const double *y,
	 const double *f, double h, double *out)
{
	const size_t n = sys->dim;
	double *Y = w->tmp, *d2 = w->d2, *d3 = w->d3, *d4 = w->d4, *d5 = w->d5;
	int st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * c[i].p1h * f[i];
	if ((st = stage_d(w, sys, t + 0.5 * h, Y, y, f, d2)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * (c[i].p1h * f[i] + c[i].p2h * d2[i]);
	if ((st = stage_d(w, sys, t + 0.5 * h, Y, y, f, d3)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * (c[i].p1 * f[i] + c[i].p2 * (d2[i] + d3[i]));
	if ((st = stage_d(w, sys, t + h, Y, y, f, d4)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * (c[i].p1h * f[i] + c[i].a52 * (d2[i] + d3[i]) + c[i].a54 * d4[i]);
	if ((st = stage_d(w, sys, t + 0.5 * h, Y, y, f, d5)) != SS_SUCCESS)
		return st;
	w->rhs_evals += 4;
	for (size_t i = 0; i < n; i++)
		out[i] = y[i] + h * (c[i].p1 * f[i] + c[i].b4 * d4[i] + c[i].b5 * d5[i]);
	return SS_SUCCESS;
}

/* One step of expRK5s8 (see coef5_one), as one_step. */
static int
one_step5(ss_ex4_work *w, const ss_system *sys, const ex5_coef *c, double t, const double *y,
	  const double *f, double h, double *out)
{
	const size_t n = sys->dim;
	double *Y = w->tmp, *d2 = w->d2, *d3 = w->d3, *d4 = w->d4, *d5 = w->d5, *d6 = w->d6,
	       *d7 = w->d7, *d8 = w->d8;
	int st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * c[i].p1h * f[i];
	if ((st = stage_d(w, sys, t + 0.5 * h, Y, y, f, d2)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * (c[i].p1h * f[i] + c[i].a32 * d2[i]);
	if ((st = stage_d(w, sys, t + 0.5 * h, Y, y, f, d3)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * (c[i].p1q * f[i] + c[i].a43 * d3[i]);
	if ((st = stage_d(w, sys, t + 0.25 * h, Y, y, f, d4)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * (c[i].p1h * f[i] + c[i].a53 * d3[i] + c[i].a54 * d4[i]);
	if ((st = stage_d(w, sys, t + 0.5 * h, Y, y, f, d5)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * (c[i].p1f * f[i] + c[i].a64 * d4[i] + c[i].a65 * d5[i]);
	if ((st = stage_d(w, sys, t + 0.2 * h, Y, y, f, d6)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * (c[i].p1t * f[i] + c[i].a74 * d4[i] + c[i].a75 * d5[i]
				   + c[i].a76 * d6[i]);
	if ((st = stage_d(w, sys, t + (2.0 / 3.0) * h, Y, y, f, d7)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		Y[i] = y[i] + h * (c[i].p1 * f[i] + c[i].a85 * d5[i] + c[i].a86 * d6[i]
				   + c[i].a87 * d7[i]);
	if ((st = stage_d(w, sys, t + h, Y, y, f, d8)) != SS_SUCCESS)
		return st;
	w->rhs_evals += 7;
	for (size_t i = 0; i < n; i++)
		out[i] = y[i] + h * (c[i].p1 * f[i] + c[i].b6 * d6[i] + c[i].b7 * d7[i]
				     + c[i].b8 * d8[i]);
	return SS_SUCCESS;
}

/* One step of length h of the work space's method, with the coefficients
 * for h (full) or for the halves' h (half) already in place. */
static int
method_step(ss_ex4_work *w, const ss_system *sys, int half, double t, const double *y,
	    const double *f, double h, double *out)
{
	if (w->order == 5)
		return one_step5(w, sys, half ? w->c5_half : w->c5_full, t, y, f, h, out);
	return one_step(w, sys, half ? w->co_half : w->co_full, t, y, f, h, out);
}

int
ss_ex4_halves(ss_ex4_work *w, const ss_system *sys, double t, const double *y,
	      const double *f, double h, double *out)
{
	int st;
	if (w->order == 5)
		coefs5(w, w->c5_half, w->z5_half, &w->c5_half_h, 0.5 * h);
	else
		coefs(w, w->co_half, &w->co_half_h, 0.5 * h);
	if ((st = method_step(w, sys, 1, t, y, f, 0.5 * h, w->ymid)) != SS_SUCCESS)
		return st;
	if ((st = sys->rhs(t + 0.5 * h, w->ymid, w->fmid, sys->params)) != SS_SUCCESS)
		return st;
	w->rhs_evals++;
	return method_step(w, sys, 1, t + 0.5 * h, w->ymid, w->fmid, 0.5 * h, out);
}

int
ss_ex4_trial(ss_ex4_work *w, const ss_system *sys, const ss_system *full_sys, double t,
	     const double *y, const double *f, double h, double rtol, double atol,
	     const double *scale, double *out, double *err)
{
	const size_t n = w->n;
	int st;
	if (!full_sys)
		full_sys = sys;
	const size_t nf = full_sys->dim;   /* the components the estimate covers */
	if (w->order == 5)
		coefs5(w, w->c5_full, w->z5_full, &w->c5_full_h, h);
	else
		coefs_both(w, h);
	if ((st = method_step(w, full_sys, 0, t, y, f, h, w->yfull)) != SS_SUCCESS)
		return st;
	if ((st = ss_ex4_halves(w, sys, t, y, f, h, out)) != SS_SUCCESS)
		return st;
	double e = 0, fin = 0;
	for (size_t i = 0; i < nf; i++) {
		double r = fabs((out[i] - w->yfull[i]) * EX4_RICH)
			   / (scale && scale[i] > 0 ? scale[i] : atol + rtol * fabs(out[i]));
		if (!(r <= e))   /* also takes up NaN */
			e = r;
		fin += 0.0 * w->yfull[i];   /* NaN when not finite */
	}
	for (size_t i = 0; i < n; i++)
		fin += 0.0 * out[i];
	*err = fin != 0 ? INFINITY : e;
	return SS_SUCCESS;
}

int
ss_tangent_layout_of(const ss_stepper_type *T, const ss_system *sys, ss_tangent_layout *tl,
		     char *msg, size_t len)
{
	memset(tl, 0, sizeof *tl);
	if (!ss_stepper_type_has(T, SS_STEPPER_TANGENT_ONLY))
		return SS_SUCCESS;
	const ss_tangent *tg = ss_tangent_of_system(sys);
	if (!tg) {
		ss_msg(msg, len, "%s: integrates only systems made by ss_tangent_create", T->name);
		return SS_EINVAL;
	}
	tl->on = 1;
	tl->base = ss_tangent_base(tg);
	tl->nb = tl->base->dim;
	tl->m = ss_tangent_k(tg);
	return SS_SUCCESS;
}

/* ---- the "expo4" stepper type ----------------------------------------- */

typedef struct {
	ss_onestep_base b;    /* first: sys, cfg, the loop, y_n, the pending step, h, the
				 controller */
	double *fn;           /* f(t_n, y_n) */
	ss_ex4_work *w;
	int have_fn, have_lam;
	/* the tangent types: the extended system's layout, the error scales
	 * of its vectors (ss_tangent_scales) */
	ss_tangent_layout tl;
	double *scale;        /* NULL: GSL's norm (not a tangent type) */
} ex4_state;

/* The tangent types' error scale of a vector: TANGENT_FACTOR rtol times its
 * largest component (ss_tangent_scales; dopri5_exp.c says why 1). */
#define TANGENT_FACTOR 1.0

static int
ex4_check(const ss_stepper_type *T, const ss_stepper_config *cfg, char *msg, size_t len)
{
	return ss_check_adaptive(T->name, cfg, msg, len);
}

static void
release(void *ctx)
{
	ex4_state *s = ctx;
	ss_ex4_work_free(s->w);
}

static void
restart(void *ctx)
{
	ex4_state *s = ctx;
	s->have_fn = s->have_lam = 0;
}

/* The method's solution at t_n + tau (two halves, as an accepted step). */
static int
partial(void *ctx, double tau, double *out)
{
	ex4_state *s = ctx;
	int st = ss_ex4_halves(s->w, &s->b.sys, s->b.os.t_n, s->b.y, s->fn, tau, out);
	if (st != SS_SUCCESS)
		return st;
	return ss_all_finite(out, s->b.sys.dim) ? SS_SUCCESS : SS_ENONFINITE;
}

/* A trial step of length h into ynext (ss_onestep_trial_fn). */
static int
trial(void *ctx, double h, double *err)
{
	ex4_state *s = ctx;
	return ss_ex4_trial(s->w, &s->b.sys, s->tl.base, s->b.os.t_n, s->b.y, s->fn, h,
			    s->b.cfg.rtol, s->b.cfg.atol, s->scale, s->b.ynext, err);
}

static int
take_step(void *ctx, char *reason, size_t len)
{
	ex4_state *s = ctx;
	int st = ss_onestep_base_f_n(&s->b, s->fn, &s->have_fn);
	if (st != SS_SUCCESS)
		return ss_onestep_failed(reason, len, "the right-hand side", st);
	if (!s->have_lam) {
		if ((st = ss_ex4_linear_part(s->w, &s->b.sys, s->b.os.t_n, s->b.y)) != SS_SUCCESS)
			return ss_onestep_failed(reason, len, "the Jacobian", st);
		s->have_lam = 1;
	}
	if (s->tl.on)   /* the vectors' sizes at the step's start */
		ss_tangent_scales(s->tl.nb, s->tl.m, s->b.y, s->b.cfg.rtol, TANGENT_FACTOR, s->scale);
	return ss_onestep_base_steps(&s->b, trial, s, "the right-hand side", NULL, reason, len);
}

static void
commit(void *ctx)
{
	ex4_state *s = ctx;
	ss_onestep_base_swap(&s->b);
	s->have_fn = s->have_lam = 0;
}

/* The work space's evaluations are counted there. */
static void
more_stats(const void *ctx, ss_stepper_stats *st)
{
	const ex4_state *s = ctx;
	long rhs, jac;
	ss_ex4_counts(s->w, &rhs, &jac);
	st->rhs_evals += rhs;
	st->jac_evals = jac;
}

static const ss_onestep_ops ex4_ops = {
	.take_step = take_step, .commit = commit, .partial = partial, .restart = restart,
	.stats = more_stats, .release = release,
};

/* expo4 or expo5: the type's order is the method's (4 or 5). */
static void *
ex4_alloc(const ss_stepper_type *T, const ss_system *sys, const ss_stepper_config *cfg,
	  char *msg, size_t len)
{
	if (!sys->jac) {
		ss_msg(msg, len, "%s: needs the system's Jacobian (its diagonal is the "
		       "method's linear part)", T->name);
		return NULL;
	}
	ss_tangent_layout tl;
	if (ss_tangent_layout_of(T, sys, &tl, msg, len) != SS_SUCCESS)
		return NULL;
	ex4_state *s = ss_onestep_base_new(T, sys, cfg, &ex4_ops, EX4_Q, sizeof *s, 2 * sys->dim,
					   msg, len);
	if (!s)
		return NULL;
	if (!(s->w = ss_ex4_work_new(sys->dim, T->order)))
		return ss_onestep_base_oom(s, msg, len);
	double *scale;
	double **v[] = { &s->fn, &scale };
	ss_onestep_base_vectors(&s->b, v, 2);
	s->tl = tl;
	s->scale = tl.on ? scale : NULL;
	return s;
}

static const ss_stepper_type expo4_type = {
	.name = "expo4",
	.summary = "exponential RK of stiff order 4 (Hochbruck-Ostermann), L = diag J: "
		   "the friction's stiffness exactly",
	.cost = "14 f and 1 J a step (step doubling)",
	.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_NEEDS_JAC | SS_STEPPER_STIFF | SS_STEPPER_EVENTS
		 | SS_STEPPER_H_LIMIT,
	.order = 4,
	.tangent = &ss_stepper_expo4_tangent,
	.check = ex4_check, .alloc = ex4_alloc, .reset = ss_onestep_type_reset,
	.advance = ss_onestep_type_advance, .stats = ss_onestep_type_stats,
	.free = ss_onestep_type_free, .set_event = ss_onestep_type_set_event,
};

static const ss_stepper_type expo5_type = {
	.name = "expo5",
	.summary = "exponential RK of stiff order 5 (Luan-Ostermann), L = diag J",
	.cost = "23 f and 1 J a step (step doubling)",
	.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_NEEDS_JAC | SS_STEPPER_STIFF | SS_STEPPER_EVENTS
		 | SS_STEPPER_H_LIMIT,
	.order = 5,
	.tangent = &ss_stepper_expo5_tangent,
	.check = ex4_check, .alloc = ex4_alloc, .reset = ss_onestep_type_reset,
	.advance = ss_onestep_type_advance, .stats = ss_onestep_type_stats,
	.free = ss_onestep_type_free, .set_event = ss_onestep_type_set_event,
};

static const ss_stepper_type expo4_tangent_type = {
	.name = "expo4-tangent",
	.summary = "expo4 for tangent systems: each tangent vector's error relative to its "
		   "own size",
	.cost = "as expo4",
	.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_NEEDS_JAC | SS_STEPPER_STIFF
		 | SS_STEPPER_H_LIMIT | SS_STEPPER_TANGENT_ONLY,
	.order = 4,
	.check = ex4_check, .alloc = ex4_alloc, .reset = ss_onestep_type_reset,
	.advance = ss_onestep_type_advance, .stats = ss_onestep_type_stats,
	.free = ss_onestep_type_free,
};

static const ss_stepper_type expo5_tangent_type = {
	.name = "expo5-tangent",
	.summary = "expo5 for tangent systems: each tangent vector's error relative to its "
		   "own size",
	.cost = "as expo5",
	.flags = SS_STEPPER_ADAPTIVE | SS_STEPPER_NEEDS_JAC | SS_STEPPER_STIFF
		 | SS_STEPPER_H_LIMIT | SS_STEPPER_TANGENT_ONLY,
	.order = 5,
	.check = ex4_check, .alloc = ex4_alloc, .reset = ss_onestep_type_reset,
	.advance = ss_onestep_type_advance, .stats = ss_onestep_type_stats,
	.free = ss_onestep_type_free,
};
const ss_stepper_type *const ss_stepper_expo4 = &expo4_type;
const ss_stepper_type *const ss_stepper_expo5 = &expo5_type;
const ss_stepper_type *const ss_stepper_expo4_tangent = &expo4_tangent_type;
const ss_stepper_type *const ss_stepper_expo5_tangent = &expo5_tangent_type;
