/* rk4.c -- classical fourth-order Runge-Kutta with a fixed step h, the
 * paper's integrator (h = 0.001).  Abramowitz & Stegun 25.5.10:
 *   k1 = f(t, y),  k2 = f(t + h/2, y + h k1/2),  k3 = f(t + h/2, y + h k2/2),
 *   k4 = f(t + h, y + h k3),  y+ = y + h (k1 + 2 k2 + 2 k3 + k4) / 6.
 *
 * The solution lives on the grid t_n = t0 + n h (n counted, not summed, so
 * the grid does not drift).  An output time between two grid points is
 * served by one extra RK4 step of the remaining length from the last grid
 * point into a scratch vector; the grid itself is never moved, so the
 * trajectory does not depend on the output times asked for.
 *
 * Stability: for the real eigenvalue lambda of the sticking phase,
 * lambda ~ -mu0 N / eps (about -42 at the paper's values), RK4 needs
 * h |lambda| < 2.785; h = 0.001 is far inside.  A step whose result is not
 * finite fails with SS_ENONFINITE, the state left at the last finite step.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_stepper.h"
#include "stepper_impl.h"

typedef struct {
	ss_system sys;
	double h;
	double t0;
	long n;            /* grid index of y */
	double *y;         /* solution at t0 + n h */
	double *k1, *k2, *k3, *k4, *tmp;
	long rhs_evals;
	long steps;
	double last_h;
} rk4_state;

/* A grid point within this fraction of h of t_out counts as t_out: far
 * below h, far above the rounding of t0 + n h (~1e-16 n h). */
#define GRID_SNAP 1e-9

static int
rk4_check(const ss_stepper_config *cfg, char *msg, size_t len)
{
	if (!(cfg->h > 0) || !isfinite(cfg->h)) {
		ss_msg(msg, len, "rk4: h = %g must be a finite number > 0", cfg->h);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

static void *
rk4_alloc(const ss_system *sys, const ss_stepper_config *cfg, char *msg, size_t len)
{
	rk4_state *s = calloc(1, sizeof *s);
	double *mem = calloc(6 * sys->dim, sizeof(double));
	if (!s || !mem) {
		free(s);
		free(mem);
		ss_msg(msg, len, "rk4: out of memory");
		return NULL;
	}
	s->sys = *sys;
	s->h = cfg->h;
	s->y = mem;
	s->k1 = mem + sys->dim;
	s->k2 = mem + 2 * sys->dim;
	s->k3 = mem + 3 * sys->dim;
	s->k4 = mem + 4 * sys->dim;
	s->tmp = mem + 5 * sys->dim;
	return s;
}

static int
rk4_reset(void *vs, double t0, const double y0[])
{
	rk4_state *s = vs;
	s->t0 = t0;
	s->n = 0;
	memcpy(s->y, y0, s->sys.dim * sizeof(double));
	return SS_SUCCESS;
}

/* One RK4 step of length h from (t, y) into out (out may equal y). */
static int
rk4_step(rk4_state *s, double t, const double *y, double h, double *out)
{
	const size_t n = s->sys.dim;
	void *p = s->sys.params;
	double *k1 = s->k1, *k2 = s->k2, *k3 = s->k3, *k4 = s->k4, *tmp = s->tmp;
	int st;
	if ((st = s->sys.rhs(t, y, k1, p)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		tmp[i] = y[i] + 0.5 * h * k1[i];
	if ((st = s->sys.rhs(t + 0.5 * h, tmp, k2, p)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		tmp[i] = y[i] + 0.5 * h * k2[i];
	if ((st = s->sys.rhs(t + 0.5 * h, tmp, k3, p)) != SS_SUCCESS)
		return st;
	for (size_t i = 0; i < n; i++)
		tmp[i] = y[i] + h * k3[i];
	if ((st = s->sys.rhs(t + h, tmp, k4, p)) != SS_SUCCESS)
		return st;
	s->rhs_evals += 4;
	for (size_t i = 0; i < n; i++)
		out[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
	return SS_SUCCESS;
}

static int
rk4_advance(void *vs, double t_out, double *t, double y[], char *reason, size_t len)
{
	rk4_state *s = vs;
	const size_t dim = s->sys.dim;
	const double h = s->h;
	int st;
	/* Whole steps while the next grid point is not past t_out. */
	while (s->t0 + (double)(s->n + 1) * h <= t_out + GRID_SNAP * h) {
		double tn = s->t0 + (double)s->n * h;
		st = rk4_step(s, tn, s->y, h, y);
		if (st == SS_SUCCESS && !ss_all_finite(y, dim))
			st = SS_ENONFINITE;
		if (st != SS_SUCCESS) {
			*t = tn;
			memcpy(y, s->y, dim * sizeof(double));
			ss_msg(reason, len, st == SS_ENONFINITE
			       ? "the step from here to t + h = %.17g gave a non-finite state "
				 "(unstable: h |lambda| beyond RK4's bound 2.785?)"
			       : "the right-hand side failed in the step to t + h = %.17g",
			       tn + h);
			return st;
		}
		memcpy(s->y, y, dim * sizeof(double));
		s->n++;
		s->steps++;
		s->last_h = h;
	}
	double tn = s->t0 + (double)s->n * h;
	double rest = t_out - tn;
	if (rest > GRID_SNAP * h) {
		st = rk4_step(s, tn, s->y, rest, y);
		if (st == SS_SUCCESS && !ss_all_finite(y, dim))
			st = SS_ENONFINITE;
		if (st != SS_SUCCESS) {
			*t = tn;
			memcpy(y, s->y, dim * sizeof(double));
			ss_msg(reason, len, st == SS_ENONFINITE
			       ? "the partial step to t_out = %.17g gave a non-finite state "
				 "(unstable: h |lambda| beyond RK4's bound 2.785?)"
			       : "the right-hand side failed in the partial step to t_out = %.17g",
			       t_out);
			return st;
		}
		*t = t_out;
	} else {
		/* t_out is this grid point up to rounding (< GRID_SNAP h): report
		 * the time asked for, so that output grids come out exact. */
		memcpy(y, s->y, dim * sizeof(double));
		*t = t_out;
	}
	return SS_SUCCESS;
}

static void
rk4_stats(const void *vs, ss_stepper_stats *st)
{
	const rk4_state *s = vs;
	st->steps = s->steps;
	st->rhs_evals = s->rhs_evals;
	st->last_h = s->last_h;
}

static void
rk4_free(void *vs)
{
	rk4_state *s = vs;
	if (!s)
		return;
	free(s->y);
	free(s);
}

const ss_stepper_type ss_rk4_type = {
	"rk4", rk4_check, rk4_alloc, rk4_reset, rk4_advance, rk4_stats, rk4_free,
};

const ss_stepper_type *const ss_stepper_rk4 = &ss_rk4_type;
