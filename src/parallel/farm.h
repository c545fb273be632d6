/* farm.h -- the values of a sweep computed by worker threads that take them
 * on demand, each result handed to the caller one at a time.
 *
 * A value's result is a record: rec_len doubles, the value's index first,
 * plus a message (empty unless the value failed).  A record is what the
 * journal stores (journal.h) and what an MPI rank sends to the master
 * (mpi_sweep.c), so a value gives the same bytes whichever thread or rank
 * computes it; the caller stores records by index, never by arrival.
 *
 * Two layers.  The pool (farm_pool_*) is one process's worker threads fed
 * with indices by its owner: farm_run() below, or the MPI drivers, which
 * feed it from the master rank.  farm_run() is the whole sweep in one
 * process: it hands the values to do out to the pool on demand (values
 * differ in cost), in index order, at most threads + 1 queued at a time.
 */
#ifndef SS_CLI_FARM_H
#define SS_CLI_FARM_H

#include <stddef.h>

#define FARM_MSG 512   /* bytes of a record's message, NUL included */

/* compute's return when poll told it to abandon the value. */
#define FARM_ABANDONED (-1)

/* Non-zero: abandon the value under way (interrupt, or the sweep failed
 * elsewhere).  Cheap; call it every so often. */
typedef int (*farm_poll_fn)(void *poll_data);

/* Compute value i into rec[rec_len] (rec[0] = i) and msg[FARM_MSG]; called
 * on worker threads at once, so ctx is read-only.  Returns 0 when the record
 * is filled (a solver failure of this value is a record too, with its
 * status and message), FARM_ABANDONED when poll said so, or an exit code
 * (EXIT_USAGE, EXIT_SOLVER, ...) when this process cannot go on, msg saying
 * why: the sweep stops. */
typedef int (*farm_compute_fn)(size_t i, double *rec, char *msg, farm_poll_fn poll,
			       void *poll_data, void *ctx);

/* One finished record, on the calling thread (the master rank's), in
 * completion order; a non-zero return (an exit code) stops the sweep. */
typedef int (*farm_done_fn)(const double *rec, const char *msg, void *data);

typedef struct {
	size_t n;                   /* values 0 .. n-1 */
	size_t rec_len;             /* doubles per record, >= 1 */
	const unsigned char *todo;  /* values to do (NULL: all); read on the master */
	int threads;                /* worker threads of this process, >= 1 */
	farm_compute_fn compute;
	void *ctx;
	farm_done_fn done;          /* the master's */
	void *data;
	int (*stop)(void *data);    /* interrupt requested (may be NULL) */
	const char *fingerprint;    /* the settings (journal header): MPI ranks must agree */
} farm_spec;

/* The whole sweep in this process.  Returns EXIT_OK when every value to do
 * was handed to done, done's non-zero return, EXIT_INTERRUPT when stop
 * fired, or compute's exit code after printing its message. */
int farm_run(const farm_spec *f);

/* ---- the pool ------------------------------------------------------- */

typedef struct farm_pool farm_pool;
typedef struct farm_item {
	struct farm_item *next;
	char msg[FARM_MSG];
	double rec[];               /* rec_len */
} farm_item;

enum {
	FARM_GOT = 0,        /* *item is a finished record (farm_item_free it) */
	FARM_TIMEOUT = 1,    /* nothing within the timeout */
	FARM_IDLE = 2,       /* closed, every index done and delivered */
	FARM_STOPPED = 3,    /* stop fired on a worker (an interrupt) */
	FARM_FAILED = 4      /* compute failed: farm_pool_error says how */
};

/* Start f->threads workers waiting for indices; NULL when none could start. */
farm_pool *farm_pool_start(const farm_spec *f);
/* Queue index i; no more after farm_pool_close. */
void farm_pool_give(farm_pool *p, size_t i);
void farm_pool_close(farm_pool *p);
/* Indices queued or under way: what the owner has handed out and not yet
 * got back (finished records not yet taken excluded). */
size_t farm_pool_pending(farm_pool *p);
/* Wait up to timeout seconds (0: poll) for a finished record or an end. */
int farm_pool_next(farm_pool *p, double timeout, farm_item **item);
/* The first compute failure: its exit code and message. */
int farm_pool_error(farm_pool *p, const char **msg);
/* Make the workers drop their values and stop taking new ones. */
void farm_pool_abandon(farm_pool *p);
/* Join the workers (abandoning what is under way) and free everything. */
void farm_pool_free(farm_pool *p);
void farm_item_free(farm_item *it);

/* Worker threads to use by default: the CPUs this process may run on (its
 * affinity mask: what mpirun's binding or Slurm's cpus-per-task leave it). */
int farm_default_threads(void);

#endif
