/* ss_files.h -- each analysis' HDF5 file: one layout, one writer.
 *
 * The stickslip commands write their files through these calls, and so
 * does the Python package's save(): a file of one kind has the same
 * datasets and attributes whoever wrote it (docs/hdf5-layout.md).  Each
 * call writes into an open ss_h5out (ss_io.h: the file is complete or
 * absent); the caller commits or aborts it.  Every call returns 0, or -1
 * with the reason in ss_h5out_error(h).
 *
 * The trajectory and the section stream their rows (a run of 1e9 samples
 * is not held in memory): _open, a _row/_crossing per row, then _close with
 * the attributes, which need the whole run.
 */
#ifndef STICKSLIP_SS_FILES_H
#define STICKSLIP_SS_FILES_H

#include "ss_analysis.h"
#include "ss_basins.h"
#include "ss_io.h"
#include "ss_section.h"
#include "ss_sweep.h"
#include "ss_trajectory.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What every file of a run records: the model, the integrator as run, the
 * command line (NULL: ""), the stepper's counters (NULL: none written) and
 * the CPU time. */
typedef struct {
	const ss_params *params;
	const ss_stepper_type *type;
	const ss_stepper_config *cfg;
	const char *command_line;
	const ss_stepper_stats *stats;
	double cpu_seconds;
} ss_file_run;

/* ---- trajectory: /trajectory/t, y (columns), normal_force, friction --- */
typedef struct {
	ss_h5series *t, *y, *normal_force, *friction;
	const ss_params *params;   /* borrowed: N and the friction of each row */
	int nonsmooth;             /* the friction of the limit (ss_nonsmooth_friction) */
} ss_file_trajectory;
/* rows: the rows to come (0: unknown), for the chunks' size. */
SS_API int ss_file_trajectory_open(ss_h5out *h, const ss_params *p, size_t rows,
				   ss_file_trajectory *w);
/* After open: the friction column of the model the stepper type integrates
 * (ss_model_system_for; the smooth model's unless called).  0, or -1 for
 * no type. */
SS_API int ss_file_trajectory_model(ss_file_trajectory *w, const ss_stepper_type *type);
SS_API int ss_file_trajectory_row(ss_file_trajectory *w, double t, const double y[]);
/* The provenance (kind "trajectory"), the counters, the grid and y0. */
SS_API int ss_file_trajectory_close(ss_h5out *h, const ss_file_run *run,
				    const ss_trajectory_spec *spec, const double y0[]);

/* ---- section: /section/t, y (columns) and its attributes -------------- */
typedef struct {
	ss_h5series *t, *y;
} ss_file_section;
SS_API int ss_file_section_open(ss_h5out *h, size_t rows, ss_file_section *w);
SS_API int ss_file_section_crossing(ss_file_section *w, double t, const double y[]);
/* The section's settings and outcome: the variable (component), the
 * direction (SS_EVENT_*), skip, keep, t_max, what ss_section_run found
 * (res) and its status (SS_SECTION_SHORT: "short", else "complete"). */
typedef struct {
	size_t component;
	int direction;
	long skip, keep;
	double t_max;
	ss_section_result res;
	int status;
} ss_file_section_info;
SS_API int ss_file_section_close(ss_h5out *h, const ss_file_run *run,
				 const ss_file_section_info *info, const double y0[]);

/* ---- bifurcation: a sweep's sections ---------------------------------- */
typedef struct {
	const char *param;        /* the swept parameter's name (the dataset /bifurcation/P) */
	const double *values;     /* n, in the order computed */
	size_t n;
	double lo, hi;            /* the range's ends, lo <= hi: P_min, P_max (a list's
				     smallest and largest) */
	const char *order;        /* sweep_direction: "ascending", "descending", "single",
				     "as listed" */
	int start;                /* SS_START_ZERO or SS_START_CONTINUE */
	const double *y0;         /* [SS_MODEL_DIM] */
	long threads, ranks;
	double cpu_this_run;
	size_t component;         /* the section's */
	int direction;
	long skip, keep;
	double t_max;
	const char *failures;     /* the failed values, described ("" for none) */
	/* the results: t n x keep, y n x keep x SS_MODEL_DIM (NaN past kept),
	 * t_reached, cpu n, y_end n x SS_MODEL_DIM; found, kept, status n */
	const double *t, *y, *t_reached, *y_end, *cpu;
	const long *found, *kept, *status;
} ss_file_bifurcation;
/* run->stats is not used (each value has its own stepper); cpu_seconds is
 * the sum of cpu[]. */
SS_API int ss_file_bifurcation_write(ss_h5out *h, const ss_file_run *run,
				     const ss_file_bifurcation *b);

/* ---- lyapunov: the spectrum of the job, time average or attractor ------ */
/* Exactly one of average (the time average) and orbit (what the attractor
 * shortcut found) is non-NULL.  The provenance names the tangent stepper
 * of a time average, rk8pd (the maps) for an orbit; the counters are the
 * tangent stepper's and the transient's (time average) or the search's. */
SS_API int ss_file_lyapunov_write(ss_h5out *h, const char *command_line, const ss_lyap_job *job,
				  const ss_params *p, const double y0[],
				  const ss_lyap_result *average, const ss_orbit_result *orbit,
				  double cpu_seconds);

/* ---- lyapunov --replicas: R independent time averages, pooled ------------- */
/* The pooled values under /lyapunov (exponents, stderr the replicas'
 * standard error, stderr_batch_means, stderr_ratio, second_half,
 * zero_band), each replica's under /lyapunov/replicas; rs the replicas'
 * spec that ran (its count, component, step, threads).  The provenance
 * names the tangent stepper; the counters are the replicas' summed. */
SS_API int ss_file_lyapunov_replicas_write(ss_h5out *h, const char *command_line,
					   const ss_lyap_job *job, const ss_params *p,
					   const double y0[], const ss_lyap_replicas *replicas,
					   const ss_lyap_replica_spec *rs, double cpu_seconds);

/* ---- lyapunov-sweep: spectra over a line or a grid ------------------------ */
/* The records of every point, by index (npts x SS_LYAP_SWEEP_RECORD_LEN(k):
 * ss_lyap_sweep_decode makes the datasets of them); from[a], to[a] each
 * axis' ends as given (a list's first and last); failures the failed
 * points, described; threads and ranks the run's. */
SS_API int ss_file_lyapunov_sweep_write(ss_h5out *h, const char *command_line,
					const ss_lyap_sweep_spec *sp, const double from[2],
					const double to[2], const double *records,
					const char *failures, long threads, long ranks);

/* ---- basins: labels over a 2-D slice, the attractors, the transients -- */
/* The model p's basins run sp (sp->sys the model's system, dim
 * SS_MODEL_DIM) with its result r: /basins (per start, shaped n[0] x n[1],
 * or random x 1), /basins/attractors, and /transients (the statistics of
 * the settle times of the starts that did not fail, those not settled
 * censored at sp->t_max; t_fit as ss_transient_stats_compute's, < 0: the
 * smallest).  failures: the failed starts, described ("" for none). */
SS_API int ss_file_basins_write(ss_h5out *h, const char *command_line, const ss_params *p,
				const ss_basins_spec *sp, const ss_basins_result *r, double t_fit,
				const char *failures, long threads, long ranks);
/* ---- fixed point: /fixed_point/y, eigenvalues_re, _im ------------------ */
SS_API int ss_file_fixed_point_write(ss_h5out *h, const char *command_line, const ss_params *p,
				     const double y[], const double re[], const double im[],
				     double residual, long iterations, const double y0_guess[],
				     double tol);
/* The same for an equilibrium of the limit (ss_nonsmooth_fixed_point): the
 * root attributes model_kind = "nonsmooth" and model as every file of the
 * limit has, /fixed_point's mode ("slip+", "slip-", "free"). */
SS_API int ss_file_nonsmooth_fixed_point_write(ss_h5out *h, const char *command_line,
					       const ss_params *p, const double y[],
					       const double re[], const double im[],
					       double residual, long iterations,
					       const double y0_guess[], double tol, int mode);

/* ---- continuation: /continuation (ss_io_write_branch) and the run ------ */
/* The branch b that ss_cont_job_run computed with job (checked: its cont
 * filled in) on the model p from y0: the root's provenance (periodic: the
 * maps' rk8pd and ss_cont_job_maps' configuration, the counters b->stats
 * and cpu_seconds; equilibria: no integrator), the continued parameter
 * NaN at the root (it varies along the branch) and named in
 * continued_parameter, y0, start, orbit_rtol (periodic), the branch under
 * /continuation with job->cont's settings, and end_message (what the run
 * said of a failure; NULL: ""). */
SS_API int ss_file_continuation_write(ss_h5out *h, const char *command_line,
				      const ss_cont_job *job, const ss_params *p,
				      const double y0[], const ss_cont_branch *b,
				      const char *end_message, double cpu_seconds);
/* The doubled branch d of ss_cont_job_run_pd (from special point
 * from_point of the branch from) under /continuation_doubled,
 * the layout of /continuation (its settings job->cont's with p0 the
 * period doubling's parameter), with the attributes from_point (the
 * special point's row in /continuation/points), from_crossings (k; d's
 * crossings are 2k) and end_message (NULL: ""); after
 * ss_file_continuation_write into the same file. */
SS_API int ss_file_continuation_doubled_write(ss_h5out *h, const ss_cont_job *job,
					      const ss_cont_branch *from, size_t from_point,
					      const ss_cont_branch *d, const char *end_message);

/* The cascade c of ss_cont_job_run_cascade (bounds cc) after
 * ss_file_continuation_write of its branch[0] into the same file: branch
 * 1 as /continuation_doubled (ss_file_continuation_doubled_write's
 * layout, what --switch-pd writes), branch I >= 2 as
 * /continuation_cascade/branch_I (the layout of /continuation, its
 * settings job->cont's with p0 the period doubling's parameter, and
 * from_point, from_crossings, end_message), each with parent (the
 * branch's index: 0 /continuation) and depth; /continuation_cascade the
 * bounds (depth, max_crossings, max_branches), branches (the count with
 * /continuation) and switches/ (a row per period doubling met: parent,
 * point, branch or -1, status, skipped, crossings of the parent, the
 * parameter; the messages an attribute of switches/branch). */
SS_API int ss_file_continuation_cascade_write(ss_h5out *h, const ss_cont_job *job,
					      const ss_cont_cascade_config *cc,
					      const ss_cont_cascade *c);

#ifdef __cplusplus
}
#endif
#endif
