/* basins.c -- basins of attraction over a 2-D slice of initial conditions
 * (ss_basins.h): each start integrated with a Poincare section until its
 * section points repeat (a cycle of k crossings, k <= max_period) or its
 * motion stops (an equilibrium), the start's record for the pool, and the
 * attractors' labels assigned afterwards in index order.
 *
 * The settling test is the attractor search's near-return test
 * (orbit_search.c: d(y_j, y_{j-k}) <= tol, the smallest such k) made
 * persistent: the start has settled when `confirm` consecutive crossings
 * (at least three periods) all return within tol with the same k.  A
 * chaotic motion has near-returns too (its unstable periodic orbits), but
 * not 64 in a row at tol = 1e-6: a return within 1e-6 after an excursion
 * of relative size 1 needs the motion to shadow a cycle whose largest
 * multiplier is > 1 for 64 crossings, which the expansion makes as rare as
 * |mu|^-64.  Unlike the search, nothing is solved by Newton: a basin image
 * needs a label per start, not the orbit's exponents, and costs one
 * section run per start.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stickslip/ss_basins.h"
#include "orbit_impl.h"     /* ss_orbit_dist */
#include "stepper_impl.h"   /* ss_msg, ss_all_finite */

/* Consecutive quiet checks that make an equilibrium: 4 intervals of
 * t_check with the state moving by <= tol each (a slow drift passes one or
 * two by chance at its turning points, not four). */
#define EQ_CHECKS 4
/* Near-returns below 1e-3 tol count as converged whatever their trend:
 * on a settled cycle they fall to the integration's noise (rtol 1e-9
 * against tol 1e-6 by default), where they wander rather than shrink. */
#define CONVERGED_FLOOR 1e-3
/* The period check after a cycle of k0 crossings has settled (below,
 * `period_check`): at most this many proper divisors of k0 <= 1000 (840
 * has 31). */
#define MAX_DIVISORS 32
/* A divisor q is rejected when its return d_q exceeds REJECT_MARGIN times
 * the bound B on how far the points still are from the cycle: a cycle of
 * period q would have d_q <= 2 B, and B is an estimate (the geometric rate
 * measured over a window, max-norms): a factor 2 on top. */
#define REJECT_MARGIN 4

const char *
ss_settle_kind_name(int kind)
{
	switch (kind) {
	case SS_SETTLE_NONE: return "not settled";
	case SS_SETTLE_CYCLE: return "cycle";
	case SS_SETTLE_EQUILIBRIUM: return "equilibrium";
	default: return "unknown";
	}
}

void
ss_basins_spec_default(ss_basins_spec *sp)
{
	*sp = (ss_basins_spec)SS_BASINS_SPEC_INIT;
}

size_t
ss_basins_starts(const ss_basins_spec *sp)
{
	return sp->random > 0 ? sp->random : sp->n[0] * sp->n[1];
}

/* SplitMix64 (Steele, Lea & Flood 2014; Vigna's reference code): output n
 * of the generator seeded with s is mix(s + (n + 1) gamma), so any output
 * is computed from (s, n) alone. */
static uint64_t
splitmix(uint64_t seed, uint64_t n)
{
	uint64_t z = seed + (n + 1) * 0x9e3779b97f4a7c15ULL;
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

/* A uniform in (0, 1): the top 53 bits, centred in their cell. */
static double
uniform(uint64_t z)
{
	return ((double)(z >> 11) + 0.5) * 0x1p-53;
}

static double
grid_value(double lo, double hi, size_t n, size_t i)
{
	return n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * (double)i / (double)(n - 1);
}

void
ss_basins_start(const ss_basins_spec *sp, size_t p, double *y)
{
	memcpy(y, sp->base, sp->sys->dim * sizeof(double));
	double a, b;
	if (sp->random > 0) {
		a = sp->lo[0] + (sp->hi[0] - sp->lo[0]) * uniform(splitmix(sp->seed, 2 * (uint64_t)p));
		b = sp->lo[1] + (sp->hi[1] - sp->lo[1])
				* uniform(splitmix(sp->seed, 2 * (uint64_t)p + 1));
	} else {
		a = grid_value(sp->lo[0], sp->hi[0], sp->n[0], p / sp->n[1]);
		b = grid_value(sp->lo[1], sp->hi[1], sp->n[1], p % sp->n[1]);
	}
	y[sp->axis[0]] = a;
	y[sp->axis[1]] = b;
}

int
ss_basins_check(const ss_basins_spec *sp, char *msg, size_t len)
{
	if (!sp->sys || !sp->sys->rhs || sp->sys->dim == 0) {
		ss_msg(msg, len, "basins: no system (sys with rhs and dim >= 1)");
		return SS_EINVAL;
	}
	size_t n = sp->sys->dim;
	if (!sp->type) {
		ss_msg(msg, len, "basins: no stepper type");
		return SS_EINVAL;
	}
	if (!ss_stepper_type_has(sp->type, SS_STEPPER_EVENTS)) {
		ss_msg(msg, len, "basins: the stepper type %s must locate events (the section)",
		       ss_stepper_type_name(sp->type));
		return SS_EINVAL;
	}
	if (!sp->base || !ss_all_finite(sp->base, n)) {
		ss_msg(msg, len, "basins: base must hold %zu finite numbers", n);
		return SS_EINVAL;
	}
	for (int a = 0; a < 2; a++) {
		if (sp->axis[a] >= n) {
			ss_msg(msg, len, "basins: axis[%d] = %zu must be a component < %zu", a, sp->axis[a],
			       n);
			return SS_EINVAL;
		}
		if (!isfinite(sp->lo[a]) || !isfinite(sp->hi[a]) || !(sp->lo[a] <= sp->hi[a])) {
			ss_msg(msg, len, "basins: axis %d's range [%g, %g] must be finite with lo <= hi",
			       a, sp->lo[a], sp->hi[a]);
			return SS_EINVAL;
		}
		if (sp->random == 0 && sp->n[a] < 1) {
			ss_msg(msg, len, "basins: n[%d] = %zu must be >= 1", a, sp->n[a]);
			return SS_EINVAL;
		}
	}
	if (sp->axis[0] == sp->axis[1]) {
		ss_msg(msg, len, "basins: the two axes must be different components (both %zu)",
		       sp->axis[0]);
		return SS_EINVAL;
	}
	if (sp->random == 0 && sp->n[1] > 0 && sp->n[0] > SIZE_MAX / sp->n[1]) {
		ss_msg(msg, len, "basins: n[0] x n[1] = %zu x %zu starts do not fit in size_t",
		       sp->n[0], sp->n[1]);
		return SS_EINVAL;
	}
	if (sp->component >= n) {
		ss_msg(msg, len, "basins: component = %zu must be < %zu", sp->component, n);
		return SS_EINVAL;
	}
	if (sp->direction < -1 || sp->direction > 1) {
		ss_msg(msg, len, "basins: direction = %d must be -1, 0 or 1", sp->direction);
		return SS_EINVAL;
	}
	if (!(sp->t_max > 0) || !isfinite(sp->t_max)) {
		ss_msg(msg, len, "basins: t_max = %g must be a finite number > 0", sp->t_max);
		return SS_EINVAL;
	}
	if (sp->max_period < 1 || sp->max_period > 1000) {
		ss_msg(msg, len, "basins: max_period = %ld must be in 1..1000", sp->max_period);
		return SS_EINVAL;
	}
	if (!(sp->tol > 0 && sp->tol < 1)) {
		ss_msg(msg, len, "basins: tol = %g must be in (0, 1)", sp->tol);
		return SS_EINVAL;
	}
	if (sp->confirm < 2 || sp->confirm > 1000000) {
		ss_msg(msg, len, "basins: confirm = %ld must be in 2..1e6", sp->confirm);
		return SS_EINVAL;
	}
	if (!(sp->match_tol > 0 && sp->match_tol < 1)) {
		ss_msg(msg, len, "basins: match_tol = %g must be in (0, 1)", sp->match_tol);
		return SS_EINVAL;
	}
	if (!(sp->t_check > 0) || !isfinite(sp->t_check)) {
		ss_msg(msg, len, "basins: t_check = %g must be a finite number > 0", sp->t_check);
		return SS_EINVAL;
	}
	if (sp->threads < 1) {
		ss_msg(msg, len, "basins: threads = %d must be >= 1", sp->threads);
		return SS_EINVAL;
	}
	if (ss_basins_starts(sp) == 0) {
		ss_msg(msg, len, "basins: no starts");
		return SS_EINVAL;
	}
	return ss_stepper_type_check(sp->type, &sp->cfg, msg, len);
}

static double
thread_cpu(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The fingerprint of the k states at ring slots of crossings j-k .. j-1
 * (or the one state y when k = 0) into rec's min, max, mean. */
static void
fingerprint(double *rec, size_t n, const double *ring, long L, long j, long k, const double *y)
{
	double *mn = rec + SS_BR_FP, *mx = mn + n, *mean = mx + n;
	for (size_t c = 0; c < n; c++) {
		mn[c] = INFINITY;
		mx[c] = -INFINITY;
		mean[c] = 0;
	}
	long m = k > 0 ? k : 1;
	for (long q = 0; q < m; q++) {
		const double *z = k > 0 ? ring + ((j - 1 - q) % L) * (long)n : y;
		for (size_t c = 0; c < n; c++) {
			mn[c] = fmin(mn[c], z[c]);
			mx[c] = fmax(mx[c], z[c]);
			mean[c] += z[c];
		}
	}
	for (size_t c = 0; c < n; c++)
		mean[c] /= (double)m;
}

/* A cycle of k crossings settled at crossing j - 1 (time t, state y), its
 * run's cycle from t0: rec's k, settle time, period and fingerprint. */
static void
settled_cycle(double *rec, size_t n, const double *ring, const double *tring, long L, long j,
	      long k, double t0, double t, const double *y)
{
	rec[SS_BR_K] = (double)k;
	rec[SS_BR_T_SETTLE] = t0;
	rec[SS_BR_PERIOD] = t - tring[(j - 1 - k) % L];
	fingerprint(rec, n, ring, L, j, k, y);
}

typedef struct {
	ss_pool_poll_fn poll;
	void *poll_data;
	const ss_basins_spec *sp;
} poll_ctx;

static int
polled(const poll_ctx *pc)
{
	if (pc->poll)
		return pc->poll(pc->poll_data);
	return pc->sp->stop && pc->sp->stop(pc->sp->progress_data);
}

/* The period check.  A run settles on the smallest k whose returns stay
 * within tol, but while a start spirals in along a slowly turning complex
 * pair of multipliers (angle theta a crossing), the returns after a
 * multiple k0 of the true period p with k0 theta near a whole turn come
 * back nearer than those after p, by |1 - mu^p| / |1 - mu^k0|: the run
 * settles at k0 first (the stickslip model's period-1 orbit at V0 =
 * 0.01712 at 11 crossings: 131.6 degrees a return).  The true period
 * divides k0, so after the settling crossing the run goes on while some
 * proper divisor q of k0 is still open:
 *  - q closes when d(y_j, y_{j-q}) <= tol for k0 crossings in a row (every
 *    point of the k0-cycle within tol of the one q before it);
 *  - q is rejected when d_q > REJECT_MARGIN B: the points are within B of
 *    the cycle they converge to, B = D / (1 - rho) by the telescoping sum of
 *    the k0-returns still to come, D the largest k0-return of the last k0
 *    crossings and rho their ratio over k0 crossings (measured over the
 *    last need / 2 crossings), so that two points q apart on a cycle of
 *    period q are within 2 B; at the noise floor (D <= CONVERGED_FLOOR tol)
 *    B = tol; while the k0-returns do not shrink, nothing is rejected.
 * It ends when no open divisor is smaller than the smallest closed one (or
 * k0): k is that one.  On a cycle whose period is k0 every divisor is
 * rejected at the settling crossing itself, so the check costs no
 * integration there; on a spiralling start it runs until d_p is within
 * tol, ~ln(|1 - mu^p| / |1 - mu^k0|) / ln(1 / |mu|) crossings more (~1100 at
 * 0.01712).  It ends at t_max too (the smallest closed one). */
typedef struct {
	long k0, need, nq;
	long q[MAX_DIVISORS];      /* the proper divisors of k0, ascending */
	long run[MAX_DIVISORS];    /* crossings in a row with d_q <= tol */
	int state[MAX_DIVISORS];   /* 0 open, 1 closed, -1 rejected */
	double t0[MAX_DIVISORS];   /* the start of q's run's cycle (its settle time) */
} period_check;

static void
period_check_begin(period_check *pk, long k0, long need)
{
	pk->k0 = k0;
	pk->need = need;
	pk->nq = 0;
	for (long q = 1; q < k0 && pk->nq < MAX_DIVISORS; q++)
		if (k0 % q == 0) {
			pk->q[pk->nq] = q;
			pk->run[pk->nq] = 0;
			pk->state[pk->nq] = 0;
			pk->t0[pk->nq] = NAN;
			pk->nq++;
		}
}

/* The largest of the k distances of dring ending at crossing e (e - k + 1
 * .. e). */
static double
dmax(const double *dring, long LD, long e, long k)
{
	double m = 0;
	for (long q = 0; q < k; q++)
		m = fmax(m, dring[(e - q) % LD]);
	return m;
}

/* One crossing j - 1 (its state y, the k0-returns of the last LD crossings
 * in dring): update every open divisor; returns the period found, 0 while
 * a smaller divisor is still open. */
static long
period_check_step(period_check *pk, const double *y, const double *ring, const double *tring,
		  long L, const double *dring, long LD, long j, size_t n, double tol)
{
	long k0 = pk->k0, h = pk->need / 2;
	double D = dmax(dring, LD, j - 1, k0), B = INFINITY;
	if (D <= CONVERGED_FLOOR * tol) {
		B = tol;
	} else {
		double Dh = dmax(dring, LD, j - 1 - h, k0);
		double rho = D < Dh ? pow(D / Dh, (double)k0 / (double)h) : 1;
		if (rho < 1)
			B = D / (1 - rho);
	}
	long found = k0;
	for (long i = pk->nq - 1; i >= 0; i--) {
		if (pk->state[i] < 0)
			continue;
		long q = pk->q[i];
		if (pk->state[i] == 0) {
			double dq = ss_orbit_dist(y, ring + ((j - 1 - q) % L) * (long)n, n);
			if (dq <= tol) {
				if (pk->run[i]++ == 0)
					pk->t0[i] = tring[(j - 1 - q) % L];
				if (pk->run[i] >= k0)
					pk->state[i] = 1;
			} else {
				pk->run[i] = 0;
				if (dq > REJECT_MARGIN * B)
					pk->state[i] = -1;
			}
		}
		if (pk->state[i] == 1)
			found = q;
	}
	for (long i = 0; i < pk->nq && pk->q[i] < found; i++)
		if (pk->state[i] == 0)
			return 0;
	return found;
}

/* The settle time of period q of the check (q = k0: t0). */
static double
period_check_t0(const period_check *pk, long q, double t0)
{
	for (long i = 0; i < pk->nq; i++)
		if (pk->q[i] == q)
			return pk->t0[i];
	return t0;
}

/* The section run of one start from y0 into rec (every field but index
 * and cpu): SS_SUCCESS (settled or not; rec[STATUS] a stepper's failure
 * is a record too, its message in msg), SS_STOPPED, SS_ENOMEM. */
static int
settle(const ss_basins_spec *sp, ss_stepper *s, const double *y0, double *rec, char *msg,
       size_t len, const poll_ctx *pc)
{
	const size_t n = sp->sys->dim;
	const long L = sp->max_period + 1;   /* ring of the last L crossings (the period
						 needs k + 1 of them) */
	double *ring = malloc((size_t)L * n * sizeof(double));
	double *tring = malloc((size_t)L * sizeof(double));
	double *y = malloc(n * sizeof(double)), *yprev = malloc(n * sizeof(double));
	/* the near-return distances of the last LD crossings */
	const long LD = (sp->confirm > 3 * sp->max_period ? sp->confirm : 3 * sp->max_period) + 1;
	double *dring = malloc((size_t)LD * sizeof(double));
	int st = SS_SUCCESS;
	if (!ring || !tring || !y || !yprev || !dring) {
		st = SS_ENOMEM;
		goto out;
	}
	size_t comp = sp->component;
	st = ss_stepper_set_event(s, ss_event_component, sp->direction, &comp);
	if (st == SS_SUCCESS)
		st = ss_stepper_reset(s, 0.0, y0);
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "%s", ss_stepper_error(s));
		rec[SS_BR_STATUS] = st;
		st = SS_SUCCESS;
		goto out;
	}
	memcpy(y, y0, n * sizeof(double));
	memcpy(yprev, y0, n * sizeof(double));
	double t = 0, t_prev_check = 0, run_t0 = NAN, eq_t0 = NAN;
	long j = 0, run_k = 0, run_len = 0, eq_len = 0, j_at_check = 0, m = 1;
	int kind = SS_SETTLE_NONE, status = SS_SUCCESS;
	period_check pk;
	int checking = 0;   /* settled at run_k: the period check is under way */
	while (kind == SS_SETTLE_NONE && t < sp->t_max) {
		/* checks on the fixed grid m t_check (output times do not perturb
		 * the integration, ss_stepper.h) */
		double target = fmin(sp->t_max, (double)m * sp->t_check);
		int a = ss_stepper_advance(s, target, &t, y);
		if (a == SS_EVENT && checking) {
			memcpy(ring + (j % L) * (long)n, y, n * sizeof(double));
			tring[j % L] = t;
			dring[j % LD] = ss_orbit_dist(y, ring + ((j - run_k) % L) * (long)n, n);
			j++;
			eq_len = 0;
			long q = period_check_step(&pk, y, ring, tring, L, dring, LD, j, n, sp->tol);
			if (q > 0) {
				kind = SS_SETTLE_CYCLE;
				settled_cycle(rec, n, ring, tring, L, j, q, period_check_t0(&pk, q, run_t0), t,
					      y);
			}
		} else if (a == SS_EVENT) {
			memcpy(ring + (j % L) * (long)n, y, n * sizeof(double));
			tring[j % L] = t;
			long k = 0;
			double d = INFINITY;
			for (long q = 1; q <= sp->max_period && q <= j; q++) {
				d = ss_orbit_dist(y, ring + ((j - q) % L) * (long)n, n);
				if (d <= sp->tol) {
					k = q;
					break;
				}
			}
			if (k > 0 && k == run_k) {
				run_len++;
			} else if (k > 0) {
				run_k = k;
				run_len = 1;
				run_t0 = tring[(j - k) % L];   /* the run's cycle starts there */
			} else {
				run_k = run_len = 0;
			}
			j++;
			eq_len = 0;
			long need = sp->confirm > 3 * run_k ? sp->confirm : 3 * run_k;
			/* converging, not drifting: a slow passage by a weakly
			 * unstable cycle returns within tol for many crossings too,
			 * but its returns grow; a settled run's shrink, down to the
			 * integration's noise (CONVERGED_FLOOR tol): the distance
			 * now against need / 2 crossings ago (a max-norm hides a
			 * slow drift of a small component under a larger one that
			 * converges: comparing with the run's first return would
			 * not see it) */
			dring[(j - 1) % LD] = d;
			if (run_k > 0 && run_len >= need
			    && (d <= dring[(j - 1 - need / 2) % LD] || d <= CONVERGED_FLOOR * sp->tol)) {
				/* settled on run_k: is it the cycle's period, or a
				 * multiple of it (period_check)? */
				period_check_begin(&pk, run_k, need);
				long q = period_check_step(&pk, y, ring, tring, L, dring, LD, j, n,
							   sp->tol);
				if (q > 0) {
					kind = SS_SETTLE_CYCLE;
					settled_cycle(rec, n, ring, tring, L, j, q,
						      period_check_t0(&pk, q, run_t0), t, y);
				} else {
					checking = 1;
				}
			}
		} else if (a == SS_SUCCESS) {
			m++;
			if (j == j_at_check && ss_orbit_dist(y, yprev, n) <= sp->tol) {
				if (eq_len++ == 0)
					eq_t0 = t_prev_check;
			} else {
				eq_len = 0;
			}
			memcpy(yprev, y, n * sizeof(double));
			t_prev_check = t;
			j_at_check = j;
			if (eq_len >= EQ_CHECKS) {
				kind = SS_SETTLE_EQUILIBRIUM;
				rec[SS_BR_K] = 0;
				rec[SS_BR_T_SETTLE] = eq_t0;
				rec[SS_BR_PERIOD] = 0;
				fingerprint(rec, n, NULL, 1, 0, 0, y);
			} else if (polled(pc)) {
				st = SS_STOPPED;
				goto out;
			}
		} else if (a == SS_STOPPED) {
			st = SS_STOPPED;
			goto out;
		} else {
			status = a;
			ss_msg(msg, len, "%s", ss_stepper_error(s));
			break;
		}
	}
	if (checking && kind == SS_SETTLE_NONE && status == SS_SUCCESS) {
		/* t_max during the period check: the smallest period closed */
		long q = pk.k0;
		for (long i = pk.nq - 1; i >= 0; i--)
			if (pk.state[i] == 1)
				q = pk.q[i];
		kind = SS_SETTLE_CYCLE;
		settled_cycle(rec, n, ring, tring, L, j, q, period_check_t0(&pk, q, run_t0), t, y);
	}
	rec[SS_BR_STATUS] = status;
	rec[SS_BR_KIND] = status < 0 ? -1 : kind;
	if (kind == SS_SETTLE_NONE)
		rec[SS_BR_K] = 0;
	rec[SS_BR_T_END] = t;
	rec[SS_BR_CROSSINGS] = (double)j;
	memcpy(rec + SS_BR_FP + 3 * n, y, n * sizeof(double));
	ss_stepper_stats ss;
	ss_stepper_get_stats(s, &ss);
	rec[SS_BR_STEPS] = (double)ss.steps;
out:
	ss_stepper_set_event(s, NULL, 0, NULL);
	free(ring);
	free(tring);
	free(y);
	free(yprev);
	free(dring);
	return st;
}

int
ss_basins_point(const ss_basins_spec *sp, size_t p, double *rec, char *msg, size_t len,
		ss_pool_poll_fn poll, void *poll_data)
{
	const size_t n = sp->sys->dim;
	double c0 = thread_cpu();
	for (size_t i = 0; i < SS_BASINS_RECORD_LEN(n); i++)
		rec[i] = NAN;
	double *y0 = malloc(n * sizeof(double));
	if (!y0) {
		ss_msg(msg, len, "basins: out of memory");
		return SS_ENOMEM;
	}
	ss_basins_start(sp, p, y0);
	rec[SS_BR_INDEX] = (double)p;
	rec[SS_BR_X] = y0[sp->axis[0]];
	rec[SS_BR_Y] = y0[sp->axis[1]];
	char why[SS_POOL_MSG - 128];
	why[0] = '\0';
	ss_stepper *s = ss_stepper_alloc(sp->type, sp->sys, &sp->cfg, why, sizeof why);
	if (!s) {
		ss_msg(msg, len, "basins: %s", why);
		free(y0);
		return SS_EINVAL;
	}
	poll_ctx pc = { poll, poll_data, sp };
	int st = settle(sp, s, y0, rec, why, sizeof why, &pc);
	ss_stepper_free(s);
	free(y0);
	if (st == SS_STOPPED)
		return SS_POOL_ABANDONED;
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "basins: out of memory");
		return st;
	}
	rec[SS_BR_CPU] = thread_cpu() - c0;
	if (rec[SS_BR_STATUS] < 0)
		ss_msg(msg, len, "start %zu (%.17g, %.17g): %s (%s)", p, rec[SS_BR_X], rec[SS_BR_Y],
		       why, ss_status_name((int)rec[SS_BR_STATUS]));
	else
		ss_msg(msg, len, "%s", "");
	return SS_SUCCESS;
}

/* ---- the labels ------------------------------------------------------ */

void
ss_basins_result_free(ss_basins_result *r)
{
	if (!r)
		return;
	free(r->x);
	free(r->y);
	free(r->label);
	free(r->kind);
	free(r->status);
	free(r->k);
	free(r->crossings);
	free(r->steps);
	free(r->t_settle);
	free(r->t_end);
	free(r->period);
	free(r->cpu);
	free(r->y_end);
	for (size_t a = 0; a < r->n_attractors; a++) {
		free(r->attractors[a].min);   /* min, max, mean, point: one block */
	}
	free(r->attractors);
	free(r);
}

/* Does the record's fingerprint match attractor a (ss_basins.h)?  A cycle
 * matches at any k that is a multiple or a divisor of the attractor's with
 * the same time a crossing (period / k): the fingerprint of k = m p
 * crossings of a cycle of period p is its p crossings' (min, max and mean
 * over whole turns), so a start labelled at a multiple of the period (the
 * period check's limit, basins.c) still finds its attractor. */
static int
matches(const ss_basin_attractor *a, const double *rec, size_t n, double tol)
{
	long k = (long)rec[SS_BR_K];
	if ((int)rec[SS_BR_KIND] != a->kind)
		return 0;
	if (a->kind == SS_SETTLE_CYCLE) {
		if (k < 1 || (k % a->k != 0 && a->k % k != 0))
			return 0;
		double per = rec[SS_BR_PERIOD] / (double)k, aper = a->period / (double)a->k;
		if (!(fabs(per - aper) <= tol * aper))
			return 0;
	} else if (k != a->k) {
		return 0;
	}
	/* d over the min, max and mean vectors together: a->min is the first
	 * of three consecutive blocks of n */
	return ss_orbit_dist(rec + SS_BR_FP, a->min, 3 * n) <= tol;
}

int
ss_basins_classify(const ss_basins_spec *sp, const double *records, ss_basins_result **out,
		   char *msg, size_t len)
{
	*out = NULL;
	const size_t n = sp->sys->dim, N = ss_basins_starts(sp), rl = SS_BASINS_RECORD_LEN(n);
	ss_basins_result *r = calloc(1, sizeof *r);
	if (!r)
		return SS_ENOMEM;
	r->n_starts = N;
	r->dim = n;
	r->n[0] = sp->random ? sp->random : sp->n[0];
	r->n[1] = sp->random ? 1 : sp->n[1];
	r->x = malloc(N * sizeof(double));
	r->y = malloc(N * sizeof(double));
	r->label = malloc(N * sizeof(int));
	r->kind = malloc(N * sizeof(int));
	r->status = malloc(N * sizeof(int));
	r->k = malloc(N * sizeof(long));
	r->crossings = malloc(N * sizeof(long));
	r->steps = malloc(N * sizeof(long));
	r->t_settle = malloc(N * sizeof(double));
	r->t_end = malloc(N * sizeof(double));
	r->period = malloc(N * sizeof(double));
	r->cpu = malloc(N * sizeof(double));
	r->y_end = malloc(N * n * sizeof(double));
	size_t cap = 0;
	int st = SS_SUCCESS;
	if (!r->x || !r->y || !r->label || !r->kind || !r->status || !r->k || !r->crossings
	    || !r->steps || !r->t_settle || !r->t_end || !r->period || !r->cpu || !r->y_end) {
		st = SS_ENOMEM;
		goto fail;
	}
	for (size_t p = 0; p < N; p++) {
		const double *rec = records + p * rl;
		if (rec[SS_BR_INDEX] != (double)p) {
			ss_msg(msg, len, "basins: record %zu holds start %.17g", p, rec[SS_BR_INDEX]);
			st = SS_EINVAL;
			goto fail;
		}
		r->x[p] = rec[SS_BR_X];
		r->y[p] = rec[SS_BR_Y];
		r->status[p] = (int)rec[SS_BR_STATUS];
		int failed = r->status[p] < 0;
		r->kind[p] = failed ? -1 : (int)rec[SS_BR_KIND];
		r->k[p] = failed ? 0 : (long)rec[SS_BR_K];
		r->crossings[p] = failed ? 0 : (long)rec[SS_BR_CROSSINGS];
		r->steps[p] = failed ? 0 : (long)rec[SS_BR_STEPS];
		r->t_end[p] = rec[SS_BR_T_END];
		r->cpu[p] = rec[SS_BR_CPU];
		int settled = !failed && r->kind[p] != SS_SETTLE_NONE;
		r->t_settle[p] = settled ? rec[SS_BR_T_SETTLE] : NAN;
		r->period[p] = settled ? rec[SS_BR_PERIOD] : NAN;
		memcpy(r->y_end + p * n, rec + SS_BR_FP + 3 * n, n * sizeof(double));
		if (failed) {
			r->label[p] = SS_BASIN_FAILED;
			r->n_failed++;
			continue;
		}
		if (!settled) {
			r->label[p] = SS_BASIN_UNSETTLED;
			r->n_unsettled++;
			continue;
		}
		size_t a = 0;
		while (a < r->n_attractors && !matches(&r->attractors[a], rec, n, sp->match_tol))
			a++;
		if (a == r->n_attractors) {   /* a new one, from this start */
			if (a == cap) {
				size_t nc = cap ? 2 * cap : 8;
				ss_basin_attractor *na = realloc(r->attractors, nc * sizeof *na);
				if (!na) {
					st = SS_ENOMEM;
					goto fail;
				}
				r->attractors = na;
				cap = nc;
			}
			ss_basin_attractor *at = &r->attractors[a];
			memset(at, 0, sizeof *at);
			at->min = malloc(4 * n * sizeof(double));
			if (!at->min) {
				st = SS_ENOMEM;
				goto fail;
			}
			r->n_attractors++;
			at->max = at->min + n;
			at->mean = at->min + 2 * n;
			at->point = at->min + 3 * n;
			memcpy(at->min, rec + SS_BR_FP, 4 * n * sizeof(double));
			at->kind = r->kind[p];
			at->k = r->k[p];
			at->period = r->period[p];
			at->first = p;
		}
		ss_basin_attractor *at = &r->attractors[a];
		if (at->kind == SS_SETTLE_CYCLE && r->k[p] < at->k) {
			/* the attractor's own period: the smallest k of its starts */
			at->k = r->k[p];
			at->period = r->period[p];
		}
		at->count++;
		r->label[p] = (int)a;
	}
	*out = r;
	return SS_SUCCESS;
fail:
	ss_basins_result_free(r);
	if (st == SS_ENOMEM)
		ss_msg(msg, len, "basins: out of memory for %zu starts", N);
	return st;
}

/* ---- the run on the pool --------------------------------------------- */

typedef struct {
	const ss_basins_spec *sp;
	double *records;
	size_t done, total, rl;
} run_ctx;

static int
pool_compute(size_t i, double *rec, char *msg, ss_pool_poll_fn poll, void *poll_data, void *ctx)
{
	const run_ctx *c = ctx;
	return ss_basins_point(c->sp, i, rec, msg, SS_POOL_MSG, poll, poll_data);
}

static int
pool_done(const double *rec, const char *msg, void *data)
{
	run_ctx *c = data;
	(void)msg;
	size_t p = (size_t)rec[SS_BR_INDEX];
	memcpy(c->records + p * c->rl, rec, c->rl * sizeof(double));
	c->done++;
	const ss_basins_spec *sp = c->sp;
	return sp->progress && sp->progress(c->done, c->total, sp->progress_data) ? SS_POOL_STOPPED
										     : 0;
}

static int
pool_stop(void *data)
{
	run_ctx *c = data;
	return c->sp->stop(c->sp->progress_data);
}

int
ss_basins_compute(const ss_basins_spec *sp, double *records, char *msg, size_t len)
{
	int st = ss_basins_check(sp, msg, len);
	if (st != SS_SUCCESS)
		return st;
	size_t N = ss_basins_starts(sp), rl = SS_BASINS_RECORD_LEN(sp->sys->dim);
	run_ctx c = { sp, records, 0, N, rl };
	ss_pool_spec f = {
		.n = N, .rec_len = rl, .todo = NULL, .threads = sp->threads,
		.compute = pool_compute, .ctx = &c, .done = pool_done, .data = &c,
		.stop = sp->stop ? pool_stop : NULL, .fingerprint = NULL,
	};
	int r = ss_pool_run(&f, msg, len);
	return r == SS_POOL_STOPPED ? SS_STOPPED : r;
}

int
ss_basins_run(const ss_basins_spec *sp, ss_basins_result **out, char *msg, size_t len)
{
	*out = NULL;
	int st = ss_basins_check(sp, msg, len);
	if (st != SS_SUCCESS)
		return st;
	size_t N = ss_basins_starts(sp), rl = SS_BASINS_RECORD_LEN(sp->sys->dim);
	if (N > SIZE_MAX / rl / sizeof(double)) {
		ss_msg(msg, len, "basins: %zu starts do not fit in memory", N);
		return SS_EINVAL;
	}
	double *records = malloc(N * rl * sizeof(double));
	if (!records) {
		ss_msg(msg, len, "basins: out of memory for %zu starts", N);
		return SS_ENOMEM;
	}
	int r = ss_basins_compute(sp, records, msg, len);
	if (r == SS_SUCCESS)
		r = ss_basins_classify(sp, records, out, msg, len);
	free(records);
	return r;
}
