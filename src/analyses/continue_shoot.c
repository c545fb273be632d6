/* continue_shoot.c -- the branch of periodic orbits by multiple shooting
 * (ss_cont_config.segments > 1; ss_continue.h): u = (y_1, .., y_S, p),
 * y_i segment i's starting point on the section without the section's
 * coordinate; F_i = P^(k_i)(x_i) - x_(i+1) (cyclically) on those
 * coordinates; DF block-cyclic: DP_i on the diagonal (the segment's own
 * monodromy restricted to the section, as continue_orbit.c's DP), -I at
 * (i, i+1), the column dP^(k_i)/dp of each segment by central
 * differences.  The multipliers: the eigenvalues of DP_S ... DP_1
 * (ss_orbit_floquet of the product).  Accuracy: an eigenvalue of the
 * product is computed with an absolute error of about eps ||DP_S ..
 * DP_1|| times its condition number (the product formed from blocks of
 * norms ||DP_i|| adds at most eps prod ||DP_i|| more), the same as single
 * shooting's from M: a multiplier near the unit circle is accurate to
 * ~eps |mu_max| kappa, so with an expanding multiplier of 1e14 only ~2
 * digits of a multiplier near 1 are left, whatever the segments; tiny
 * multipliers (below resolution |mu_max|) are noise.  The periodic QR of
 * ortho.c/orbit_floquet.c gives every |mu_i| to full relative accuracy
 * (ss_orbit_solve uses it for the exponents) but not the multipliers'
 * signs and phases, which classify the special points; a periodic Schur
 * decomposition (Bojanczyk, Golub & Van Dooren 1992) would give both and
 * is not in GSL.  The first orbit is ss_orbit_solve's multiple shooting
 * (spec->segments = S). */
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"
#include "orbit_impl.h"

typedef struct {
	ss_stepper *base, *ext;
	const ss_orbit_spec *sp;
	const ss_cont_config *cfg;
	long k, S;
	size_t n, m, ix;
	double T, T_bound;
	double *x, *P, *Pp, *Pm, *f, *z, *M, *D, *prod, *tmp;
	ss_orbit_result *r, *rm;
} shoot_data;

static int
set_p(shoot_data *d, double p, char *msg, size_t len)
{
	void *params = ss_stepper_system(d->base)->params;
	if (d->cfg->set_param(params, p, d->cfg->set_data) != SS_SUCCESS) {
		ss_msg(msg, len, "the parameter cannot be set to %.10g", p);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

/* segment i's point y_i (u[i m ..]) to the full state x (S n) */
static void
expand_all(const shoot_data *d, const double *u, double *x)
{
	for (long s = 0; s < d->S; s++)
		for (size_t i = 0, ii = 0; i < d->n; i++)
			x[(size_t)s * d->n + i] = i == d->ix ? 0.0 : u[(size_t)s * d->m + ii++];
}

static int
seg_map(shoot_data *d, long s, double *P, double *T, char *msg, size_t len)
{
	long ks = ss_orbit_shoot_len(d->k, d->S, s);
	int st = ss_orbit_return_map(d->base, d->sp, d->x + (size_t)s * d->n, ks, d->T_bound, T, P,
				     NULL, d->r, msg, len);
	if (st == SS_SUCCESS && !ss_all_finite(P, d->n)) {
		ss_msg(msg, len, "the return map of segment %ld is not finite", s + 1);
		st = SS_ENONFINITE;
	}
	return st;
}

static int
sh_eval(cont_problem *pb, const double *u, double *F, double *J, char *msg, size_t len)
{
	shoot_data *d = pb->data;
	size_t n = d->n, m = d->m, q = pb->m + 1, ix = d->ix, N = pb->m;
	double p = u[N];
	expand_all(d, u, d->x);
	int st = set_p(d, p, msg, len);
	if (st != SS_SUCCESS)
		return st;
	const ss_system *sys = ss_stepper_system(d->base);
	if (J)
		memset(J, 0, N * q * sizeof(double));
	d->T = 0;
	for (long s = 0; s < d->S; s++) {
		double T;
		double *P = d->P + (size_t)s * n;
		if ((st = seg_map(d, s, P, &T, msg, len)) != SS_SUCCESS)
			return st;
		d->T += T;
		const double *xn = d->x + (size_t)((s + 1) % d->S) * n;
		size_t r0 = (size_t)s * m, c1 = (size_t)((s + 1) % d->S) * m;
		for (size_t i = 0, ii = 0; i < n; i++)
			if (i != ix) {
				F[r0 + ii] = P[i] - xn[i];
				ii++;
			}
		if (!J)
			continue;
		double trint;
		st = ss_orbit_monodromy(d->ext, d->x + (size_t)s * n, T, d->z, d->M, &trint, d->r, msg,
					len);
		if (st != SS_SUCCESS)
			return st;
		if (sys->rhs(T, P, d->f, sys->params) != SS_SUCCESS || !ss_all_finite(d->f, n)) {
			ss_msg(msg, len, "the right-hand side failed at segment %ld's end, p = %.10g",
			       s + 1, p);
			return SS_ERHS;
		}
		if (d->f[ix] == 0) {
			ss_msg(msg, len, "the flow is tangent to the section at segment %ld's end, "
			       "p = %.10g", s + 1, p);
			return SS_ESOLVER;
		}
		ss_orbit_section_dp(n, ix, d->M, d->f, J + r0 * q + r0, q);
		for (size_t ii = 0; ii < m; ii++)
			J[(r0 + ii) * q + c1 + ii] -= 1.0;
	}
	if (!J)
		return SS_SUCCESS;
	double h = d->cfg->fd_step * (1.0 + fabs(p));
	for (long s = 0; s < d->S; s++) {
		double Tp, Tm;
		if ((st = set_p(d, p + h, msg, len)) != SS_SUCCESS
		    || (st = seg_map(d, s, d->Pp, &Tp, msg, len)) != SS_SUCCESS
		    || (st = set_p(d, p - h, msg, len)) != SS_SUCCESS
		    || (st = seg_map(d, s, d->Pm, &Tm, msg, len)) != SS_SUCCESS) {
			set_p(d, p, NULL, 0);
			return st;
		}
		size_t r0 = (size_t)s * m;
		for (size_t i = 0, ii = 0; i < n; i++)
			if (i != ix) {
				J[(r0 + ii) * q + N] = (d->Pp[i] - d->Pm[i]) / (2 * h);
				ii++;
			}
	}
	return set_p(d, p, msg, len);
}

static int
sh_spectrum(cont_problem *pb, const double *u, const double *J, double *re, double *im,
	    char *msg, size_t len)
{
	(void)u;
	shoot_data *d = pb->data;
	size_t m = d->m, q = pb->m + 1;
	/* prod <- DP_s prod, s = 1 .. S */
	memset(d->prod, 0, m * m * sizeof(double));
	for (size_t i = 0; i < m; i++)
		d->prod[i * m + i] = 1.0;
	for (long s = 0; s < d->S; s++) {
		size_t r0 = (size_t)s * m;
		for (size_t i = 0; i < m; i++)
			for (size_t c = 0; c < m; c++) {
				double a = 0;
				for (size_t j = 0; j < m; j++)
					a += J[(r0 + i) * q + r0 + j] * d->prod[j * m + c];
				d->tmp[i * m + c] = a;
			}
		memcpy(d->prod, d->tmp, m * m * sizeof(double));
	}
	int st = ss_orbit_floquet(d->rm, d->prod, d->T, 0.0, d->sp->resolution, msg, len);
	if (st != SS_SUCCESS)
		return st;
	memcpy(re, d->rm->mult_re, m * sizeof(double));
	memcpy(im, d->rm->mult_im, m * sizeof(double));
	return SS_SUCCESS;
}

static void
sh_state(cont_problem *pb, const double *u, double *x)
{
	shoot_data *d = pb->data;
	for (size_t i = 0, ii = 0; i < d->n; i++)
		x[i] = i == d->ix ? 0.0 : u[ii++];
}

static double
sh_period(cont_problem *pb)
{
	return ((shoot_data *)pb->data)->T;
}

static int
sh_alloc(shoot_data *d)
{
	size_t n = d->n, m = d->m, S = (size_t)d->S;
	d->x = malloc(S * n * sizeof(double));
	d->P = malloc(S * n * sizeof(double));
	d->Pp = malloc(n * sizeof(double));
	d->Pm = malloc(n * sizeof(double));
	d->f = malloc(n * sizeof(double));
	d->z = malloc((n * (n + 1) + 1) * sizeof(double));
	d->M = malloc(n * n * sizeof(double));
	d->D = malloc(m * m * sizeof(double));
	d->prod = malloc(m * m * sizeof(double));
	d->tmp = malloc(m * m * sizeof(double));
	d->r = ss_orbit_result_alloc(n);
	d->rm = ss_orbit_result_alloc(m);
	return d->x && d->P && d->Pp && d->Pm && d->f && d->z && d->M && d->D && d->prod && d->tmp
	       && d->r && d->rm ? SS_SUCCESS : SS_ENOMEM;
}

static void
sh_release(shoot_data *d)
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
	free(d->D);
	free(d->prod);
	free(d->tmp);
}

int
ss_continue_orbits_shoot(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
			 const ss_orbit_spec *spec, const ss_cont_config *cfg, const double x0[],
			 long k, ss_cont_branch **out, char *msg, size_t len)
{
	*out = NULL;
	const ss_system *sys = ss_stepper_system(base);
	size_t n = sys->dim, m = n - 1;
	shoot_data d = { .base = base, .ext = ext, .sp = spec, .cfg = cfg, .n = n, .m = m,
			 .ix = spec->index };
	ss_cont_branch *b = NULL;
	ss_orbit_result *first = NULL;
	double *u = NULL, *xs = NULL;
	char why[384];
	int st;
	if ((st = set_p(&d, cfg->p0, why, sizeof why)) != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: %s (p0)", why);
		return st;
	}
	/* the first orbit by the orbit analysis' multiple shooting */
	ss_orbit_spec sp1 = *spec;
	sp1.segments = cfg->segments;
	long S = 1;
	st = ss_orbit_solve_xs(base, ext, tg, &sp1, x0, k, 0, &first, &xs, &S, why, sizeof why);
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the first orbit at p = %.10g (%ld crossings, %d "
		       "segments): %s", cfg->p0, k, cfg->segments, why);
		goto done;
	}
	if (!xs) {
		/* the orbit closed after one crossing: single shooting */
		ss_cont_config c1 = *cfg;
		c1.segments = 1;
		double x1[n];
		memcpy(x1, first->x, n * sizeof(double));
		ss_orbit_result_free(first);
		cfg->set_param(sys->params, cfg->p0, cfg->set_data);
		return ss_continue_orbits(base, ext, tg, spec, &c1, x1, 1, out, msg, len);
	}
	d.k = first->crossings;
	d.S = S;
	d.T = first->period;
	d.T_bound = first->period;
	size_t N = (size_t)S * m;
	int ast = sh_alloc(&d);
	u = malloc((N + 1) * sizeof(double));
	b = ss_cont_branch_alloc(SS_CONT_PERIODIC, n, m);
	if (ast != SS_SUCCESS || !u || !b) {
		st = SS_ENOMEM;
		ss_msg(msg, len, "continuation: out of memory");
		goto done;
	}
	b->crossings = d.k;
	b->segments = S;
	for (long s = 0; s < S; s++)
		for (size_t i = 0, ii = 0; i < n; i++)
			if (i != d.ix)
				u[(size_t)s * m + ii++] = xs[(size_t)s * n + i];
	u[N] = cfg->p0;
	size_t ixv = spec->index;
	if ((st = ss_stepper_set_event(base, ss_event_component, spec->direction, &ixv)) != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the section event: %s", ss_stepper_error(base));
		goto done;
	}
	cont_problem pb = { .m = N, .n = n, .n_ev = m, .discrete = 1, .chord = 1, .eval = sh_eval,
			    .spectrum = sh_spectrum, .state = sh_state, .period = sh_period,
			    .data = &d };
	st = ss_cont_run(&pb, cfg, u, NULL, b, msg, len);
	ss_stepper_set_event(base, NULL, 0, NULL);
	b->stats = d.r->stats;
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
	sh_release(&d);
	free(u);
	free(xs);
	return st;
}
