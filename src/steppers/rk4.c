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
 * Events: g is checked at every grid point; when it changes sign in the
 * asked direction over the step [t_n, t_n + h] (or over the partial step to
 * an output time), the crossing is located on the integrator's own
 * continuous solution tau -> RK4 step of length tau from (t_n, y_n) by
 * ss_event_check() (event.c).  The grid is never moved by an event.
 *
 * Stability: for the real eigenvalue lambda of the sticking phase,
 * lambda ~ -mu0 N / eps, RK4 needs h |lambda| < 2.785.  N = fg gives -42,
 * but N reaches ~0.17 along the paper's runs (lambda ~ -1350), so h = 0.001
 * runs at h |lambda| ~ 1.35: inside the bound, not far inside it; h = 0.002
 * is at its edge.  A step whose result is not finite fails with
 * SS_ENONFINITE, the state left at the last finite step.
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
	double *ynext, *ev_y;  /* the step being taken; event scratch */
	long rhs_evals;
	long steps;
	double last_h;
	ss_event_fn ev_g;
	int ev_dir;
	void *ev_data;
	double g_n;        /* g at the grid point n */
	double t_cur;      /* last time reported (reset, output or event) */
	int (*stop)(void *data);   /* ss_stepper_config.stop, may be NULL */
	void *stop_data;
} rk4_state;

/* A grid point within this fraction of h of t_out counts as t_out: far
 * below h, far above the rounding of t0 + n h (~1e-16 n h). */
#define GRID_SNAP 1e-9

static int
rk4_check(const ss_stepper_type *T, const ss_stepper_config *cfg, char *msg, size_t len)
{
	if (!(cfg->h > 0) || !isfinite(cfg->h)) {
		ss_msg(msg, len, "%s: h = %g must be a finite number > 0", T->name, cfg->h);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

static void *
rk4_alloc(const ss_stepper_type *T, const ss_system *sys, const ss_stepper_config *cfg,
	  char *msg, size_t len)
{
	rk4_state *s = calloc(1, sizeof *s);
	double *mem = calloc(8 * sys->dim, sizeof(double));
	if (!s || !mem) {
		free(s);
		free(mem);
		ss_msg(msg, len, "%s: out of memory", T->name);
		return NULL;
	}
	s->sys = *sys;
	s->h = cfg->h;
	s->stop = cfg->stop;
	s->stop_data = cfg->stop_data;
	s->y = mem;
	s->k1 = mem + sys->dim;
	s->k2 = mem + 2 * sys->dim;
	s->k3 = mem + 3 * sys->dim;
	s->k4 = mem + 4 * sys->dim;
	s->tmp = mem + 5 * sys->dim;
	s->ynext = mem + 6 * sys->dim;
	s->ev_y = mem + 7 * sys->dim;
	return s;
}

static int
rk4_reset(void *vs, double t0, const double y0[])
{
	rk4_state *s = vs;
	s->t0 = t0;
	s->n = 0;
	s->t_cur = t0;
	memcpy(s->y, y0, s->sys.dim * sizeof(double));
	if (s->ev_g)
		s->g_n = s->ev_g(t0, y0, s->ev_data);
	return SS_SUCCESS;
}

static int
rk4_set_event(void *vs, ss_event_fn g, int direction, void *data)
{
	rk4_state *s = vs;
	s->ev_g = g;
	s->ev_dir = direction;
	s->ev_data = data;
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

/* One RK4 step of length tau from the grid point: the integrator's own
 * continuous solution, for the event locator. */
static int
partial(void *ctx, double tau, double *out)
{
	rk4_state *s = ctx;
	return rk4_step(s, s->t0 + (double)s->n * s->h, s->y, tau, out);
}

static int
fail_step(rk4_state *s, int st, double tn, double t_to, double *t, double y[],
	  char *reason, size_t len, const char *what)
{
	*t = tn;
	memcpy(y, s->y, s->sys.dim * sizeof(double));
	ss_msg(reason, len, st == SS_ENONFINITE
	       ? "the %s from here to %.17g gave a non-finite state "
		 "(unstable: h |lambda| beyond RK4's bound 2.785?)"
	       : "the right-hand side failed in the %s from here to %.17g", what, t_to);
	return st;
}

/* After a step from the grid point to tn + tau landed in s->ynext: if the
 * event fired after t_cur, report it.  Returns SS_EVENT, SS_SUCCESS (none),
 * or an error. */
static int
check_event(rk4_state *s, double tn, double tau, double *gr, double *t, double y[])
{
	*gr = s->ev_g(tn + tau, s->ynext, s->ev_data);
	return ss_event_check(partial, s, s->sys.dim, tn, tau, s->g_n, *gr, s->ynext,
			      s->ev_g, s->ev_dir, s->ev_data, s->ev_y, s->t_cur,
			      GRID_SNAP * s->h, &s->t_cur, t, y);
}

static int
rk4_advance(void *vs, double t_out, double *t, double y[], char *reason, size_t len)
{
	rk4_state *s = vs;
	const size_t dim = s->sys.dim;
	const double h = s->h;
	int st;
	double gr = 0;
	long taken = 0;
	/* Whole steps while the next grid point is not past t_out. */
	while (s->t0 + (double)(s->n + 1) * h <= t_out + GRID_SNAP * h) {
		double tn = s->t0 + (double)s->n * h;
		if (s->stop && taken > 0 && taken % SS_STOP_POLL_STEPS == 0
		    && s->stop(s->stop_data) != 0) {
			/* at the grid point: the state an advance to tn gives */
			*t = tn;
			memcpy(y, s->y, dim * sizeof(double));
			s->t_cur = tn;
			ss_msg(reason, len, "stopped by the caller at t = %.17g", tn);
			return SS_STOPPED;
		}
		taken++;
		st = rk4_step(s, tn, s->y, h, s->ynext);
		if (st == SS_SUCCESS && !ss_all_finite(s->ynext, dim))
			st = SS_ENONFINITE;
		if (st != SS_SUCCESS)
			return fail_step(s, st, tn, tn + h, t, y, reason, len, "step");
		if (s->ev_g) {
			st = check_event(s, tn, h, &gr, t, y);
			if (st == SS_EVENT)
				return SS_EVENT;   /* the step is retaken next call */
			if (st != SS_SUCCESS)
				return fail_step(s, st, tn, tn + h, t, y, reason, len,
						 "event location in the step");
			s->g_n = gr;
		}
		memcpy(s->y, s->ynext, dim * sizeof(double));
		s->n++;
		s->steps++;
		s->last_h = h;
	}
	double tn = s->t0 + (double)s->n * h;
	double rest = t_out - tn;
	if (rest > GRID_SNAP * h) {
		st = rk4_step(s, tn, s->y, rest, s->ynext);
		if (st == SS_SUCCESS && !ss_all_finite(s->ynext, dim))
			st = SS_ENONFINITE;
		if (st != SS_SUCCESS)
			return fail_step(s, st, tn, t_out, t, y, reason, len, "partial step");
		if (s->ev_g) {
			st = check_event(s, tn, rest, &gr, t, y);
			if (st == SS_EVENT)
				return SS_EVENT;
			if (st != SS_SUCCESS)
				return fail_step(s, st, tn, t_out, t, y, reason, len,
						 "event location in the partial step");
		}
		memcpy(y, s->ynext, dim * sizeof(double));
	} else {
		/* t_out is this grid point up to rounding (< GRID_SNAP h): report
		 * the time asked for, so that output grids come out exact. */
		memcpy(y, s->y, dim * sizeof(double));
	}
	*t = t_out;
	s->t_cur = t_out;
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

static const ss_stepper_type rk4_type = {
	.name = "rk4",
	.summary = "classical Runge-Kutta, fixed step h (the paper's)",
	.cost = "4 f a step",
	.flags = SS_STEPPER_FIXED_STEP | SS_STEPPER_EVENTS,
	.order = 4,
	.check = rk4_check, .alloc = rk4_alloc, .reset = rk4_reset, .advance = rk4_advance,
	.stats = rk4_stats, .free = rk4_free, .set_event = rk4_set_event,
};
const ss_stepper_type *const ss_stepper_rk4 = &rk4_type;
