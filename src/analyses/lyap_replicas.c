/* lyap_replicas.c -- the Lyapunov spectrum's error bars from independent
 * realizations (ss_lyapunov.h, "replicas"; issue 16).
 *
 * Replica r (0-based) is ss_lyapunov_compute's run (the limit's type:
 * ss_nonsmooth_lyapunov's) from y0 with
 * y0[component] += step (r + 1), each with its own transient.  The R runs
 * are independent problems, so they go to the library's pool (ss_pool.h),
 * each result stored in its own slot by its worker and pooled in index
 * order once all are done: the result is the same bits whatever the
 * number of threads.  Pooled, for each exponent x and for <tr J>:
 *
 *   mean      x = (1 / R) sum_r x_r
 *   mean_se   s / sqrt(R),  s^2 = sum_r (x_r - x)^2 / (R - 1)
 *   batch_se  sqrt(sum_r se_r^2) / R   (the SE of x if each run's batch
 *             means se_r were right)
 *   ratio     mean_se / batch_se
 *   t95       Student's t quantile 0.975 at R - 1 degrees of freedom
 *             (gsl_cdf_tdist_Pinv): x +- t95 mean_se is a 95 % interval
 *             for normal x_r (a run's exponents are means of ~1e4 nearly
 *             independent intervals: normal to a good approximation).
 *
 * Why: on the sliding model at V0 = 0.01 the batch means of a window of
 * 1e5 are 1.8x too small (32 realizations, data/lyap_chart/
 * calib_T1e5_v0.01.txt) because of episodes of ~2e4 tau in a second
 * regime, longer than any batch; independent runs do not share them.
 * Cost: R runs, transients included, spread over the threads.
 */
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stickslip/ss_lyapunov.h"
#include "stickslip/ss_nonsmooth.h"
#include "stickslip/ss_pool.h"
#include "lyap_impl.h"
#include "stepper_impl.h"   /* ss_msg */

/* The most worker threads, as the CLI's sweeps. */
#define MAX_THREADS 1024

void
ss_lyap_replica_y0(const ss_lyap_replica_spec *rs, size_t n, const double y0[], size_t r,
		   double y[])
{
	memcpy(y, y0, n * sizeof(double));
	y[rs->component] += rs->step * (double)(r + 1);
}

void
ss_lyap_replicas_free(ss_lyap_replicas *r)
{
	if (!r)
		return;
	double **arrays[] = {
		&r->y0, &r->exponents, &r->se, &r->second_half, &r->mean_div, &r->mean_div_se,
		&r->sum_residual, &r->max_log_spread, &r->y_end, &r->cpu_seconds, &r->mean,
		&r->mean_se, &r->batch_se, &r->ratio, &r->second_half_mean, &r->tolerance,
	};
	for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
		free(*arrays[i]);
	free(r);
}

static ss_lyap_replicas *
replicas_alloc(size_t R, size_t n, size_t k)
{
	ss_lyap_replicas *r = calloc(1, sizeof *r);
	if (!r)
		return NULL;
	r->replicas = R;
	r->n = n;
	r->k = k;
	struct { double **p; size_t count; } a[] = {
		{ &r->y0, R * n }, { &r->exponents, R * k }, { &r->se, R * k },
		{ &r->second_half, R * k }, { &r->mean_div, R }, { &r->mean_div_se, R },
		{ &r->sum_residual, R }, { &r->max_log_spread, R }, { &r->y_end, R * n },
		{ &r->cpu_seconds, R }, { &r->mean, k }, { &r->mean_se, k }, { &r->batch_se, k },
		{ &r->ratio, k }, { &r->second_half_mean, k }, { &r->tolerance, k },
	};
	for (size_t i = 0; i < sizeof a / sizeof a[0]; i++) {
		if (!(*a[i].p = calloc(a[i].count, sizeof(double)))) {
			ss_lyap_replicas_free(r);
			return NULL;
		}
	}
	return r;
}

typedef struct {
	const ss_stepper_type *type, *ext_type;
	const ss_stepper_config *cfg;
	const ss_system *sys;
	ss_tangent_fn fused;
	const ss_lyap_spec *spec;
	double t0;
	const double *y0;
	const ss_lyap_replica_spec *rs;
	ss_lyap_result **res;   /* [R]: slot r written by replica r's worker only */
	double *cpu;            /* [R], the same */
	size_t finished;        /* the owner's */
} job_ctx;

typedef struct {
	ss_pool_poll_fn poll;
	void *poll_data;
} poll_ctx;

/* ss_lyap_progress_fn: the pool's poll, once per interval (and per
 * dt_ortho of the transient). */
static int
on_interval(double done, double total, const double *running, size_t k, void *data)
{
	poll_ctx *pc = data;
	(void)done; (void)total; (void)running; (void)k;
	return pc->poll && pc->poll(pc->poll_data);   /* non-zero: SS_STOPPED */
}

static double
thread_cpu(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The room for a replica's message within the pool's, beside its label. */
#define EMSG_LEN (SS_POOL_MSG - 96)

/* ss_pool_compute_fn: replica i into its slot; the record is its index
 * and status. */
static int
compute(size_t i, double *rec, char *msg, ss_pool_poll_fn poll, void *poll_data, void *data)
{
	job_ctx *c = data;
	size_t n = c->sys->dim;
	double *y = malloc(n * sizeof(double));
	if (!y) {
		ss_msg(msg, SS_POOL_MSG, "lyapunov replicas: out of memory");
		return SS_ENOMEM;
	}
	ss_lyap_replica_y0(c->rs, n, c->y0, i, y);
	poll_ctx pc = { poll, poll_data };
	char emsg[EMSG_LEN];
	emsg[0] = '\0';
	double c0 = thread_cpu();
	int st = ss_stepper_type_has(c->type, SS_STEPPER_NONSMOOTH)
		 /* the limit's own time average (its system's params are the model's) */
		 ? ss_nonsmooth_lyapunov(c->sys->params, c->cfg, c->spec, y, on_interval, &pc,
					 &c->res[i], NULL, emsg, sizeof emsg)
		 : ss_lyapunov_compute(c->type, c->ext_type, c->cfg, c->sys, c->fused, c->spec,
				       c->t0, y, on_interval, &pc, &c->res[i], emsg, sizeof emsg);
	c->cpu[i] = thread_cpu() - c0;
	rec[0] = (double)i;
	rec[1] = st;
	double yc = y[c->rs->component];
	free(y);
	if (st == SS_SUCCESS) {
		msg[0] = '\0';
		return 0;
	}
	ss_lyap_result_free(c->res[i]);
	c->res[i] = NULL;
	if (st == SS_STOPPED) {
		if (poll && poll(poll_data))
			return SS_POOL_ABANDONED;
		/* a stepper's own stop hook (cfg->stop): the caller's, stop the job */
		ss_msg(msg, SS_POOL_MSG, "lyapunov replicas: replica %zu stopped", i);
		return SS_STOPPED;
	}
	ss_msg(msg, SS_POOL_MSG, "replica %zu (y0[%zu] = %.17g): %s", i, c->rs->component, yc,
	       emsg);
	/* every failure is the job's: the replicas' statistics need them all */
	return st;
}

static int
on_done(const double *rec, const char *msg, void *data)
{
	job_ctx *c = data;
	(void)msg;
	c->finished++;
	if (c->rs->done
	    && c->rs->done((size_t)rec[0], c->finished, c->rs->replicas, c->rs->data))
		return SS_STOPPED;   /* the owner's code: differs from SS_POOL_STOPPED */
	return 0;
}

static int
on_stop(void *data)
{
	job_ctx *c = data;
	return c->rs->stop(c->rs->data);
}

/* mean, s / sqrt(R), sqrt(sum se^2) / R and their ratio of x[r * stride]
 * and se[r * stride], r = 0 .. R-1, summed in index order. */
static void
pool_stats(const double *x, const double *se, size_t R, size_t stride, double *mean,
	   double *mean_se, double *batch_se, double *ratio)
{
	double s = 0, v = 0, b = 0;
	for (size_t r = 0; r < R; r++)
		s += x[r * stride];
	double m = s / (double)R;
	for (size_t r = 0; r < R; r++) {
		double d = x[r * stride] - m;
		v += d * d;
		b += se[r * stride] * se[r * stride];
	}
	*mean = m;
	*mean_se = sqrt(v / (double)(R - 1) / (double)R);
	*batch_se = sqrt(b) / (double)R;
	*ratio = *batch_se > 0 ? *mean_se / *batch_se : NAN;
}

static void
stats_add(ss_stepper_stats *a, const ss_stepper_stats *b)
{
	a->steps += b->steps;
	a->rhs_evals += b->rhs_evals;
	a->jac_evals += b->jac_evals;
	a->lin_setups += b->lin_setups;
	a->err_test_fails += b->err_test_fails;
	a->conv_fails += b->conv_fails;
	a->last_h = b->last_h;
}

/* The replicas' results into out, and the pooled values. */
static void
pool_results(ss_lyap_result *const *res, const ss_lyap_replica_spec *rs, double z,
	     const double y0[], const double *cpu, ss_lyap_replicas *o)
{
	size_t R = o->replicas, n = o->n, k = o->k;
	o->n_blocks = res[0]->n_blocks;
	o->t_start = res[0]->t_start;
	o->t_end = res[0]->t_end;
	o->intervals = res[0]->intervals;
	o->saturated = 0;
	o->max_log_spread_max = -INFINITY;
	o->cpu_total = 0;
	memset(&o->stats, 0, sizeof o->stats);
	memset(&o->transient_stats, 0, sizeof o->transient_stats);
	double sr = 0;
	for (size_t r = 0; r < R; r++) {
		const ss_lyap_result *a = res[r];
		ss_lyap_replica_y0(rs, n, y0, r, o->y0 + r * n);
		memcpy(o->exponents + r * k, a->exponents, k * sizeof(double));
		memcpy(o->se + r * k, a->se, k * sizeof(double));
		memcpy(o->second_half + r * k, a->second_half, k * sizeof(double));
		memcpy(o->y_end + r * n, a->y_end, n * sizeof(double));
		o->mean_div[r] = a->mean_div;
		o->mean_div_se[r] = a->mean_div_se;
		o->sum_residual[r] = a->sum_residual;
		o->max_log_spread[r] = a->max_log_spread;
		o->cpu_seconds[r] = cpu[r];
		o->cpu_total += cpu[r];
		o->max_log_spread_max = fmax(o->max_log_spread_max, a->max_log_spread);
		o->saturated |= a->saturated;
		sr += a->sum_residual;
		stats_add(&o->stats, &a->stats);
		stats_add(&o->transient_stats, &a->transient_stats);
	}
	o->sum_residual_mean = sr / (double)R;
	for (size_t i = 0; i < k; i++) {
		double shm = 0;
		for (size_t r = 0; r < R; r++)
			shm += o->second_half[r * k + i];
		o->second_half_mean[i] = shm / (double)R;
		pool_stats(o->exponents + i, o->se + i, R, k, &o->mean[i], &o->mean_se[i],
			   &o->batch_se[i], &o->ratio[i]);
		o->tolerance[i] = z * o->mean_se[i] + fabs(o->mean[i] - o->second_half_mean[i]);
		if (isinf(o->mean[i])) {
			/* the limit's lambda_8 = -inf (a stick's projection): exact, no spread */
			o->mean_se[i] = o->batch_se[i] = o->tolerance[i] = 0;
			o->ratio[i] = NAN;
		}
	}
	pool_stats(o->mean_div, o->mean_div_se, R, 1, &o->div, &o->div_se, &o->div_batch_se,
		   &o->div_ratio);
	o->t95 = gsl_cdf_tdist_Pinv(0.975, (double)(R - 1));
	o->ky_dim = ss_kaplan_yorke(o->mean, k);
	o->kind = ss_lyap_classify(o->mean, o->tolerance, k, &o->n_positive, &o->n_zero,
				   &o->n_negative);
}

static int
check_replicas(const ss_lyap_replica_spec *rs, const ss_system *sys, const ss_lyap_spec *spec,
	       const double y0[], char *msg, size_t len)
{
	if (!rs) {
		ss_msg(msg, len, "lyapunov replicas: no replica spec");
		return SS_EINVAL;
	}
	if (rs->replicas < 2 || rs->replicas > SS_LYAP_REPLICAS_MAX) {
		ss_msg(msg, len, "lyapunov replicas: replicas = %zu must lie in 2..%d (a spread "
		       "needs two)", rs->replicas, SS_LYAP_REPLICAS_MAX);
		return SS_EINVAL;
	}
	if (rs->threads < 1 || rs->threads > MAX_THREADS) {
		ss_msg(msg, len, "lyapunov replicas: threads = %d must lie in 1..%d", rs->threads,
		       MAX_THREADS);
		return SS_EINVAL;
	}
	if (rs->component >= sys->dim) {
		ss_msg(msg, len, "lyapunov replicas: component = %zu must be a state index (< n = "
		       "%zu)", rs->component, sys->dim);
		return SS_EINVAL;
	}
	if (!isfinite(rs->step) || rs->step == 0) {
		ss_msg(msg, len, "lyapunov replicas: step = %g must be a finite number != 0",
		       rs->step);
		return SS_EINVAL;
	}
	if (spec->target_stderr != 0) {
		ss_msg(msg, len, "lyapunov replicas: target_stderr = %g must be 0 (each replica "
		       "would stop on its own batch means, the error bars the replicas replace)",
		       spec->target_stderr);
		return SS_EINVAL;
	}
	if (!ss_all_finite(y0, sys->dim)
	    || !isfinite(y0[rs->component] + rs->step * (double)rs->replicas)) {
		ss_msg(msg, len, "lyapunov replicas: y0 and every replica's initial state must be "
		       "finite");
		return SS_EINVAL;
	}
	long M;
	return ss_lyap_spec_check(spec, sys->dim, &M, msg, len);
}

int
ss_lyapunov_replicas(const ss_stepper_type *type, const ss_stepper_type *ext_type,
		     const ss_stepper_config *cfg, const ss_system *sys, ss_tangent_fn fused,
		     const ss_lyap_spec *spec, double t0, const double y0[],
		     const ss_lyap_replica_spec *rs, ss_lyap_replicas **out, char *msg, size_t len)
{
	*out = NULL;
	int st = check_replicas(rs, sys, spec, y0, msg, len);
	if (st != SS_SUCCESS)
		return st;
	size_t R = rs->replicas;
	ss_lyap_result **res = calloc(R, sizeof *res);
	double *cpu = calloc(R, sizeof(double));
	ss_lyap_replicas *o = replicas_alloc(R, sys->dim, spec->k);
	if (!res || !cpu || !o) {
		free(res);
		free(cpu);
		ss_lyap_replicas_free(o);
		ss_msg(msg, len, "lyapunov replicas: out of memory");
		return SS_ENOMEM;
	}
	job_ctx c = {
		.type = type, .ext_type = ext_type, .cfg = cfg, .sys = sys, .fused = fused,
		.spec = spec, .t0 = t0, .y0 = y0, .rs = rs, .res = res, .cpu = cpu,
	};
	ss_pool_spec f = {
		.n = R, .rec_len = 2, .todo = NULL, .threads = rs->threads, .compute = compute,
		.ctx = &c, .done = on_done, .data = &c, .stop = rs->stop ? on_stop : NULL,
		.fingerprint = NULL,
	};
	st = ss_pool_run(&f, msg, len);
	if (st == SS_SUCCESS) {
		pool_results(res, rs, spec->z, y0, cpu, o);
		*out = o;
		o = NULL;
	} else if (st == SS_POOL_STOPPED || st == SS_STOPPED) {
		ss_msg(msg, len, "lyapunov replicas: stopped after %zu of %zu replicas", c.finished,
		       R);
		st = SS_STOPPED;
	}
	for (size_t r = 0; r < R; r++)
		ss_lyap_result_free(res[r]);
	free(res);
	free(cpu);
	ss_lyap_replicas_free(o);
	return st;
}
