/* continue_eq.c -- the branch of equilibria f(x; p) = 0 (ss_continue.h):
 * F = f, DF = [f_x f_p] with the system's analytic Jacobian for f_x and
 * central differences in p for f_p, the eigenvalues of f_x by
 * ss_jacobian_eigenvalues, the first point by ss_fixed_point_solve. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"
#include "stickslip/ss_fixedpoint.h"

typedef struct {
	const ss_system *sys;
	const ss_cont_config *cfg;
	double *jx, *fp, *fm;   /* [n n], [n], [n] */
} eq_data;

static int
set_p(eq_data *d, double p, char *msg, size_t len)
{
	if (d->cfg->set_param(d->sys->params, p, d->cfg->set_data) != SS_SUCCESS) {
		ss_msg(msg, len, "the parameter cannot be set to %.10g", p);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

static int
eq_eval(cont_problem *pb, const double *u, double *F, double *J, char *msg, size_t len)
{
	eq_data *d = pb->data;
	const ss_system *s = d->sys;
	size_t n = s->dim, q = n + 1;
	double p = u[n];
	int st = set_p(d, p, msg, len);
	if (st != SS_SUCCESS)
		return st;
	if (s->rhs(0.0, u, F, s->params) != SS_SUCCESS || !ss_all_finite(F, n)) {
		ss_msg(msg, len, "the right-hand side failed or is not finite at p = %.10g", p);
		return SS_ERHS;
	}
	if (!J)
		return SS_SUCCESS;
	if (s->jac(0.0, u, d->jx, NULL, s->params) != SS_SUCCESS || !ss_all_finite(d->jx, n * n)) {
		ss_msg(msg, len, "the Jacobian failed or is not finite at p = %.10g", p);
		return SS_ERHS;
	}
	double h = d->cfg->fd_step * (1.0 + fabs(p));
	int a = set_p(d, p + h, msg, len), bst;
	if (a == SS_SUCCESS)
		a = s->rhs(0.0, u, d->fp, s->params);
	bst = set_p(d, p - h, msg, len);
	if (bst == SS_SUCCESS)
		bst = s->rhs(0.0, u, d->fm, s->params);
	if (set_p(d, p, msg, len) != SS_SUCCESS || a != SS_SUCCESS || bst != SS_SUCCESS
	    || !ss_all_finite(d->fp, n) || !ss_all_finite(d->fm, n)) {
		ss_msg(msg, len, "f at p +- %.3g around p = %.10g failed", h, p);
		return SS_ERHS;
	}
	for (size_t i = 0; i < n; i++) {
		memcpy(J + i * q, d->jx + i * n, n * sizeof(double));
		J[i * q + n] = (d->fp[i] - d->fm[i]) / (2 * h);
	}
	return SS_SUCCESS;
}

static int
eq_spectrum(cont_problem *pb, const double *u, const double *J, double *re, double *im,
	    char *msg, size_t len)
{
	(void)J;   /* ss_jacobian_eigenvalues takes the system's own */
	eq_data *d = pb->data;
	int st = set_p(d, u[d->sys->dim], msg, len);
	if (st == SS_SUCCESS)
		st = ss_jacobian_eigenvalues(d->sys, 0.0, u, re, im, msg, len);
	return st;
}

static void
eq_state(cont_problem *pb, const double *u, double *x)
{
	memcpy(x, u, pb->n * sizeof(double));
}

static double
eq_period(cont_problem *pb)
{
	(void)pb;
	return 0.0;
}

int
ss_continue_equilibria(const ss_system *sys, const ss_cont_config *cfg, const ss_fp_config *fc,
		       const double y0[], ss_cont_branch **out, char *msg, size_t len)
{
	*out = NULL;
	ss_msg(msg, len, "%s", "");   /* empty unless something is to be said */
	if (!sys || !sys->rhs || !sys->jac || sys->dim == 0) {
		ss_msg(msg, len, "continuation: the system needs a right-hand side and a Jacobian");
		return SS_EINVAL;
	}
	int st = ss_cont_config_check(cfg, msg, len);
	if (st != SS_SUCCESS)
		return st;
	size_t n = sys->dim;
	eq_data d = { .sys = sys, .cfg = cfg };
	d.jx = malloc(n * n * sizeof(double));
	d.fp = malloc(n * sizeof(double));
	d.fm = malloc(n * sizeof(double));
	double *u = malloc((n + 1) * sizeof(double));
	ss_cont_branch *b = ss_cont_branch_alloc(SS_CONT_EQUILIBRIA, n, n);
	if (!d.jx || !d.fp || !d.fm || !u || !b) {
		st = SS_ENOMEM;
		ss_msg(msg, len, "continuation: out of memory");
		goto done;
	}
	memcpy(u, y0, n * sizeof(double));
	u[n] = cfg->p0;
	char why[256];
	if ((st = set_p(&d, cfg->p0, why, sizeof why)) != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: %s (p0)", why);
		goto done;
	}
	long it;
	st = ss_fixed_point_solve(sys, 0.0, u, fc, NULL, &it, why, sizeof why);
	if (st != SS_SUCCESS) {
		ss_msg(msg, len, "continuation: the first equilibrium at p = %.10g: %s", cfg->p0,
		       why);
		goto done;
	}
	cont_problem pb = { .m = n, .n = n, .discrete = 0, .chord = 0, .eval = eq_eval,
			    .spectrum = eq_spectrum, .state = eq_state, .period = eq_period,
			    .data = &d };
	st = ss_cont_run(&pb, cfg, u, NULL, b, msg, len);
done:
	cfg->set_param(sys->params, cfg->p0, cfg->set_data);
	if (b && b->count > 0 && (st == SS_SUCCESS || b->end == SS_CONT_END_STOPPED))
		*out = b;
	else
		ss_cont_branch_free(b);
	free(u);
	free(d.jx);
	free(d.fp);
	free(d.fm);
	return st;
}
