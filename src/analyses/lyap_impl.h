/* lyap_impl.h -- what the Lyapunov files share (ss_lyapunov.h):
 *   lyapunov.c       the time average, ss_lyapunov_run
 *   lyap_replicas.c  independent realizations of it, ss_lyapunov_replicas
 *   nonsmooth_lyap.c the time average of the limit model (ss_nonsmooth.h)
 * Internal to the library (hidden symbols). */
#ifndef SS_LYAP_IMPL_H
#define SS_LYAP_IMPL_H

#include "stickslip/ss_lyapunov.h"

/* The spec's own checks (not the stopping rule's) for a system of
 * dimension n, as ss_lyapunov_run makes them; *intervals T / dt_ortho.
 * SS_SUCCESS, or SS_EINVAL with "lyapunov: FIELD = ... must ..." in msg. */
int ss_lyap_spec_check(const ss_lyap_spec *sp, size_t n, long *intervals, char *msg,
		       size_t len);

/* The stopping rule's checks of the spec (target_stderr, target_count
 * against the m exponents from the QR, target_min_time, the M intervals
 * kept), as ss_lyapunov_run makes them; SS_SUCCESS without a target. */
int ss_lyap_target_check(const ss_lyap_spec *sp, size_t m, long M, char *msg, size_t len);

/* The sums over a window of M intervals, interval by interval: what the
 * statistics of the result are made of.  A run without a target adds each
 * interval as it comes; a run with one keeps the intervals and adds them
 * again here once its window is known (the same additions in the same
 * order, so the same bits as a run of that length). */
typedef struct {
	size_t k, m, B, R;      /* exponents, vectors, batches, running rows wanted */
	long M;                 /* intervals in the window */
	double dt, t_start;
	double *sum, *sum2;     /* [k] over the window, over its second half */
	double *bsum;           /* [B (k + 1)] per batch; [k] = the divergence */
	double div_sum, spread_max;
	size_t next_run;        /* running rows recorded */
	double *running_t, *running;   /* [R], [R k]; NULL: none recorded */
} ss_lyap_accum;

/* The result's arrays for n states, k exponents, nb batches, nr running
 * rows (transfer full, ss_lyap_result_free); NULL without memory. */
ss_lyap_result *ss_lyap_result_alloc(size_t n, size_t k, size_t nb, size_t nr);
/* A window of M intervals begins: every sum zeroed. */
void ss_lyap_accum_start(ss_lyap_accum *a, long M);
/* Interval j's ln|R_ii| (logr[k]; lambda_n's by the sum rule at k - 1 when
 * m < k) and d, the interval's divergence (the integral of tr J). */
void ss_lyap_accum_add(ss_lyap_accum *a, long j, const double *logr, double d);
/* The window's statistics into r (ss_lyapunov.h) from the sums of a:
 * exponents, batch-means errors, second half, zero bands, <d> and its
 * error, the sum rule (k == n), spread, Kaplan-Yorke, classification.
 * SS_SUCCESS or SS_ENOMEM. */
int ss_lyap_accum_finish(const ss_lyap_accum *a, const ss_lyap_spec *sp, size_t n,
			 ss_lyap_result *r);

/* The stopping rule (spec->target_stderr > 0), shared by the smooth
 * model's time average (lyapunov.c) and the limit's (nonsmooth_lyap.c).
 * At interval j: its logr[k] and d kept in *kept (grown, up to M rows of
 * k + 1), logr added to live (the running sums the progress shows), and
 * at a check (j + 1 >= *next_check, j + 1 < M) the kept intervals summed
 * into chk from its start, its statistics into scratch (n states), *stop
 * = 1 when the first n_target standard errors are all <= target_stderr;
 * the next check 2 % later.  SS_SUCCESS, SS_ENOMEM (msg says so) or
 * ss_lyap_accum_finish's status. */
int ss_lyap_target_step(double **kept, size_t *kept_cap, double *live, long *next_check, long j,
			long M, size_t k, const double *logr, double d, ss_lyap_accum *chk,
			const ss_lyap_spec *sp, size_t n, size_t n_target, ss_lyap_result *scratch,
			int *stop, char *msg, size_t len);
/* The first M kept intervals (rows of a->k + 1) summed into a from a new
 * window: the same additions in the same order as a run of that length. */
void ss_lyap_kept_replay(ss_lyap_accum *a, const double *kept, long M);

#endif
