/* run.h -- the work shared by the subcommands: one trajectory to one HDF5
 * file, with every parameter and setting recorded, progress on a terminal,
 * clean interruption. */
#ifndef SS_CLI_RUN_H
#define SS_CLI_RUN_H

#include "stickslip/stickslip.h"

typedef struct {
	ss_params params;
	const ss_stepper_type *type;
	ss_stepper_config cfg;
	ss_trajectory_spec spec;
	double y0[SS_MODEL_DIM];
	const char *out_path;
	const char *command_line;
	const char *label;       /* for progress and messages */
	int quiet;               /* no progress */
} traj_job;

/* Install SIGINT/SIGTERM handlers that make long loops stop cleanly. */
void run_install_signals(void);
int run_interrupted(void);

/* Run it; returns an exit code (EXIT_OK, EXIT_SOLVER, EXIT_OUTPUT,
 * EXIT_INTERRUPT) after printing any error. */
int run_trajectory(const traj_job *job);

/* The root attributes of every file: ss_io_write_provenance (ss_io.h). */
struct ss_h5out;

/* The end of every output file: when failed (a write into h went wrong)
 * ss_h5out_abort(h), else ss_h5out_commit(h); either failure is one message,
 * "OPT PATH: why" ("PATH: why" when opt is NULL: a path the program chose),
 * and EXIT_OUTPUT.  EXIT_OK when PATH is in place.  h is freed in every
 * case. */
int run_commit(struct ss_h5out *h, int failed, const char *opt, const char *path);

/* The output path given as opt (-o), before any work: EXIT_OK when it may
 * be written (ss_io.h's contract), else, after "OPT 'PATH': why",
 * EXIT_USAGE for a name that is wrong in itself (empty, a directory, a
 * device, a FIFO, too long) or EXIT_OUTPUT for a place that cannot be
 * written (no such directory, no permission). */
int run_check_output(const char *opt, const char *path);

/* The progress line of a sweep on stderr, at most twice a second (always
 * when final): "LABEL: DONE / TOTAL UNIT, E s elapsed, ~R s left", the
 * estimate from the FINISHED_NOW of TODO values done by this run. */
void run_sweep_progress(const char *label, const char *unit, size_t done, size_t total,
			size_t finished_now, size_t todo, double wall0, double *next_report,
			int final);

double run_cpu_seconds(void);
double run_wall_seconds(void);
/* The calling thread's CPU time: what one value of a sweep, or one run of
 * several on worker threads, cost. */
double run_thread_cpu_seconds(void);

#endif
