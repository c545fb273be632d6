/* continue_job_cascade.c -- `stickslip continue --cascade N` as one library
 * call (ss_analysis.h, ss_cont_job_run_cascade): the job's branch by
 * ss_cont_job_run, then the period-doubling cascade from it with the same
 * integrators (continue_job.c's: rk8pd at orbit_rtol, atol 1e-2 of it) and
 * the same section (V1 = 0 rising). */
#include <string.h>

#include "stickslip/ss_analysis.h"
#include "cont_impl.h"       /* ss_cont_job_spec */
#include "stepper_impl.h"   /* ss_msg */

int
ss_cont_job_run_cascade(ss_cont_job *j, ss_params *p, const double y0[],
			const ss_cont_cascade_config *cc, ss_cont_branch **out,
			ss_orbit_result **found, ss_cont_cascade **cascade, char *msg, size_t len)
{
	*out = NULL;
	*cascade = NULL;
	if (found)
		*found = NULL;
	if (j->kind != SS_CONT_PERIODIC) {
		ss_msg(msg, len, "continuation: the cascade applies to periodic orbits only "
		       "(equilibria have no period doubling)");
		return SS_EINVAL;
	}
	if (j->nonsmooth) {   /* the limit has its own switch (ss_nonsmooth_continue_orbits_pd) */
		ss_msg(msg, len, "continuation: the cascade is the smooth model's: with the limit "
		       "(model nonsmooth) switch at the first period doubling only (switch_pd)");
		return SS_EINVAL;
	}
	int st = ss_cont_cascade_config_check(cc, msg, len);
	if (st != SS_SUCCESS)
		return st;
	if ((st = ss_cont_job_run(j, p, y0, out, found, msg, len)) != SS_SUCCESS || !*out)
		return st;
	/* the steppers and the section of ss_cont_job_run_pd */
	ss_system sys = ss_model_system(p);
	ss_stepper_config mc;
	ss_cont_job_maps(j, &mc);
	ss_orbit_spec sp;
	ss_cont_job_spec(j, &sp);
	char why[512];
	ss_tangent *tg = ss_tangent_create(&sys, SS_MODEL_DIM, ss_model_tangent, why, sizeof why);
	ss_stepper *base = tg ? ss_stepper_alloc(ss_stepper_rk8pd, &sys, &mc, why, sizeof why)
			      : NULL;
	ss_stepper *ext = base ? ss_stepper_alloc(ss_stepper_rk8pd, ss_tangent_system(tg), &mc,
						  why, sizeof why) : NULL;
	int cst;
	if (!ext) {
		cst = SS_ESOLVER;
	} else {
		/* the branch's own message (a failure's where and why) stays in msg */
		cst = ss_continue_orbits_cascade(base, ext, &sp, &j->cont, cc, *out, cascade, why,
						 sizeof why);
	}
	if (cst != SS_SUCCESS && (!*cascade || cst == SS_ENOMEM || cst == SS_ESOLVER)) {
		ss_msg(msg, len, "continuation: the cascade: %s", why);
		ss_cont_cascade_free(*cascade);
		*cascade = NULL;
	}
	ss_stepper_free(base);
	ss_stepper_free(ext);
	ss_tangent_free(tg);
	return cst != SS_SUCCESS ? cst : st;
}
