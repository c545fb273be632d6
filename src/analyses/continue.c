/* continue.c -- pseudo-arclength continuation of F(u) = 0 (cont_impl.h,
 * ss_continue.h): predictor, bordered Newton corrector, adaptive step,
 * the special points detected by the count of unstable eigenvalues and
 * located on the arc by a safeguarded secant, and the branch they fill.
 *
 * GSL's error handler is never set here: the LU solves are guarded by a
 * zero-determinant test (gsl_linalg_LU_solve reports a singular matrix
 * through GSL_ERROR, the host's handler), as orbit_newton.c does. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>

#include "cont_impl.h"

/* Tangents of two consecutive points more than 30 degrees apart: the step
 * jumped across the curve's bend or onto another branch. */
#define COS_MAX_TURN 0.866
/* A corrector that converged within this many iterations lengthens the
 * next step by GROW. */
#define FAST_ITER 3
#define GROW 1.5
/* Secant iterations of a location; every third is a bisection, so 60
 * halve the bracket at least 20 times past the secant's own progress. */
#define LOCATE_MAX 60
/* An eigenvalue with |Im| above this fraction of 1 + |lambda| is one of a
 * complex pair (QR returns real eigenvalues with Im exactly 0; two close
 * real ones may come out as a pair with a tiny Im). */
#define PAIR_IM 1e-6

const char *
ss_cont_point_name(int type)
{
	switch (type) {
	case SS_CONT_FOLD: return "fold";
	case SS_CONT_HOPF: return "Hopf";
	case SS_CONT_PERIOD_DOUBLING: return "period doubling";
	case SS_CONT_NEIMARK_SACKER: return "Neimark-Sacker";
	case SS_CONT_BRANCH_POINT: return "branch point";
	default: return "unknown";
	}
}

const char *
ss_cont_end_name(int end)
{
	switch (end) {
	case SS_CONT_END_BOUND: return "parameter bound";
	case SS_CONT_END_MAX_POINTS: return "max points";
	case SS_CONT_END_FAILURE: return "failure";
	case SS_CONT_END_STOPPED: return "stopped";
	case SS_CONT_END_MAX_PERIOD: return "max period";
	case SS_CONT_END_UNSTABLE: return "lost stability";
	case SS_CONT_END_LEFT_MODE: return "left its mode";
	default: return "none";
	}
}

void
ss_cont_config_default(ss_cont_config *cfg)
{
	const ss_cont_config d = SS_CONT_CONFIG_INIT;
	*cfg = d;
}

int
ss_cont_config_check(const ss_cont_config *c, char *msg, size_t len)
{
	if (!c || !c->set_param) {
		ss_msg(msg, len, "continuation: set_param is required");
		return SS_EINVAL;
	}
	if (!isfinite(c->p0) || !isfinite(c->p_min) || !isfinite(c->p_max)
	    || !(c->p_min < c->p_max) || c->p0 < c->p_min || c->p0 > c->p_max) {
		ss_msg(msg, len, "continuation: p0 = %g must lie in [p_min, p_max] = [%g, %g], "
		       "p_min < p_max, all finite", c->p0, c->p_min, c->p_max);
		return SS_EINVAL;
	}
	if (c->direction != 1 && c->direction != -1) {
		ss_msg(msg, len, "continuation: direction = %d must be +1 or -1", c->direction);
		return SS_EINVAL;
	}
	if (!(c->ds_min > 0) || !(c->ds_max >= c->ds_min) || !isfinite(c->ds_max)
	    || !(c->ds > c->ds_min) || !(c->ds <= c->ds_max)) {
		ss_msg(msg, len, "continuation: ds = %g must lie in (ds_min, ds_max] = (%g, %g], "
		       "ds_min > 0", c->ds, c->ds_min, c->ds_max);
		return SS_EINVAL;
	}
	if (c->max_points < 2) {
		ss_msg(msg, len, "continuation: max_points = %ld must be >= 2", c->max_points);
		return SS_EINVAL;
	}
	if (c->max_newton < 1) {
		ss_msg(msg, len, "continuation: max_newton = %d must be >= 1", c->max_newton);
		return SS_EINVAL;
	}
	const char *names[3] = { "newton_tol", "locate_tol", "fd_step" };
	const double vals[3] = { c->newton_tol, c->locate_tol, c->fd_step };
	for (int i = 0; i < 3; i++)
		if (!(vals[i] > 0 && vals[i] < 1)) {
			ss_msg(msg, len, "continuation: %s = %g must lie in (0, 1)", names[i],
			       vals[i]);
			return SS_EINVAL;
		}
	if (!(c->max_period >= 0) || !isfinite(c->max_period)) {
		ss_msg(msg, len, "continuation: max_period = %g must be >= 0 (0: no limit)",
		       c->max_period);
		return SS_EINVAL;
	}
	if (c->stop_at_instability != 0 && c->stop_at_instability != 1) {
		ss_msg(msg, len, "continuation: stop_at_instability = %d must be 0 or 1",
		       c->stop_at_instability);
		return SS_EINVAL;
	}
	if (c->max_halvings < 0 || c->max_halvings > 1000) {
		ss_msg(msg, len, "continuation: max_halvings = %d must lie in 0..1000 (0: no cap)",
		       c->max_halvings);
		return SS_EINVAL;
	}
	if (c->segments < 0 || c->segments > 1000) {
		ss_msg(msg, len, "continuation: segments = %d must lie in 0..1000 (0 or 1: single "
		       "shooting)", c->segments);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

int
ss_cont_model_param(void *params, double value, void *data)
{
	if (!params || !data)
		return SS_EINVAL;
	return ss_params_set(params, data, value);
}

/* The arrays' capacity, in points, and the special points'. */
typedef struct {
	size_t cap, cap_points;
} branch_priv;

ss_cont_branch *
ss_cont_branch_alloc(int kind, size_t n, size_t m)
{
	ss_cont_branch *b = calloc(1, sizeof *b);
	branch_priv *pv = calloc(1, sizeof *pv);
	if (!b || !pv) {
		free(b);
		free(pv);
		return NULL;
	}
	b->kind = kind;
	b->n = n;
	b->m = m;
	b->segments = 1;
	b->priv_ = pv;
	return b;
}

void
ss_cont_branch_free(ss_cont_branch *b)
{
	if (!b)
		return;
	free(b->p);
	free(b->x);
	free(b->period);
	free(b->ev_re);
	free(b->ev_im);
	free(b->n_unstable);
	free(b->iterations);
	free(b->ds);
	for (size_t i = 0; i < b->n_points; i++)
		free(b->points[i].x);
	free(b->points);
	free(b->priv_);
	free(b);
}

int
ss_cont_stable(const ss_cont_branch *b, size_t i)
{
	return b && i < b->count && b->n_unstable[i] == 0;
}

static int
grow(void **a, size_t cap, size_t each)
{
	void *q = realloc(*a, cap * each);
	if (!q)
		return SS_ENOMEM;
	*a = q;
	return SS_SUCCESS;
}

static int
branch_append(ss_cont_branch *b, double p, const double *x, double T, const double *re,
	      const double *im, int nu, int iters, double ds)
{
	branch_priv *pv = b->priv_;
	if (b->count == pv->cap) {
		size_t c = pv->cap ? 2 * pv->cap : 64;
		if (grow((void **)&b->p, c, sizeof(double)) || grow((void **)&b->period, c, sizeof(double))
		    || grow((void **)&b->ds, c, sizeof(double))
		    || grow((void **)&b->x, c, b->n * sizeof(double))
		    || grow((void **)&b->ev_re, c, b->m * sizeof(double))
		    || grow((void **)&b->ev_im, c, b->m * sizeof(double))
		    || grow((void **)&b->n_unstable, c, sizeof(int))
		    || grow((void **)&b->iterations, c, sizeof(int)))
			return SS_ENOMEM;
		pv->cap = c;
	}
	size_t i = b->count++;
	b->p[i] = p;
	b->period[i] = T;
	b->ds[i] = ds;
	memcpy(b->x + i * b->n, x, b->n * sizeof(double));
	memcpy(b->ev_re + i * b->m, re, b->m * sizeof(double));
	memcpy(b->ev_im + i * b->m, im, b->m * sizeof(double));
	b->n_unstable[i] = nu;
	b->iterations[i] = iters;
	return SS_SUCCESS;
}

static int
branch_add_point(ss_cont_branch *b, const ss_cont_point *pt)
{
	branch_priv *pv = b->priv_;
	if (b->n_points == pv->cap_points) {
		size_t c = pv->cap_points ? 2 * pv->cap_points : 8;
		if (grow((void **)&b->points, c, sizeof *b->points))
			return SS_ENOMEM;
		pv->cap_points = c;
	}
	b->points[b->n_points++] = *pt;
	return SS_SUCCESS;
}

/* The continuation's work space and what it keeps of the current point. */
typedef struct {
	cont_problem *pb;
	const ss_cont_config *cfg;
	size_t m, q;          /* q = m + 1 unknowns */
	size_t e;             /* eigenvalues a point (pb->n_ev, else m) */
	double *F, *J, *Jc;   /* F[m], J[m q] (the corrector's), Jc (a converged point's) */
	double *re, *im;      /* [e] */
	double *x;            /* [n] */
	gsl_matrix *A;
	gsl_vector *rhs, *sol;
	gsl_permutation *perm;
} work;

/* Solve [J; c^T] d = r (q x q) into d; SS_ESOLVER when singular. */
static int
bordered_solve(work *w, const double *J, const double *c, const double *r, double *d)
{
	size_t m = w->m, q = w->q;
	for (size_t i = 0; i < m; i++)
		for (size_t j = 0; j < q; j++)
			gsl_matrix_set(w->A, i, j, J[i * q + j]);
	for (size_t j = 0; j < q; j++) {
		gsl_matrix_set(w->A, m, j, c[j]);
		gsl_vector_set(w->rhs, j, r[j]);
	}
	int sg;
	if (gsl_linalg_LU_decomp(w->A, w->perm, &sg) != 0 || gsl_linalg_LU_sgndet(w->A, sg) == 0
	    || gsl_linalg_LU_solve(w->A, w->perm, w->rhs, w->sol) != 0)
		return SS_ESOLVER;
	memcpy(d, w->sol->data, q * sizeof(double));
	return ss_all_finite(d, q) ? SS_SUCCESS : SS_ESOLVER;
}

static double
dot(const double *a, const double *b, size_t n)
{
	double s = 0;
	for (size_t i = 0; i < n; i++)
		s += a[i] * b[i];
	return s;
}

static double
norm_inf(const double *a, size_t n)
{
	double s = 0;
	for (size_t i = 0; i < n; i++)
		s = fmax(s, fabs(a[i]));
	return s;
}

/* The corrector: Newton on F(v) = 0 and one scalar constraint, from v.
 * bound_row: the constraint v[m] = target (a parameter fixed); else
 * t_ref . (v - u_ref) = target (the arclength).  *iters the iterations. */
static int
correct(work *w, double *v, int bound_row, const double *t_ref, const double *u_ref,
	double target, int *iters, char *msg, size_t len)
{
	size_t m = w->m, q = w->q;
	double c[q], r[q], d[q], v0[q];
	double prev = INFINITY;
	int have_j = 0;
	memcpy(v0, v, q * sizeof(double));
	for (int it = 0; it < w->cfg->max_newton; it++) {
		int need_j = !w->pb->chord || !have_j;
		int st = w->pb->eval(w->pb, v, w->F, need_j ? w->J : NULL, msg, len);
		if (st != SS_SUCCESS)
			return st;
		have_j = 1;
		if (bound_row) {
			memset(c, 0, q * sizeof(double));
			c[m] = 1.0;
			r[m] = -(v[m] - target);
		} else {
			memcpy(c, t_ref, q * sizeof(double));
			double s = 0;
			for (size_t j = 0; j < q; j++)
				s += t_ref[j] * (v[j] - u_ref[j]);
			r[m] = -(s - target);
		}
		for (size_t i = 0; i < m; i++)
			r[i] = -w->F[i];
		if (bordered_solve(w, w->J, c, r, d) != SS_SUCCESS) {
			ss_msg(msg, len, "the corrector's bordered matrix is singular at p = %.10g",
			       v[m]);
			return SS_ESOLVER;
		}
		for (size_t j = 0; j < q; j++)
			v[j] += d[j];
		double step = norm_inf(d, q);
		*iters = it + 1;
		if (step <= w->cfg->newton_tol)
			return SS_SUCCESS;
		/* the arclength corrector moves on the hyperplane through the
		 * predictor normal to t_ref, at ds = target from u_ref.  A branch
		 * that is a circle of radius R >= ds through u_ref meets it first
		 * where it has turned by theta, R sin(theta) = ds, at a distance
		 * R (1 - cos(theta)) <= R sin(theta) = ds from the predictor for
		 * every theta <= 90 degrees: a point farther than ds lies where
		 * the branch has turned by more than 90, far past the 30 a step
		 * may turn, so Newton has left this branch.  Stopped here, before
		 * the map at a far parameter (each costs up to MAP_TIME_FACTOR
		 * periods). */
		if (!bound_row) {
			double dd = 0;
			for (size_t j = 0; j < q; j++)
				dd += (v[j] - v0[j]) * (v[j] - v0[j]);
			if (sqrt(dd) > fabs(target)) {
				ss_msg(msg, len, "the corrector diverged at p = %.10g (it moved %.3g "
				       "from the predictor, farther than the step %.3g)", v[m],
				       sqrt(dd), fabs(target));
				return SS_EMAXSTEPS;
			}
		}
		/* the chord method gets a fresh Jacobian when it slows */
		if (w->pb->chord && step > 0.5 * prev)
			have_j = 0;
		prev = step;
	}
	ss_msg(msg, len, "the corrector did not converge in %d iterations at p = %.10g "
	       "(last step %.3g > newton_tol %.3g)", w->cfg->max_newton, v[m], prev,
	       w->cfg->newton_tol);
	return SS_EMAXSTEPS;
}

/* The unit tangent at a converged v from Jc = DF(v), oriented by t_ref. */
static int
tangent(work *w, const double *t_ref, double *t)
{
	size_t m = w->m, q = w->q;
	double r[q];
	memset(r, 0, q * sizeof(double));
	r[m] = 1.0;
	if (bordered_solve(w, w->Jc, t_ref, r, t) != SS_SUCCESS)
		return SS_ESOLVER;
	double nn = sqrt(dot(t, t, q));
	if (!(nn > 0))
		return SS_ESOLVER;
	for (size_t j = 0; j < q; j++)
		t[j] /= nn;
	return SS_SUCCESS;
}

/* At a converged v: DF into Jc, the eigenvalues into re/im, the unstable
 * count and the test function h = min distance of an eigenvalue from the
 * stability boundary (and which eigenvalue attains it). */
typedef struct {
	int nu;
	double h;
	size_t at;
} spec_info;

static int
analyse(work *w, const double *v, double *re, double *im, spec_info *si, char *msg, size_t len)
{
	int st = w->pb->eval(w->pb, v, w->F, w->Jc, msg, len);
	if (st == SS_SUCCESS)
		st = w->pb->spectrum(w->pb, v, w->Jc, re, im, msg, len);
	if (st != SS_SUCCESS)
		return st;
	si->nu = 0;
	si->h = INFINITY;
	si->at = 0;
	for (size_t i = 0; i < w->e; i++) {
		double d = w->pb->discrete ? hypot(re[i], im[i]) - 1.0 : re[i];
		if (d > 0)
			si->nu++;
		if (fabs(d) < si->h) {
			si->h = fabs(d);
			si->at = i;
		}
	}
	return SS_SUCCESS;
}

/* The special point between u (tangent t, count nu_l) and the point at
 * arclength s_r along t (count nu_r): the Illinois secant on
 * g(s) = +-h(s), + while the count is still nu_l. */
static int
locate(work *w, const double *u, const double *t, const double *v_r, const double *t_r,
       double s_r, int nu_l, ss_cont_branch *b, char *msg, size_t len)
{
	size_t q = w->q, m = w->m, n = w->pb->n, e = w->e;
	double va[q], vb[q], vc[q];
	double rea[e], ima[e], reb[e], imb[e], rec[e], imc[e];
	spec_info sa, sb, sc;
	memcpy(va, u, q * sizeof(double));
	memcpy(vb, v_r, q * sizeof(double));
	int st = analyse(w, va, rea, ima, &sa, msg, len);
	if (st == SS_SUCCESS)
		st = analyse(w, vb, reb, imb, &sb, msg, len);
	if (st != SS_SUCCESS)
		return st;
	double a = 0, bb = s_r;
	double ga = sa.h, gb = sb.nu == nu_l ? sb.h : -sb.h;   /* sb.nu != nu_l */
	double fa = ga, fb = gb;   /* the secant's (Illinois-halved) values */
	int side = 0;
	for (int it = 0; it < LOCATE_MAX && fabs(bb - a) > w->cfg->locate_tol; it++) {
		double c;
		if (it % 3 == 2 || !(fa != fb))
			c = 0.5 * (a + bb);
		else
			c = bb - fb * (bb - a) / (fb - fa);
		/* keep c inside the bracket, off its ends */
		double lo = fmin(a, bb), hi = fmax(a, bb), gap = 1e-3 * (hi - lo);
		if (!(c > lo + gap && c < hi - gap))
			c = 0.5 * (a + bb);
		for (size_t j = 0; j < q; j++)
			vc[j] = u[j] + c * t[j];
		int iters;
		char sub[256];
		st = correct(w, vc, 0, t, u, c, &iters, sub, sizeof sub);
		if (st == SS_SUCCESS)
			st = analyse(w, vc, rec, imc, &sc, sub, sizeof sub);
		if (st != SS_SUCCESS)
			break;   /* the bracket so far gives the point */
		double gc = sc.nu == nu_l ? sc.h : -sc.h;
		if ((gc > 0) == (ga > 0)) {
			a = c;
			ga = gc;
			fa = gc;
			memcpy(va, vc, q * sizeof(double));
			memcpy(rea, rec, e * sizeof(double));
			memcpy(ima, imc, e * sizeof(double));
			sa = sc;
			if (side == -1)
				fb *= 0.5;
			side = -1;
		} else {
			bb = c;
			gb = gc;
			fb = gc;
			memcpy(vb, vc, q * sizeof(double));
			memcpy(reb, rec, e * sizeof(double));
			memcpy(imb, imc, e * sizeof(double));
			sb = sc;
			if (side == 1)
				fa *= 0.5;
			side = 1;
		}
	}
	st = SS_SUCCESS;
	/* the end nearer the crossing */
	int use_a = fabs(ga) <= fabs(gb);
	const double *vp = use_a ? va : vb, *rp = use_a ? rea : reb, *ip = use_a ? ima : imb;
	size_t at = use_a ? sa.at : sb.at;
	/* The eigenvalue that names the point is one that changed side: on the
	 * unstable side of the boundary at the end with the larger count, on
	 * the stable side at the other, its nearest there (the ends are
	 * within locate_tol: the eigenvalues moved little between them).  The
	 * nearest of all to the boundary (at) could be another, close to it
	 * without crossing (a multiplier near -1 beside a fold's +1): then the
	 * crossing one nearest the boundary replaces it. */
	if (sa.nu != sb.nu) {
		const double *hr = sa.nu > sb.nu ? rea : reb, *hi = sa.nu > sb.nu ? ima : imb;
		const double *lr = sa.nu > sb.nu ? reb : rea, *li = sa.nu > sb.nu ? imb : ima;
		int h_is_chosen = (sa.nu > sb.nu) == use_a, crossing_at = 0;
		size_t best_i = at;
		double best = INFINITY;
		for (size_t i = 0; i < e; i++) {
			double dh = w->pb->discrete ? hypot(hr[i], hi[i]) - 1.0 : hr[i];
			if (!(dh > 0))
				continue;
			size_t jn = 0;
			double dist = INFINITY;
			for (size_t j = 0; j < e; j++) {
				double dd = hypot(hr[i] - lr[j], hi[i] - li[j]);
				if (dd < dist) {
					dist = dd;
					jn = j;
				}
			}
			double dl = w->pb->discrete ? hypot(lr[jn], li[jn]) - 1.0 : lr[jn];
			if (dl > 0)
				continue;   /* unstable at both ends: not this one */
			size_t idx = h_is_chosen ? i : jn;
			if (idx == at)
				crossing_at = 1;
			double dc = fabs(h_is_chosen ? dh : dl);
			if (dc < best) {
				best = dc;
				best_i = idx;
			}
		}
		if (!crossing_at && best < INFINITY)
			at = best_i;
	}
	ss_cont_point pt = { 0 };
	pt.x = malloc(n * sizeof(double));
	if (!pt.x)
		return SS_ENOMEM;
	/* a sign change of the tangent's p component over the arc makes a
	 * real crossing a fold */
	char sub[256];
	int fold = t[m] * t_r[m] < 0;
	int pair = fabs(ip[at]) > PAIR_IM * (1.0 + hypot(rp[at], ip[at]));
	if (w->pb->discrete)
		pt.type = pair ? SS_CONT_NEIMARK_SACKER
			  : rp[at] < 0 ? SS_CONT_PERIOD_DOUBLING
			  : fold ? SS_CONT_FOLD : SS_CONT_BRANCH_POINT;
	else
		pt.type = pair ? SS_CONT_HOPF : fold ? SS_CONT_FOLD : SS_CONT_BRANCH_POINT;
	pt.after = b->count - 1;
	pt.p = vp[m];
	w->pb->state(w->pb, vp, pt.x);
	/* the period of vp: evaluate there once more */
	if (w->pb->eval(w->pb, vp, w->F, NULL, sub, sizeof sub) == SS_SUCCESS)
		pt.period = w->pb->period(w->pb);
	pt.ev_re = rp[at];
	pt.ev_im = ip[at];
	pt.bracket = fabs(bb - a);
	pt.changes = abs(sb.nu - nu_l);
	st = branch_add_point(b, &pt);
	if (st != SS_SUCCESS)
		free(pt.x);
	return st;
}

static int
add_point(work *w, ss_cont_branch *b, const double *v, const spec_info *si, int iters,
	  double ds)
{
	w->pb->state(w->pb, v, w->x);
	return branch_append(b, v[w->m], w->x, w->pb->period(w->pb), w->re, w->im, si->nu, iters,
			     ds);
}

int
ss_cont_run(cont_problem *pb, const ss_cont_config *cfg, const double *u0, const double *t0,
	    ss_cont_branch *b, char *msg, size_t len)
{
	size_t m = pb->m, q = m + 1, ne = pb->n_ev ? pb->n_ev : m;
	work w = { .pb = pb, .cfg = cfg, .m = m, .q = q, .e = ne };
	w.F = malloc(m * sizeof(double));
	w.J = malloc(m * q * sizeof(double));
	w.Jc = malloc(m * q * sizeof(double));
	w.re = malloc(ne * sizeof(double));
	w.im = malloc(ne * sizeof(double));
	w.x = malloc(pb->n * sizeof(double));
	w.A = gsl_matrix_alloc(q, q);
	w.rhs = gsl_vector_alloc(q);
	w.sol = gsl_vector_alloc(q);
	w.perm = gsl_permutation_alloc(q);
	double *u = malloc(q * sizeof(double)), *v = malloc(q * sizeof(double));
	double *t = malloc(q * sizeof(double)), *tv = malloc(q * sizeof(double));
	double *ev_re = malloc(ne * sizeof(double)), *ev_im = malloc(ne * sizeof(double));
	int st = SS_SUCCESS;
	char why[384];
	if (!w.F || !w.J || !w.Jc || !w.re || !w.im || !w.x || !w.A || !w.rhs || !w.sol || !w.perm
	    || !u || !v || !t || !tv || !ev_re || !ev_im) {
		st = SS_ENOMEM;
		ss_msg(msg, len, "continuation: out of memory");
		goto done;
	}
	/* the first point, at p = p0 */
	memcpy(u, u0, q * sizeof(double));
	int iters = 0;
	spec_info si, sv;
	if (t0) {
		/* off the crossing of two branches: along t0, the step halved on
		 * failure as along the branch */
		double ds0 = cfg->ds;
		for (int h = 1;; h++) {
			for (size_t j = 0; j < q; j++)
				u[j] = u0[j] + ds0 * t0[j];
			st = correct(&w, u, 0, t0, u0, ds0, &iters, why, sizeof why);
			if (st == SS_SUCCESS)
				st = analyse(&w, u, w.re, w.im, &si, why, sizeof why);
			if (st == SS_SUCCESS && tangent(&w, t0, t) != SS_SUCCESS) {
				ss_msg(why, sizeof why, "no unique tangent at p = %.10g", u[m]);
				st = SS_ESOLVER;
			}
			if (st == SS_SUCCESS && dot(t0, t, q) < COS_MAX_TURN) {
				ss_msg(why, sizeof why, "the tangent turned by %.0f degrees from the "
				       "start's direction at p = %.10g",
				       acos(fmax(-1.0, fmin(1.0, dot(t0, t, q)))) * 180 / M_PI, u[m]);
				st = SS_ESOLVER;
			}
			if (st == SS_SUCCESS || st == SS_ENOMEM)
				break;
			ds0 *= 0.5;
			if (ds0 < cfg->ds_min || (cfg->max_halvings > 0 && h > cfg->max_halvings))
				break;
		}
		if (st != SS_SUCCESS) {
			ss_msg(msg, len, "continuation: the first point off p = %.10g along the start's "
			       "direction: %s", u0[m], why);
			goto done;
		}
	} else {
		u[m] = cfg->p0;
		st = correct(&w, u, 1, NULL, NULL, cfg->p0, &iters, why, sizeof why);
		if (st == SS_SUCCESS)
			st = analyse(&w, u, w.re, w.im, &si, why, sizeof why);
		if (st == SS_SUCCESS) {
			double e[q];
			memset(e, 0, q * sizeof(double));
			e[m] = cfg->direction;
			if (tangent(&w, e, t) != SS_SUCCESS) {
				ss_msg(why, sizeof why, "no unique tangent (a fold or branch point at the "
				       "start?)");
				st = SS_ESOLVER;
			}
		}
		if (st != SS_SUCCESS) {
			ss_msg(msg, len, "continuation: the first point at p = %.10g: %s", cfg->p0, why);
			goto done;
		}
	}
	if ((st = add_point(&w, b, u, &si, iters, 0.0)) != SS_SUCCESS)
		goto done;
	if (cfg->progress && (st = cfg->progress(0, u[m], cfg->progress_data)) != 0) {
		b->end = SS_CONT_END_STOPPED;
		goto done;
	}
	double ds = cfg->ds;
	/* failed tries since a step last converged at the length it was
	 * first tried at (max_halvings) */
	int halvings = 0;
	while (b->count < (size_t)cfg->max_points) {
		/* one step: shortened until it converges on this branch */
		int ok = 0, at_bound = 0, fails = 0, capped = 0;
		for (;;) {
			for (size_t j = 0; j < q; j++)
				v[j] = u[j] + ds * t[j];
			st = correct(&w, v, 0, t, u, ds, &iters, why, sizeof why);
			if (st == SS_SUCCESS)
				st = analyse(&w, v, ev_re, ev_im, &sv, why, sizeof why);
			if (st == SS_SUCCESS && tangent(&w, t, tv) != SS_SUCCESS) {
				ss_msg(why, sizeof why, "no unique tangent at p = %.10g", v[m]);
				st = SS_ESOLVER;
			}
			if (st == SS_SUCCESS && dot(t, tv, q) < COS_MAX_TURN) {
				ss_msg(why, sizeof why, "the tangent turned by %.0f degrees at p = %.10g",
				       acos(fmax(-1.0, fmin(1.0, dot(t, tv, q)))) * 180 / M_PI, v[m]);
				st = SS_ESOLVER;
			}
			/* more than a pair at once: shortened until the crossings
			 * separate, or down to 10 locate_tol, where they are one
			 * point (a degenerate crossing, located as one) */
			int split = 0;
			if (st == SS_SUCCESS && abs(sv.nu - si.nu) > 2
			    && 0.5 * ds >= 10 * cfg->locate_tol) {
				ss_msg(why, sizeof why, "%d eigenvalues changed side in one step at "
				       "p = %.10g", abs(sv.nu - si.nu), v[m]);
				st = SS_ESOLVER;
				split = 1;
			}
			if (st == SS_SUCCESS) {
				ok = 1;
				break;
			}
			if (st == SS_ENOMEM)
				goto done;
			ds *= 0.5;
			if (ds < cfg->ds_min)
				break;
			if (!split) {
				fails++;
				if (cfg->max_halvings > 0 && ++halvings > cfg->max_halvings) {
					capped = 1;
					break;
				}
			}
		}
		if (!ok && capped) {
			b->end = SS_CONT_END_FAILURE;
			b->end_status = st;
			ss_msg(msg, len, "continuation: stopped after point %zu (p = %.10g): the step "
			       "was halved %d times (max_halvings = %d) since a step last converged "
			       "at its first length, down to %.3g; last failure: %s", b->count - 1,
			       u[m], halvings, cfg->max_halvings, ds, why);
			st = SS_SUCCESS;
			goto done;
		}
		if (fails == 0)
			halvings = 0;
		if (!ok) {
			b->end = SS_CONT_END_FAILURE;
			b->end_status = st;
			ss_msg(msg, len, "continuation: stopped after point %zu (p = %.10g): the step "
			       "fell below ds_min = %.3g; last failure: %s", b->count - 1, u[m],
			       cfg->ds_min, why);
			st = SS_SUCCESS;
			goto done;
		}
		if (pb->admissible && !pb->admissible(pb, v, why, sizeof why)) {
			b->end = SS_CONT_END_LEFT_MODE;
			ss_msg(msg, len, "continuation: ended after point %zu (p = %.10g): %s",
			       b->count - 1, u[m], why);
			st = SS_SUCCESS;
			goto done;
		}
		double p_lim = v[m] > cfg->p_max ? cfg->p_max : v[m] < cfg->p_min ? cfg->p_min : NAN;
		double s_r = ds;
		if (!isnan(p_lim)) {
			/* the point exactly on the bound, from the chord's interpolation */
			double f = (p_lim - u[m]) / (v[m] - u[m]);
			for (size_t j = 0; j < q; j++)
				v[j] = u[j] + f * (v[j] - u[j]);
			st = correct(&w, v, 1, NULL, NULL, p_lim, &iters, why, sizeof why);
			if (st == SS_SUCCESS)
				st = analyse(&w, v, ev_re, ev_im, &sv, why, sizeof why);
			if (st != SS_SUCCESS) {
				b->end = SS_CONT_END_FAILURE;
				b->end_status = st;
				ss_msg(msg, len, "continuation: the point on the bound p = %.10g: %s",
				       p_lim, why);
				st = SS_SUCCESS;
				goto done;
			}
			tangent(&w, t, tv);
			s_r = 0;
			for (size_t j = 0; j < q; j++)
				s_r += t[j] * (v[j] - u[j]);
			at_bound = 1;
		}
		if (sv.nu != si.nu) {
			/* locate needs the right end's state intact: it re-analyses
			 * v, so copy what analyse left for the branch first */
			memcpy(w.re, ev_re, ne * sizeof(double));
			memcpy(w.im, ev_im, ne * sizeof(double));
			st = locate(&w, u, t, v, tv, s_r, si.nu, b, msg, len);
			if (st != SS_SUCCESS)
				goto done;
			/* the period and Jacobian state of v again */
			if ((st = analyse(&w, v, ev_re, ev_im, &sv, why, sizeof why)) != SS_SUCCESS) {
				ss_msg(msg, len, "continuation: p = %.10g: %s", v[m], why);
				goto done;
			}
		}
		memcpy(w.re, ev_re, ne * sizeof(double));
		memcpy(w.im, ev_im, ne * sizeof(double));
		if ((st = add_point(&w, b, v, &sv, iters, s_r)) != SS_SUCCESS)
			goto done;
		if (cfg->progress
		    && (st = cfg->progress((long)b->count - 1, v[m], cfg->progress_data)) != 0) {
			b->end = SS_CONT_END_STOPPED;
			goto done;
		}
		/* before the bound: the crossing lies inside the step, the bound
		 * at its end */
		if (cfg->stop_at_instability && si.nu == 0 && sv.nu > 0) {
			b->end = SS_CONT_END_UNSTABLE;
			goto done;
		}
		if (at_bound) {
			b->end = SS_CONT_END_BOUND;
			goto done;
		}
		if (cfg->max_period > 0 && pb->period(pb) > cfg->max_period) {
			b->end = SS_CONT_END_MAX_PERIOD;
			goto done;
		}
		memcpy(u, v, q * sizeof(double));
		memcpy(t, tv, q * sizeof(double));
		si = sv;
		if (iters <= FAST_ITER)
			ds = fmin(GROW * ds, cfg->ds_max);
	}
	b->end = SS_CONT_END_MAX_POINTS;
done:
	free(u);
	free(v);
	free(t);
	free(tv);
	free(ev_re);
	free(ev_im);
	free(w.F);
	free(w.J);
	free(w.Jc);
	free(w.re);
	free(w.im);
	free(w.x);
	gsl_matrix_free(w.A);
	gsl_vector_free(w.rhs);
	gsl_vector_free(w.sol);
	gsl_permutation_free(w.perm);
	return st;
}
