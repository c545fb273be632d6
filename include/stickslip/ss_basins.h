/* ss_basins.h -- basins of attraction and transient lengths: where each
 * start of a set of initial conditions ends, and how long it takes.
 *
 * The starts.  A 2-D slice of the state space: two components axis[0],
 * axis[1] over [lo, hi] each, the others fixed at base[]; either the grid
 * of n[0] x n[1] points (ends included; point p = i n[1] + j is
 * (lo[0] + (hi[0] - lo[0]) i / (n[0] - 1), lo[1] + ... j / (n[1] - 1)),
 * the midpoint of a range whose n is 1) or, with random > 0, that many
 * points uniform in the box, point p drawn from (seed, p) alone (SplitMix64,
 * 53-bit uniforms in (0, 1)), so a start never depends on which thread
 * or rank computes it.
 *
 * One start.  From (0, y0) the state is integrated with the section g =
 * y[component] = 0 crossed in `direction` until it settles or reaches
 * t_max.  At each crossing y_j the earlier ones y_{j-1} .. y_{j-max_period}
 * are compared with it (d: max-norm of the difference over the max-norm of
 * y_{j-k}, as the attractor search's, ss_orbit.h); the smallest k with
 * d(y_j, y_{j-k}) <= tol is the crossing's near-return period (0: none).
 * The start has settled on a cycle of k crossings when `confirm` (at
 * least 3 k) consecutive crossings have the same near-return period k and
 * the run is converging: its last near-return distance is no larger than
 * the one need / 2 crossings before, need = max(confirm, 3 k) (or below
 * 1e-3 tol, the integration's noise) -- a slow passage
 * by a weakly unstable cycle returns within tol for many crossings too,
 * with growing distances, and is not taken for an attractor; its
 * settle time is the time of the first crossing of that unbroken run's
 * cycle (the crossing k before the run's first), so it is the time after
 * which every section point stays within tol of the point k crossings
 * before it: the transient's length.  The period check: a start spiralling
 * in along a slowly turning complex pair of multipliers returns nearer
 * after a multiple k0 of the cycle's period p than after p (when k0 turns
 * of the pair come near whole turns), so its run can settle at k0 first;
 * the true period divides k0, so the run goes on until every proper
 * divisor q of k0 is either rejected (d(y_j, y_{j-q}) larger than the
 * cycle's points can still move: 4 D / (1 - rho), D the largest k0-return
 * of the last k0 crossings and rho their measured ratio over k0 crossings)
 * or closed (within tol for k0 crossings in a row), and k is the smallest
 * closed one (k0 if none; at t_max, the smallest closed so far), its settle
 * time that run's.  On a cycle whose period is k0 every divisor is
 * rejected at once: no extra integration.  A start whose motion stops crossing
 * is checked every t_check: when no crossing came in the interval and the
 * state moved by d <= tol over it, four times running, it has settled on
 * an equilibrium (settle time: the first of those checks' interval's
 * start).  A stable focus shows as a 1-crossing cycle at the equilibrium
 * (its crossings converge on it), a node as an equilibrium.  A chaotic
 * motion (a chaotic attractor, or a chaotic saddle that has not let go by
 * t_max) is "not settled".
 *
 * The fingerprint of a settled start: the kind, k, the time of the last k
 * crossings (the period; 0 at an equilibrium) and the component-wise
 * minimum, maximum and mean of its last k crossings (of the state, at an
 * equilibrium): rotation-invariant, so every start on the same cycle has
 * the same one whatever its phase, to within the settling tolerance.
 *
 * The attractors.  After all starts are done, in index order (so the
 * labels do not depend on threads, ranks or completion order): a settled
 * start matches the first attractor of the list with the same kind, a k
 * that divides or is a multiple of the attractor's (a cycle's fingerprint
 * over m p crossings is its p crossings'; equilibria: k = 0 both), the
 * same time a crossing (period / k) within match_tol (relative) and a
 * fingerprint within match_tol (d of the min, max and mean vectors
 * together); a start matching none appends a new attractor, whose
 * fingerprint is that start's.  An attractor's k and period are the
 * smallest of its starts' (its own period, however a start was labelled).  Labels are
 * 0, 1, ... in order of first appearance by index; SS_BASIN_UNSETTLED
 * (-1): not settled by t_max; SS_BASIN_FAILED (-2): the integrator failed.
 * match_tol must exceed the spread of settled fingerprints of one
 * attractor, about tol / (1 - |mu|) for a cycle whose slowest multiplier
 * is mu per period (the run stops once near-returns are within tol).
 *
 * Cost: each start is one integration of at most t_max, as one value of a
 * bifurcation sweep (ss_sweep.h), the settling test O(max_period dim) per
 * crossing; starts are independent problems on the library's pool
 * (ss_pool.h), records of doubles that the journal stores and MPI ranks
 * send, so a start is the same bytes on every path.
 */
#ifndef STICKSLIP_SS_BASINS_H
#define STICKSLIP_SS_BASINS_H

#include "ss_pool.h"
#include "ss_stepper.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A start's label when it has none. */
enum { SS_BASIN_UNSETTLED = -1, SS_BASIN_FAILED = -2 };
/* How a start ended (ss_basins_result.kind, ss_basin_attractor.kind). */
enum { SS_SETTLE_NONE = 0, SS_SETTLE_CYCLE = 1, SS_SETTLE_EQUILIBRIUM = 2 };
/* "not settled", "cycle", "equilibrium"; "unknown" otherwise. */
SS_API const char *ss_settle_kind_name(int kind);

typedef struct {
	const ss_system *sys;           /* required, borrowed; its rhs (and jac) are called
					   from several threads at once: they must only read
					   params */
	const ss_stepper_type *type;    /* required; with SS_STEPPER_EVENTS */
	ss_stepper_config cfg;
	const double *base;             /* [sys->dim]: the components not varied; borrowed */
	size_t axis[2];                 /* the two varied components, distinct, < dim */
	double lo[2], hi[2];            /* their ranges, finite, lo <= hi */
	size_t n[2];                    /* grid points of each axis, >= 1 */
	size_t random;                  /* > 0: this many random starts instead of the grid */
	unsigned long long seed;        /* of the random starts */
	size_t component;               /* the section g = y[component] */
	int direction;                  /* SS_EVENT_RISING, _FALLING or _EITHER */
	double t_max;                   /* give up on a start at this time, > 0 */
	long max_period;                /* longest cycle, in crossings, 1..1000 */
	double tol;                     /* near-return, in (0, 1) */
	long confirm;                   /* crossings of the settled run, >= 2 (at least 3 k) */
	double match_tol;               /* same attractor, in (0, 1) */
	double t_check;                 /* the equilibrium test's interval, > 0; also how
					   often a start polls the stop hook */
	int threads;                    /* >= 1 */
	/* After each finished start (on the calling thread, completion order)
	 * with the starts done and their total; a non-zero return stops the
	 * run: SS_STOPPED.  May be NULL. */
	int (*progress)(size_t done, size_t total, void *data);
	/* Polled by the workers every t_check of a start's time (and by the
	 * calling thread); non-zero abandons the run: SS_STOPPED (an
	 * interrupt).  May be NULL.  Both get progress_data. */
	int (*stop)(void *data);
	void *progress_data;
} ss_basins_spec;

/* The defaults (the stickslip model's time scale: a crossing of V1 = 0
 * every ~30 time units): a 1 x 1 grid, the section y[0] rising, t_max
 * 1e5, max_period 64, tol 1e-6 (1e3 times the section accuracy of the
 * sections' default integrator, rtol 1e-9: ss_analysis.h), confirm 64,
 * match_tol 1e-3, t_check 100, threads 1, no random starts, seed 1.  Set
 * sys, type, base and the axes.  As a macro and a function (the same
 * values, written once in the macro):
 *   ss_basins_spec sp = SS_BASINS_SPEC_INIT; */
#define SS_BASINS_SPEC_INIT                                                      \
	{ .sys = NULL, .type = NULL, .cfg = SS_STEPPER_CONFIG_INIT, .base = NULL,    \
	  .axis = { 0, 1 }, .lo = { 0, 0 }, .hi = { 0, 0 }, .n = { 1, 1 },            \
	  .random = 0, .seed = 1, .component = 0, .direction = SS_EVENT_RISING,       \
	  .t_max = 1e5, .max_period = 64, .tol = 1e-6, .confirm = 64,                \
	  .match_tol = 1e-3, .t_check = 100, .threads = 1, .progress = NULL,          \
	  .stop = NULL, .progress_data = NULL }
SS_API void ss_basins_spec_default(ss_basins_spec *sp);

/* SS_SUCCESS, or SS_EINVAL with "basins: FIELD = ... must ..." in msg[len]
 * (msg may be NULL); the stepper's settings by ss_stepper_type_check. */
SS_API int ss_basins_check(const ss_basins_spec *sp, char *msg, size_t len);

/* The number of starts: random, or n[0] n[1]. */
SS_API size_t ss_basins_starts(const ss_basins_spec *sp);
/* Start p's state into y[dim]. */
SS_API void ss_basins_start(const ss_basins_spec *sp, size_t p, double *y);

/* A start's record (the pool's, the journal's: ss_pool.h, ss_journal.h):
 * these fields, then the fingerprint's min[dim], max[dim], mean[dim] and
 * the end state y_end[dim] (the last crossing of a cycle).  Integers as
 * doubles (exact below 2^53); a start not settled has its fingerprint NaN,
 * a failed one every number NaN but index, status and cpu. */
enum {
	SS_BR_INDEX, SS_BR_STATUS, SS_BR_KIND, SS_BR_K, SS_BR_T_SETTLE, SS_BR_T_END,
	SS_BR_CROSSINGS, SS_BR_PERIOD, SS_BR_CPU, SS_BR_X, SS_BR_Y, SS_BR_STEPS,
	SS_BR_FP   /* the fingerprint's first field */
};
#define SS_BASINS_RECORD_LEN(dim) ((size_t)SS_BR_FP + 4 * (size_t)(dim))

/* Start p into rec[SS_BASINS_RECORD_LEN(dim)] (an ss_pool_compute_fn's
 * work; poll may be NULL).  SS_SUCCESS when the record is filled -- a
 * solver failure is a record too, status < 0 and "start p (x, y): why" in
 * msg[len] -- SS_POOL_ABANDONED when poll or the stepper's stop hook said
 * so, SS_EINVAL when the stepper cannot be made (msg says why).
 * sp->progress is not called; sp->stop is polled when poll is NULL. */
SS_API int ss_basins_point(const ss_basins_spec *sp, size_t p, double *rec, char *msg,
			   size_t len, ss_pool_poll_fn poll, void *poll_data);

/* One attractor of the list. */
typedef struct {
	int kind;            /* SS_SETTLE_CYCLE or SS_SETTLE_EQUILIBRIUM */
	long k;              /* crossings per period, the smallest of its starts'
				(0 at an equilibrium) */
	double period;       /* time of k crossings (0 at an equilibrium) */
	double *min, *max, *mean;   /* [dim] the fingerprint (its first start's) */
	double *point;       /* [dim] its first start's last crossing (or state) */
	size_t first;        /* its first start, by index */
	size_t count;        /* starts that settled on it */
} ss_basin_attractor;

typedef struct {
	size_t n_starts, dim;
	size_t n[2];               /* the grid's (random: n[0] = random, n[1] = 1) */
	double *x, *y;             /* [n_starts] each start's two varied components */
	int *label;                /* [n_starts] >= 0, SS_BASIN_UNSETTLED or _FAILED */
	int *kind;                 /* [n_starts] SS_SETTLE_*; -1 failed */
	int *status;               /* [n_starts] SS_SUCCESS or the integrator's < 0 */
	long *k;                   /* [n_starts] crossings per period (0: none) */
	long *crossings;           /* [n_starts] crossings counted */
	long *steps;               /* [n_starts] integrator steps */
	double *t_settle;          /* [n_starts] settle time (NaN: none) */
	double *t_end;             /* [n_starts] where the integration stopped */
	double *period;            /* [n_starts] (NaN: none) */
	double *cpu;               /* [n_starts] seconds on its thread */
	double *y_end;             /* [n_starts x dim] */
	size_t n_attractors;
	ss_basin_attractor *attractors;
	size_t n_unsettled, n_failed;
} ss_basins_result;

SS_API void ss_basins_result_free(ss_basins_result *r);   /* accepts NULL */

/* The records of every start (by index, ss_basins_starts(sp) x
 * SS_BASINS_RECORD_LEN(dim)) into a result (transfer full), labels
 * assigned as the header says.  SS_SUCCESS, SS_EINVAL (a record out of
 * order), SS_ENOMEM. */
SS_API int ss_basins_classify(const ss_basins_spec *sp, const double *records,
			      ss_basins_result **out, char *msg, size_t len);

/* Every start on sp->threads threads into records[ss_basins_starts(sp) x
 * SS_BASINS_RECORD_LEN(dim)], by index (ss_basins_classify's input), after
 * ss_basins_check.  Returns as ss_basins_run. */
SS_API int ss_basins_compute(const ss_basins_spec *sp, double *records, char *msg, size_t len);

/* The whole run on sp->threads threads: ss_basins_check, every start on
 * the pool, ss_basins_classify.  *out: transfer full (NULL unless
 * SS_SUCCESS).  Returns SS_SUCCESS (solver failures of single starts are
 * in the result), SS_EINVAL with msg, SS_ENOMEM, or SS_STOPPED when
 * progress, stop or the stepper's stop hook (sp->cfg.stop) said so
 * (ss_common.h, "Hooks"). */
SS_API int ss_basins_run(const ss_basins_spec *sp, ss_basins_result **out, char *msg,
			 size_t len);

/* ---- transient lengths ---------------------------------------------- */

/* The statistics of transient lengths tau_i (the settle times) from n
 * starts, those that did not settle by t_censor counted as censored there
 * (settled[i] == 0).
 *  - survival: S(t) = #{tau_i > t} / n (exact with one censoring time);
 *  - mean, mean_se: the sample mean of the settled ones and its standard
 *    error sd / sqrt(n_settled) (a lower bound of the true mean when some
 *    are censored);
 *  - the exponential fit of the tail beyond t_fit (t_fit < 0: the smallest
 *    settle time, the shifted exponential's maximum-likelihood offset): the
 *    censored maximum-likelihood rate, rate = n_events / sum_i (min(tau_i,
 *    t_censor) - t_fit) over the starts with tau_i >= t_fit, n_events of
 *    them settled; rate_se = rate / sqrt(n_events) (the Fisher
 *    information's); mle_mean = t_fit + 1 / rate, the mean lifetime with
 *    censoring accounted for, its standard error (1 / rate) /
 *    sqrt(n_events);
 *  - ks: the largest distance between the empirical survival of the tail
 *    (conditioned on tau > t_fit) and exp(-rate (t - t_fit)) over [t_fit,
 *    t_censor], and ks_n: ks sqrt(n_tail) (Kolmogorov's 5% critical value
 *    is 1.36; with the rate fitted from the same data a smaller value is
 *    the critical one (Lilliefors), so 1.36 is a lenient test of the
 *    exponential law). */
typedef struct {
	size_t n, n_settled, n_censored;
	double t_censor, t_fit;
	double mean, mean_se;
	double rate, rate_se, mle_mean, mle_mean_se;
	size_t n_tail, n_events;
	double ks, ks_n;
	double median;       /* of all n, censored at t_censor (NaN when over half are) */
} ss_transient_stats;

/* Into *st; surv_t, surv_s (may be NULL; n each): the sorted lengths
 * (censored ones as t_censor) and S just after each.  SS_SUCCESS, SS_EINVAL
 * (n = 0, a settle time not finite or above t_censor), SS_ENOMEM. */
SS_API int ss_transient_stats_compute(const double *tau, const int *settled, size_t n,
				      double t_censor, double t_fit, ss_transient_stats *st,
				      double *surv_t, double *surv_s);

/* The transient statistics of r as ss_file_basins_write stores them: the starts that
 * did not fail (their number into *n_used), censored at sp->t_max; surv_t,
 * surv_s (may be NULL; r->n_starts each) as ss_transient_stats_compute's. */
SS_API int ss_basins_transients(const ss_basins_spec *sp, const ss_basins_result *r,
				double t_fit, ss_transient_stats *st, double *surv_t,
				double *surv_s, size_t *n_used);

#ifdef __cplusplus
}
#endif
#endif
