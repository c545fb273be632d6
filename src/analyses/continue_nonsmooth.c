/* continue_nonsmooth.c -- continuation of the limit eps -> 0
 * (ss_nonsmooth.h, "continuation of the limit"; docs/nonsmooth.md):
 *
 * Periodic orbits: fixed points of the k-th return map to the section
 * y[index] = 0, u = the point on the section without its own coordinate,
 * and p; F = P^k(x) - x; DF = [DP - I, dP/dp], DP = (I - f e_ix^T / f_ix) M
 * restricted to the section, M the flow's derivative through the saltation
 * matrices of every switch (ss_nonsmooth_flow_jacobian, the same step as
 * ss_nonsmooth_orbit_solve's Newton), dP/dp by central differences of the
 * map (cfg->fd_step); the multipliers are the eigenvalues of DP (7 of them;
 * a stick phase makes one exactly 0: the projection of entering stick).
 * The map is smooth in (x, p) while the orbit's sequence of modes stays the
 * same; where it changes (a stick phase appears or vanishes, a grazing) P
 * is only continuous and the corrector may fail there: the branch ends in
 * a failure whose message says where.
 *
 * Equilibria (steady sliding): f_m(x; p) = 0 on the field of the mode m of
 * the first point (ss_nonsmooth_fixed_point: slip+ for V0 > 0, or free),
 * f_x = J_m (ss_nonsmooth_mode_jac), f_p by central differences, the
 * eigenvalues of J_m, as continue_eq.c does for the smooth model.  Every
 * accepted point must lie inside that mode (ss_nonsmooth_mode_of): the
 * first one that does not ends the branch (SS_CONT_END_LEFT_MODE, the
 * message naming the mode, the point's N and u): beyond it the root of f_m
 * is no equilibrium of the limit.
 */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_nonsmooth.h"
#include "cont_impl.h"
#include "nonsmooth_impl.h"
#include "orbit_impl.h"

#define N8 SS_MODEL_DIM

static int
set_param(const ss_cont_config *cc, ss_params *p, double v, char *msg, size_t len)
{
	if (cc->set_param(p, v, cc->set_data) != SS_SUCCESS) {
		ss_msg(msg, len, "the parameter cannot be set to %.10g", v);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

/* ---- periodic orbits -------------------------------------------------- */

typedef struct {
	ss_params *p;
	const ss_stepper_config *cfg;
	const ss_orbit_spec *sp;
	const ss_cont_config *cc;
	ss_stepper *s;        /* nonsmooth-dopri5 with the section: the maps alone */
	long k;
	size_t ix;
	double T, T_bound;
	double x[N8], P[N8], Pp[N8], Pm[N8], M[N8 * N8], f[N8];
	ss_orbit_result *rm;  /* 7: the multipliers */
	ss_stepper_stats stats;
	/* the orbit's switches and entries into stick over the k returns: at
	 * the last map of eval's own u (try) and at the last converged point
	 * (conv, set by the spectrum): a failure says whether they differ */
	long sw_try, st_try, sw_conv, st_conv;
	double p_try;
} nso_data;

static void
nso_expand(const nso_data *d, const double *u, double *x)
{
	for (size_t i = 0, ii = 0; i < N8; i++)
		x[i] = i == d->ix ? 0.0 : u[ii++];
}

static void
add_steps(nso_data *d, long steps)
{
	d->stats.steps += steps;
}

/* The counts of d->s since its reset: switches, entries into stick. */
static void
nso_counts(const nso_data *d, long *sw, long *st)
{
	ss_ns_counts c;
	*sw = *st = 0;
	if (ss_nonsmooth_stepper_counts(d->s, &c) != SS_SUCCESS)
		return;
	for (int i = 0; i < SS_NS_MODES; i++)
		for (int j = 0; j < SS_NS_MODES; j++) {
			*sw += c.switches[i][j];
			if (j == SS_NS_STICK)
				*st += c.switches[i][j];
		}
	*st += c.mode == SS_NS_STICK && *sw == 0;
}

/* The k-th return from d->x at parameter value v alone: P, *T. */
static int
nso_map(nso_data *d, double v, double *P, double *T, char *msg, size_t len)
{
	int st = set_param(d->cc, d->p, v, msg, len);
	if (st != SS_SUCCESS)
		return st;
	double t = 0, t_max = MAP_TIME_FACTOR * d->T_bound;
	memcpy(P, d->x, N8 * sizeof(double));
	ss_stepper_stats a, b;
	ss_stepper_get_stats(d->s, &a);
	if ((st = ss_stepper_reset(d->s, 0.0, P)) != SS_SUCCESS) {
		ss_msg(msg, len, "nonsmooth: %s", ss_stepper_error(d->s));
		return st;
	}
	for (long j = 0; j < d->k; j++) {
		int r = ss_stepper_advance(d->s, t_max, &t, P);
		if (r == SS_EVENT)
			continue;
		if (r == SS_SUCCESS) {
			ss_msg(msg, len, "%ld of %ld crossings of the section by t = %g at p = %.10g",
			       j, d->k, t_max, v);
			st = SS_ESOLVER;
		} else {
			ss_msg(msg, len, "nonsmooth: %s (p = %.10g)", ss_stepper_error(d->s), v);
			st = r;
		}
		break;
	}
	ss_stepper_get_stats(d->s, &b);
	add_steps(d, b.steps - a.steps);
	*T = t;
	if (st == SS_SUCCESS && !ss_all_finite(P, N8)) {
		ss_msg(msg, len, "the return map is not finite at p = %.10g", v);
		st = SS_ENONFINITE;
	}
	return st;
}

static int
nso_eval(cont_problem *pb, const double *u, double *F, double *J, char *msg, size_t len)
{
	nso_data *d = pb->data;
	const size_t m = N8 - 1, q = N8, ix = d->ix;
	const double v = u[m];
	nso_expand(d, u, d->x);
	int st;
	double T;
	d->p_try = v;
	if (!J) {
		st = nso_map(d, v, d->P, &T, msg, len);
		nso_counts(d, &d->sw_try, &d->st_try);
		if (st != SS_SUCCESS)
			return st;
	} else {
		if ((st = set_param(d->cc, d->p, v, msg, len)) != SS_SUCCESS)
			return st;
		T = MAP_TIME_FACTOR * d->T_bound;
		ss_ns_flow_info inf;
		char why[384];
		st = ss_nonsmooth_flow_jacobian(d->p, d->cfg, d->x, d->k, ix, d->sp->direction, &T,
						d->P, d->M, &inf, why, sizeof why);
		add_steps(d, inf.steps + inf.var_steps);
		d->sw_try = inf.switches;
		d->st_try = inf.sticks;
		if (st != SS_SUCCESS) {
			ss_msg(msg, len, "%s (p = %.10g)", why, v);
			return st;
		}
		if (!ss_all_finite(d->P, N8) || !ss_all_finite(d->M, N8 * N8)) {
			ss_msg(msg, len, "the return map or its derivative is not finite at p = %.10g",
			       v);
			return SS_ENONFINITE;
		}
	}
	d->T = T;
	for (size_t i = 0, ii = 0; i < N8; i++)
		if (i != ix)
			F[ii++] = d->P[i] - d->x[i];
	if (!J)
		return SS_SUCCESS;
	/* the field at the return, in the mode the integrator ended in (V2 =
	 * V0 bit for bit while sticking; the section's row is friction-free) */
	ss_nonsmooth_rhs(0.0, d->P, d->f, d->p);
	if (!(d->f[ix] != 0) || !ss_all_finite(d->f, N8)) {
		ss_msg(msg, len, "the flow is tangent to the section at the return, p = %.10g", v);
		return SS_ESOLVER;
	}
	double h = d->cc->fd_step * (1.0 + fabs(v)), Tp, Tm;
	if ((st = nso_map(d, v + h, d->Pp, &Tp, msg, len)) != SS_SUCCESS
	    || (st = nso_map(d, v - h, d->Pm, &Tm, msg, len)) != SS_SUCCESS) {
		set_param(d->cc, d->p, v, NULL, 0);
		return st;
	}
	if ((st = set_param(d->cc, d->p, v, msg, len)) != SS_SUCCESS)
		return st;
	ss_orbit_section_dp(N8, ix, d->M, d->f, J, q);   /* DP, then DP - I and dP/dp */
	for (size_t i = 0, ii = 0; i < N8; i++) {
		if (i == ix)
			continue;
		J[ii * q + ii] -= 1.0;
		J[ii * q + m] = (d->Pp[i] - d->Pm[i]) / (2 * h);
		ii++;
	}
	return SS_SUCCESS;
}

static int
nso_spectrum(cont_problem *pb, const double *u, const double *J, double *re, double *im,
	     char *msg, size_t len)
{
	(void)u;
	nso_data *d = pb->data;
	const size_t m = N8 - 1, q = N8;
	double A[(N8 - 1) * (N8 - 1)];
	for (size_t i = 0; i < m; i++)
		for (size_t j = 0; j < m; j++)
			A[i * m + j] = J[i * q + j] + (i == j ? 1.0 : 0.0);
	/* resolution as ss_nonsmooth_orbit_solve's: M's relative accuracy,
	 * ~100 rtol of its integrations */
	int st = ss_orbit_floquet(d->rm, A, d->T, 0.0, 100.0 * d->cfg->rtol, msg, len);
	if (st != SS_SUCCESS)
		return st;
	d->sw_conv = d->sw_try;   /* the eval at this converged u came just before */
	d->st_conv = d->st_try;
	memcpy(re, d->rm->mult_re, m * sizeof(double));
	memcpy(im, d->rm->mult_im, m * sizeof(double));
	return SS_SUCCESS;
}

static void
nso_state(cont_problem *pb, const double *u, double *x)
{
	nso_expand(pb->data, u, x);
}

static double
nso_period(cont_problem *pb)
{
	return ((nso_data *)pb->data)->T;
}

/* A branch that ended in a failure: whether the orbit's sequence of
 * modes changed between its last point and the last try (then the map
 * is not smooth there: a nonsmooth transition the corrector cannot pass),
 * appended to msg. */
static void
nso_failure_note(const nso_data *d, const ss_cont_branch *b, char *msg, size_t len)
{
	if (!b || b->end != SS_CONT_END_FAILURE || !msg || len == 0)
		return;
	size_t used = strlen(msg);
	if (used + 1 >= len)
		return;
	if (d->sw_try != d->sw_conv || d->st_try != d->st_conv)
		ss_msg(msg + used, len - used, "; the orbit's modes differ there: %ld switches "
		       "(%ld into stick) over its %ld crossings at the last point, %ld (%ld) at the "
		       "last try p = %.10g (a switch or stick phase gained or lost between them: a "
		       "nonsmooth transition, across which the return map is not smooth)",
		       d->sw_conv, d->st_conv, d->k, d->sw_try, d->st_try, d->p_try);
	else
		ss_msg(msg + used, len - used, "; the orbit's switches are the same at the last "
		       "point and the last try (%ld, %ld into stick, over %ld crossings)",
		       d->sw_conv, d->st_conv, d->k);
}

static double
section_g(double t, const double y[], void *data)
{
	(void)t;
	return y[*(const size_t *)data];
}

int
ss_nonsmooth_continue_orbits(ss_params *p, const ss_stepper_config *cfg,
			     const ss_orbit_spec *spec, const ss_cont_config *cc, const double x0[],
			     long k, ss_cont_branch **out, char *msg, size_t len)
{
	*out = NULL;
	ss_msg(msg, len, "%s", "");
	if (!p || !cfg || !spec || !cc || !x0 || k < 1 || spec->index >= N8
	    || (spec->direction != SS_EVENT_RISING && spec->direction != SS_EVENT_FALLING
		&& spec->direction != SS_EVENT_EITHER)) {
		ss_msg(msg, len, "continuation: bad arguments (k >= 1, index < 8, a direction)");
		return SS_EINVAL;
	}
	int st = ss_cont_config_check(cc, msg, len);
	if (st != SS_SUCCESS)
		return st;
	nso_data d = { .p = p, .cfg = cfg, .sp = spec, .cc = cc, .ix = spec->index };
	ss_system sys = ss_nonsmooth_system(p);
	ss_cont_branch *b = NULL;
	ss_orbit_result *first = NULL;
	char why[512];
	double u[N8];
	if ((st = set_param(cc, p, cc->p0, why, sizeof why)) != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: %s (p0)", why);
		return st;
	}
	d.s = ss_stepper_alloc(ss_stepper_nonsmooth, &sys, cfg, why, sizeof why);
	d.rm = ss_orbit_result_alloc(N8 - 1);
	b = ss_cont_branch_alloc(SS_CONT_PERIODIC, N8, N8 - 1);
	if (!d.s || !d.rm || !b) {
		st = d.s ? SS_ENOMEM : SS_EINVAL;
		ss_msg(msg, len, "continuation: %s", d.s ? "out of memory" : why);
		goto done;
	}
	ss_stepper_set_event(d.s, section_g, spec->direction, &d.ix);
	/* the first orbit by the limit's own Newton on the return map; the
	 * time of k returns bounded as the search bounds it */
	double x[N8];
	memcpy(x, x0, sizeof x);
	x[d.ix] = 0.0;
	double t_max = spec->t_search > 0 ? spec->t_search : 1e5;
	st = ss_nonsmooth_orbit_solve(p, cfg, spec, x, k, t_max, &first, why, sizeof why);
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the first orbit at p = %.10g (%ld crossings): %s",
		       cc->p0, k, why);
		goto done;
	}
	d.k = first->crossings;
	d.T = d.T_bound = first->period;
	b->crossings = d.k;
	for (size_t i = 0, ii = 0; i < N8; i++)
		if (i != d.ix)
			u[ii++] = first->x[i];
	u[N8 - 1] = cc->p0;
	cont_problem pb = { .m = N8 - 1, .n = N8, .discrete = 1, .chord = 1, .eval = nso_eval,
			    .spectrum = nso_spectrum, .state = nso_state, .period = nso_period,
			    .data = &d };
	st = ss_cont_run(&pb, cc, u, NULL, b, msg, len);
	nso_failure_note(&d, b, msg, len);
	b->stats = d.stats;
	b->stats.steps += first->stats.steps;
done:
	cc->set_param(p, cc->p0, cc->set_data);
	if (b && b->count > 0 && (st == SS_SUCCESS || b->end == SS_CONT_END_STOPPED))
		*out = b;
	else
		ss_cont_branch_free(b);
	ss_orbit_result_free(first);
	ss_orbit_result_free(d.rm);
	ss_stepper_free(d.s);
	return st;
}

int
ss_nonsmooth_continue_orbits_pd(ss_params *p, const ss_stepper_config *cfg,
				const ss_orbit_spec *spec, const ss_cont_config *cc,
				const ss_cont_branch *from, size_t which, ss_cont_branch **out,
				char *msg, size_t len)
{
	*out = NULL;
	ss_msg(msg, len, "%s", "");
	if (!p || !cfg || !spec || !cc || spec->index >= N8 || !from
	    || from->kind != SS_CONT_PERIODIC || from->n != N8 || which >= from->n_points
	    || from->points[which].type != SS_CONT_PERIOD_DOUBLING) {
		ss_msg(msg, len, "continuation: special point %zu of the branch is not a period "
		       "doubling of the limit's periodic orbits", which);
		return SS_EINVAL;
	}
	const ss_cont_point *pt = &from->points[which];
	/* the same settings, started at the period doubling */
	ss_cont_config c2 = *cc;
	c2.p0 = pt->p;
	int st = ss_cont_config_check(&c2, msg, len);
	if (st != SS_SUCCESS)
		return st;
	if (from->crossings > LONG_MAX / 2) {
		ss_msg(msg, len, "continuation: 2 k overflows (k = %ld)", from->crossings);
		return SS_EINVAL;
	}
	const size_t m = N8 - 1;
	nso_data d = { .p = p, .cfg = cfg, .sp = spec, .cc = &c2, .ix = spec->index,
		       .k = from->crossings, .T = pt->period, .T_bound = pt->period };
	ss_system sys = ss_nonsmooth_system(p);
	ss_cont_branch *b = NULL;
	char why[512];
	double u[N8], t0[N8], F[N8 - 1], J[(N8 - 1) * N8], A[(N8 - 1) * (N8 - 1)], vec[N8 - 1];
	d.s = ss_stepper_alloc(ss_stepper_nonsmooth, &sys, cfg, why, sizeof why);
	d.rm = ss_orbit_result_alloc(m);
	b = ss_cont_branch_alloc(SS_CONT_PERIODIC, N8, m);
	if (!d.s || !d.rm || !b) {
		st = d.s ? SS_ENOMEM : SS_EINVAL;
		ss_msg(msg, len, "continuation: %s", d.s ? "out of memory" : why);
		goto done;
	}
	ss_stepper_set_event(d.s, section_g, spec->direction, &d.ix);
	b->crossings = 2 * from->crossings;
	for (size_t i = 0, ii = 0; i < N8; i++)
		if (i != d.ix)
			u[ii++] = pt->x[i];
	u[m] = pt->p;
	cont_problem pb = { .m = m, .n = N8, .discrete = 1, .chord = 1, .eval = nso_eval,
			    .spectrum = nso_spectrum, .state = nso_state, .period = nso_period,
			    .data = &d };
	/* DP of the k-th map there: the 2k-th map's is DP^2, whose eigenvalue
	 * 1 (mu^2 for mu = -1) has the same eigenvector */
	double mu = 0;
	st = nso_eval(&pb, u, F, J, why, sizeof why);
	if (st == SS_SUCCESS) {
		for (size_t i = 0; i < m; i++)
			for (size_t j = 0; j < m; j++)
				A[i * m + j] = J[i * N8 + j] + (i == j ? 1.0 : 0.0);
		st = ss_cont_pd_vector(A, m, vec, &mu, why, sizeof why);
	}
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the period doubling at p = %.10g: %s", pt->p, why);
		goto done;
	}
	d.k = 2 * from->crossings;
	d.T_bound = 2 * pt->period;
	/* the doubled branch leaves the point along the eigenvector, p
	 * changing only to second order (the pitchfork of P^2 - I) */
	for (size_t i = 0; i < m; i++)
		t0[i] = vec[i];
	t0[m] = 0;
	st = ss_cont_run(&pb, &c2, u, t0, b, msg, len);
	nso_failure_note(&d, b, msg, len);
	b->stats = d.stats;
done:
	cc->set_param(p, cc->p0, cc->set_data);
	if (b && b->count > 0 && (st == SS_SUCCESS || b->end == SS_CONT_END_STOPPED))
		*out = b;
	else
		ss_cont_branch_free(b);
	ss_orbit_result_free(d.rm);
	ss_stepper_free(d.s);
	return st;
}

/* ---- equilibria ------------------------------------------------------- */

typedef struct {
	ss_params *p;
	const ss_cont_config *cc;
	int mode;
	double jx[N8 * N8], fp[N8], fm[N8];
} nse_data;

static int
nse_eval(cont_problem *pb, const double *u, double *F, double *J, char *msg, size_t len)
{
	nse_data *d = pb->data;
	const size_t q = N8 + 1;
	const double v = u[N8];
	int st = set_param(d->cc, d->p, v, msg, len);
	if (st != SS_SUCCESS)
		return st;
	if (ss_nonsmooth_mode_rhs(d->mode, d->p, u, F) != SS_SUCCESS || !ss_all_finite(F, N8)) {
		ss_msg(msg, len, "the %s field is not finite at p = %.10g",
		       ss_nonsmooth_mode_name(d->mode), v);
		return SS_ERHS;
	}
	if (!J)
		return SS_SUCCESS;
	ss_nonsmooth_mode_jac(d->mode, d->p, u, d->jx);
	double h = d->cc->fd_step * (1.0 + fabs(v));
	int a = set_param(d->cc, d->p, v + h, msg, len);
	if (a == SS_SUCCESS)
		a = ss_nonsmooth_mode_rhs(d->mode, d->p, u, d->fp);
	int c = set_param(d->cc, d->p, v - h, msg, len);
	if (c == SS_SUCCESS)
		c = ss_nonsmooth_mode_rhs(d->mode, d->p, u, d->fm);
	if (set_param(d->cc, d->p, v, msg, len) != SS_SUCCESS || a != SS_SUCCESS
	    || c != SS_SUCCESS || !ss_all_finite(d->fp, N8) || !ss_all_finite(d->fm, N8)
	    || !ss_all_finite(d->jx, N8 * N8)) {
		ss_msg(msg, len, "the %s field at p +- %.3g around p = %.10g failed",
		       ss_nonsmooth_mode_name(d->mode), h, v);
		return SS_ERHS;
	}
	for (size_t i = 0; i < N8; i++) {
		memcpy(J + i * q, d->jx + i * N8, N8 * sizeof(double));
		J[i * q + N8] = (d->fp[i] - d->fm[i]) / (2 * h);
	}
	return SS_SUCCESS;
}

static int
nse_spectrum(cont_problem *pb, const double *u, const double *J, double *re, double *im,
	     char *msg, size_t len)
{
	(void)J;
	nse_data *d = pb->data;
	int st = set_param(d->cc, d->p, u[N8], msg, len);
	if (st != SS_SUCCESS)
		return st;
	ss_ns_mode_ctx c = { d->p, d->mode };
	ss_system sys = { .rhs = ss_ns_mode_rhs, .jac = ss_ns_mode_jac, .dim = N8, .params = &c };
	return ss_jacobian_eigenvalues(&sys, 0.0, u, re, im, msg, len);
}

static int
nse_admissible(cont_problem *pb, const double *u, char *msg, size_t len)
{
	nse_data *d = pb->data;
	if (set_param(d->cc, d->p, u[N8], msg, len) != SS_SUCCESS)
		return 0;
	int now = ss_nonsmooth_mode_of(d->p, u);
	if (now == d->mode)
		return 1;
	double n = d->p->fg - d->p->e1 * u[SS_Y1] + d->p->e2 * u[SS_PHI];
	ss_msg(msg, len, "the equilibrium leaves its mode %s at p = %.10g (N = %.6g, u = V0 - V2 "
	       "= %.6g: the state is in %s there, where the root of the %s field is no "
	       "equilibrium of the limit)", ss_nonsmooth_mode_name(d->mode), u[N8], n,
	       d->p->v0 - u[SS_V2], ss_nonsmooth_mode_name(now), ss_nonsmooth_mode_name(d->mode));
	return 0;
}

static void
nse_state(cont_problem *pb, const double *u, double *x)
{
	(void)pb;
	memcpy(x, u, N8 * sizeof(double));
}

static double
nse_period(cont_problem *pb)
{
	(void)pb;
	return 0.0;
}

int
ss_nonsmooth_continue_equilibria(ss_params *p, const ss_cont_config *cc,
				 const ss_fp_config *fc, const double y0[], ss_cont_branch **out,
				 int *mode, char *msg, size_t len)
{
	*out = NULL;
	ss_msg(msg, len, "%s", "");
	if (!p || !cc || !y0) {
		ss_msg(msg, len, "continuation: bad arguments");
		return SS_EINVAL;
	}
	int st = ss_cont_config_check(cc, msg, len);
	if (st != SS_SUCCESS)
		return st;
	nse_data d = { .p = p, .cc = cc };
	char why[512];
	double u[N8 + 1], res, re[N8], im[N8];
	long it;
	ss_cont_branch *b = NULL;
	if ((st = set_param(cc, p, cc->p0, why, sizeof why)) != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: %s (p0)", why);
		return st;
	}
	memcpy(u, y0, N8 * sizeof(double));
	st = ss_nonsmooth_fixed_point(p, u, fc, &d.mode, &res, &it, re, im, why, sizeof why);
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the first equilibrium at p = %.10g: %s", cc->p0,
		       why);
		goto done;
	}
	if (mode)
		*mode = d.mode;
	u[N8] = cc->p0;
	b = ss_cont_branch_alloc(SS_CONT_EQUILIBRIA, N8, N8);
	if (!b) {
		st = SS_ENOMEM;
		ss_msg(msg, len, "continuation: out of memory");
		goto done;
	}
	cont_problem pb = { .m = N8, .n = N8, .discrete = 0, .chord = 0, .eval = nse_eval,
			    .spectrum = nse_spectrum, .state = nse_state, .period = nse_period,
			    .admissible = nse_admissible, .data = &d };
	st = ss_cont_run(&pb, cc, u, NULL, b, msg, len);
done:
	cc->set_param(p, cc->p0, cc->set_data);
	if (b && b->count > 0 && (st == SS_SUCCESS || b->end == SS_CONT_END_STOPPED))
		*out = b;
	else
		ss_cont_branch_free(b);
	return st;
}

/* ---- the job (ss_cont_job_run with job->nonsmooth) --------------------- */

int
ss_cont_job_run_nonsmooth(const ss_cont_job *j, ss_params *p, const double y0[],
			  ss_cont_branch **out, ss_orbit_result **found, char *msg, size_t len,
			  ss_cont_branch **doubled, size_t *pd_point, int *doubled_status,
			  char *msg2, size_t len2)
{
	const int orbit = j->kind == SS_CONT_PERIODIC, search = j->start == SS_CONT_START_SEARCH;
	ss_stepper_config mc;
	ss_cont_job_maps(j, &mc);
	ss_orbit_spec sp;
	ss_cont_job_spec(j, &sp);
	ss_orbit_result *r = NULL;
	double x0[N8];
	long k = j->crossings;
	int st = SS_SUCCESS;
	memcpy(x0, y0, sizeof x0);
	if (search) {
		/* z only classifies the exponents (the lyapunov job's default) */
		st = ss_nonsmooth_orbit_find(p, &j->search, &mc, &sp, 3.0, y0, &r, msg, len);
		if (st == SS_SUCCESS && r->kind != (orbit ? SS_ORBIT_PERIODIC : SS_ORBIT_FIXED_POINT)) {
			if (r->kind == SS_ORBIT_NONE)
				ss_msg(msg, len, "the attractor search found no stable fixed point or "
				       "periodic orbit of the limit by tau = %g", r->t_end);
			else
				ss_msg(msg, len, "the attractor is a %s, not %s",
				       ss_orbit_kind_name(r->kind),
				       orbit ? "a periodic orbit" : "an equilibrium");
			st = SS_ESOLVER;
		}
		if (st != SS_SUCCESS)
			goto done;
		memcpy(x0, r->x, sizeof x0);
		if (orbit)
			k = r->crossings;
	}
	st = orbit ? ss_nonsmooth_continue_orbits(p, &mc, &sp, &j->cont, x0, k, out, msg, len)
		   : ss_nonsmooth_continue_equilibria(p, &j->cont, NULL, x0, out, NULL, msg, len);
	if (st == SS_SUCCESS && orbit && doubled && *out) {   /* as ss_cont_job_run_pd */
		const ss_cont_branch *b = *out;
		size_t w = ss_cont_first_pd(b);
		if (w == b->n_points) {
			ss_msg(msg2, len2, "no period doubling on the branch: no doubled branch");
		} else {
			if (pd_point)
				*pd_point = w;
			int s2 = ss_nonsmooth_continue_orbits_pd(p, &mc, &sp, &j->cont, b, w, doubled,
								 msg2, len2);
			if (s2 != SS_SUCCESS && doubled_status)
				*doubled_status = s2;
		}
	}
done:
	if (found)
		*found = r;
	else
		ss_orbit_result_free(r);
	return st;
}
