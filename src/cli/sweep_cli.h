/* sweep_cli.h -- what `stickslip bifurcation` and `stickslip lyapunov-sweep`
 * share around their own values and records: the MPI job the command runs
 * in (dist.h), the one check of the integrator settings, the journal
 * FILE.h5.partial (journal.h) and the interrupt poll. */
#ifndef SS_CLI_SWEEP_CLI_H
#define SS_CLI_SWEEP_CLI_H

#include <stddef.h>
#include "stickslip/stickslip.h"

/* body (the command) between dist_begin(command) and dist_end(): every way
 * out of it, bad options included, then releases the other ranks. */
int sweep_main(const char *command, int (*body)(int, char **, const char *), int argc,
	       char **argv, const char *command_line);

/* The integrator settings, once before any work: settings the stepper
 * refuses would fail at every value.  0, or -1 after the message. */
int sweep_check_stepper(const ss_stepper_type *type, const ss_params *p,
			const ss_stepper_config *cfg);

/* The stop of ss_pool_spec and ss_sweep_run: an interrupt came (run.h). */
int sweep_stop_requested(void *data);

/* -o out of a sweep, before any work: out under h5out.h's contract, and
 * its journal's name OUT.partial within the file system's longest name.
 * An exit code, as run_check_output's. */
int sweep_check_output(const char *out);

/* The journal of the output out: "OUT.partial"; transfer full, NULL when
 * out of memory. */
char *sweep_journal_path(const char *out);
/* ss_journal_open*() failed with err: the message, and the exit code. */
int sweep_journal_failed(const char *err);
/* After ss_journal_open*() with --resume (`resume`): on stderr "COMMAND:
 * resumed K of N UNIT from the journal PATH; computing M" (unless quiet),
 * and, even when quiet, how many records were damaged (their values are
 * among the M); a torn last record cut off is said unless quiet. */
struct ss_journal;
void sweep_journal_opened(const char *command, const char *unit, const struct ss_journal *j,
			  const char *path, size_t n, size_t todo, int resume, int quiet);
/* todo[i] = !done[i] over the n values; returns how many are to do. */
size_t sweep_todo(const unsigned char *done, size_t n, unsigned char *todo);

#endif
