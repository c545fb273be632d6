/* continue_orbit.c -- the branch of periodic orbits as fixed points of the
 * k-th return map to a section (ss_continue.h): u = the orbit's point on
 * the section without its own coordinate, and p; F = P^k(x) - x there;
 * DF = [DP - I, dP/dp] with DP = (I - f e^T / f_index) M restricted to
 * the section (M the monodromy matrix by the tangent system, as
 * orbit_newton.c's Newton step) and dP/dp by central differences of the
 * map; the multipliers are the eigenvalues of DP (ss_orbit_floquet on the
 * restricted matrix: the trivial multiplier is not among them).  The map
 * and M are orbit_map.c's; the first point is ss_orbit_solve's Newton. */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>

#include "cont_impl.h"
#include "orbit_impl.h"

typedef struct {
	ss_stepper *base, *ext;
	const ss_orbit_spec *sp;
	const ss_cont_config *cfg;
	long k;
	size_t n, ix;
	double T;         /* the period at the last map of eval's own u */
	double T_bound;   /* the maps' time bound: MAP_TIME_FACTOR times this */
	double *x, *P, *Pp, *Pm, *f, *z, *M, *times;
	ss_orbit_result *r;    /* n: the stats and what orbit_map.c's helpers need */
	ss_orbit_result *rm;   /* m: the multipliers */
} orb_data;

static int
set_p(orb_data *d, double p, char *msg, size_t len)
{
	void *params = ss_stepper_system(d->base)->params;
	if (d->cfg->set_param(params, p, d->cfg->set_data) != SS_SUCCESS) {
		ss_msg(msg, len, "the parameter cannot be set to %.10g", p);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

/* u (the section's other coordinates, then p) to the full state x */
static void
expand(const orb_data *d, const double *u, double *x)
{
	for (size_t i = 0, ii = 0; i < d->n; i++)
		x[i] = i == d->ix ? 0.0 : u[ii++];
}

static int
map_at(orb_data *d, double p, double *P, double *T, double *times, char *msg, size_t len)
{
	int st = set_p(d, p, msg, len);
	if (st == SS_SUCCESS)
		st = ss_orbit_return_map(d->base, d->sp, d->x, d->k, d->T_bound, T, P, times, d->r,
					 msg, len);
	if (st == SS_SUCCESS && !ss_all_finite(P, d->n)) {
		ss_msg(msg, len, "the return map is not finite at p = %.10g", p);
		st = SS_ENONFINITE;
	}
	return st;
}

static int
orb_eval(cont_problem *pb, const double *u, double *F, double *J, char *msg, size_t len)
{
	orb_data *d = pb->data;
	size_t n = d->n, m = n - 1, q = n, ix = d->ix;
	double p = u[m];
	expand(d, u, d->x);
	double T;
	int st = map_at(d, p, d->P, &T, d->times, msg, len);
	if (st != SS_SUCCESS)
		return st;
	d->T = T;
	for (size_t i = 0, ii = 0; i < n; i++)
		if (i != ix) {
			F[ii] = d->P[i] - d->x[i];
			ii++;
		}
	if (!J)
		return SS_SUCCESS;
	double trint;
	if ((st = ss_orbit_monodromy(d->ext, d->x, T, d->z, d->M, &trint, d->r, msg, len)) != SS_SUCCESS)
		return st;
	const ss_system *sys = ss_stepper_system(d->base);
	if (sys->rhs(T, d->P, d->f, sys->params) != SS_SUCCESS || !ss_all_finite(d->f, n)) {
		ss_msg(msg, len, "the right-hand side failed at the return, p = %.10g", p);
		return SS_ERHS;
	}
	if (d->f[ix] == 0) {
		ss_msg(msg, len, "the flow is tangent to the section at the return, p = %.10g", p);
		return SS_ESOLVER;
	}
	double h = d->cfg->fd_step * (1.0 + fabs(p)), Tp, Tm;
	if ((st = map_at(d, p + h, d->Pp, &Tp, NULL, msg, len)) != SS_SUCCESS
	    || (st = map_at(d, p - h, d->Pm, &Tm, NULL, msg, len)) != SS_SUCCESS) {
		set_p(d, p, NULL, 0);
		return st;
	}
	if ((st = set_p(d, p, msg, len)) != SS_SUCCESS)
		return st;
	ss_orbit_section_dp(n, ix, d->M, d->f, J, q);   /* DP, then DP - I and dP/dp */
	for (size_t i = 0, ii = 0; i < n; i++) {
		if (i == ix)
			continue;
		J[ii * q + ii] -= 1.0;
		J[ii * q + m] = (d->Pp[i] - d->Pm[i]) / (2 * h);
		ii++;
	}
	return SS_SUCCESS;
}

static int
orb_spectrum(cont_problem *pb, const double *u, const double *J, double *re, double *im,
	     char *msg, size_t len)
{
	(void)u;
	orb_data *d = pb->data;
	size_t m = d->n - 1, q = d->n;
	double *A = malloc(m * m * sizeof(double));
	if (!A)
		return SS_ENOMEM;
	for (size_t i = 0; i < m; i++)
		for (size_t j = 0; j < m; j++)
			A[i * m + j] = J[i * q + j] + (i == j ? 1.0 : 0.0);
	/* the multipliers by modulus; the exponents and the trace term are
	 * not used here (trint 0) */
	int st = ss_orbit_floquet(d->rm, A, d->T, 0.0, d->sp->resolution, msg, len);
	free(A);
	if (st != SS_SUCCESS)
		return st;
	memcpy(re, d->rm->mult_re, m * sizeof(double));
	memcpy(im, d->rm->mult_im, m * sizeof(double));
	return SS_SUCCESS;
}

static void
orb_state(cont_problem *pb, const double *u, double *x)
{
	expand(pb->data, u, x);
}

static double
orb_period(cont_problem *pb)
{
	return ((orb_data *)pb->data)->T;
}

/* The work arrays for n and d->k; 0 or SS_ENOMEM. */
static int
orb_alloc(orb_data *d)
{
	size_t n = d->n;
	d->x = malloc(n * sizeof(double));
	d->P = malloc(n * sizeof(double));
	d->Pp = malloc(n * sizeof(double));
	d->Pm = malloc(n * sizeof(double));
	d->f = malloc(n * sizeof(double));
	d->z = malloc((n * (n + 1) + 1) * sizeof(double));
	d->M = malloc(n * n * sizeof(double));
	d->times = malloc((size_t)d->k * sizeof(double));
	d->r = ss_orbit_result_alloc(n);
	d->rm = ss_orbit_result_alloc(n - 1);
	return d->x && d->P && d->Pp && d->Pm && d->f && d->z && d->M && d->times && d->r && d->rm
	       ? SS_SUCCESS : SS_ENOMEM;
}

static void
orb_release(orb_data *d)
{
	ss_orbit_result_free(d->r);
	ss_orbit_result_free(d->rm);
	free(d->x);
	free(d->P);
	free(d->Pp);
	free(d->Pm);
	free(d->f);
	free(d->z);
	free(d->M);
	free(d->times);
}

int
ss_continue_orbits(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
		   const ss_orbit_spec *spec, const ss_cont_config *cfg, const double x0[], long k,
		   ss_cont_branch **out, char *msg, size_t len)
{
	*out = NULL;
	ss_msg(msg, len, "%s", "");   /* empty unless something is to be said */
	int st = ss_cont_config_check(cfg, msg, len);
	if (st != SS_SUCCESS)
		return st;
	const ss_system *sys = ss_stepper_system(base);
	size_t n = sys->dim;
	if (n < 2) {
		ss_msg(msg, len, "continuation: a periodic orbit needs a system of dimension >= 2");
		return SS_EINVAL;
	}
	if (ss_orbit_shoot_count(cfg->segments, k) > 1)   /* multiple shooting: continue_shoot.c */
		return ss_continue_orbits_shoot(base, ext, tg, spec, cfg, x0, k, out, msg, len);
	orb_data d = { .base = base, .ext = ext, .sp = spec, .cfg = cfg, .n = n, .ix = spec->index };
	ss_cont_branch *b = NULL;
	ss_orbit_result *first = NULL;
	double *u = NULL;
	char why[384];
	if ((st = set_p(&d, cfg->p0, why, sizeof why)) != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: %s (p0)", why);
		return st;
	}
	/* the first orbit by the orbit analysis' own Newton */
	st = ss_orbit_solve(base, ext, tg, spec, x0, k, &first, why, sizeof why);
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the first orbit at p = %.10g (%ld crossings): %s",
		       cfg->p0, k, why);
		goto done;
	}
	d.k = first->crossings;
	d.T = first->period;
	d.T_bound = first->period;
	int ast = orb_alloc(&d);
	u = malloc(n * sizeof(double));
	b = ss_cont_branch_alloc(SS_CONT_PERIODIC, n, n - 1);
	if (ast != SS_SUCCESS || !u || !b) {
		st = SS_ENOMEM;
		ss_msg(msg, len, "continuation: out of memory");
		goto done;
	}
	b->crossings = d.k;
	for (size_t i = 0, ii = 0; i < n; i++)
		if (i != d.ix)
			u[ii++] = first->x[i];
	u[n - 1] = cfg->p0;
	size_t ixv = spec->index;
	if ((st = ss_stepper_set_event(base, ss_event_component, spec->direction, &ixv)) != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the section event: %s", ss_stepper_error(base));
		goto done;
	}
	cont_problem pb = { .m = n - 1, .n = n, .discrete = 1, .chord = 1, .eval = orb_eval,
			    .spectrum = orb_spectrum, .state = orb_state, .period = orb_period,
			    .data = &d };
	st = ss_cont_run(&pb, cfg, u, NULL, b, msg, len);
	ss_stepper_set_event(base, NULL, 0, NULL);
	b->stats = d.r->stats;
	/* add the first solve's work */
	b->stats.steps += first->stats.steps;
	b->stats.rhs_evals += first->stats.rhs_evals;
	b->stats.jac_evals += first->stats.jac_evals;
done:
	cfg->set_param(sys->params, cfg->p0, cfg->set_data);
	if (b && b->count > 0 && (st == SS_SUCCESS || b->end == SS_CONT_END_STOPPED))
		*out = b;
	else
		ss_cont_branch_free(b);
	ss_orbit_result_free(first);
	orb_release(&d);
	free(u);
	return st;
}

/* The real eigenvector of A (m x m, row-major) for its real eigenvalue
 * nearest -1, unit Euclidean norm, into v; *mu that eigenvalue. */
static int
pd_vector(const double *A, size_t m, double *v, double *mu, char *msg, size_t len)
{
	gsl_matrix *a = gsl_matrix_alloc(m, m);
	gsl_vector_complex *ev = gsl_vector_complex_alloc(m);
	gsl_matrix_complex *V = gsl_matrix_complex_alloc(m, m);
	gsl_eigen_nonsymmv_workspace *ws = gsl_eigen_nonsymmv_alloc(m);
	int st = SS_ENOMEM;
	if (!a || !ev || !V || !ws) {
		ss_msg(msg, len, "out of memory");
		goto out;
	}
	for (size_t i = 0; i < m; i++)
		for (size_t j = 0; j < m; j++)
			gsl_matrix_set(a, i, j, A[i * m + j]);
	st = SS_ESOLVER;
	if (gsl_eigen_nonsymmv(a, ev, V, ws) != 0) {
		ss_msg(msg, len, "the eigenvectors of DP at the period doubling did not converge");
		goto out;
	}
	size_t best = m;
	double bd = INFINITY;
	for (size_t i = 0; i < m; i++) {
		gsl_complex z = gsl_vector_complex_get(ev, i);
		double d = hypot(GSL_REAL(z) + 1.0, GSL_IMAG(z));
		if (GSL_IMAG(z) == 0 && d < bd) {
			bd = d;
			best = i;
		}
	}
	if (best == m) {
		ss_msg(msg, len, "DP has no real multiplier at the period doubling");
		goto out;
	}
	*mu = GSL_REAL(gsl_vector_complex_get(ev, best));
	double nn = 0;
	for (size_t i = 0; i < m; i++) {
		v[i] = GSL_REAL(gsl_matrix_complex_get(V, i, best));
		nn += v[i] * v[i];
	}
	nn = sqrt(nn);
	if (!(nn > 0)) {
		ss_msg(msg, len, "the critical eigenvector is zero");
		goto out;
	}
	for (size_t i = 0; i < m; i++)
		v[i] /= nn;
	st = SS_SUCCESS;
out:
	gsl_matrix_free(a);
	gsl_vector_complex_free(ev);
	gsl_matrix_complex_free(V);
	gsl_eigen_nonsymmv_free(ws);
	return st;
}

int
ss_continue_orbits_pd(ss_stepper *base, ss_stepper *ext, const ss_orbit_spec *spec,
		      const ss_cont_config *cfg, const ss_cont_branch *from, size_t which,
		      ss_cont_branch **out, char *msg, size_t len)
{
	*out = NULL;
	ss_msg(msg, len, "%s", "");
	if (!from || from->kind != SS_CONT_PERIODIC || which >= from->n_points
	    || from->points[which].type != SS_CONT_PERIOD_DOUBLING) {
		ss_msg(msg, len, "continuation: special point %zu of the branch is not a period "
		       "doubling of periodic orbits", which);
		return SS_EINVAL;
	}
	const ss_cont_point *pt = &from->points[which];
	const ss_system *sys = ss_stepper_system(base);
	size_t n = sys->dim, m = n - 1;
	if (n != from->n || spec->index >= n) {
		ss_msg(msg, len, "continuation: the system's dimension %zu is not the branch's %zu",
		       n, from->n);
		return SS_EINVAL;
	}
	/* the same settings, started at the period doubling */
	ss_cont_config c2 = *cfg;
	c2.p0 = pt->p;
	int st = ss_cont_config_check(&c2, msg, len);
	if (st != SS_SUCCESS)
		return st;
	if (from->crossings > LONG_MAX / 2) {
		ss_msg(msg, len, "continuation: 2 k overflows (k = %ld)", from->crossings);
		return SS_EINVAL;
	}
	orb_data d = { .base = base, .ext = ext, .sp = spec, .cfg = &c2, .n = n,
		       .ix = spec->index, .k = 2 * from->crossings, .T = 2 * pt->period,
		       .T_bound = 2 * pt->period };
	ss_cont_branch *b = NULL;
	double *u = malloc(n * sizeof(double)), *t0 = malloc(n * sizeof(double));
	double *J = malloc(m * n * sizeof(double)), *A = calloc(m * m, sizeof(double));
	double *F = malloc(m * sizeof(double)), *vec = malloc(m * sizeof(double));
	char why[384];
	int ast = orb_alloc(&d);
	b = ss_cont_branch_alloc(SS_CONT_PERIODIC, n, m);
	if (ast != SS_SUCCESS || !u || !t0 || !J || !A || !F || !vec || !b) {
		st = SS_ENOMEM;
		ss_msg(msg, len, "continuation: out of memory");
		goto done;
	}
	b->crossings = d.k;
	for (size_t i = 0, ii = 0; i < n; i++)
		if (i != d.ix)
			u[ii++] = pt->x[i];
	u[m] = pt->p;
	size_t ixv = spec->index;
	if ((st = ss_stepper_set_event(base, ss_event_component, spec->direction, &ixv)) != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the section event: %s", ss_stepper_error(base));
		goto done;
	}
	cont_problem pb = { .m = m, .n = n, .discrete = 1, .chord = 1, .eval = orb_eval,
			    .spectrum = orb_spectrum, .state = orb_state, .period = orb_period,
			    .data = &d };
	/* DP of the k-th map there: the 2k-th map's is DP^2, whose eigenvalue
	 * 1 (mu^2 for mu = -1) has the same eigenvector */
	d.k = from->crossings;
	d.T_bound = pt->period;
	st = orb_eval(&pb, u, F, J, why, sizeof why);
	d.k = 2 * from->crossings;
	d.T_bound = 2 * pt->period;
	double mu = 0;
	if (st == SS_SUCCESS) {
		for (size_t i = 0; i < m; i++)
			for (size_t j = 0; j < m; j++)
				A[i * m + j] = J[i * n + j] + (i == j ? 1.0 : 0.0);
		st = pd_vector(A, m, vec, &mu, why, sizeof why);
	}
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the period doubling at p = %.10g: %s", pt->p, why);
		ss_stepper_set_event(base, NULL, 0, NULL);
		goto done;
	}
	/* the doubled branch leaves the point along the eigenvector, p
	 * changing only to second order (the pitchfork of P^2 - I) */
	for (size_t i = 0; i < m; i++)
		t0[i] = vec[i];
	t0[m] = 0;
	st = ss_cont_run(&pb, &c2, u, t0, b, msg, len);
	ss_stepper_set_event(base, NULL, 0, NULL);
	b->stats = d.r->stats;
done:
	cfg->set_param(sys->params, cfg->p0, cfg->set_data);
	if (b && b->count > 0 && (st == SS_SUCCESS || b->end == SS_CONT_END_STOPPED))
		*out = b;
	else
		ss_cont_branch_free(b);
	orb_release(&d);
	free(u);
	free(t0);
	free(J);
	free(A);
	free(F);
	free(vec);
	return st;
}

/* pd_vector for the limit's branch switching (cont_impl.h; continue_nonsmooth.c) */
int
ss_cont_pd_vector(const double *A, size_t m, double *v, double *mu, char *msg, size_t len)
{
	return pd_vector(A, m, v, mu, msg, len);
}
