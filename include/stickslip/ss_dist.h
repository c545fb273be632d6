/* ss_dist.h -- where a pool job's items (ss_pool.h) are computed: the
 * worker threads of this process, or those of every rank of an MPI job.
 *
 * Two implementations, one per build: src/parallel/dist_local.c (the
 * default; no MPI) and src/parallel/dist_mpi.c (meson -Dmpi=enabled).  The
 * MPI one becomes an MPI job only when an MPI launcher started the program
 * (mpirun, mpiexec, srun with a PMI plugin), so one binary serves both
 * ways; otherwise it behaves exactly as dist_local.c.
 *
 * Every rank runs the same program with the same settings.  Rank 0, the
 * master, hands items out on demand, receives every record (f->done runs
 * there) and writes the results; the other ranks only compute.  A program
 * does:
 *
 *   ss_dist_begin(&codes, msg, len);      (before anything else)
 *   ...its settings...                    (identical on every rank)
 *   if (ss_dist_rank() > 0) return ss_dist_run(&f, &codes, msg, len);
 *   ...rank 0's own preparation...
 *   code = ss_dist_run(&f, &codes, msg, len);   (rank 0: records to f->done)
 *   ...the results...
 *   return ss_dist_end(code);
 * A rank that returns without ss_dist_run (bad settings, a file that
 * cannot be opened) is seen to by ss_dist_end: rank 0 releases the ranks
 * waiting in ss_dist_run; another rank tells the master, which stops the
 * job.  So no path leaves a rank waiting.
 *
 * The codes.  The items' own codes (f->compute's and f->done's, an
 * interrupt's) are the caller's and pass through unchanged; for the ways
 * the hand-out itself ends the caller says which of its codes to use
 * (ss_dist_codes).  Messages go into the caller's msg[len]; nothing is
 * printed.  MPI_Init_thread and MPI_Finalize are called by ss_dist_begin
 * and ss_dist_end, and only under an MPI launcher.
 */
#ifndef STICKSLIP_SS_DIST_H
#define STICKSLIP_SS_DIST_H

#include <stddef.h>
#include "ss_common.h"
#include "ss_pool.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The caller's codes (non-zero, other than SS_POOL_STOPPED) for: bad
 * settings (MPI cannot start, srun tasks that cannot see each other, ranks
 * whose settings or build differ), a failure (threads that cannot start, a
 * damaged or lost record), an interrupt (the stop hook fired). */
typedef struct {
	int usage, failure, interrupt;
} ss_dist_codes;

/* Join the MPI job if there is one.  Returns SS_SUCCESS, or codes->usage
 * with msg[len] saying why; codes is kept (borrowed) for ss_dist_end.
 * Without ss_dist_begin, ss_dist_run is the job on this process alone. */
SS_API int ss_dist_begin(const ss_dist_codes *codes, char *msg, size_t len);
/* Leave it (see above); returns code. */
SS_API int ss_dist_end(int code);

SS_API int ss_dist_rank(void);     /* 0 without MPI */
SS_API int ss_dist_size(void);     /* 1 without MPI */
SS_API int ss_dist_mpi(void);      /* 1 in an MPI job, even of one rank */

/* "threads only (built without MPI)" or the MPI library's version;
 * transfer none. */
SS_API const char *ss_dist_build(void);

/* Run the job on every rank (f->threads workers each): dynamic hand-out by
 * the master, records to f->done on rank 0.  Returns SS_SUCCESS when every
 * item to do was handed to done; else done's or compute's code, the
 * interrupt code, or a failure code, with msg[len] saying why (a failure of
 * another rank names it; msg is "" when done's own code ended it).  On
 * ranks > 0, SS_SUCCESS unless that rank failed itself.  Not in an MPI
 * job: the job on this process's threads (ss_pool_run). */
SS_API int ss_dist_run(const ss_pool_spec *f, const ss_dist_codes *codes, char *msg,
			size_t len);

#ifdef __cplusplus
}
#endif
#endif
