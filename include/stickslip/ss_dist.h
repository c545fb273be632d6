/* dist.h -- where a sweep's values are computed: the worker threads of this
 * process, or the ranks of an MPI job.
 *
 * Two implementations, one per build: dist_local.c (the default; no MPI) and
 * mpi_sweep.c (meson -Dmpi=enabled).  The MPI one becomes an MPI job only
 * when an MPI launcher started the program (mpirun, mpiexec, srun with a
 * PMI plugin), so one binary serves both ways; otherwise it behaves exactly
 * as dist_local.c.
 *
 * Every rank runs the same command with the same options.  Rank 0, the
 * master, parses, opens the journal, hands values out on demand, receives
 * every record and writes the HDF5 file; the other ranks only compute.  A
 * sweep command does:
 *
 *   dist_begin();                         (before any option parsing)
 *   ...parse and check the options...     (identical on every rank; messages
 *                                          only on rank 0)
 *   if (dist_rank() > 0) return dist_run(&farm);
 *   ...open the journal...
 *   code = dist_run(&farm);               (rank 0: records go to farm.done)
 *   ...write the file...
 *   return dist_end(code);                (in the command's wrapper)
 * A rank that returns without dist_run (bad options, the journal cannot be
 * opened) is seen to by dist_end: rank 0 releases the ranks waiting in
 * dist_run; another rank tells the master, which stops the job.  So no
 * path leaves a rank waiting.
 */
#ifndef SS_CLI_DIST_H
#define SS_CLI_DIST_H

#include "farm.h"

/* Join the MPI job if there is one (command: for messages).  Returns EXIT_OK,
 * or EXIT_USAGE after a message (MPI cannot start; srun started tasks that
 * cannot see each other).  Silences option errors on ranks > 0. */
int dist_begin(const char *command);
/* Leave it (see above); returns the exit status of this process. */
int dist_end(int code);

int dist_rank(void);     /* 0 without MPI */
int dist_size(void);     /* 1 without MPI */
int dist_mpi(void);      /* 1 in an MPI job, even of one rank */

/* "threads only (built without MPI)" or the MPI library's version. */
const char *dist_build(void);

/* Run the sweep on every rank (f->threads workers each): dynamic hand-out
 * by the master, records to f->done on rank 0.  Returns as farm_run; on a
 * failure of another rank, its exit code after a message naming the rank
 * (an interrupted rank: EXIT_INTERRUPT); on ranks > 0, EXIT_OK unless that
 * rank failed itself.  Not in an MPI job: farm_run(f). */
int dist_run(const ss_pool_spec *f);

#endif
