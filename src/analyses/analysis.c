/* analysis.c -- the analyses as the commands run them (ss_analysis.h): each
 * one's default integrator with the measurements that chose it, the
 * paper's method, and the Lyapunov pipeline (the attractor shortcut of
 * ss_orbit.h first, else the time average of ss_lyapunov.h).
 *
 * The defaults are the cheapest settings measured at least as accurate as
 * the paper's RK4 at h = 0.001 (Section 4 of the paper) on the scenes each
 * analysis serves; docs/integrators.md has the whole study.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "stickslip/ss_analysis.h"
#include "stickslip/ss_nonsmooth.h"
#include "orbit_impl.h"     /* ss_orbit_spec_check */
#include "stepper_impl.h"   /* ss_msg */

int
ss_analysis_integrator(int analysis, const ss_stepper_type **type, ss_stepper_config *cfg)
{
	switch (analysis) {
	case SS_ANALYSIS_TRAJECTORY:
		/* data/work_precision (summary.md; CSV rows "dopri5-exp,rtol,1e-10",
		 * atol = 1e-3 rtol as measured), both trajectory scenes:
		 *   trajectory_v0_0.015.csv, tau in [0, 200]: error 5.03e-11 (RK4
		 *     8.08e-9), CPU 0.201 of RK4's;
		 *   trajectory_v0_0.002.csv (chaotic, one Lyapunov time): 4.05e-12
		 *     (RK4 6.15e-11), CPU 0.157.
		 * rtol 1e-9 is cheaper at V0 = 0.015 (0.131, 3.97e-10) but 1.98e-10
		 * on the chaotic window, 3x RK4's error.  The next single setting at
		 * RK4's error on both: dopri5 rtol 1e-9, 0.230 / 0.241 (expo5 needs
		 * 1e-11 on the chaotic window: 0.401 / 0.178). */
		*type = ss_stepper_dopri5_exp;
		cfg->rtol = 1e-10;
		cfg->atol = 1e-13;
		return SS_SUCCESS;
	case SS_ANALYSIS_SECTION:
	case SS_ANALYSIS_BIFURCATION:
		/* docs/integrators.md, `bench_sections 2 dopri5-exp 1e-9`, V0 =
		 * 0.015, 150 points after 1000, error in X1, X2 against RK4 h =
		 * 2.5e-4:
		 *   dopri5-exp rtol 1e-9 (atol 1e-11)  1.6e-10 at 0.13 of RK4's CPU;
		 *   RK4 h = 0.001                      4.9e-10;
		 *   dopri5-exp rtol 2e-9               6.9e-10 (less accurate, 0.11);
		 * over the whole diagram 125.0 s CPU against RK4's 1702 s (13.6x);
		 * at V0 = 0.025 1.6e-10 against 1.0e-9 at 0.090.  (data/
		 * work_precision/section.csv, decades of rtol only: dopri5-exp 1e-8
		 * 2.3e-9, worse than RK4's 5.0e-10; 1e-10 8.9e-12 at 0.23.) */
		*type = ss_stepper_dopri5_exp;
		cfg->rtol = 1e-9;
		cfg->atol = 1e-11;
		return SS_SUCCESS;
	case SS_ANALYSIS_LYAPUNOV:
		/* The time average (where the attractor shortcut finds nothing:
		 * chaotic motion) by dopri5-exp on the tangent system
		 * (dopri5-exp-tangent: each tangent vector's error relative to its
		 * own size), rtol 1e-8, 7 vectors, lambda_8 by the sum rule,
		 * Gram-Schmidt every 10 (docs/table1.md, "The fast method";
		 * bench/bench_lyap_chart.c, bench/bench_lyapunov.c, data/lyap_chart).
		 * The work-precision chart of Table 1's four chaotic rows
		 * (bench_lyap_chart, T = 2e4 against the paper's method at 1e5):
		 * 29-45 us of CPU per unit of tau against 400-460 for the paper's
		 * method and 68-189 for CVODE at rtol 1e-9 (the default before),
		 * every exponent and <tr J> within the error bars; at the paper's T
		 * side by side (bench_lyapunov --chaotic) 12-19x less CPU than the
		 * paper's method with the attractor search included (12-24x since
		 * the search by dopri5-exp and -O3, bench_lyapunov --subset 0.1).  rtol 1e-8 and
		 * not 1e-7 (1.5x cheaper, as good on the chaotic rows: 32
		 * realizations each at V0 = 0.01, every exponent within 0.4
		 * standard errors of the paper's method's pooled mean,
		 * data/lyap_chart/pooled_*): the margin for the motions the search
		 * misses, where the time average must resolve zero bands of ~1e-4
		 * (at the fixed point V0 = 0.05, attractor off, every exponent
		 * within 0.6 bands of the eigenvalues at 1e-8).  CVODE at rtol 1e-8
		 * is biased on the chaotic rows (its sticking statistics: <tr J>
		 * -200.5 against -223..-227 at V0 = 0.01, issue 16).  atol: the
		 * config's default, 1e-10. */
		*type = ss_stepper_dopri5_exp;
		cfg->rtol = 1e-8;
		return SS_SUCCESS;
	default:
		return SS_EINVAL;
	}
}

/* ---- the Lyapunov pipeline ------------------------------------------ */

/* The attractor search's trajectory: dopri5-exp at the job's rtol and atol
 * (ss_lyap_job_orbit), the time average's own method.  Until issue 16's
 * last step it was rkck, which the friction row's stiffness holds to h ~
 * 3e-3 while sticking: the search cost ~0.5 s of CPU per 1e4 of tau, as
 * much as a sixth of a chaotic row's whole time average, and 4.0 s of the
 * 4.4 s of V0 = 0.005 (transient 3e5; its chaotic transient lasts ~1e5).
 * Measured (this machine under load, rtol 1e-8, the search alone, CPU s
 * rkck / dopri5-exp, Table 1's settings): V0 = 0.001 0.65 / 0.11, 0.01
 * 0.52 / 0.19, 0.005 3.96 / 0.95, 0.015 0.66 / 0.58, 0.02 1.04 / 0.70,
 * 0.025 1.49 / 1.38, 0.032 2.58 / 2.57, 0.03 7.5 / 8.4 (its maps and the
 * periodic QR dominate); the same kind found on every row, the same cycles
 * (periods within 2e-11 relative: the maps' rk8pd at 1e-11 decides them,
 * not the trajectory) and the same exponents to 7 digits. */
#define SEARCH_TYPE ss_stepper_dopri5_exp

void
ss_lyap_job_default(ss_lyap_job *job)
{
	/* The method, chosen by the measurements (README "The fast method",
	 * bench/bench_lyapunov.c; data/work_precision "lambda_1"):
	 *  - periodic and fixed-point motion: the attractor shortcut, the exact
	 *    exponents (Floquet multipliers, eigenvalues; error bars <= 4e-7 in
	 *    log2 units, data/table1.md) where the paper's time average carries
	 *    its O(1/T) bias; on Table 1's 8 such rows 0.0-6.7 s against 37-199
	 *    s for the paper's method (bench_lyapunov, 2026-12-12), every row
	 *    within the error bars;
	 *  - chaotic motion (nothing found): the time average of
	 *    ss_analysis_integrator(SS_ANALYSIS_LYAPUNOV), whose comment has
	 *    its measurements. */
	memset(job, 0, sizeof *job);
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	job->cfg = cfg;
	ss_analysis_integrator(SS_ANALYSIS_LYAPUNOV, &job->type, &job->cfg);
	job->tangent_type = ss_stepper_type_tangent(job->type);
	ss_lyap_spec_default(&job->spec, SS_MODEL_DIM);   /* T = 1e5 after 1e4, the paper's */
	job->spec.last_from_trace = 1;
	job->spec.dt_ortho = 10;
	job->spec.n_blocks = 0;   /* the default: ss_lyap_job_check */
	job->attractor = 1;
	/* The shortcut's own settings, `lyapunov --attractor auto`'s
	 * (docs/table1.md): the maps (rk8pd) at rtol 1e-11, cycles of up to
	 * 400 crossings, a search that gives up after 5000 time units without
	 * a near-return. */
	job->orbit_rtol = 1e-11;
	job->max_period = 400;
	job->quiet_time = 5000;
	/* The maps' budget: the periodic rows of Table 1 use at most 2.4e7
	 * evaluations (V0 = 0.03, an 88-crossing cycle of period 1954; the
	 * others <= 2.8e6), a chaotic motion near periodic windows (V0 =
	 * 0.0108) more than 1.8e8 on one candidate (85 s of CPU and on)
	 * before this bound; 5e7 gives up there after ~8.5 s of CPU on this
	 * machine (rk8pd on the tangent system: ~0.15 us an evaluation). */
	job->orbit_evals = 50000000L;
	/* Used only when a caller sets spec.target_stderr: on the model's
	 * chaotic rows the batch means of a window shorter than 1e4 are not to
	 * be trusted (32 realizations at T = 2e4, V0 = 0.01: their spread 3.5
	 * times the reported standard errors, data/lyap_chart/calib_T2e4.txt). */
	job->spec.target_min_time = 1e4;
}

void
ss_lyap_job_paper(ss_lyap_job *job, unsigned keep)
{
	job->type = job->tangent_type = ss_stepper_rk4;
	job->attractor = 0;
	if (!(keep & SS_LYAP_KEEP_H))
		job->cfg.h = SS_PAPER_H;
	if (!(keep & SS_LYAP_KEEP_DT_ORTHO))
		job->spec.dt_ortho = 0.5;
	if (!(keep & SS_LYAP_KEEP_LAST))
		job->spec.last_from_trace = 0;
	if (!(keep & SS_LYAP_KEEP_T_TOTAL))
		job->spec.t_total = 1e5;
	if (!(keep & SS_LYAP_KEEP_T_TRANSIENT))
		job->spec.t_transient = 1e4;
}

/* NAME-dense: a type whose tangent type is another, on both systems. */
#define DENSE_SUFFIX "-dense"

int
ss_lyap_method(const char *name, const ss_stepper_type **type,
	       const ss_stepper_type **tangent_type)
{
	const ss_stepper_type *t = ss_stepper_type_by_name(name);
	if (t && !ss_stepper_type_has(t, SS_STEPPER_TANGENT_ONLY)) {
		*type = t;
		*tangent_type = ss_stepper_type_tangent(t);
		return SS_SUCCESS;
	}
	size_t n = strlen(name), nd = strlen(DENSE_SUFFIX);
	if (n > nd && strcmp(name + n - nd, DENSE_SUFFIX) == 0) {
		char base[64];
		snprintf(base, sizeof base, "%.*s", (int)(n - nd), name);
		t = ss_stepper_type_by_name(base);
		if (t && !ss_stepper_type_has(t, SS_STEPPER_TANGENT_ONLY)
		    && ss_stepper_type_tangent(t) != t) {
			*type = *tangent_type = t;
			return SS_SUCCESS;
		}
	}
	return SS_EINVAL;
}

void
ss_lyap_method_name(const ss_stepper_type *type, const ss_stepper_type *tangent_type, char *buf,
		    size_t len)
{
	int dense = tangent_type == type && ss_stepper_type_tangent(type) != type;
	ss_msg(buf, len, "%s%s", ss_stepper_type_name(type), dense ? DENSE_SUFFIX : "");
}

/* Rounding allowance of "a whole multiple" (as lyapunov.c's). */
#define WHOLE_SLACK 1e-9

int
ss_lyap_job_check(ss_lyap_job *job, char *msg, size_t len)
{
	ss_lyap_spec *sp = &job->spec;
	if (!job->type || !job->tangent_type) {
		ss_msg(msg, len, "lyapunov: no stepper type");
		return SS_EINVAL;
	}
	if (ss_stepper_type_check(job->type, &job->cfg, msg, len) != SS_SUCCESS)
		return SS_EINVAL;
	if (sp->k < 1 || sp->k > SS_MODEL_DIM) {
		ss_msg(msg, len, "lyapunov: k = %zu exponents must lie in 1..%d", sp->k, SS_MODEL_DIM);
		return SS_EINVAL;
	}
	if (sp->last_from_trace && sp->k != SS_MODEL_DIM) {
		ss_msg(msg, len, "lyapunov: last_from_trace needs all %d exponents (k = %zu)",
		       SS_MODEL_DIM, sp->k);
		return SS_EINVAL;
	}
	if (!(sp->dt_ortho > 0) || !isfinite(sp->dt_ortho)) {
		ss_msg(msg, len, "lyapunov: dt_ortho = %g must be a finite number > 0", sp->dt_ortho);
		return SS_EINVAL;
	}
	if (ss_stepper_type_has(job->type, SS_STEPPER_FIXED_STEP)) {
		/* an interval's end between two grid points costs a partial step,
		 * and from there the grid restarts: the trajectory would depend on
		 * dt_ortho */
		double q = sp->dt_ortho / job->cfg.h;
		if (fabs(q - nearbyint(q)) > WHOLE_SLACK * q) {
			ss_msg(msg, len, "lyapunov: dt_ortho = %g must be a whole multiple of h = %g "
			       "with %s", sp->dt_ortho, job->cfg.h, ss_stepper_type_name(job->type));
			return SS_EINVAL;
		}
	}
	if (job->cfg.jac != SS_JAC_ANALYTIC && job->tangent_type != job->type
	    && ss_stepper_type_has(job->tangent_type, SS_STEPPER_NEEDS_JAC)) {
		char name[64];
		ss_lyap_method_name(job->type, job->tangent_type, name, sizeof name);
		ss_msg(msg, len, "lyapunov: the %s method needs the analytic Jacobian (its tangent "
		       "type, %s, uses the model's); differences work with %s" DENSE_SUFFIX, name,
		       ss_stepper_type_name(job->tangent_type), ss_stepper_type_name(job->type));
		return SS_EINVAL;
	}
	if (!(sp->t_total > 0) || !isfinite(sp->t_total)) {
		ss_msg(msg, len, "lyapunov: t_total = %g must be a finite number > 0", sp->t_total);
		return SS_EINVAL;
	}
	double m = sp->t_total / sp->dt_ortho;
	if (fabs(m - nearbyint(m)) > WHOLE_SLACK * m || m > 1e12) {
		ss_msg(msg, len, "lyapunov: t_total = %g must be a whole multiple of dt_ortho = %g "
		       "(at most 1e12 intervals)", sp->t_total, sp->dt_ortho);
		return SS_EINVAL;
	}
	long M = (long)nearbyint(m);
	if (sp->n_blocks == 0)   /* the default, 32 batches, or one per interval when fewer */
		sp->n_blocks = M < 32 ? (size_t)M : 32;
	if (sp->n_blocks < 2 || (long)sp->n_blocks > M || sp->n_blocks > 1000000) {
		ss_msg(msg, len, "lyapunov: n_blocks = %zu must lie in 2..min(1e6, t_total / "
		       "dt_ortho = %ld)", sp->n_blocks, M);
		return SS_EINVAL;
	}
	if (job->attractor) {
		if (!(job->orbit_rtol >= 1e-14 && job->orbit_rtol <= 1e-6)) {
			ss_msg(msg, len, "lyapunov: orbit_rtol = %g must lie in [1e-14, 1e-6]",
			       job->orbit_rtol);
			return SS_EINVAL;
		}
		if (!(job->quiet_time >= 0) || !isfinite(job->quiet_time)) {
			ss_msg(msg, len, "lyapunov: quiet_time = %g must be a finite number >= 0 (0: "
			       "never give up)", job->quiet_time);
			return SS_EINVAL;
		}
		if (job->orbit_evals < 0) {
			ss_msg(msg, len, "lyapunov: orbit_evals = %ld must be >= 0 (0: no bound)",
			       job->orbit_evals);
			return SS_EINVAL;
		}
		ss_orbit_spec os;
		ss_stepper_config sc, oc;
		ss_lyap_job_orbit(job, &os, &sc, &oc);
		char why[512];
		if (ss_orbit_spec_check(&os, SS_MODEL_DIM, why, sizeof why) != SS_SUCCESS) {
			ss_msg(msg, len, "lyapunov: the attractor search: %s", why);
			return SS_EINVAL;
		}
		if (ss_stepper_type_check(SEARCH_TYPE, &sc, why, sizeof why) != SS_SUCCESS
		    || ss_stepper_type_check(ss_stepper_rk8pd, &oc, why, sizeof why) != SS_SUCCESS) {
			ss_msg(msg, len, "lyapunov: the attractor search: %s", why);
			return SS_EINVAL;
		}
	}
	return SS_SUCCESS;
}

void
ss_lyap_job_orbit(const ss_lyap_job *job, ss_orbit_spec *sp, ss_stepper_config *search,
		  ss_stepper_config *maps)
{
	*search = job->cfg;
	*maps = job->cfg;
	maps->rtol = job->orbit_rtol;
	maps->atol = 1e-2 * job->orbit_rtol;
	ss_orbit_spec_default(sp);
	sp->index = SS_V1;
	sp->direction = SS_EVENT_RISING;
	sp->max_period = job->max_period;
	sp->t_search = job->spec.t_transient + job->spec.t_total;
	sp->t_quiet = job->quiet_time;
	sp->t_quiet_after = job->spec.t_transient;
	sp->map_evals = job->orbit_evals;
	sp->progress = job->search_progress;
	sp->progress_data = job->progress_data;
}

int
ss_lyap_job_search(const ss_lyap_job *job, ss_params *p, const double y0[],
		   ss_orbit_result **out, char *msg, size_t len)
{
	ss_system sys = ss_model_system(p);
	ss_stepper_config sc, oc;
	ss_orbit_spec sp;
	ss_lyap_job_orbit(job, &sp, &sc, &oc);
	if (ss_stepper_type_has(job->type, SS_STEPPER_NONSMOOTH))   /* the limit's own */
		return ss_nonsmooth_orbit_find(p, &sc, &oc, &sp, job->spec.z, y0, out, msg, len);
	return ss_orbit_spectrum(&sys, job->dense_tangent ? NULL : ss_model_tangent,
				 SEARCH_TYPE, &sc, ss_stepper_rk8pd, &oc, &sp, job->spec.z, 0.0,
				 y0, out, msg, len);
}

int
ss_lyap_job_average(const ss_lyap_job *job, ss_params *p, const double y0[],
		    ss_lyap_result **out, char *msg, size_t len)
{
	if (ss_stepper_type_has(job->type, SS_STEPPER_NONSMOOTH))   /* the limit's own */
		return ss_nonsmooth_lyapunov(p, &job->cfg, &job->spec, y0, job->progress,
					     job->progress_data, out, NULL, msg, len);
	ss_system sys = ss_model_system(p);
	return ss_lyapunov_compute(job->type, job->tangent_type, &job->cfg, &sys,
				   job->dense_tangent ? NULL : ss_model_tangent, &job->spec, 0.0, y0,
				   job->progress, job->progress_data, out, msg, len);
}

/* Every parameter in its accepted range (ss_params_set_msg's checks). */
static int
check_params(const ss_params *p, char *msg, size_t len)
{
	char why[256];
	for (size_t i = 0; i < ss_params_count(); i++) {
		ss_params q = *p;
		if (ss_params_set_msg(&q, ss_params_name(i), ss_params_get(p, i), why, sizeof why)
		    != SS_SUCCESS) {
			ss_msg(msg, len, "lyapunov: %s", why);
			return SS_EINVAL;
		}
	}
	return SS_SUCCESS;
}

int
ss_lyap_job_replicas(ss_lyap_job *job, ss_params *p, const double y0[],
		     const ss_lyap_replica_spec *rs, ss_lyap_replicas **out, char *msg, size_t len)
{
	*out = NULL;
	int st = check_params(p, msg, len);
	if (st == SS_SUCCESS)
		st = ss_lyap_job_check(job, msg, len);
	if (st != SS_SUCCESS)
		return st;
	ss_system sys = ss_model_system_for(job->type, p);   /* the limit's: nonsmooth-dopri5 */
	return ss_lyapunov_replicas(job->type, job->tangent_type, &job->cfg, &sys,
				    job->dense_tangent ? NULL : ss_model_tangent, &job->spec, 0.0,
				    y0, rs, out, msg, len);
}

int
ss_lyap_job_run(ss_lyap_job *job, ss_params *p, const double y0[], ss_orbit_result **orbit,
		ss_lyap_result **average, int *phase, char *msg, size_t len)
{
	*orbit = NULL;
	*average = NULL;
	if (phase)
		*phase = 0;
	int st = check_params(p, msg, len);
	if (st == SS_SUCCESS)
		st = ss_lyap_job_check(job, msg, len);
	if (st != SS_SUCCESS)
		return st;
	if (job->attractor) {
		if (phase)
			*phase = 1;
		st = ss_lyap_job_search(job, p, y0, orbit, msg, len);
		if (st != SS_SUCCESS || (*orbit && (*orbit)->kind != SS_ORBIT_NONE))
			return st;
	}
	if (phase)
		*phase = 2;
	return ss_lyap_job_average(job, p, y0, average, msg, len);
}
