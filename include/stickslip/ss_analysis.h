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

#include "ss_lyapunov.h"
#include "ss_orbit.h"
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
} ss_lyap_job;

/* The default of `stickslip lyapunov` (the evidence: analysis.c): the
 * attractor shortcut (orbit_rtol 1e-11, max_period 400, quiet_time 5000),
 * else the time average by cvode with the block solver on the tangent
 * system (cvode-block) at rtol 1e-9, atol 1e-10, 7 vectors and lambda_8 by
 * the sum rule (last_from_trace), classical Gram-Schmidt every dt_ortho =
 * 10, T = 1e5 after 1e4 (ss_lyap_spec_default's window), n_blocks 0 (the
 * default: ss_lyap_job_check sets it), the structured tangent. */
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
 * ss_stepper_rkck and ss_stepper_rk8pd. */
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

#ifdef __cplusplus
}
#endif
#endif
