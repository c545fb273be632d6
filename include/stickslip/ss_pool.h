/* ss_pool.h -- the library's one pool of worker threads: independent work
 * items 0 .. n-1 computed on demand, each result handed to the owner one at
 * a time.
 *
 * A result is a record: rec_len doubles, the item's index first, plus a
 * message (empty unless the item failed).  A record is what the sweep
 * journal stores (ss_journal.h) and what an MPI rank sends to the master,
 * so an item gives the same bytes whichever thread or rank computes it;
 * the owner stores records by index, never by arrival.  The bifurcation
 * sweep (ss_sweep_run), the CLI's Lyapunov maps and Table 1's scene all run
 * on it.
 *
 * Two levels.  The pool (ss_pool_start .. ss_pool_free) is one process's
 * worker threads fed with indices by its owner: ss_pool_run() below, or an
 * MPI driver that feeds it from the master rank.  ss_pool_run() is the
 * whole job in one process: it hands the items to do out on demand (items
 * differ in cost), in index order, at most threads + 1 queued at a time.
 *
 * The pool changes nothing in the process but its own threads: no signal
 * dispositions, no global state; every message goes into a buffer.
 */
#ifndef STICKSLIP_SS_POOL_H
#define STICKSLIP_SS_POOL_H

#include <stddef.h>
#include "ss_common.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SS_POOL_MSG 1024   /* bytes of a record's message, NUL included */

/* compute's return when poll told it to abandon the item, and
 * ss_pool_run's when the stop hook fired: information, not an error.  The
 * owner's own codes (compute's and done's) must differ from it. */
#define SS_POOL_STOPPED 1
#define SS_POOL_ABANDONED SS_POOL_STOPPED

/* Non-zero: abandon the item under way (an interrupt, or the job failed
 * elsewhere).  Cheap; call it every so often. */
typedef int (*ss_pool_poll_fn)(void *poll_data);

/* Compute item i into rec[rec_len] (rec[0] = i) and msg[SS_POOL_MSG];
 * called on worker threads at once, so ctx is shared (read it only, or
 * write per-index slots).  Returns 0 when the record is filled (a solver
 * failure of one item is a record too, with its status and message),
 * SS_POOL_ABANDONED when poll said so, or the owner's non-zero code when
 * the job cannot go on, msg saying why: the job stops. */
typedef int (*ss_pool_compute_fn)(size_t i, double *rec, char *msg, ss_pool_poll_fn poll,
				  void *poll_data, void *ctx);

/* One finished record, on the owner's thread, in completion order; a
 * non-zero return (the owner's code) stops the job. */
typedef int (*ss_pool_done_fn)(const double *rec, const char *msg, void *data);

typedef struct {
	size_t n;                   /* items 0 .. n-1 */
	size_t rec_len;             /* doubles per record, >= 1 */
	const unsigned char *todo;  /* items to do (NULL: all); read by the owner */
	int threads;                /* worker threads, >= 1 */
	ss_pool_compute_fn compute;
	void *ctx;
	ss_pool_done_fn done;       /* the owner's */
	void *data;
	int (*stop)(void *data);    /* an interrupt was requested (may be NULL) */
	const char *fingerprint;    /* the settings: MPI ranks must agree (may be NULL) */
} ss_pool_spec;

/* The whole job on this process's threads.  Returns SS_SUCCESS when every
 * item to do was handed to done; done's non-zero return; SS_POOL_STOPPED
 * when stop fired; compute's code with its message in msg[len]; SS_ENOMEM
 * (msg says so) when no thread could start or memory ran out. */
SS_API int ss_pool_run(const ss_pool_spec *f, char *msg, size_t len);

/* ---- the pool ------------------------------------------------------- */

typedef struct ss_pool ss_pool;
typedef struct ss_pool_item {
	struct ss_pool_item *next;
	char msg[SS_POOL_MSG];
	double rec[];               /* rec_len */
} ss_pool_item;

enum {
	SS_POOL_GOT = 0,        /* *item is a finished record (ss_pool_item_free it) */
	SS_POOL_TIMEOUT = 1,    /* nothing within the timeout */
	SS_POOL_IDLE = 2,       /* closed, every index done and delivered */
	SS_POOL_STOP = 3,       /* stop fired on a worker (an interrupt) */
	SS_POOL_FAILED = 4      /* compute failed: ss_pool_error says how */
};

/* Start f->threads workers waiting for indices; f is borrowed until
 * ss_pool_free.  NULL when none could start. */
SS_API ss_pool *ss_pool_start(const ss_pool_spec *f);
/* Queue index i; no more after ss_pool_close. */
SS_API void ss_pool_give(ss_pool *p, size_t i);
SS_API void ss_pool_close(ss_pool *p);
/* Indices queued or under way: what the owner has handed out and not yet
 * got back (finished records not yet taken excluded). */
SS_API size_t ss_pool_pending(ss_pool *p);
/* Wait up to timeout seconds (0: poll) for a finished record or an end. */
SS_API int ss_pool_next(ss_pool *p, double timeout, ss_pool_item **item);
/* The first compute failure: its code and message (transfer none). */
SS_API int ss_pool_error(ss_pool *p, const char **msg);
/* Make the workers drop their items and stop taking new ones. */
SS_API void ss_pool_abandon(ss_pool *p);
/* Join the workers (abandoning what is under way) and free everything;
 * NULL is accepted. */
SS_API void ss_pool_free(ss_pool *p);
SS_API void ss_pool_item_free(ss_pool_item *it);

/* Worker threads to use by default: the CPUs this process may run on (its
 * affinity mask: what mpirun's binding or Slurm's cpus-per-task leave it). */
SS_API int ss_pool_default_threads(void);

#ifdef __cplusplus
}
#endif
#endif
