/* continue_job.c -- `stickslip continue` as one library call
 * (ss_analysis.h, "continuation"): a branch of the sliding model's (eq. (7))
 * equilibria or periodic orbits on the section V1 = 0 rising, continued
 * in one parameter by name from a first point found as the command finds
 * it (the attractor search, or a given state), so that the command and
 * the Python package (stickslip.continuation) run the same computation
 * with the same defaults and get the same numbers.
 *
 * Integrators.  Equilibria integrate nothing (the analytic Jacobian).
 * Periodic orbits: the return maps and the monodromy by rk8pd at
 * orbit_rtol (atol 1e-2 of it: the choice of `lyapunov --attractor auto`,
 * whose maps these are), the attractor search's trajectory by rkck at the
 * search configuration (rtol 1e-9, atol 1e-11 by default).  The
 * corrector's default tolerance for orbits, 1e3 orbit_rtol, is the maps'
 * own noise (orbit_impl.h's TRIVIAL_SLACK reasoning), below which Newton
 * cannot converge.
 */
#include <math.h>
#include <string.h>

#include "stickslip/ss_analysis.h"
#include "cont_impl.h"       /* ss_cont_job_run_nonsmooth */
#include "stepper_impl.h"   /* ss_msg */

void
ss_cont_job_default(ss_cont_job *j, int kind)
{
	memset(j, 0, sizeof *j);
	j->kind = kind;
	j->start = kind == SS_CONT_PERIODIC ? SS_CONT_START_SEARCH : SS_CONT_START_Y0;
	j->param = "v0";
	j->from = 0.05;
	j->to = 0.001;
	j->crossings = 1;
	j->search_time = 1e5;
	j->search_crossings = 400;
	j->orbit_rtol = 1e-11;
	ss_stepper_config_default(&j->search);
	j->search.rtol = 1e-9;
	j->search.atol = 1e-11;
	ss_cont_config_default(&j->cont);
	if (kind == SS_CONT_PERIODIC) {
		j->cont.ds = 1e-4;
		j->cont.ds_max = 1e-3;
		j->cont.newton_tol = 1e3 * j->orbit_rtol;
	}
}

/* The parameter's index, or ss_params_count() for an unknown name. */
static size_t
param_index(const char *name)
{
	size_t i = 0;
	for (; name && i < ss_params_count(); i++)
		if (strcmp(ss_params_name(i), name) == 0)
			break;
	return name ? i : ss_params_count();
}

static int
check_value(size_t i, const char *what, double v, char *msg, size_t len)
{
	int pos = ss_params_positive(i);
	if (!isfinite(v) || (pos && !(v > 0))) {
		ss_msg(msg, len, "continuation: %s = %g must be a finite number%s (the parameter "
		       "%s)", what, v, pos ? " > 0" : "", ss_params_name(i));
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

/* cont_impl.h */
void
ss_cont_job_spec(const ss_cont_job *j, ss_orbit_spec *sp)
{
	ss_orbit_spec_default(sp);
	sp->index = SS_V1;
	sp->direction = SS_EVENT_RISING;
	sp->max_period = j->search_crossings;
	sp->t_search = j->search_time;
	sp->progress = j->search_progress;
	sp->progress_data = j->search_progress_data;
}

/* cont_impl.h */
size_t
ss_cont_first_pd(const ss_cont_branch *b)
{
	size_t w = 0;
	while (w < b->n_points && b->points[w].type != SS_CONT_PERIOD_DOUBLING)
		w++;
	return w;
}

int
ss_cont_job_check(ss_cont_job *j, char *msg, size_t len)
{
	if (j->kind != SS_CONT_EQUILIBRIA && j->kind != SS_CONT_PERIODIC) {
		ss_msg(msg, len, "continuation: kind = %d must be SS_CONT_EQUILIBRIA or "
		       "SS_CONT_PERIODIC", j->kind);
		return SS_EINVAL;
	}
	if (j->start != SS_CONT_START_SEARCH && j->start != SS_CONT_START_Y0) {
		ss_msg(msg, len, "continuation: start = %d must be SS_CONT_START_SEARCH or "
		       "SS_CONT_START_Y0", j->start);
		return SS_EINVAL;
	}
	size_t i = param_index(j->param);
	if (i == ss_params_count()) {
		ss_msg(msg, len, "continuation: param = '%s' is not a parameter of the model",
		       j->param ? j->param : "(null)");
		return SS_EINVAL;
	}
	if (check_value(i, "from", j->from, msg, len) || check_value(i, "to", j->to, msg, len))
		return SS_EINVAL;
	if (j->from == j->to) {
		ss_msg(msg, len, "continuation: from = %g and to = %g must differ (the branch runs "
		       "from one to the other)", j->from, j->to);
		return SS_EINVAL;
	}
	if (j->crossings < 1 || j->crossings > 1000 || j->search_crossings < 1
	    || j->search_crossings > 1000) {
		ss_msg(msg, len, "continuation: crossings = %ld and search_crossings = %ld must lie "
		       "in 1..1000", j->crossings, j->search_crossings);
		return SS_EINVAL;
	}
	if (!(j->search_time > 0) || !isfinite(j->search_time)) {
		ss_msg(msg, len, "continuation: search_time = %g must be a finite number > 0",
		       j->search_time);
		return SS_EINVAL;
	}
	if (!(j->orbit_rtol >= 1e-14 && j->orbit_rtol <= 1e-6)) {
		ss_msg(msg, len, "continuation: orbit_rtol = %g must lie in [1e-14, 1e-6]",
		       j->orbit_rtol);
		return SS_EINVAL;
	}
	if (j->kind == SS_CONT_EQUILIBRIA && j->cont.max_period > 0) {
		ss_msg(msg, len, "continuation: max_period = %g applies to periodic orbits only "
		       "(equilibria have no period)", j->cont.max_period);
		return SS_EINVAL;
	}
	if (j->cont.segments > 1 && (j->kind == SS_CONT_EQUILIBRIA || j->nonsmooth)) {
		ss_msg(msg, len, "continuation: segments = %d applies to the smooth model's periodic "
		       "orbits only (%s: single shooting, segments 1)", j->cont.segments,
		       j->kind == SS_CONT_EQUILIBRIA ? "equilibria have no return map"
						      : "the limit's continuation");
		return SS_EINVAL;
	}
	j->cont.set_param = ss_cont_model_param;
	j->cont.set_data = (void *)ss_params_name(i);
	j->cont.p0 = j->from;
	j->cont.p_min = fmin(j->from, j->to);
	j->cont.p_max = fmax(j->from, j->to);
	j->cont.direction = j->to > j->from ? 1 : -1;
	int st = ss_cont_config_check(&j->cont, msg, len);
	if (st != SS_SUCCESS)
		return st;
	if (j->kind == SS_CONT_PERIODIC || j->start == SS_CONT_START_SEARCH) {
		ss_stepper_config maps;
		ss_cont_job_maps(j, &maps);
		char why[512];
		if ((st = ss_stepper_type_check(ss_stepper_rkck, &j->search, why, sizeof why))
		    != SS_SUCCESS) {
			ss_msg(msg, len, "continuation: the search's integrator: %s", why);
			return st;
		}
		if ((st = ss_stepper_type_check(ss_stepper_rk8pd, &maps, why, sizeof why))
		    != SS_SUCCESS) {
			ss_msg(msg, len, "continuation: the maps' integrator: %s", why);
			return st;
		}
	}
	return SS_SUCCESS;
}

void
ss_cont_job_maps(const ss_cont_job *j, ss_stepper_config *maps)
{
	*maps = j->search;
	maps->rtol = j->orbit_rtol;
	maps->atol = 1e-2 * j->orbit_rtol;
}

int
ss_cont_job_run(ss_cont_job *j, ss_params *p, const double y0[], ss_cont_branch **out,
		ss_orbit_result **found, char *msg, size_t len)
{
	return ss_cont_job_run_pd(j, p, y0, out, found, msg, len, NULL, NULL, NULL, NULL, 0);
}

int
ss_cont_job_run_pd(ss_cont_job *j, ss_params *p, const double y0[], ss_cont_branch **out,
		   ss_orbit_result **found, char *msg, size_t len, ss_cont_branch **doubled,
		   size_t *pd_point, int *doubled_status, char *msg2, size_t len2)
{
	*out = NULL;
	if (doubled)
		*doubled = NULL;
	if (doubled_status)
		*doubled_status = SS_SUCCESS;
	ss_msg(msg2, len2, "%s", "");
	if (found)
		*found = NULL;
	int st = ss_cont_job_check(j, msg, len);
	if (st != SS_SUCCESS)
		return st;
	if ((st = ss_params_set_msg(p, j->param, j->from, msg, len)) != SS_SUCCESS)
		return st;
	if (j->nonsmooth)   /* the limit's own (continue_nonsmooth.c) */
		return ss_cont_job_run_nonsmooth(j, p, y0, out, found, msg, len, doubled, pd_point,
						 doubled_status, msg2, len2);
	const int orbit = j->kind == SS_CONT_PERIODIC, search = j->start == SS_CONT_START_SEARCH;
	ss_system sys = ss_model_system(p);
	ss_stepper_config mc;
	ss_cont_job_maps(j, &mc);
	ss_orbit_spec sp;
	ss_cont_job_spec(j, &sp);
	ss_tangent *tg = NULL;
	ss_stepper *srch = NULL, *base = NULL, *ext = NULL;
	ss_orbit_result *r = NULL;
	double x0[SS_MODEL_DIM];
	long k = j->crossings;
	memcpy(x0, y0, sizeof x0);
	if (orbit || search) {
		tg = ss_tangent_create(&sys, SS_MODEL_DIM, ss_model_tangent, msg, len);
		srch = tg ? ss_stepper_alloc(ss_stepper_rkck, &sys, &j->search, msg, len) : NULL;
		base = srch ? ss_stepper_alloc(ss_stepper_rk8pd, &sys, &mc, msg, len) : NULL;
		ext = base ? ss_stepper_alloc(ss_stepper_rk8pd, ss_tangent_system(tg), &mc, msg, len)
			   : NULL;
		if (!ext) {
			st = SS_ESOLVER;
			goto done;
		}
	}
	if (search) {
		st = ss_orbit_find(srch, base, ext, tg, &sp, 0.0, y0, &r, msg, len);
		if (st == SS_SUCCESS && r->kind != (orbit ? SS_ORBIT_PERIODIC : SS_ORBIT_FIXED_POINT)) {
			if (r->kind == SS_ORBIT_NONE)
				ss_msg(msg, len, "the attractor search found no stable fixed point or "
				       "periodic orbit by tau = %g", r->t_end);
			else
				ss_msg(msg, len, "the attractor is a %s, not %s",
				       ss_orbit_kind_name(r->kind),
				       orbit ? "a periodic orbit" : "an equilibrium");
			st = SS_ESOLVER;
			goto done;
		}
		if (st != SS_SUCCESS)
			goto done;
		memcpy(x0, r->x, sizeof x0);
		if (orbit)
			k = r->crossings;
	}
	st = orbit ? ss_continue_orbits(base, ext, tg, &sp, &j->cont, x0, k, out, msg, len)
		   : ss_continue_equilibria(&sys, &j->cont, NULL, x0, out, msg, len);
	if (st == SS_SUCCESS && orbit && doubled && *out) {
		const ss_cont_branch *b = *out;
		size_t w = ss_cont_first_pd(b);
		if (w == b->n_points) {
			ss_msg(msg2, len2, "no period doubling on the branch: no doubled branch");
		} else {
			if (pd_point)
				*pd_point = w;
			int s2 = ss_continue_orbits_pd(base, ext, &sp, &j->cont, b, w, doubled, msg2,
						       len2);
			if (s2 != SS_SUCCESS && doubled_status)
				*doubled_status = s2;
		}
	}
done:
	if (found)
		*found = r;
	else
		ss_orbit_result_free(r);
	ss_stepper_free(srch);
	ss_stepper_free(base);
	ss_stepper_free(ext);
	ss_tangent_free(tg);
	return st;
}
