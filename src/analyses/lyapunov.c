/* lyapunov.c -- the Lyapunov spectrum by re-orthonormalised tangent
 * vectors (Benettin, Galgani, Giorgilli & Strelcyn 1980; Shimada &
 * Nagashima 1979), the method of the paper's Section 4, with batch-means
 * error bars, the sum rule and a classification (ss_lyapunov.h).
 *
 * Procedure, with M = T / dt_ortho intervals:
 *   1. the state alone from (t0, y0) over t_transient (base stepper);
 *   2. z = (y, e_1 .. e_m, 0) with m tangent vectors, m = k or n - 1;
 *   3. for each interval j: advance the extended system by dt_ortho;
 *      V = Q R; l_ij = ln|R_ii|; d_j = q (the integral of tr J over the
 *      interval); V <- Q, q <- 0; reset the stepper there;
 *   4. lambda_i = sum_j l_ij / T, <tr J> = sum_j d_j / T; with
 *      last_from_trace, l_nj = d_j - sum_{i<n} l_ij, so lambda_n is the
 *      sum rule's and every statistic below treats it like the others.
 * Interval ends are t_start + j dt_ortho (multiplied, not summed, so the
 * grid does not drift); T / dt_ortho must be a whole number to 1e-9.
 * Batches: interval j belongs to batch floor(j B / M), so batches differ by
 * at most one interval (integer arithmetic: no rounding at the edges).  Running estimates: at the end of interval
 * ceil((r + 1) M / R) - 1, r = 0 .. R - 1 (the last is the final value).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_lyapunov.h"
#include "lyap_impl.h"
#include "stepper_impl.h"

/* A whole number of intervals to this relative accuracy: far above the
 * rounding of T / dt_ortho (~1e-16 M), far below one interval. */
#define WHOLE_SLACK 1e-9

/* At most 1e12 intervals and 1e6 batches or running points: their products
 * (<= 1e18) stay inside long long in the index arithmetic below. */
#define MAX_INTERVALS 1e12
#define MAX_ROWS 1000000u

void
ss_lyap_spec_default(ss_lyap_spec *spec, size_t n)
{
	*spec = (ss_lyap_spec)SS_LYAP_SPEC_INIT(n);
}

size_t
ss_lyap_spec_vectors(const ss_lyap_spec *spec)
{
	return spec->last_from_trace ? spec->k - 1 : spec->k;
}

const char *
ss_lyap_kind_name(int kind)
{
	switch (kind) {
	case SS_LYAP_FIXED_POINT: return "fixed point";
	case SS_LYAP_PERIODIC: return "periodic";
	case SS_LYAP_QUASI_PERIODIC: return "quasi-periodic";
	case SS_LYAP_CHAOTIC: return "chaotic";
	case SS_LYAP_HYPERCHAOTIC: return "hyper-chaotic";
	default: return "unknown";
	}
}

static int
cmp_desc(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return x < y ? 1 : x > y ? -1 : 0;
}

double
ss_kaplan_yorke(const double lambda[], size_t k)
{
	double *s = malloc(k * sizeof(double));
	if (!s || k == 0) {
		free(s);
		return NAN;
	}
	memcpy(s, lambda, k * sizeof(double));
	qsort(s, k, sizeof(double), cmp_desc);
	double sum = 0, d = 0;
	size_t j = 0;
	while (j < k && sum + s[j] >= 0) {
		sum += s[j];
		j++;
	}
	if (j == 0)
		d = 0;
	else if (j == k)
		d = (double)k;
	else
		d = (double)j + sum / fabs(s[j]);
	free(s);
	return d;
}

int
ss_lyap_classify(const double lambda[], const double tol[], size_t k, int *pos, int *zero,
		 int *neg)
{
	int p = 0, z = 0, m = 0;
	for (size_t i = 0; i < k; i++) {
		if (lambda[i] > tol[i])
			p++;
		else if (lambda[i] < -tol[i])
			m++;
		else
			z++;
	}
	if (pos)
		*pos = p;
	if (zero)
		*zero = z;
	if (neg)
		*neg = m;
	if (p >= 2)
		return SS_LYAP_HYPERCHAOTIC;
	if (p == 1)
		return SS_LYAP_CHAOTIC;
	if (z >= 2)
		return SS_LYAP_QUASI_PERIODIC;
	if (z == 1)
		return SS_LYAP_PERIODIC;
	return SS_LYAP_FIXED_POINT;
}

void
ss_lyap_result_free(ss_lyap_result *r)
{
	if (!r)
		return;
	free(r->exponents);
	free(r->se);
	free(r->second_half);
	free(r->tolerance);
	free(r->block_means);
	free(r->block_edges);
	free(r->running_t);
	free(r->running);
	free(r->y_end);
	free(r);
}

ss_lyap_result *
ss_lyap_result_alloc(size_t n, size_t k, size_t nb, size_t nr)
{
	ss_lyap_result *r = calloc(1, sizeof *r);
	if (!r)
		return NULL;
	r->n = n;
	r->k = k;
	r->n_blocks = nb;
	r->n_running = nr;
	r->exponents = calloc(k, sizeof(double));
	r->se = calloc(k, sizeof(double));
	r->second_half = calloc(k, sizeof(double));
	r->tolerance = calloc(k, sizeof(double));
	r->block_means = calloc(nb * k, sizeof(double));
	r->block_edges = calloc(nb + 1, sizeof(double));
	r->running_t = calloc(nr, sizeof(double));
	r->running = calloc(nr * k, sizeof(double));
	r->y_end = calloc(n, sizeof(double));
	if (!r->exponents || !r->se || !r->second_half || !r->tolerance || !r->block_means
	    || !r->block_edges || !r->running_t || !r->running || !r->y_end) {
		ss_lyap_result_free(r);
		return NULL;
	}
	return r;
}

int
ss_lyap_spec_check(const ss_lyap_spec *sp, size_t n, long *intervals, char *msg, size_t len)
{
	if (!(sp->t_transient >= 0) || !isfinite(sp->t_transient)) {
		ss_msg(msg, len, "lyapunov: t_transient = %g must be a finite number >= 0",
		       sp->t_transient);
		return SS_EINVAL;
	}
	if (!(sp->t_total > 0) || !isfinite(sp->t_total)) {
		ss_msg(msg, len, "lyapunov: t_total = %g must be a finite number > 0", sp->t_total);
		return SS_EINVAL;
	}
	if (!(sp->dt_ortho > 0) || !isfinite(sp->dt_ortho) || sp->dt_ortho > sp->t_total) {
		ss_msg(msg, len, "lyapunov: dt_ortho = %g must lie in (0, t_total = %g]",
		       sp->dt_ortho, sp->t_total);
		return SS_EINVAL;
	}
	double m = sp->t_total / sp->dt_ortho;
	if (fabs(m - nearbyint(m)) > WHOLE_SLACK * m || m > MAX_INTERVALS) {
		ss_msg(msg, len, "lyapunov: t_total = %g must be a whole multiple of dt_ortho = %g "
		       "(and at most 1e12 intervals)", sp->t_total, sp->dt_ortho);
		return SS_EINVAL;
	}
	*intervals = (long)nearbyint(m);
	if (sp->k < 1 || sp->k > n) {
		ss_msg(msg, len, "lyapunov: k = %zu exponents must lie in [1, n = %zu]", sp->k, n);
		return SS_EINVAL;
	}
	if (sp->last_from_trace && (sp->k != n || n < 2)) {
		ss_msg(msg, len, "lyapunov: the last exponent from the trace needs all n = %zu "
		       "exponents (k = %zu) and n >= 2", n, sp->k);
		return SS_EINVAL;
	}
	if (!ss_ortho_name(sp->ortho)) {
		ss_msg(msg, len, "lyapunov: unknown orthonormalisation %d", sp->ortho);
		return SS_EINVAL;
	}
	if (sp->n_blocks < 2 || sp->n_blocks > MAX_ROWS || (long)sp->n_blocks > *intervals) {
		ss_msg(msg, len, "lyapunov: n_blocks = %zu must lie in [2, min(1e6, T / dt_ortho "
		       "= %ld)]", sp->n_blocks, *intervals);
		return SS_EINVAL;
	}
	if (sp->n_running < 1 || sp->n_running > MAX_ROWS) {
		ss_msg(msg, len, "lyapunov: n_running = %zu must lie in [1, 1e6]", sp->n_running);
		return SS_EINVAL;
	}
	if (!(sp->z > 0) || !isfinite(sp->z)) {
		ss_msg(msg, len, "lyapunov: z = %g must be a finite number > 0", sp->z);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

/* "the <type> stepper failed at t = T, y = [the n state values] (+ m n
 * tangent components and q not shown): why".  The stepper's own message
 * holds the whole extended state, which for n (1 + m) + 1 = 73 numbers
 * does not fit its buffer and loses the reason at its end; the reason is
 * taken from it when it survived, else from the status. */
static void
stepper_failure(char *msg, size_t len, ss_stepper *s, int st, double t, const double *z,
		size_t n, size_t extra)
{
	const char *em = ss_stepper_error(s), *why = strstr(em, "]: ");
	size_t off = 0;
	if (!msg || len == 0)
		return;
	off += (size_t)snprintf(msg, len, "lyapunov: the %s stepper failed at t = %.17g, y = [",
				ss_stepper_name(s), t);
	for (size_t i = 0; i < n && off < len; i++)
		off += (size_t)snprintf(msg + off, len - off, "%s%.17g", i ? ", " : "", z[i]);
	if (off < len)
		snprintf(msg + off, len - off, "]%s: %s", extra ? " (tangent components not "
			 "shown)" : "", why ? why + 3
			 : st == SS_EMAXSTEPS ? "too much work: more than max_steps steps in one call"
			 : st == SS_ENONFINITE ? "the state became non-finite"
			 : st == SS_ERHS ? "the right-hand side or Jacobian failed"
			 : ss_status_name(st));
}

/* A hook asked to stop at t (ss_common.h, "Hooks"): the message, and
 * SS_STOPPED. */
static int
stopped(char *msg, size_t len, double t)
{
	ss_msg(msg, len, "lyapunov: stopped by the caller at t = %.17g", t);
	return SS_STOPPED;
}

/* Batch means: mean, and the standard error with weights w_b = T_b / T. */
static void
batch_stats(const double *means, const double *edges, size_t nb, size_t stride,
	    double total, double *mean, double *se)
{
	double m = 0, v = 0;
	for (size_t b = 0; b < nb; b++)
		m += means[b * stride] * (edges[b + 1] - edges[b]) / total;
	for (size_t b = 0; b < nb; b++) {
		double w = (edges[b + 1] - edges[b]) / total, d = means[b * stride] - m;
		v += w * w * d * d;
	}
	*mean = m;
	*se = sqrt(v * (double)nb / (double)(nb - 1));
}


void
ss_lyap_accum_start(ss_lyap_accum *a, long M)
{
	a->M = M;
	memset(a->sum, 0, a->k * sizeof(double));
	memset(a->sum2, 0, a->k * sizeof(double));
	memset(a->bsum, 0, a->B * (a->k + 1) * sizeof(double));
	a->div_sum = a->spread_max = 0;
	a->next_run = 0;
}

/* Interval j's ln|R_ii| (logr[k], lambda_n's by the sum rule at k - 1 when
 * m < k) and the integral d of tr J over it. */
void
ss_lyap_accum_add(ss_lyap_accum *a, long j, const double *logr, double d)
{
	const size_t k = a->k, B = a->B;
	const long M = a->M;
	double lo = logr[0], hi = logr[0];
	for (size_t i = 1; i < a->m; i++) {
		lo = fmin(lo, logr[i]);
		hi = fmax(hi, logr[i]);
	}
	a->spread_max = fmax(a->spread_max, hi - lo);
	size_t b = (size_t)((long long)j * (long long)B / M);
	for (size_t i = 0; i < k; i++) {
		a->sum[i] += logr[i];
		if (j >= M / 2)
			a->sum2[i] += logr[i];
		a->bsum[b * (k + 1) + i] += logr[i];
	}
	a->bsum[b * (k + 1) + k] += d;
	a->div_sum += d;
	const size_t R = a->R;
	if (a->running && a->next_run < R) {
		long long jr = ((long long)(a->next_run + 1) * M + (long long)R - 1)
			       / (long long)R - 1;
		if (j >= jr) {
			double el = (double)(j + 1) * a->dt;
			a->running_t[a->next_run] = a->t_start + el;
			for (size_t i = 0; i < k; i++)
				a->running[a->next_run * k + i] = a->sum[i] / el;
			a->next_run++;
		}
	}
}

/* The window's statistics into r (ss_lyapunov.h) from the sums of a. */
int
ss_lyap_accum_finish(const ss_lyap_accum *a, const ss_lyap_spec *sp, size_t n,
		     ss_lyap_result *r)
{
	const size_t k = a->k, B = a->B;
	const long M = a->M;
	const double T = (double)M * a->dt, t_start = a->t_start;
	r->t_start = t_start;
	r->t_end = t_start + T;
	r->intervals = M;
	for (size_t b = 0; b <= B; b++) {
		/* the first interval of batch b: the smallest j with
		 * floor(j B / M) >= b, i.e. ceil(b M / B) */
		long long jb = ((long long)b * M + (long long)B - 1) / (long long)B;
		r->block_edges[b] = t_start + (double)jb * a->dt;
	}
	double half = (double)(M - M / 2) * a->dt;
	for (size_t i = 0; i < k; i++) {
		for (size_t b = 0; b < B; b++) {
			double tb = r->block_edges[b + 1] - r->block_edges[b];
			r->block_means[b * k + i] = a->bsum[b * (k + 1) + i] / tb;
		}
		double mean;
		batch_stats(r->block_means + i, r->block_edges, B, k, T, &mean, &r->se[i]);
		r->exponents[i] = a->sum[i] / T;
		r->second_half[i] = a->sum2[i] / half;
		r->tolerance[i] = sp->z * r->se[i] + fabs(r->exponents[i] - r->second_half[i]);
	}
	{
		double *dm = calloc(B, sizeof(double));
		if (!dm)
			return SS_ENOMEM;
		for (size_t b = 0; b < B; b++)
			dm[b] = a->bsum[b * (k + 1) + k]
				/ (r->block_edges[b + 1] - r->block_edges[b]);
		double mean;
		batch_stats(dm, r->block_edges, B, 1, T, &mean, &r->mean_div_se);
		free(dm);
	}
	r->mean_div = a->div_sum / T;
	r->sum_residual = NAN;
	r->last_from_trace = NAN;
	r->last_from_trace_se = NAN;
	if (k == n) {
		double s = 0;
		for (size_t i = 0; i < k; i++)
			s += r->exponents[i];
		r->sum_residual = s - r->mean_div;
		r->last_from_trace = r->mean_div - (s - r->exponents[k - 1]);
		/* its batch means, for an error bar of its own */
		double *lm = calloc(B, sizeof(double));
		if (!lm)
			return SS_ENOMEM;
		for (size_t b = 0; b < B; b++) {
			double tb = r->block_edges[b + 1] - r->block_edges[b];
			double v = a->bsum[b * (k + 1) + k];
			for (size_t i = 0; i + 1 < k; i++)
				v -= a->bsum[b * (k + 1) + i];
			lm[b] = v / tb;
		}
		double mean;
		batch_stats(lm, r->block_edges, B, 1, T, &mean, &r->last_from_trace_se);
		free(lm);
	}
	r->max_log_spread = a->spread_max;
	r->saturated = a->spread_max > (sp->single_precision ? SS_LYAP_SPREAD_LIMIT_SINGLE
							  : SS_LYAP_SPREAD_LIMIT);
	r->ky_dim = ss_kaplan_yorke(r->exponents, k);
	r->kind = ss_lyap_classify(r->exponents, r->tolerance, k, &r->n_positive, &r->n_zero,
				   &r->n_negative);
	if (a->running)
		r->n_running = a->next_run;
	return SS_SUCCESS;
}

/* lyap_impl.h */
void
ss_lyap_kept_replay(ss_lyap_accum *a, const double *kept, long M)
{
	ss_lyap_accum_start(a, M);
	for (long j = 0; j < M; j++)
		ss_lyap_accum_add(a, j, kept + (size_t)j * (a->k + 1),
				  kept[(size_t)j * (a->k + 1) + a->k]);
}

/* lyap_impl.h */
int
ss_lyap_target_step(double **kept, size_t *kept_cap, double *live, long *next_check, long j,
		    long M, size_t k, const double *logr, double d, ss_lyap_accum *chk,
		    const ss_lyap_spec *sp, size_t n, size_t n_target, ss_lyap_result *scratch,
		    int *stop, char *msg, size_t len)
{
	*stop = 0;
	if ((size_t)j + 1 > *kept_cap) {
		size_t cap = *kept_cap ? 2 * *kept_cap : 1024;
		if (cap > (size_t)M)
			cap = (size_t)M;
		double *nk = realloc(*kept, cap * (k + 1) * sizeof(double));
		if (!nk) {
			ss_msg(msg, len, "lyapunov: out of memory for the intervals kept");
			return SS_ENOMEM;
		}
		*kept = nk;
		*kept_cap = cap;
	}
	memcpy(*kept + (size_t)j * (k + 1), logr, k * sizeof(double));
	(*kept)[(size_t)j * (k + 1) + k] = d;
	for (size_t i = 0; i < k; i++)
		live[i] += logr[i];
	if (j + 1 >= *next_check && j + 1 < M) {
		ss_lyap_kept_replay(chk, *kept, j + 1);
		int st = ss_lyap_accum_finish(chk, sp, n, scratch);
		if (st != SS_SUCCESS)
			return st;
		*stop = 1;
		for (size_t i = 0; i < n_target; i++)
			*stop &= scratch->se[i] <= sp->target_stderr;
		long nx = (long)ceil((double)(j + 1) * 1.02);
		*next_check = nx > j + 2 ? nx : j + 2;
	}
	return SS_SUCCESS;
}

/* The target's own checks of the spec (lyap_impl.h). */
int
ss_lyap_target_check(const ss_lyap_spec *sp, size_t m, long M, char *msg, size_t len)
{
	if (sp->target_stderr == 0)
		return SS_SUCCESS;
	if (!(sp->target_stderr > 0) || !isfinite(sp->target_stderr)) {
		ss_msg(msg, len, "lyapunov: target_stderr = %g must be a finite number >= 0 (0: no "
		       "target)", sp->target_stderr);
		return SS_EINVAL;
	}
	if (sp->target_count > m) {
		ss_msg(msg, len, "lyapunov: target_count = %zu must lie in [0, %zu] (the exponents "
		       "from the QR; 0: all of them)", sp->target_count, m);
		return SS_EINVAL;
	}
	if (!(sp->target_min_time >= 0) || !isfinite(sp->target_min_time)) {
		ss_msg(msg, len, "lyapunov: target_min_time = %g must be a finite number >= 0",
		       sp->target_min_time);
		return SS_EINVAL;
	}
	if (M > SS_LYAP_TARGET_MAX_INTERVALS) {
		ss_msg(msg, len, "lyapunov: with a target, t_total / dt_ortho = %ld intervals must "
		       "be at most %ld (each is kept)", M, SS_LYAP_TARGET_MAX_INTERVALS);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

int
ss_lyapunov_run(ss_stepper *base_stepper, ss_stepper *ext_stepper, const ss_tangent *tg,
		const ss_lyap_spec *sp, double t0, const double y0[],
		ss_lyap_progress_fn progress, void *data, ss_lyap_result **out,
		ss_stepper **failed_stepper, char *msg, size_t len)
{
	const ss_system *base = ss_tangent_base(tg);
	const size_t n = base->dim, k = sp->k, m = ss_lyap_spec_vectors(sp);
	long M = 0;
	int st;
	*out = NULL;
	if (failed_stepper)
		*failed_stepper = NULL;
	if ((st = ss_lyap_spec_check(sp, n, &M, msg, len)) != SS_SUCCESS)
		return st;
	if ((st = ss_lyap_target_check(sp, m, M, msg, len)) != SS_SUCCESS)
		return st;
	if (ss_tangent_k(tg) != m || ss_stepper_system(ext_stepper)->dim != n * (1 + m) + 1) {
		ss_msg(msg, len, "lyapunov: the extended stepper must integrate %zu tangent "
		       "vectors (dimension %zu)", m, n * (1 + m) + 1);
		return SS_EINVAL;
	}
	if (sp->t_transient > 0 && (!base_stepper || ss_stepper_system(base_stepper)->dim != n)) {
		ss_msg(msg, len, "lyapunov: a transient needs a stepper on the base system");
		return SS_EINVAL;
	}
	if (!isfinite(t0) || !ss_all_finite(y0, n)) {
		ss_msg(msg, len, "lyapunov: the initial time and state must be finite");
		return SS_EINVAL;
	}
	const int target = sp->target_stderr > 0;
	const size_t n_target = sp->target_count ? sp->target_count : m;
	/* at most one running estimate per interval */
	const size_t B = sp->n_blocks, dim = n * (1 + m) + 1;
	const size_t R = (long)sp->n_running > M ? (size_t)M : sp->n_running;
	ss_lyap_result *r = ss_lyap_result_alloc(n, k, B, R);
	ss_lyap_result *scratch = target ? ss_lyap_result_alloc(n, k, B, 1) : NULL;
	double *z = calloc(dim, sizeof(double));
	double *logr = calloc(k, sizeof(double));
	double *live = calloc(k, sizeof(double));   /* the running sums the progress shows */
	ss_lyap_accum acc = { .k = k, .m = m, .B = B, .R = R, .dt = sp->dt_ortho };
	acc.sum = calloc(k, sizeof(double));
	acc.sum2 = calloc(k, sizeof(double));
	acc.bsum = calloc(B * (k + 1), sizeof(double));
	ss_lyap_accum chk = acc;   /* the target's checks: their own sums, no running rows */
	chk.sum = target ? calloc(k, sizeof(double)) : NULL;
	chk.sum2 = target ? calloc(k, sizeof(double)) : NULL;
	chk.bsum = target ? calloc(B * (k + 1), sizeof(double)) : NULL;
	double *kept = NULL;   /* with a target: each interval's logr[k] and d */
	size_t kept_cap = 0;
	if (!r || !z || !logr || !live || !acc.sum || !acc.sum2 || !acc.bsum
	    || (target && (!scratch || !chk.sum || !chk.sum2 || !chk.bsum))) {
		st = SS_ENOMEM;
		ss_msg(msg, len, "lyapunov: out of memory");
		goto fail;
	}
	acc.running_t = r->running_t;
	acc.running = r->running;
	double t = t0;
	memcpy(z, y0, n * sizeof(double));
	if (sp->t_transient > 0) {
		/* in pieces of dt_ortho, as the intervals: max_steps is per piece,
		 * and an interrupt is seen within one */
		st = ss_stepper_reset(base_stepper, t0, y0);
		long pieces = (long)ceil(sp->t_transient / sp->dt_ortho - WHOLE_SLACK);
		for (long j = 1; st == SS_SUCCESS && j <= pieces; j++) {
			double tj = j == pieces ? t0 + sp->t_transient : t0 + (double)j * sp->dt_ortho;
			st = ss_stepper_advance(base_stepper, tj, &t, z);
			if (st == SS_SUCCESS && progress
			    && progress(-(t0 + sp->t_transient - tj), sp->t_total, NULL, k, data) != 0)
				st = SS_STOPPED;
		}
		if (st == SS_STOPPED) {
			st = stopped(msg, len, t);
			goto fail;
		}
		if (st != SS_SUCCESS) {
			if (failed_stepper)
				*failed_stepper = base_stepper;
			stepper_failure(msg, len, base_stepper, st, t, z, n, 0);
			goto fail;
		}
	}
	if (sp->t_transient > 0)
		ss_stepper_get_stats(base_stepper, &r->transient_stats);
	const double t_start = t;
	acc.t_start = chk.t_start = t_start;
	ss_lyap_accum_start(&acc, M);
	for (size_t c = 0; c < m; c++)
		z[n + c * n + c] = 1.0;
	if ((st = ss_stepper_reset(ext_stepper, t_start, z)) != SS_SUCCESS) {
		if (failed_stepper)
			*failed_stepper = ext_stepper;
		ss_msg(msg, len, "lyapunov: %s", ss_stepper_error(ext_stepper));
		goto fail;
	}
	/* the first check: when the window holds n_blocks intervals and
	 * target_min_time */
	long next_check = (long)B, M_done = M;
	if (target) {
		double mi = ceil(sp->target_min_time / sp->dt_ortho - WHOLE_SLACK);
		if (mi > (double)next_check)
			next_check = mi < (double)M ? (long)mi : M;
	}
	/* Counters over resets: some types zero theirs at a reset (cvode),
	 * some do not (rk4); the difference from just after each reset is the
	 * interval's work either way. */
	ss_stepper_stats st_reset, st_now, stats_acc;
	memset(&stats_acc, 0, sizeof stats_acc);
	ss_stepper_get_stats(ext_stepper, &st_reset);
	for (long j = 0; j < M; j++) {
		double t_next = t_start + (double)(j + 1) * sp->dt_ortho;
		st = ss_stepper_advance(ext_stepper, t_next, &t, z);
		if (st == SS_STOPPED) {
			st = stopped(msg, len, t);
			goto fail;
		}
		if (st != SS_SUCCESS) {
			if (failed_stepper)
				*failed_stepper = ext_stepper;
			stepper_failure(msg, len, ext_stepper, st, t, z, n, dim - n);
			goto fail;
		}
		ss_stepper_get_stats(ext_stepper, &st_now);
		stats_acc.steps += st_now.steps - st_reset.steps;
		stats_acc.rhs_evals += st_now.rhs_evals - st_reset.rhs_evals;
		stats_acc.jac_evals += st_now.jac_evals - st_reset.jac_evals;
		stats_acc.lin_setups += st_now.lin_setups - st_reset.lin_setups;
		stats_acc.err_test_fails += st_now.err_test_fails - st_reset.err_test_fails;
		stats_acc.conv_fails += st_now.conv_fails - st_reset.conv_fails;
		stats_acc.last_h = st_now.last_h;
		st = ss_ortho_qr(sp->ortho, sp->single_precision, n, m, z + n, logr);
		if (st != SS_SUCCESS) {
			ss_msg(msg, len, "lyapunov: the tangent vectors degenerated (a zero or "
			       "non-finite column) at t = %.17g, interval %ld", t, j);
			goto fail;
		}
		double d = z[dim - 1];
		if (m < k) {   /* last_from_trace: lambda_n by the sum rule */
			double s = 0;
			for (size_t i = 0; i < m; i++)
				s += logr[i];
			logr[k - 1] = d - s;
		}
		int stop = 0;
		if (!target) {
			ss_lyap_accum_add(&acc, j, logr, d);
		} else if ((st = ss_lyap_target_step(&kept, &kept_cap, live, &next_check, j, M, k,
						     logr, d, &chk, sp, n, n_target, scratch, &stop,
						     msg, len)) != SS_SUCCESS) {
			goto fail;
		}
		z[dim - 1] = 0;
		if (stop) {
			M_done = j + 1;
			r->target_reached = 1;
			break;
		}
		if (j + 1 < M) {
			if ((st = ss_stepper_reset(ext_stepper, t_next, z)) != SS_SUCCESS) {
				if (failed_stepper)
					*failed_stepper = ext_stepper;
				ss_msg(msg, len, "lyapunov: %s", ss_stepper_error(ext_stepper));
				goto fail;
			}
			ss_stepper_get_stats(ext_stepper, &st_reset);
		}
		if (progress) {
			double el = (double)(j + 1) * sp->dt_ortho;
			const double *sums = target ? live : acc.sum;
			for (size_t i = 0; i < k; i++)
				logr[i] = sums[i] / el;
			if (progress(el, sp->t_total, logr, k, data) != 0) {
				st = stopped(msg, len, t);
				goto fail;
			}
		}
	}
	if (target) {   /* the window is known now: its sums, as a run of that length */
		acc.R = (long)sp->n_running > M_done ? (size_t)M_done : sp->n_running;
		ss_lyap_kept_replay(&acc, kept, M_done);
	}
	if ((st = ss_lyap_accum_finish(&acc, sp, n, r)) != SS_SUCCESS)
		goto fail;
	r->stats = stats_acc;
	memcpy(r->y_end, z, n * sizeof(double));
	ss_lyap_result_free(scratch);
	free(z);
	free(logr);
	free(live);
	free(acc.sum);
	free(acc.sum2);
	free(acc.bsum);
	free(chk.sum);
	free(chk.sum2);
	free(chk.bsum);
	free(kept);
	*out = r;
	return SS_SUCCESS;
fail:
	ss_lyap_result_free(r);
	ss_lyap_result_free(scratch);
	free(z);
	free(logr);
	free(live);
	free(acc.sum);
	free(acc.sum2);
	free(acc.bsum);
	free(chk.sum);
	free(chk.sum2);
	free(chk.bsum);
	free(kept);
	return st;
}

int
ss_lyapunov_compute(const ss_stepper_type *type, const ss_stepper_type *ext_type,
		    const ss_stepper_config *cfg,
		    const ss_system *sys, ss_tangent_fn fused, const ss_lyap_spec *spec,
		    double t0, const double y0[], ss_lyap_progress_fn progress, void *data,
		    ss_lyap_result **out, char *msg, size_t len)
{
	*out = NULL;
	if (spec->k < 1 || spec->k > sys->dim || (spec->last_from_trace && spec->k < 2)) {
		ss_msg(msg, len, "lyapunov: k = %zu exponents must lie in [1, n = %zu]", spec->k,
		       sys->dim);
		return SS_EINVAL;
	}
	ss_tangent *tg = ss_tangent_create(sys, ss_lyap_spec_vectors(spec), fused, msg, len);
	if (!tg)
		return SS_EINVAL;
	ss_stepper *sb = NULL,
		   *se = ss_stepper_alloc(ext_type ? ext_type : type, ss_tangent_system(tg), cfg,
					  msg, len);
	if (se && spec->t_transient > 0)
		sb = ss_stepper_alloc(type, sys, cfg, msg, len);
	int st;
	if (!se || (spec->t_transient > 0 && !sb)) {
		st = SS_EINVAL;
	} else {
		st = ss_lyapunov_run(sb, se, tg, spec, t0, y0, progress, data, out, NULL, msg,
				     len);
	}
	ss_stepper_free(sb);
	ss_stepper_free(se);
	ss_tangent_free(tg);
	return st;
}
