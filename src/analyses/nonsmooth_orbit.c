/* nonsmooth_orbit.c -- tangent dynamics, return maps and periodic orbits of
 * the limit eps -> 0 (ss_nonsmooth.h; docs/nonsmooth.md, "Periodic orbits
 * and Floquet multipliers").
 *
 * The derivative of the limit's flow over [0, T] is the product
 *   M = Phi_m S_m ... Phi_1 S_1 Phi_0 (S_0),
 * Phi_j the solution of the variational equations Phi' = J_mode(y) Phi of
 * the mode in force between switches j and j + 1 (from I), S_j the
 * saltation matrix at switch j (Mueller 1995; Leine & Nijmeijer 2004):
 *   S = I + (f+ - f-) n^T / (n^T f-),
 * f-, f+ the fields of the modes before and after, n the gradient of the
 * guard that fired.  Every transition of the limit is covered by it:
 *   - slip -> stick (u = 0, Filippov's sliding): the stick field is
 *     tangent to u = 0, f+ - f- = -V2'(slip) e_V2, n = -e_V2, so
 *     S = I - e_V2 e_V2^T: the projection that removes the V2 perturbation
 *     (the constraint u = 0 of the reduced dynamics);
 *   - slip+ <-> slip- (u = 0 crossed): the jump 2 mu0 N e_V2 of V2';
 *   - stick -> slip, slip <-> free: the fields agree at the switch
 *     (V2' = A -+ mu0 N = 0 at the cone's edge; F -> 0 as N -> 0), S = I.
 * A start in stick gets S_0 = I - e_V2 e_V2^T: a perturbation of V2 inside
 * the cone returns to stick at once (both slip fields point back).
 * The state is integrated once by nonsmooth-dopri5 with the switches
 * logged (ss_nonsmooth_stepper_on_switch); each segment's variational
 * equations are integrated by rk8pd from the logged switch state, with the
 * mode held fixed (each mode's field is a polynomial, defined beyond its
 * guards).  A switch with n^T f- = 0 (a grazing) and a jump of the field
 * has no derivative: SS_ESOLVER says so.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

#include "stickslip/ss_nonsmooth.h"
#include "nonsmooth_impl.h"
#include "orbit_impl.h"

#define N8 SS_MODEL_DIM
#define NZ (N8 + N8 * N8)

int
ss_ns_log_switch(double t, const double y[], int from, int to, void *data)
{
	ss_ns_switch_log *l = data;
	if (l->n == l->cap) {
		size_t cap = l->cap ? 2 * l->cap : 64;
		ss_ns_switch *v = realloc(l->v, cap * sizeof *v);
		if (!v) {
			l->oom = 1;
			return 1;
		}
		l->v = v;
		l->cap = cap;
	}
	ss_ns_switch *r = &l->v[l->n++];
	r->t = t;
	memcpy(r->y, y, sizeof r->y);
	r->from = from;
	r->to = to;
	return 0;
}

/* The variational system of one mode: z = (y, Phi column by column). */
typedef struct {
	ss_params *p;
	int mode;
} var_ctx;

static int
var_rhs(double t, const double z[], double dz[], void *params)
{
	const var_ctx *c = params;
	double J[N8 * N8];
	(void)t;
	int st = ss_nonsmooth_mode_rhs(c->mode, c->p, z, dz);
	if (st == SS_SUCCESS)
		st = ss_nonsmooth_mode_jac(c->mode, c->p, z, J);
	if (st != SS_SUCCESS)
		return st;
	for (int col = 0; col < N8; col++) {
		const double *ph = z + N8 + col * N8;
		double *d = dz + N8 + col * N8;
		for (int i = 0; i < N8; i++) {
			double a = 0;
			for (int j = 0; j < N8; j++)
				a += J[i * N8 + j] * ph[j];
			d[i] = a;
		}
	}
	return SS_SUCCESS;
}

/* A <- B A (row-major n8 x n8). */
static void
left_mul(double *A, const double *B)
{
	double t[N8 * N8];
	for (int i = 0; i < N8; i++)
		for (int c = 0; c < N8; c++) {
			double a = 0;
			for (int j = 0; j < N8; j++)
				a += B[i * N8 + j] * A[j * N8 + c];
			t[i * N8 + c] = a;
		}
	memcpy(A, t, sizeof t);
}

static void
set_identity(double *A)
{
	memset(A, 0, N8 * N8 * sizeof(double));
	for (int i = 0; i < N8; i++)
		A[i * N8 + i] = 1.0;
}

/* The saltation matrix of the switch r into S. */
static int
saltation(const ss_params *p, const ss_ns_switch *r, double *S, char *msg, size_t len)
{
	double fm[N8], fp[N8], c[SS_NS_MAX_GUARDS][N8], c0[SS_NS_MAX_GUARDS];
	ss_nonsmooth_mode_rhs(r->from, p, r->y, fm);
	ss_nonsmooth_mode_rhs(r->to, p, r->y, fp);
	/* the guard that fired: the from mode's nearest to zero, relative to
	 * the size of its terms */
	int ng = ss_nonsmooth_guards(r->from, p, c, c0), best = 0;
	double bv = INFINITY;
	for (int k = 0; k < ng; k++) {
		double g = c0[k], sc = fabs(c0[k]);
		for (int i = 0; i < N8; i++) {
			g += c[k][i] * r->y[i];
			sc += fabs(c[k][i] * r->y[i]);
		}
		double rel = fabs(g) / (sc > 0 ? sc : 1.0);
		if (rel < bv) {
			bv = rel;
			best = k;
		}
	}
	set_identity(S);
	double d = 0, dn = 0, df = 0, fs = 0, nn = 0;
	for (int i = 0; i < N8; i++) {
		d += c[best][i] * fm[i];
		dn += fabs(c[best][i] * fm[i]);
		nn = fmax(nn, fabs(c[best][i]));
		df = fmax(df, fabs(fp[i] - fm[i]));
		fs = fmax(fs, fmax(fabs(fm[i]), fabs(fp[i])));
	}
	if (df == 0)
		return SS_SUCCESS;
	/* a denominator within rounding of zero: a grazing switch */
	if (!(fabs(d) > 64 * DBL_EPSILON * dn)) {
		if (df <= 64 * DBL_EPSILON * fs)
			return SS_SUCCESS;   /* the field is continuous there */
		ss_msg(msg, len, "nonsmooth: a %s -> %s switch at t = %.17g is tangent to its "
		       "guard and the field jumps: the flow has no derivative there",
		       ss_nonsmooth_mode_name(r->from), ss_nonsmooth_mode_name(r->to), r->t);
		return SS_ESOLVER;
	}
	(void)nn;
	for (int i = 0; i < N8; i++)
		for (int j = 0; j < N8; j++)
			S[i * N8 + j] += (fp[i] - fm[i]) * c[best][j] / d;
	return SS_SUCCESS;
}

static double
section_g(double t, const double y[], void *data)
{
	(void)t;
	return y[*(const size_t *)data];
}

/* ---- the maps' budget (nonsmooth_impl.h) ---- */

/* The evaluations used: the finished maps' and those of the map running. */
static long
budget_now(const ss_ns_budget *b)
{
	long u = b->used;
	for (int i = 0; i < 2; i++)
		if (b->live[i]) {
			ss_stepper_stats st;
			ss_stepper_get_stats(b->live[i], &st);
			u += st.rhs_evals;
		}
	return u;
}

static int
budget_stop(void *data)
{
	ss_ns_budget *b = data;
	int u = b->user ? b->user(b->user_data) : 0;
	if (u)
		return u;
	if (budget_now(b) > b->budget) {
		b->spent = 1;
		return 1;
	}
	return 0;
}

/* A map's configuration: cfg, with the budget's hook when it bounds. */
static ss_stepper_config
budget_cfg(const ss_stepper_config *cfg, ss_ns_budget *b)
{
	ss_stepper_config c = *cfg;
	if (b && b->budget > 0) {
		b->user = cfg->stop;
		b->user_data = cfg->stop_data;
		c.stop = budget_stop;
		c.stop_data = b;
	}
	return c;
}

/* 1 (spent set, msg) when the budget is spent now. */
static int
budget_over(ss_ns_budget *b, char *msg, size_t len)
{
	if (!b || b->budget <= 0)
		return 0;
	long u = budget_now(b);
	if (!b->spent && u <= b->budget)
		return 0;
	b->spent = 1;
	ss_msg(msg, len, "orbit: the maps' budget map_evals = %ld is spent (%ld used)", b->budget,
	       u);
	return 1;
}

/* A map's stepper s (may be NULL) ends: its evaluations into b->used. */
static void
budget_end(ss_ns_budget *b, ss_stepper *s)
{
	if (!b || !s)
		return;
	ss_stepper_stats st;
	ss_stepper_get_stats(s, &st);
	b->used += st.rhs_evals;
	for (int i = 0; i < 2; i++)
		if (b->live[i] == s)
			b->live[i] = NULL;
}

/* A stepper's status st: SS_EMAXSTEPS (msg) when the budget's hook stopped
 * it, else st. */
static int
budget_status(ss_ns_budget *b, int st, char *msg, size_t len)
{
	if (st == SS_STOPPED && b && b->spent) {
		budget_over(b, msg, len);
		return SS_EMAXSTEPS;
	}
	return st;
}

static int
flow_jacobian(ss_params *p, const ss_stepper_config *cfg0, const double x[], long k,
	      size_t index, int direction, double *T, double yT[], double M[],
	      ss_ns_flow_info *info, ss_ns_budget *b, char *msg, size_t len)
{
	ss_ns_flow_info inf = { 0 };
	if (!p || !cfg0 || !x || !T || !yT || !M || k < 0 || (k > 0 && index >= N8) ||
	    !(*T > 0) || !isfinite(*T)) {
		ss_msg(msg, len, "nonsmooth: flow jacobian: bad arguments (k >= 0, index < 8, "
		       "T > 0 finite)");
		return SS_EINVAL;
	}
	if (budget_over(b, msg, len))
		return SS_EMAXSTEPS;
	ss_stepper_config bc = budget_cfg(cfg0, b);
	const ss_stepper_config *cfg = &bc;
	ss_system sys = ss_nonsmooth_system(p);
	var_ctx vc = { .p = p, .mode = 0 };
	ss_system vsys = { .rhs = var_rhs, .jac = NULL, .dim = NZ, .params = &vc };
	ss_stepper *s = ss_stepper_alloc(ss_stepper_nonsmooth, &sys, cfg, msg, len);
	ss_stepper *v = s ? ss_stepper_alloc(ss_stepper_rk8pd, &vsys, cfg, msg, len) : NULL;
	if (b) {
		b->live[0] = s;
		b->live[1] = v;
	}
	ss_ns_switch_log lg = { 0 };
	double *z = malloc(NZ * sizeof(double));
	double y0[N8], t = 0, S[N8 * N8], Phi[N8 * N8];
	int st = SS_SUCCESS, mode0;
	if (!s || !v || !z) {
		st = s && v ? SS_ENOMEM : SS_EINVAL;
		goto done;
	}
	ss_nonsmooth_stepper_on_switch(s, ss_ns_log_switch, &lg);
	if (k > 0)
		ss_stepper_set_event(s, section_g, direction, &index);
	if ((st = ss_stepper_reset(s, 0.0, x)) != SS_SUCCESS)
		goto fail_s;
	ss_ns_counts cn;
	ss_nonsmooth_stepper_counts(s, &cn);
	mode0 = cn.mode;
	memcpy(y0, x, sizeof y0);
	if (mode0 == SS_NS_STICK)
		y0[SS_V2] = p->v0;   /* as the reset decided */
	/* the state, the switches logged */
	long found = 0;
	memcpy(yT, x, N8 * sizeof(double));
	for (;;) {
		int a = ss_stepper_advance(s, *T, &t, yT);
		if (a == SS_EVENT && budget_over(b, msg, len)) {
			st = SS_EMAXSTEPS;
			goto done;
		}
		if (a == SS_EVENT && ++found < k)
			continue;
		if (a == SS_EVENT || (a == SS_SUCCESS && k == 0))
			break;
		if (a == SS_SUCCESS) {
			ss_msg(msg, len, "nonsmooth: %ld of %ld crossings of the section by t = %g",
			       found, k, *T);
			st = SS_ESOLVER;
			goto done;
		}
		if ((st = budget_status(b, a, msg, len)) == SS_EMAXSTEPS)
			goto done;
		goto fail_s;
	}
	if (lg.oom) {
		st = SS_ENOMEM;
		goto done;
	}
	*T = t;
	ss_stepper_stats sst;
	ss_stepper_get_stats(s, &sst);
	inf.steps = sst.steps;
	/* the tangent maps, segment by segment */
	set_identity(M);
	if (mode0 == SS_NS_STICK) {
		M[SS_V2 * N8 + SS_V2] = 0.0;
		inf.sticks++;
	}
	int mode = mode0;
	const double *ya = y0;
	double ta = 0;
	for (size_t j = 0; j <= lg.n; j++) {
		double tb = j < lg.n ? lg.v[j].t : *T;
		if (tb > ta) {
			memset(z, 0, NZ * sizeof(double));
			memcpy(z, ya, N8 * sizeof(double));
			for (int c = 0; c < N8; c++)
				z[N8 + c * N8 + c] = 1.0;
			vc.mode = mode;
			double tv = ta;
			ss_stepper_stats vb, va;
			ss_stepper_get_stats(v, &vb);
			if ((st = ss_stepper_reset(v, ta, z)) == SS_SUCCESS)
				st = ss_stepper_advance(v, tb, &tv, z);
			ss_stepper_get_stats(v, &va);
			inf.var_steps += va.steps - vb.steps;
			if ((st = budget_status(b, st, msg, len)) == SS_EMAXSTEPS)
				goto done;
			if (st == SS_SUCCESS && budget_over(b, msg, len)) {
				st = SS_EMAXSTEPS;
				goto done;
			}
			if (st != SS_SUCCESS) {
				ss_msg(msg, len, "nonsmooth: variational equations in %s on [%.17g, "
				       "%.17g]: %s", ss_nonsmooth_mode_name(mode), ta, tb,
				       ss_stepper_error(v));
				goto done;
			}
			for (int i = 0; i < N8; i++)
				for (int c = 0; c < N8; c++)
					Phi[i * N8 + c] = z[N8 + c * N8 + i];
			left_mul(M, Phi);
		}
		if (j == lg.n)
			break;
		if ((st = saltation(p, &lg.v[j], S, msg, len)) != SS_SUCCESS)
			goto done;
		left_mul(M, S);
		inf.switches++;
		inf.sticks += lg.v[j].to == SS_NS_STICK;
		mode = lg.v[j].to;
		ya = lg.v[j].y;
		ta = tb;
	}
	goto done;
fail_s:
	ss_msg(msg, len, "nonsmooth: %s", ss_stepper_error(s));
done:
	if (info)
		*info = inf;
	free(lg.v);
	free(z);
	budget_end(b, v);
	budget_end(b, s);
	ss_stepper_free(v);
	ss_stepper_free(s);
	return st;
}

int
ss_nonsmooth_flow_jacobian(ss_params *p, const ss_stepper_config *cfg, const double x[], long k,
			   size_t index, int direction, double *T, double yT[], double M[],
			   ss_ns_flow_info *info, char *msg, size_t len)
{
	return flow_jacobian(p, cfg, x, k, index, direction, T, yT, M, info, NULL, msg, len);
}

/* The state alone from x over k crossings of the section (index,
 * direction), all by t_max: pts[k][8] the crossings (may be NULL), *T the
 * time of the k-th, yk[8] (may be NULL) the state there.  SS_ESOLVER when
 * they do not come by t_max; SS_EMAXSTEPS when b's budget cut them. */
static int
ns_returns(ss_params *p, const ss_stepper_config *cfg0, const double x[], long k, size_t index,
	   int direction, double t_max, double *pts, double *T, double *yk, ss_ns_budget *b,
	   char *msg, size_t len)
{
	if (budget_over(b, msg, len))
		return SS_EMAXSTEPS;
	ss_stepper_config cfg = budget_cfg(cfg0, b);
	ss_system sys = ss_nonsmooth_system(p);
	ss_stepper *s = ss_stepper_alloc(ss_stepper_nonsmooth, &sys, &cfg, msg, len);
	if (!s)
		return SS_EINVAL;
	if (b)
		b->live[0] = s;
	double y[N8], t = 0;
	memcpy(y, x, sizeof y);
	ss_stepper_set_event(s, section_g, direction, &index);
	int st = ss_stepper_reset(s, 0.0, y);
	for (long j = 0; st == SS_SUCCESS && j < k; j++) {
		int a = ss_stepper_advance(s, t_max, &t, y);
		if (a == SS_EVENT) {
			if (pts)
				memcpy(pts + j * N8, y, sizeof y);
			if (budget_over(b, msg, len))
				st = SS_EMAXSTEPS;
			continue;
		}
		if (a == SS_SUCCESS) {
			ss_msg(msg, len, "nonsmooth: %ld of %ld crossings of the section by t = %g", j,
			       k, t_max);
			st = SS_ESOLVER;
		} else if ((st = budget_status(b, a, msg, len)) != SS_EMAXSTEPS) {
			ss_msg(msg, len, "nonsmooth: %s", ss_stepper_error(s));
			st = a;
		}
	}
	*T = t;
	if (yk)
		memcpy(yk, y, sizeof y);
	budget_end(b, s);
	ss_stepper_free(s);
	return st;
}

int
ss_ns_nth_return(ss_params *p, const ss_stepper_config *cfg, const ss_orbit_spec *spec,
		 const double x[], long k, double t_max, ss_ns_budget *b, double P[])
{
	double T;
	char why[256];
	return ns_returns(p, cfg, x, k, spec->index, spec->direction, t_max, NULL, &T, P, b, why,
			  sizeof why);
}

typedef struct {
	gsl_matrix *A;
	gsl_vector *b, *dx;
	gsl_permutation *perm;
} ns_work;

/* Newton on P^k from r->x (in place): r->x, y_end, residual, iterations,
 * period, crossings and stats set; M[64] the flow's derivative at the last
 * iterate.  SS_SUCCESS converged, SS_ESOLVER not (msg says why), the flow's
 * failures. */
static int
ns_newton(ss_params *p, const ss_stepper_config *cfg, const ss_orbit_spec *spec, long k,
	  double t_max, ss_orbit_result *r, double M[], const ns_work *w, ss_ns_budget *b,
	  char *msg, size_t len)
{
	const size_t ix = spec->index;
	double *x = r->x, P[N8], DP[N8 * N8], f[N8], T = 0, cost = 0;
	int st = SS_SUCCESS, it, conv = 0;
	for (it = 0; it <= spec->max_newton; it++) {
		/* the budget: an iteration is begun when the evaluations used and
		 * its cost, estimated by the last one's, fit (the first is bounded
		 * inside its maps) */
		if (b && b->budget > 0 && (double)b->used + cost > (double)b->budget) {
			ss_msg(msg, len, "orbit: the maps' budget map_evals = %ld is spent (%ld used, "
			       "an iteration needs ~%.3g)", b->budget, b->used, cost);
			b->spent = 1;
			st = SS_EMAXSTEPS;
			break;
		}
		long e_iter = b ? b->used : 0;
		T = t_max;
		ss_ns_flow_info inf;
		st = flow_jacobian(p, cfg, x, k, ix, spec->direction, &T, P, M, &inf, b, msg, len);
		if (b)
			cost = (double)(b->used - e_iter);
		if (st != SS_SUCCESS)
			break;
		r->stats.steps += inf.steps + inf.var_steps;
		r->residual = ss_orbit_dist(P, x, N8);
		if (r->residual <= spec->newton_tol) {
			conv = 1;
			break;
		}
		if (it == spec->max_newton)
			break;
		/* DP = (I - f e^T / f_ix) M at P */
		ss_nonsmooth_rhs(0.0, P, f, p);
		for (size_t i = 0; i < N8; i++)
			for (size_t c = 0; c < N8; c++)
				DP[i * N8 + c] = M[i * N8 + c] - f[i] * M[ix * N8 + c] / f[ix];
		for (size_t i = 0, ii = 0; i < N8; i++) {
			if (i == ix)
				continue;
			for (size_t c = 0, cc = 0; c < N8; c++) {
				if (c == ix)
					continue;
				gsl_matrix_set(w->A, ii, cc, DP[i * N8 + c] - (i == c ? 1.0 : 0.0));
				cc++;
			}
			gsl_vector_set(w->b, ii, x[i] - P[i]);
			ii++;
		}
		int sgn;
		if (gsl_linalg_LU_decomp(w->A, w->perm, &sgn) != 0 ||
		    gsl_linalg_LU_solve(w->A, w->perm, w->b, w->dx) != 0) {
			ss_msg(msg, len, "nonsmooth: orbit: DP - I is singular at Newton iteration %d",
			       it);
			st = SS_ESOLVER;
			break;
		}
		for (size_t i = 0, ii = 0; i < N8; i++)
			if (i != ix)
				x[i] += gsl_vector_get(w->dx, ii++);
	}
	r->iterations = it;
	r->crossings = k;
	r->period = T;
	memcpy(r->y_end, P, sizeof P);
	if (st == SS_SUCCESS && !conv) {
		ss_msg(msg, len, "nonsmooth: orbit: Newton did not converge in %d iterations "
		       "(residual %.3g > newton_tol %.3g)", spec->max_newton, r->residual,
		       spec->newton_tol);
		st = SS_ESOLVER;
	}
	return st;
}

int
ss_nonsmooth_orbit_solve(ss_params *p, const ss_stepper_config *cfg, const ss_orbit_spec *spec,
			 const double x0[], long k, double t_max, ss_orbit_result **out, char *msg,
			 size_t len)
{
	return ss_ns_orbit_solve_budget(p, cfg, spec, x0, k, t_max, NULL, out, msg, len);
}

int
ss_ns_orbit_solve_budget(ss_params *p, const ss_stepper_config *cfg, const ss_orbit_spec *spec,
			 const double x0[], long k, double t_max, ss_ns_budget *b,
			 ss_orbit_result **out, char *msg, size_t len)
{
	const long used0 = b ? b->used : 0;
	if (out)
		*out = NULL;
	if (!p || !cfg || !spec || !x0 || !out || k < 1 || spec->index >= N8 ||
	    !(spec->newton_tol > 0) || spec->max_newton < 1 || !(t_max > 0)) {
		ss_msg(msg, len, "nonsmooth: orbit: bad arguments (k >= 1, index < 8, newton_tol "
		       "> 0, max_newton >= 1, t_max > 0)");
		return SS_EINVAL;
	}
	ss_orbit_result *r = ss_orbit_result_alloc(N8);
	ns_work w = { gsl_matrix_alloc(N8 - 1, N8 - 1), gsl_vector_alloc(N8 - 1),
		      gsl_vector_alloc(N8 - 1), gsl_permutation_alloc(N8 - 1) };
	double *pts = k > 1 ? malloc((size_t)k * N8 * sizeof(double)) : NULL;
	double M[N8 * N8];
	int st = SS_SUCCESS;
	if (!r || !w.A || !w.b || !w.dx || !w.perm || (k > 1 && !pts)) {
		ss_orbit_result_free(r);
		r = NULL;
		st = SS_ENOMEM;
		goto out;
	}
	memcpy(r->x, x0, N8 * sizeof(double));
	st = ns_newton(p, cfg, spec, k, t_max, r, M, &w, b, msg, len);
	/* The orbit traversed more than once (a multiplier near -1 makes the
	 * returns after 2 periods closer than after 1; a guess k that is a
	 * multiple of the true period): the smallest d | k whose map already
	 * closes within 1e3 newton_tol is the period, as ss_orbit_solve. */
	if (st == SS_SUCCESS && k > 1) {
		double Tk;
		st = ns_returns(p, cfg, r->x, k - 1, spec->index, spec->direction, t_max, pts, &Tk,
				NULL, b, msg, len);
		for (long d = 1; st == SS_SUCCESS && d < k; d++) {
			if (k % d == 0 && ss_orbit_dist(pts + (d - 1) * N8, r->x, N8)
						  <= 1e3 * spec->newton_tol) {
				st = ns_newton(p, cfg, spec, d, t_max, r, M, &w, b, msg, len);
				break;
			}
		}
	}
	r->kind = SS_ORBIT_NONE;
	if (st == SS_SUCCESS) {
		/* resolution: M's relative accuracy, ~100 rtol of its integrations */
		st = ss_orbit_floquet(r, M, r->period, 0.0, 100.0 * cfg->rtol, msg, len);
		if (st == SS_SUCCESS) {
			for (size_t i = 0; i < N8; i++)
				if (hypot(r->mult_re[i], r->mult_im[i]) < r->resolution)
					r->exponents[i] = -INFINITY;   /* a stick's projection */
			r->unresolved = 0;
			r->last_from_trace = 0;
			r->mean_div = NAN;
			r->kind = SS_ORBIT_PERIODIC;
		}
	}
out:
	if (r && b)
		r->map_evals = b->used - used0;   /* this solve's maps */
	free(pts);
	gsl_matrix_free(w.A);
	gsl_vector_free(w.b);
	gsl_vector_free(w.dx);
	gsl_permutation_free(w.perm);
	if (out)
		*out = r;
	return st;
}

/* The saltation matrix of one switch (nonsmooth_impl.h), for the time
 * averages of nonsmooth_lyap.c. */
int
ss_ns_saltation_at(const ss_params *p, double t, const double y[], int from, int to,
		   double S[], char *msg, size_t len)
{
	ss_ns_switch r = { .t = t, .from = from, .to = to };
	memcpy(r.y, y, sizeof r.y);
	return saltation(p, &r, S, msg, len);
}
