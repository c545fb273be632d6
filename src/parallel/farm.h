/* farm.h -- the program's side of the thread pool (ss_pool.h): a sweep run
 * on this process's threads, its outcome as an exit code and a message.
 *
 * The pool itself is the library's (src/parallel/pool.c); this layer only
 * turns its status into the program's exit codes (opts.h) and prints its
 * message, for the MPI distribution (dist.h) and the sweep commands.  A
 * sweep's compute returns SS_POOL_ABANDONED or an exit code (EXIT_USAGE,
 * EXIT_SOLVER, ...), never 1.
 */
#ifndef SS_CLI_FARM_H
#define SS_CLI_FARM_H

#include "stickslip/ss_pool.h"

/* ss_pool_run(f): EXIT_OK when every value to do was handed to done,
 * done's non-zero return, EXIT_INTERRUPT when stop fired, compute's exit
 * code after printing its message, EXIT_SOLVER after a message when the
 * threads could not start. */
int farm_run(const ss_pool_spec *f);

#endif
