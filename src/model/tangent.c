/* tangent.c -- the variational (tangent) equations as one extended system
 * (ss_lyapunov.h):
 *   z = (y, v_1 .. v_k, q),  y' = f(t, y),  v_c' = J(t, y) v_c,  q' = tr J.
 *
 * The generic product is dense, J from the base system's jac (row-major):
 * n^2 k multiply-adds per evaluation.  ss_model_tangent is the sliding
 * model's fused version, see the comment above it.
 *
 * The extended Jacobian, for implicit steppers, is block lower-triangular:
 *   d(y')/dy = J,  d(v_c')/dy = d(J v_c)/dy,  d(v_c')/dv_c = J,
 *   d(q')/dy = grad tr J,  everything else 0.
 * We give its block diagonal (J in each of the k + 1 blocks, 0 for q):
 * the left-out blocks need second derivatives of f.  The state block is exact,
 * so Newton's iteration for y is unchanged; the tangent equations are
 * linear in v with exactly the matrix given, so their iterate is exact once
 * y has converged: the approximation costs at most one iteration.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_lyapunov.h"
#include "stepper_impl.h"
#include "model_impl.h"
#include "tangent_impl.h"

struct ss_tangent {
	ss_system base;
	ss_system ext;
	size_t n, k;
	ss_tangent_fn fused;
	double *jbuf;     /* n x n Jacobian of the base system */
};

static int
ext_rhs(double t, const double z[], double dz[], void *data)
{
	ss_tangent *tg = data;
	const size_t n = tg->n, k = tg->k;
	const double *V = z + n;
	double *JV = dz + n;
	double *dq = dz + n * (1 + k);
	if (tg->fused)
		return tg->fused(t, z, k, V, dz, JV, dq, tg->base.params);
	int st = tg->base.rhs(t, z, dz, tg->base.params);
	if (st != SS_SUCCESS)
		return st;
	if ((st = tg->base.jac(t, z, tg->jbuf, NULL, tg->base.params)) != SS_SUCCESS)
		return st;
	const double *J = tg->jbuf;
	for (size_t c = 0; c < k; c++) {
		const double *v = V + c * n;
		double *w = JV + c * n;
		for (size_t i = 0; i < n; i++) {
			double s = 0;
			for (size_t j = 0; j < n; j++)
				s += J[i * n + j] * v[j];
			w[i] = s;
		}
	}
	double tr = 0;
	for (size_t i = 0; i < n; i++)
		tr += J[i * n + i];
	*dq = tr;
	return SS_SUCCESS;
}

/* Block diagonal of the extended Jacobian; see the comment at the top. */
/* The base system's step limit at the base state (the first n components
 * of z): the tangent vectors follow the base trajectory's steps. */
static double
ext_h_limit(double t, const double z[], void *data)
{
	ss_tangent *tg = data;
	return tg->base.h_limit(t, z, tg->base.params);
}

static int
ext_jac(double t, const double z[], double *dfdz, double dfdt[], void *data)
{
	ss_tangent *tg = data;
	const size_t n = tg->n, k = tg->k, dim = tg->ext.dim;
	int st = tg->base.jac(t, z, tg->jbuf, NULL, tg->base.params);
	if (st != SS_SUCCESS)
		return st;
	memset(dfdz, 0, dim * dim * sizeof(double));
	for (size_t b = 0; b <= k; b++) {
		size_t o = b * n;
		for (size_t i = 0; i < n; i++)
			memcpy(dfdz + (o + i) * dim + o, tg->jbuf + i * n, n * sizeof(double));
	}
	if (dfdt)
		memset(dfdt, 0, dim * sizeof(double));
	return SS_SUCCESS;
}

ss_tangent *
ss_tangent_create(const ss_system *base, size_t k, ss_tangent_fn fused, char *msg, size_t len)
{
	if (!base || !base->rhs || base->dim == 0) {
		ss_msg(msg, len, "tangent: no base system");
		return NULL;
	}
	if (k < 1 || k > base->dim) {
		ss_msg(msg, len, "tangent: k = %zu vectors must lie in [1, n = %zu]", k, base->dim);
		return NULL;
	}
	if (!base->jac) {
		ss_msg(msg, len, "tangent: the base system has no Jacobian (jac is NULL)");
		return NULL;
	}
	ss_tangent *tg = calloc(1, sizeof *tg);
	double *jb = malloc(base->dim * base->dim * sizeof(double));
	if (!tg || !jb) {
		free(tg);
		free(jb);
		ss_msg(msg, len, "tangent: out of memory");
		return NULL;
	}
	tg->base = *base;
	tg->n = base->dim;
	tg->k = k;
	tg->fused = fused;
	tg->jbuf = jb;
	tg->ext.rhs = ext_rhs;
	tg->ext.jac = ext_jac;
	tg->ext.dim = base->dim * (1 + k) + 1;
	tg->ext.params = tg;
	tg->ext.h_limit = base->h_limit ? ext_h_limit : NULL;
	return tg;
}

void
ss_tangent_free(ss_tangent *tg)
{
	if (!tg)
		return;
	free(tg->jbuf);
	free(tg);
}

const ss_system *
ss_tangent_system(const ss_tangent *tg)
{
	return &tg->ext;
}

size_t
ss_tangent_k(const ss_tangent *tg)
{
	return tg->k;
}

const ss_system *
ss_tangent_base(const ss_tangent *tg)
{
	return &tg->base;
}

const ss_tangent *
ss_tangent_of_system(const ss_system *sys)
{
	const ss_tangent *tg = sys->params;
	return sys->rhs == ext_rhs && tg ? tg : NULL;
}

/* The sliding model, fused.  With th = tanh(N/eps), tu = tanh(u/eps),
 * u = V0 - V2, N = fg - e1 Y1 + e2 phi and, for N > 0 (model_impl.h):
 *   G = N th^3,  G' = th^2 (th + 3 (N/eps)(1 - th^2)),
 *   fk = mu0 tu - alpha u + beta u^3,  fk' = (mu0/eps)(1 - tu^2) - alpha + 3 beta u^2,
 * the rows of J v are
 *   (J v)_1..4 = v_5..8
 *   (J v)_5 = -a1 v_1 - a2 v_3 + a3 v_4
 *   (J v)_6 = -b1 v_2 + b2 v_3
 *   (J v)_7 = -c1 v_1 + c2 v_2 - c3 v_3 + c4 v_4
 *   (J v)_8 = v_1 - v_4 + (1 + e2 G' fk) v_3 - e1 G' fk v_2 - G fk' v_8
 * and tr J = -G fk'.  The two tanh are shared between f and J: one
 * evaluation costs what ss_model_rhs alone costs plus 15 k multiply-adds. */
int
ss_model_tangent(double t, const double y[], size_t k, const double *V, double dydt[],
		 double *JV, double *trace, void *params)
{
	const ss_params *p = params;
	(void)t;
	ss_friction f;
	double fr = 0, j_y1 = 0, j_phi = 1.0, j_v2 = 0;
	if (ss_friction_at(p, y, &f)) {   /* eq. (9): out of contact the row is constant */
		double g = ss_friction_g(&f), dg = ss_friction_dg(p, &f);
		fr = f.fk * g;
		j_y1 = -p->e1 * dg * f.fk;
		j_phi = 1.0 + p->e2 * dg * f.fk;
		j_v2 = -g * ss_friction_dfk(p, &f);
	}
	ss_model_rows(p, y, fr, dydt);
	for (size_t c = 0; c < k; c++) {
		const double *v = V + c * SS_MODEL_DIM;
		double *w = JV + c * SS_MODEL_DIM;
		w[SS_X1] = v[SS_V1];
		w[SS_Y1] = v[SS_Z1];
		w[SS_PHI] = v[SS_OMEGA];
		w[SS_X2] = v[SS_V2];
		w[SS_V1] = -p->a1 * v[SS_X1] - p->a2 * v[SS_PHI] + p->a3 * v[SS_X2];
		w[SS_Z1] = -p->b1 * v[SS_Y1] + p->b2 * v[SS_PHI];
		w[SS_OMEGA] = -p->c1 * v[SS_X1] + p->c2 * v[SS_Y1] - p->c3 * v[SS_PHI]
			      + p->c4 * v[SS_X2];
		w[SS_V2] = v[SS_X1] - v[SS_X2] + j_phi * v[SS_PHI] + j_y1 * v[SS_Y1]
			   + j_v2 * v[SS_V2];
	}
	*trace = j_v2;
	return SS_SUCCESS;
}
