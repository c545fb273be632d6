/* ss_analysis.h -- the analyses as the stickslip commands run them: each
 * one's default integrator (chosen by measurement: the evidence is in
 * src/analyses/analysis.c), the paper's own method, the defaults of the
 * paper's Fig. 5 section and sweep, and the Lyapunov command's whole
 * pipeline (the attractor shortcut first, else the time average), so that
 * every program on the library -- the stickslip CLI, the Python package --
 * runs the same computation with the same defaults by calling it.
 *
 * A default is a starting point: set what you change by name afterwards
 * (docs/c-api.md, "Growing a struct").
 */
#ifndef STICKSLIP_SS_ANALYSIS_H
#define STICKSLIP_SS_ANALYSIS_H

#include "ss_continue.h"
#include "ss_lyapunov.h"
#include "ss_orbit.h"
#include "ss_pool.h"
#include "ss_section.h"
#include "ss_stepper.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The analyses with a default integrator of their own. */
enum {
	SS_ANALYSIS_TRAJECTORY = 0,   /* stickslip trajectory */
	SS_ANALYSIS_SECTION = 1,      /* stickslip section */
	SS_ANALYSIS_BIFURCATION = 2,  /* stickslip bifurcation */
	SS_ANALYSIS_LYAPUNOV = 3      /* stickslip lyapunov, lyapunov-sweep: the time
					 average's base type (the tangent system's:
					 ss_stepper_type_tangent) */
};

/* The analysis' default integrator: *type, and the tolerances it sets in
 * cfg (its other fields are left as they are: start from
 * SS_STEPPER_CONFIG_INIT).  SS_SUCCESS, or SS_EINVAL for an unknown
 * analysis. */
SS_API int ss_analysis_integrator(int analysis, const ss_stepper_type **type,
				  ss_stepper_config *cfg);

/* The paper's method (its Section 4): ss_stepper_rk4 with h = SS_PAPER_H. */
#define SS_PAPER_H 0.001

/* The paper's Fig. 5: the section V1 = 0 crossed rising, 1000 crossings
 * dropped and 150 kept, at most 1e5 time units; the sweep over V0 in
 * [0.001, 0.05] (the paper gives no range: this one spans every V0 of its
 * Table 1) at 400 values (its count), every value from zero initial
 * conditions.  The trajectory command's output grid: [0, 1000] every 0.01. */
#define SS_SECTION_DEFAULT_COMPONENT SS_V1
#define SS_SECTION_DEFAULT_DIRECTION SS_EVENT_RISING
#define SS_SECTION_DEFAULT_SKIP 1000L
#define SS_SECTION_DEFAULT_KEEP 150L
#define SS_SECTION_DEFAULT_T_MAX 1e5
#define SS_SWEEP_DEFAULT_FROM 0.001
#define SS_SWEEP_DEFAULT_TO 0.05
#define SS_SWEEP_DEFAULT_N 400L
#define SS_TRAJECTORY_DEFAULT_T_END 1000.0
#define SS_TRAJECTORY_DEFAULT_DT_OUT 0.01

/* ---- the Lyapunov pipeline ------------------------------------------ */

/* Everything `stickslip lyapunov` computes with, but the model and y0. */
typedef struct {
	const ss_stepper_type *type;     /* the base system's (the transient) */
	const ss_stepper_type *tangent_type;   /* the tangent system's */
	ss_stepper_config cfg;           /* both steppers'; the search's trajectory */
	ss_lyap_spec spec;
	int dense_tangent;    /* the generic dense J v instead of ss_model_tangent */
	int attractor;        /* 1: the attractor shortcut first (--attractor auto) */
	double orbit_rtol;    /* the orbit maps' rtol (rk8pd), atol 1e-2 of it */
	long max_period;      /* the longest cycle sought, in crossings */
	double quiet_time;    /* the search gives up when no near-return came for
				 this long after the transient (0: never) */
	/* May be NULL: the time average's progress (ss_lyapunov_run's), and the
	 * search's (ss_orbit_spec.progress); a non-zero return stops the run
	 * with it. */
	ss_lyap_progress_fn progress;
	int (*search_progress)(double t, double t_end, long candidates, void *data);
	void *progress_data;  /* both's */
	long orbit_evals;     /* the search gives up when the candidates' maps have
				 taken this many right-hand-side evaluations in all
				 (ss_orbit_spec.map_evals; 0: no bound) */
} ss_lyap_job;

/* The default of `stickslip lyapunov` (the evidence: analysis.c): the
 * attractor shortcut (orbit_rtol 1e-11, max_period 400, quiet_time 5000,
 * orbit_evals 5e7), else the time average by dopri5-exp on the tangent
 * system (dopri5-exp-tangent: each tangent vector's error relative to its
 * own size) at rtol 1e-8, atol 1e-10, 7 vectors and lambda_8 by the sum
 * rule (last_from_trace), classical Gram-Schmidt every dt_ortho = 10, T =
 * 1e5 after 1e4 (ss_lyap_spec_default's window), n_blocks 0 (the default:
 * ss_lyap_job_check sets it), the structured tangent; no stopping rule
 * (spec.target_stderr 0), its target_min_time 1e4 for when one is set. */
SS_API void ss_lyap_job_default(ss_lyap_job *job);

/* What ss_lyap_job_paper keeps as the caller set it. */
enum {
	SS_LYAP_KEEP_H = 1u << 0,
	SS_LYAP_KEEP_DT_ORTHO = 1u << 1,
	SS_LYAP_KEEP_LAST = 1u << 2,
	SS_LYAP_KEEP_T_TOTAL = 1u << 3,
	SS_LYAP_KEEP_T_TRANSIENT = 1u << 4
};
/* The paper's method (its Sections 4 and 5) into job: rk4 on both systems
 * with h = SS_PAPER_H, re-orthonormalisation (spec.ortho as set: the
 * default is the paper's Gram-Schmidt) every 0.5 on all 8 vectors
 * (lambda_8 from the QR, not the trace), no attractor shortcut, T = 1e5
 * after 1e4; each but the method and the shortcut unless `keep` says the
 * caller's value stays. */
SS_API void ss_lyap_job_paper(ss_lyap_job *job, unsigned keep);

/* The method as a user names it: a registered type's name (the type on the
 * base system, its ss_stepper_type_tangent on the tangent one: cvode ->
 * cvode-block), or NAME-dense for a type whose tangent type is another
 * (the type itself on both: cvode-dense).  SS_SUCCESS or SS_EINVAL (an
 * unknown name, a tangent-only type). */
SS_API int ss_lyap_method(const char *name, const ss_stepper_type **type,
			  const ss_stepper_type **tangent_type);
/* The name of the pair back into buf[len] ("cvode", "cvode-dense"). */
SS_API void ss_lyap_method_name(const ss_stepper_type *type, const ss_stepper_type *tangent_type,
				char *buf, size_t len);

/* The checks that need the whole job, and n_blocks 0 set to its default
 * (32, or one batch per interval when there are fewer): last_from_trace
 * with all n exponents, dt_ortho on a fixed-step type's grid, the analytic
 * Jacobian for the block solver, t_total a whole multiple of dt_ortho,
 * the stepper settings, the search's.  SS_SUCCESS, or SS_EINVAL with
 * "lyapunov: FIELD = ... must ..." in msg[len] (msg may be NULL). */
SS_API int ss_lyap_job_check(ss_lyap_job *job, char *msg, size_t len);

/* The shortcut's settings from job: the search's spec (the section V1 = 0
 * rising, t_search = t_transient + t_total, t_quiet after t_transient,
 * max_period) and its steppers' configurations (the trajectory: the job's
 * cfg; the maps: orbit_rtol, atol 1e-2 orbit_rtol); the stepper types are
 * ss_stepper_dopri5_exp (the trajectory) and ss_stepper_rk8pd (the maps). */
SS_API void ss_lyap_job_orbit(const ss_lyap_job *job, ss_orbit_spec *spec,
			      ss_stepper_config *search, ss_stepper_config *maps);

/* The shortcut alone: ss_orbit_spectrum of the model p (borrowed) from y0
 * at t0 = 0 with the job's settings (z the job's spec.z).  Returns as
 * ss_orbit_spectrum (*out also when nothing was found: kind SS_ORBIT_NONE;
 * transfer full). */
SS_API int ss_lyap_job_search(const ss_lyap_job *job, ss_params *p, const double y0[],
			      ss_orbit_result **out, char *msg, size_t len);

/* The time average alone: ss_lyapunov_compute of the model p from y0 at
 * t0 = 0 with the job's types, cfg and spec (the model's fused tangent
 * unless dense_tangent).  Returns as ss_lyapunov_compute. */
SS_API int ss_lyap_job_average(const ss_lyap_job *job, ss_params *p, const double y0[],
			       ss_lyap_result **out, char *msg, size_t len);

/* Replicas of the time average (ss_lyapunov_replicas, ss_lyapunov.h,
 * "replicas": R independent realizations, error bars from their spread)
 * of the model p: the job's types, cfg and spec (the model's fused tangent
 * unless dense_tangent), replica r from y0 with y0[rs->component] +=
 * rs->step (r + 1) (SS_LYAP_REPLICA_SPEC_INIT: X1, 1e-4), at t0 = 0, each
 * replica bit for bit ss_lyap_job_average from its initial state.  The
 * job's progress hooks are not used (rs's are), nor the attractor
 * shortcut: where the search finds an attractor its exact exponents are
 * the answer and replicas of it say nothing (`stickslip lyapunov
 * --replicas` runs the search first).  ss_lyap_job_check first (n_blocks
 * 0 set to its default).  Returns as ss_lyapunov_replicas. */
SS_API int ss_lyap_job_replicas(ss_lyap_job *job, ss_params *p, const double y0[],
				const ss_lyap_replica_spec *rs, ss_lyap_replicas **out,
				char *msg, size_t len);

/* The pipeline, as `stickslip lyapunov` runs it: ss_lyap_job_check, then
 * with attractor the search; when it found a stable fixed point or
 * periodic orbit that is the answer (*average NULL), else (and without
 * attractor) the time average.  *orbit holds the search's result whenever
 * it ran (kind SS_ORBIT_NONE when it found nothing), else NULL; *average
 * the time average's when it ran; both transfer full (free each).  *phase
 * (may be NULL) says which part the return value is from: 0 the checks, 1
 * the search, 2 the time average.  Returns SS_SUCCESS, SS_EINVAL with msg,
 * a stepper's negative status with its message (time and state) in msg,
 * or a progress function's non-zero value. */
SS_API int ss_lyap_job_run(ss_lyap_job *job, ss_params *p, const double y0[],
			   ss_orbit_result **orbit, ss_lyap_result **average, int *phase,
			   char *msg, size_t len);

/* ---- continuation (stickslip continue) ------------------------------- */

/* Where the first point of a branch comes from. */
enum {
	SS_CONT_START_SEARCH = 0,   /* the attractor reached from y0 (ss_orbit_find): a
				       stable equilibrium or periodic orbit */
	SS_CONT_START_Y0 = 1        /* y0 itself: the root finder's guess (equilibria),
				       Newton's start on the return map (orbits) */
};

/* Everything `stickslip continue` computes with, but the model and y0: a
 * branch of the sliding model's equilibria or periodic orbits (on the
 * section V1 = 0 rising) in one parameter, from `from` towards `to`. */
typedef struct {
	int kind;              /* SS_CONT_EQUILIBRIA or SS_CONT_PERIODIC */
	int start;             /* SS_CONT_START_* */
	const char *param;     /* the continued parameter (a name ss_params knows;
				  borrowed) */
	double from, to;       /* the first point's value and the end of the
				  branch, from != to, both valid for param */
	long crossings;        /* periodic, start y0: crossings a period, 1..1000 */
	double search_time;    /* the attractor search's time, > 0 */
	long search_crossings; /* the longest cycle the search seeks, 1..1000 */
	double orbit_rtol;     /* the return maps' rtol (rk8pd, atol 1e-2 of it),
				  in [1e-14, 1e-6] */
	ss_stepper_config search;   /* the search's trajectory (rkck); its stop
				       hook also the maps' */
	ss_cont_config cont;   /* the steps and tolerances; set_param, set_data,
				  p0, p_min, p_max and direction are set by
				  ss_cont_job_check from param, from and to */
	/* May be NULL: the search's progress (ss_orbit_spec.progress); a
	 * non-zero return stops the run with SS_STOPPED. */
	int (*search_progress)(double t, double t_end, long candidates, void *data);
	void *search_progress_data;
	/* 0: the smooth model (eqs. (8)-(9) at p's eps); 1: the limit eps -> 0
	 * (ss_nonsmooth.h, `continue --model nonsmooth`): the search by
	 * ss_nonsmooth_orbit_find (its trajectory by nonsmooth-dopri5 at
	 * `search`, the maps at ss_cont_job_maps' tolerances), the branch by
	 * ss_nonsmooth_continue_orbits or ss_nonsmooth_continue_equilibria
	 * (the maps' state by nonsmooth-dopri5, each mode's variational
	 * equations by rk8pd); the doubled branch of ss_cont_job_run_pd by
	 * ss_nonsmooth_continue_orbits_pd. */
	int nonsmooth;
} ss_cont_job;

/* The default of `stickslip continue --branch equilibrium` (kind
 * SS_CONT_EQUILIBRIA) or `--branch orbit` (SS_CONT_PERIODIC): param "v0"
 * from 0.05 to 0.001; equilibria start from y0 by the root finder, orbits
 * by the attractor search (search_time 1e5, search_crossings 400; rkck at
 * rtol 1e-9, atol 1e-11); crossings 1; orbit_rtol 1e-11; the library's
 * ss_cont_config_default but, for orbits, ds 1e-4, ds_max 1e-3 (the
 * model's orbits move ~1 in the section state per 0.01 of V0: steps of
 * 1e-2 would jump over features of the branch) and newton_tol 1e3
 * orbit_rtol (the maps' own noise, below which Newton cannot converge:
 * set it again when orbit_rtol changes). */
SS_API void ss_cont_job_default(ss_cont_job *job, int kind);

/* The checks that need the whole job, then job->cont's set_param
 * (ss_cont_model_param), set_data (the parameter's name), p0 = from,
 * p_min, p_max and direction set from from and to; ds in (ds_min,
 * ds_max]; max_period for orbits only.  SS_SUCCESS, or SS_EINVAL with
 * "continuation: FIELD = ... must ..." in msg[len]. */
SS_API int ss_cont_job_check(ss_cont_job *job, char *msg, size_t len);

/* The return maps' configuration: job->search with rtol orbit_rtol and
 * atol 1e-2 orbit_rtol (the type is ss_stepper_rk8pd). */
SS_API void ss_cont_job_maps(const ss_cont_job *job, ss_stepper_config *maps);

/* The command's computation: ss_cont_job_check; param set to from in p
 * (borrowed; the continuation restores it there); with start search,
 * the attractor search from y0 (t0 = 0) and its answer as the first
 * point (an orbit's crossings as k), else y0 (and crossings); then
 * ss_continue_equilibria or ss_continue_orbits.  *out: the branch
 * (transfer full), also when it ended in a failure after its first point
 * (SS_SUCCESS, end SS_CONT_END_FAILURE, msg says where and why).  *found
 * (may be NULL; transfer full): the search's result when it ran.  Returns
 * SS_SUCCESS; SS_EINVAL (msg); SS_ESOLVER when the search found no
 * attractor or one of the other kind (msg says which; *found tells);
 * the search's, the first point's or a hook's status (*out NULL, or the
 * branch so far when the continuation's progress hook stopped it). */
SS_API int ss_cont_job_run(ss_cont_job *job, ss_params *p, const double y0[],
			   ss_cont_branch **out, ss_orbit_result **found, char *msg,
			   size_t len);

/* ss_cont_job_run, then, with doubled not NULL, a periodic job and a
 * period doubling on the branch (its first one, SS_CONT_PERIOD_DOUBLING
 * in (*out)->points), the doubled branch (2k crossings) from it by
 * ss_continue_orbits_pd with the same steppers and job->cont (its bounds
 * from and to): *doubled (transfer full), msg2[len2] its failure's where
 * and why (as msg for the branch), and *pd_point the special point's
 * index.  No period doubling on the branch: *doubled NULL and msg2 says
 * so; the doubled branch cannot start: *doubled NULL, msg2 says why, and
 * *doubled_status is that status (else SS_SUCCESS).  The return value and
 * *out are ss_cont_job_run's. */
SS_API int ss_cont_job_run_pd(ss_cont_job *job, ss_params *p, const double y0[],
			      ss_cont_branch **out, ss_orbit_result **found, char *msg,
			      size_t len, ss_cont_branch **doubled, size_t *pd_point,
			      int *doubled_status, char *msg2, size_t len2);

/* ss_cont_job_run, then, for a periodic job whose branch has a point, the
 * period-doubling cascade from it (ss_continue_orbits_cascade with the
 * job's steppers and section and job->cont: its bounds from and to):
 * *cascade (transfer full, ss_cont_cascade_free; its branch[0] is *out,
 * which the caller frees) with every branch, its parent and the switches'
 * failures.  An equilibrium job: SS_EINVAL.  cc: the bounds (depth,
 * max_crossings, max_branches; checked).  The return value is
 * ss_cont_job_run's, or the cascade's SS_ENOMEM or a hook's stop (then
 * *cascade holds what was computed). */
SS_API int ss_cont_job_run_cascade(ss_cont_job *job, ss_params *p, const double y0[],
				   const ss_cont_cascade_config *cc, ss_cont_branch **out,
				   ss_orbit_result **found, ss_cont_cascade **cascade,
				   char *msg, size_t len);

/* ---- Lyapunov spectra over parameters (stickslip lyapunov-sweep) ----- */

/* The job at every point of a line (n[1] = 1) or a grid (two) of one or
 * two model parameters, each point from y0 at t0 = 0: point p = i n[1] + j
 * is (values[0][i], values[1][j]) (row-major).  Each point is an
 * independent problem, so the points go to the library's pool (ss_pool.h)
 * and the result does not depend on the threads that computed it. */
typedef struct {
	ss_lyap_job job;           /* its progress hooks are not used */
	ss_params base;            /* every parameter but the swept ones */
	size_t param[2];           /* the swept parameters' indices */
	const double *values[2];   /* n[0] and (two) n[1] values; borrowed */
	size_t n[2];               /* n[1] = 1 for a line (values[1] unused) */
	int two;                   /* a 2-D map */
	double y0[SS_MODEL_DIM];
	int threads;               /* >= 1 */
} ss_lyap_sweep_spec;

/* A point's record (the pool's, the journal's: ss_pool.h, ss_journal.h):
 * these fields, then exponents[k], stderr[k], zero_band[k] (k =
 * job.spec.k); SS_LSW_HOW: SS_ORBIT_* of the attractor shortcut's answer
 * (SS_ORBIT_NONE: the time average); SS_LSW_TAVG the window the time
 * average averaged over (NaN for an attractor's exact exponents),
 * SS_LSW_STOP 1 when the stopping rule (spec.target_stderr) ended it.  A
 * failed point: its status < 0 and every number NaN. */
enum {
	SS_LSW_INDEX, SS_LSW_STATUS, SS_LSW_CPU, SS_LSW_KIND, SS_LSW_NPOS, SS_LSW_NZERO,
	SS_LSW_NNEG, SS_LSW_KY, SS_LSW_DIV, SS_LSW_DIV_SE, SS_LSW_SUMRES, SS_LSW_SPREAD,
	SS_LSW_SAT, SS_LSW_STEPS, SS_LSW_RHS, SS_LSW_HOW, SS_LSW_TAVG, SS_LSW_STOP, SS_LSW_YEND,
	SS_LSW_EXP = SS_LSW_YEND + SS_MODEL_DIM
};
#define SS_LYAP_SWEEP_RECORD_LEN(k) ((size_t)SS_LSW_EXP + 3 * (size_t)(k))

/* The number of points, n[0] n[1]; the parameters of point p into *out;
 * "v0 = 0.015" or "v0 = 0.015, mu0 = 0.3" (%.17g) into s[len]. */
SS_API size_t ss_lyap_sweep_points(const ss_lyap_sweep_spec *sp);
SS_API void ss_lyap_sweep_params(const ss_lyap_sweep_spec *sp, size_t p, ss_params *out);
SS_API void ss_lyap_sweep_label(const ss_lyap_sweep_spec *sp, size_t p, char *s, size_t len);

/* SS_SUCCESS when the spec is valid (the job's checks of ss_lyap_job_check
 * at the first point, the swept values each parameter takes, threads),
 * else SS_EINVAL with the reason in msg[len].  Sets job.spec.n_blocks when
 * 0 (its default). */
SS_API int ss_lyap_sweep_check(ss_lyap_sweep_spec *sp, char *msg, size_t len);

/* Point p into rec[SS_LYAP_SWEEP_RECORD_LEN(k)] (an ss_pool_compute_fn's
 * work; poll may be NULL): the attractor shortcut with job.attractor, else
 * (and where it finds nothing) the time average.  SS_SUCCESS when the
 * record is filled -- a solver failure is a record too, its status < 0 and
 * "LABEL: why (SS_...)" in msg -- SS_POOL_ABANDONED when poll said so, or
 * SS_EINVAL with msg when the job cannot run at all (the spec is wrong for
 * every point). */
SS_API int ss_lyap_sweep_point(const ss_lyap_sweep_spec *sp, size_t p, double *rec, char *msg,
			       size_t len, ss_pool_poll_fn poll, void *poll_data);

/* The points whose todo[p] is non-zero (todo NULL: all) on sp->threads
 * threads; done gets each finished record on the calling thread (in
 * completion order), stop (may be NULL) is polled by the workers and the
 * calling thread, both with data.  Returns SS_SUCCESS, SS_STOPPED (done or
 * stop said to: ss_common.h's hooks), SS_EINVAL (a point the job cannot
 * run: msg says why), SS_ENOMEM. */
SS_API int ss_lyap_sweep_run(const ss_lyap_sweep_spec *sp, const unsigned char *todo,
			     ss_pool_done_fn done, int (*stop)(void *data), void *data,
			     char *msg, size_t len);

/* The records of every point (by index, npts x SS_LYAP_SWEEP_RECORD_LEN(k))
 * as the file's arrays: per point (npts) lambda_max and its stderr (the
 * largest finite exponent's), ky_dim, mean_divergence(_stderr),
 * sum_rule_residual, max_log_spread, cpu_seconds; the counts, kind, status,
 * saturated, steps, attractor (-1 where a point failed); per point and
 * exponent (npts x k) exponents, std_error (the stderr dataset), zero_band;
 * y_end (npts x 8).  Any
 * pointer may be NULL (not wanted). */
typedef struct {
	double *lambda_max, *lambda_max_stderr, *ky_dim, *mean_divergence,
	       *mean_divergence_stderr, *sum_rule_residual, *max_log_spread, *cpu_seconds;
	long *n_positive, *n_zero, *n_negative, *kind, *status, *saturated, *steps, *attractor;
	double *exponents, *std_error, *zero_band, *y_end;
	double *t_averaged;         /* per point: SS_LSW_TAVG */
	long *stopped_by_target;    /* per point: 1 the stopping rule ended the time
				       average, 0 not (or exact exponents), -1 failed */
} ss_lyap_sweep_fields;
SS_API void ss_lyap_sweep_decode(size_t k, size_t npts, const double *records,
				 const ss_lyap_sweep_fields *f);

#ifdef __cplusplus
}
#endif
#endif
