/* nonsmooth_lyap.c -- the Lyapunov spectrum of the limit eps -> 0 by time
 * average (ss_nonsmooth_lyapunov, ss_nonsmooth.h; docs/nonsmooth.md,
 * "Lyapunov spectra of the limit").
 *
 * Benettin's procedure (lyapunov.c) on the limit's tangent dynamics: the
 * state by nonsmooth-dopri5, its switches logged; over each interval of
 * dt_ortho the m tangent vectors V (8 x m) by the variational equations
 * V' = J_mode(y) V of the mode in force between two switches (rk8pd at the
 * configuration's rtol and atol, the mode held fixed, as
 * ss_nonsmooth_flow_jacobian), V <- S V at each switch, S the saltation
 * matrix (Mueller 1995; Leine & Nijmeijer 2004); then V = Q R, ln|R_ii|
 * accumulated, and the window's statistics by the smooth model's
 * accumulator (lyap_impl.h: batch means, second half, zero bands).
 *
 * At most 7 vectors.  Entering stick, S = I - e_V2 e_V2^T: every stick
 * phase projects the tangent space onto the 7 dimensions V2 = V0, so
 * det M = 0 and lambda_8 = -infinity for any motion that sticks (the
 * smooth model's lambda_8 ~ -mu0 N T_stick / (eps T)).  With k = 8,
 * lambda_8 is the 8-dimensional sum rule's, interval by interval
 *   l_8 = int tr J_mode dt + sum ln|det S| - sum_{i<8} ln R_ii,
 *   det S = n^T f+ / n^T f- = 1 + tr(S - I)   (0 entering stick),
 * so -infinity as soon as a stick entered, else the eighth exponent.
 *
 * The sum rule of the seven.  The smooth model's rule, sum lambda_i =
 * <tr J>, is -infinity = -infinity here.  What holds for the seven finite
 * exponents is the growth of 7-volumes: the span of the 7 vectors is a
 * hyperplane W with normal nu, and
 *   vol_7(M W) / vol_7(W) = |cof(M) nu|,   cof(M) = det(M) M^-T,
 * which is multiplicative and defined for singular M.  Between switches
 * cof(Phi) nu = exp(int tr J) w, w' = -J^T w (the adjoint, from w = nu);
 * at a switch cof(S) w = (1 + tr(S - I)) w - (S - I)^T w (S - I has rank
 * one); entering stick that is e_V2 (nu . e_V2): the factor |nu_V2| and
 * the new normal e_V2.  So
 *   sum_{i<=7} lambda_i = (1/T) sum over intervals of
 *                         [ int tr J_mode dt + ln |w_end| ]    (w_start = nu)
 * with w integrated beside V (a second, independent integration: the
 * adjoint instead of the tangent vectors): the result's mean_div is that
 * time average, sum_residual the difference, which measures the tangent
 * integration and the saltation matrices as the smooth model's sum rule
 * does.  While sticking, J_stick's V2 row is zero: w stays e_V2 and the
 * rate is tr J_stick, the trace of the reduced 7-dimensional dynamics.
 * With fewer than 7 vectors there is no such rule (mean_div is then the
 * 8-dimensional divergence, -infinity once a stick entered).
 *
 * The stopping rule (spec->target_stderr) is ss_lyapunov_run's: the
 * intervals kept, the window's statistics checked on them, and at the stop
 * the sums added again from the kept intervals, so that the result is
 * bitwise that of a run of t_total = the window.
 *
 * Cost: per interval, one nonsmooth-dopri5 run of the state and one rk8pd
 * run a segment of the 8 (2 + m) + 1 components (the state again, V, w,
 * the trace), restarted at each switch.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_nonsmooth.h"
#include "lyap_impl.h"
#include "nonsmooth_impl.h"
#include "stepper_impl.h"

#define N8 SS_MODEL_DIM
#define NV (N8 - 1)   /* the most tangent vectors: a stick projects the 8th away */

/* z = (y[8], V[8 m] column by column, w[8], q): one mode's field, J V,
 * -J^T w and tr J. */
typedef struct {
	ss_params *p;
	int mode;
	size_t m;
} tvar_ctx;

static int
tvar_rhs(double t, const double z[], double dz[], void *params)
{
	const tvar_ctx *c = params;
	double J[N8 * N8];
	(void)t;
	int st = ss_nonsmooth_mode_rhs(c->mode, c->p, z, dz);
	if (st == SS_SUCCESS)
		st = ss_nonsmooth_mode_jac(c->mode, c->p, z, J);
	if (st != SS_SUCCESS)
		return st;
	for (size_t col = 0; col < c->m; col++) {
		const double *v = z + N8 + col * N8;
		double *d = dz + N8 + col * N8;
		for (int i = 0; i < N8; i++) {
			double a = 0;
			for (int j = 0; j < N8; j++)
				a += J[i * N8 + j] * v[j];
			d[i] = a;
		}
	}
	const double *w = z + N8 + c->m * N8;
	double *dw = dz + N8 + c->m * N8, tr = 0;
	for (int i = 0; i < N8; i++) {
		double a = 0;
		for (int j = 0; j < N8; j++)
			a -= J[j * N8 + i] * w[j];
		dw[i] = a;
		tr += J[i * N8 + i];
	}
	dz[N8 + c->m * N8 + N8] = tr;
	return SS_SUCCESS;
}

static double
norm8(const double *w)
{
	double s = 0;
	for (int i = 0; i < N8; i++)
		s += w[i] * w[i];
	return sqrt(s);
}

/* V <- S V (8 x m, column-major), w <- cof(S) w; returns ln|det S|
 * (-INFINITY for a projection). */
static double
apply_saltation(const double *S, size_t m, double *V, double *w)
{
	double tmp[N8], trd = 0;
	for (size_t c = 0; c < m; c++) {
		double *v = V + c * N8;
		for (int i = 0; i < N8; i++) {
			double a = 0;
			for (int j = 0; j < N8; j++)
				a += S[i * N8 + j] * v[j];
			tmp[i] = a;
		}
		memcpy(v, tmp, sizeof tmp);
	}
	for (int i = 0; i < N8; i++)
		trd += S[i * N8 + i] - 1.0;
	const double det = 1.0 + trd;
	/* cof(S) w = det w - (S - I)^T w, S - I of rank one */
	for (int i = 0; i < N8; i++) {
		double a = det * w[i];
		for (int j = 0; j < N8; j++)
			a -= (S[j * N8 + i] - (i == j ? 1.0 : 0.0)) * w[j];
		tmp[i] = a;
	}
	memcpy(w, tmp, sizeof tmp);
	return det == 0 ? -INFINITY : log(fabs(det));
}

static int
stopped_at(char *msg, size_t len, double t)
{
	ss_msg(msg, len, "lyapunov: stopped by the caller at t = %.17g", t);
	return SS_STOPPED;
}

int
ss_nonsmooth_lyapunov(ss_params *p, const ss_stepper_config *cfg, const ss_lyap_spec *sp,
		      const double y0[], ss_lyap_progress_fn progress, void *data,
		      ss_lyap_result **out, ss_ns_flow_info *info, char *msg, size_t len)
{
	long M = 0;
	int st;
	ss_ns_flow_info inf = { 0 };
	if (msg && len)
		msg[0] = '\0';   /* empty on success */
	if (out)
		*out = NULL;
	if (info)
		*info = inf;
	if (!p || !cfg || !sp || !y0 || !out) {
		ss_msg(msg, len, "lyapunov: nonsmooth: bad arguments (NULL)");
		return SS_EINVAL;
	}
	if ((st = ss_lyap_spec_check(sp, N8, &M, msg, len)) != SS_SUCCESS)
		return st;
	if (!ss_all_finite(y0, N8)) {
		ss_msg(msg, len, "lyapunov: the initial state must be finite");
		return SS_EINVAL;
	}
	const size_t k = sp->k, m = k < N8 ? k : NV, B = sp->n_blocks;
	if ((st = ss_lyap_target_check(sp, m, M, msg, len)) != SS_SUCCESS)
		return st;
	const int rule7 = m == NV;   /* the 7-volume rule and its adjoint w */
	const size_t R = (long)sp->n_running > M ? (size_t)M : sp->n_running;
	const size_t nz = N8 + m * N8 + N8 + 1;
	ss_system sys = ss_nonsmooth_system(p);
	tvar_ctx vc = { .p = p, .mode = 0, .m = m };
	ss_system vsys = { .rhs = tvar_rhs, .jac = NULL, .dim = nz, .params = &vc };
	ss_stepper *s = ss_stepper_alloc(ss_stepper_nonsmooth, &sys, cfg, msg, len);
	ss_stepper *v = s ? ss_stepper_alloc(ss_stepper_rk8pd, &vsys, cfg, msg, len) : NULL;
	ss_lyap_result *r = ss_lyap_result_alloc(N8, k, B, R);
	double *z = calloc(nz, sizeof(double));
	double *V = calloc(N8 * m, sizeof(double));
	double logr[N8], w[N8], y[N8], ya[N8];
	ss_ns_switch_log lg = { 0 };
	ss_lyap_accum acc = { .k = k, .m = m, .B = B, .R = R, .dt = sp->dt_ortho };
	acc.sum = calloc(k, sizeof(double));
	acc.sum2 = calloc(k, sizeof(double));
	acc.bsum = calloc(B * (k + 1), sizeof(double));
	/* the stopping rule, as ss_lyapunov_run's (lyapunov.c): each interval
	 * kept, the window's statistics checked on them at n_blocks intervals
	 * (target_min_time) and then every 2 %; at the stop, the window's sums
	 * added again from the kept intervals, as a run of that length */
	const int target = sp->target_stderr > 0;
	const size_t n_target = sp->target_count ? sp->target_count : m;
	ss_lyap_result *scratch = target ? ss_lyap_result_alloc(N8, k, B, 1) : NULL;
	ss_lyap_accum chk = acc;   /* the target's checks: their own sums, no running rows */
	chk.sum = target ? calloc(k, sizeof(double)) : NULL;
	chk.sum2 = target ? calloc(k, sizeof(double)) : NULL;
	chk.bsum = target ? calloc(B * (k + 1), sizeof(double)) : NULL;
	double *live = calloc(k, sizeof(double));   /* the running sums the progress shows */
	double *kept = NULL;   /* with a target: each interval's logr[k] and d */
	size_t kept_cap = 0;
	long M_done = M;
	if (!s || !v) {
		st = SS_EINVAL;
		goto fail;
	}
	if (!r || !z || !V || !acc.sum || !acc.sum2 || !acc.bsum || !live
	    || (target && (!scratch || !chk.sum || !chk.sum2 || !chk.bsum))) {
		st = SS_ENOMEM;
		ss_msg(msg, len, "lyapunov: out of memory");
		goto fail;
	}
	acc.running_t = r->running_t;
	acc.running = r->running;
	ss_nonsmooth_stepper_on_switch(s, ss_ns_log_switch, &lg);
	double t = 0;
	memcpy(y, y0, sizeof y);
	if ((st = ss_stepper_reset(s, 0.0, y)) != SS_SUCCESS)
		goto fail_s;
	if (sp->t_transient > 0) {
		/* in pieces of dt_ortho, as lyapunov.c: an interrupt is seen within one */
		long pieces = (long)ceil(sp->t_transient / sp->dt_ortho - 1e-9);
		for (long j = 1; j <= pieces; j++) {
			double tj = j == pieces ? sp->t_transient : (double)j * sp->dt_ortho;
			lg.n = 0;
			st = ss_stepper_advance(s, tj, &t, y);
			if (st == SS_STOPPED || (st == SS_SUCCESS && progress &&
			    progress(-(sp->t_transient - tj), sp->t_total, NULL, k, data) != 0)) {
				st = stopped_at(msg, len, t);
				goto fail;
			}
			if (st != SS_SUCCESS)
				goto fail_s;
		}
		ss_stepper_get_stats(s, &r->transient_stats);
	}
	lg.n = 0;
	const double t_start = t;
	acc.t_start = chk.t_start = t_start;
	ss_lyap_accum_start(&acc, M);
	long next_check = (long)B;   /* the first check: n_blocks intervals and target_min_time */
	if (target) {
		double mi = ceil(sp->target_min_time / sp->dt_ortho - 1e-9);
		if (mi > (double)next_check)
			next_check = mi < (double)M ? (long)mi : M;
	}
	/* e_1 .. e_m: V2 (the last component) untouched, so a start in stick
	 * needs no projection; w = e_V2 the normal of e_1 .. e_7 */
	for (size_t c = 0; c < m; c++)
		V[c * N8 + c] = 1.0;
	memset(w, 0, sizeof w);
	w[SS_V2] = 1.0;
	ss_stepper_stats vs0, vs1;
	ss_stepper_get_stats(v, &vs0);
	for (long j = 0; j < M; j++) {
		double t_next = t_start + (double)(j + 1) * sp->dt_ortho;
		ss_ns_counts cn;
		ss_nonsmooth_stepper_counts(s, &cn);
		int mode = cn.mode;
		double ta = t;
		memcpy(ya, y, sizeof ya);
		lg.n = 0;
		st = ss_stepper_advance(s, t_next, &t, y);
		if (st == SS_STOPPED) {
			st = stopped_at(msg, len, t);
			goto fail;
		}
		if (st != SS_SUCCESS)
			goto fail_s;
		if (lg.oom) {
			st = SS_ENOMEM;
			ss_msg(msg, len, "lyapunov: out of memory for the switches");
			goto fail;
		}
		double tr = 0, lndet = 0;
		for (size_t i = 0; i <= lg.n; i++) {
			double tb = i < lg.n ? lg.v[i].t : t_next;
			if (tb > ta) {
				memcpy(z, ya, N8 * sizeof(double));
				memcpy(z + N8, V, N8 * m * sizeof(double));
				memcpy(z + N8 + N8 * m, w, N8 * sizeof(double));
				z[nz - 1] = 0;
				vc.mode = mode;
				double tv = ta;
				if ((st = ss_stepper_reset(v, ta, z)) == SS_SUCCESS)
					st = ss_stepper_advance(v, tb, &tv, z);
				if (st == SS_STOPPED) {
					st = stopped_at(msg, len, tv);
					goto fail;
				}
				if (st != SS_SUCCESS) {
					ss_msg(msg, len, "lyapunov: nonsmooth: the variational equations "
					       "in %s on [%.17g, %.17g]: %s", ss_nonsmooth_mode_name(mode),
					       ta, tb, ss_stepper_error(v));
					goto fail;
				}
				memcpy(V, z + N8, N8 * m * sizeof(double));
				memcpy(w, z + N8 + N8 * m, N8 * sizeof(double));
				tr += z[nz - 1];
			}
			if (i == lg.n)
				break;
			const ss_ns_switch *e = &lg.v[i];
			double S[N8 * N8];
			if ((st = ss_ns_saltation_at(p, e->t, e->y, e->from, e->to, S, msg, len))
			    != SS_SUCCESS)
				goto fail;
			lndet += apply_saltation(S, m, V, w);
			inf.switches++;
			inf.sticks += e->to == SS_NS_STICK;
			mode = e->to;
			memcpy(ya, e->y, sizeof ya);
			ta = tb;
		}
		double wn = norm8(w);
		if (rule7 && !(wn > 0 && isfinite(wn))) {
			st = SS_ENONFINITE;
			ss_msg(msg, len, "lyapunov: nonsmooth: the normal of the tangent vectors "
			       "degenerated at t = %.17g, interval %ld", t, j);
			goto fail;
		}
		for (int i = 0; i < N8; i++)
			w[i] /= wn;
		st = ss_ortho_qr(sp->ortho, sp->single_precision, N8, m, V, logr);
		if (st != SS_SUCCESS) {
			ss_msg(msg, len, "lyapunov: the tangent vectors degenerated (a zero or "
			       "non-finite column) at t = %.17g, interval %ld", t, j);
			goto fail;
		}
		if (k == N8) {   /* lambda_8 by the 8-dimensional rule: -inf after a stick */
			double sl = 0;
			for (size_t i = 0; i < m; i++)
				sl += logr[i];
			logr[N8 - 1] = tr + lndet - sl;
		}
		/* the interval's divergence: the seven's (the rule above), else the
		 * whole flow's */
		const double d = rule7 ? tr + log(wn) : tr + lndet;
		int stop = 0;
		if (!target) {
			ss_lyap_accum_add(&acc, j, logr, d);
		} else if ((st = ss_lyap_target_step(&kept, &kept_cap, live, &next_check, j, M, k,
						     logr, d, &chk, sp, N8, n_target, scratch, &stop,
						     msg, len)) != SS_SUCCESS) {
			goto fail;
		}
		if (stop) {
			M_done = j + 1;
			r->target_reached = 1;
			break;
		}
		if (progress) {
			double el = (double)(j + 1) * sp->dt_ortho;
			const double *sums = target ? live : acc.sum;
			for (size_t i = 0; i < k; i++)
				logr[i] = sums[i] / el;
			if (progress(el, sp->t_total, logr, k, data) != 0) {
				st = stopped_at(msg, len, t);
				goto fail;
			}
		}
	}
	if (target) {   /* the window is known now: its sums, as a run of that length */
		acc.R = (long)sp->n_running > M_done ? (size_t)M_done : sp->n_running;
		ss_lyap_kept_replay(&acc, kept, M_done);
	}
	if ((st = ss_lyap_accum_finish(&acc, sp, N8, r)) != SS_SUCCESS)
		goto fail;
	/* The limit's own sum rule and lambda_8 (above) */
	r->sum_residual = NAN;
	r->last_from_trace = r->last_from_trace_se = NAN;
	if (rule7) {
		double s7 = 0;
		for (size_t i = 0; i < NV; i++)
			s7 += r->exponents[i];
		r->sum_residual = s7 - r->mean_div;
	}
	if (k == N8) {
		r->last_from_trace = r->exponents[N8 - 1];
		if (isinf(r->exponents[N8 - 1])) {
			/* exactly -infinity: no error, no zero band */
			r->se[N8 - 1] = r->tolerance[N8 - 1] = 0;
			r->second_half[N8 - 1] = -INFINITY;
		}
		r->last_from_trace_se = r->se[N8 - 1];
		r->ky_dim = ss_kaplan_yorke(r->exponents, k);
		r->kind = ss_lyap_classify(r->exponents, r->tolerance, k, &r->n_positive,
					   &r->n_zero, &r->n_negative);
	}
	ss_stepper_get_stats(v, &vs1);
	ss_stepper_stats sst;
	ss_stepper_get_stats(s, &sst);
	r->stats.steps = sst.steps - r->transient_stats.steps;
	r->stats.rhs_evals = sst.rhs_evals - r->transient_stats.rhs_evals;
	inf.steps = sst.steps;
	inf.var_steps = vs1.steps - vs0.steps;
	r->stats.steps += inf.var_steps;
	r->stats.rhs_evals += vs1.rhs_evals - vs0.rhs_evals;
	r->stats.last_h = sst.last_h;
	memcpy(r->y_end, y, sizeof y);
	*out = r;
	r = NULL;
	st = SS_SUCCESS;
	goto done;
fail_s:
	ss_msg(msg, len, "lyapunov: nonsmooth: %s", ss_stepper_error(s));
fail:
	ss_lyap_result_free(r);
	r = NULL;
done:
	if (info)
		*info = inf;
	free(lg.v);
	free(z);
	free(V);
	free(acc.sum);
	free(acc.sum2);
	free(acc.bsum);
	ss_lyap_result_free(scratch);
	free(chk.sum);
	free(chk.sum2);
	free(chk.bsum);
	free(live);
	free(kept);
	ss_stepper_free(v);
	ss_stepper_free(s);
	return st;
}
