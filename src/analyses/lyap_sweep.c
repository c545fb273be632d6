/* lyap_sweep.c -- Lyapunov spectra over a line or a grid of one or two
 * model parameters (ss_analysis.h): at each point the Lyapunov job of
 * `stickslip lyapunov` (the attractor shortcut, else the time average),
 * from the same y0, as a record of doubles for the pool, the journal and
 * the MPI ranks (ss_pool.h), so that a point is the same bytes on every
 * path.  `stickslip lyapunov-sweep` and the Python package run it. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "stickslip/ss_analysis.h"
#include "stepper_impl.h"   /* ss_msg */

size_t
ss_lyap_sweep_points(const ss_lyap_sweep_spec *sp)
{
	return sp->n[0] * (sp->two ? sp->n[1] : 1);
}

/* n[1] as the point order uses it: 1 for a line */
static size_t
n2(const ss_lyap_sweep_spec *sp)
{
	return sp->two ? sp->n[1] : 1;
}

void
ss_lyap_sweep_params(const ss_lyap_sweep_spec *sp, size_t p, ss_params *prm)
{
	*prm = sp->base;
	ss_params_set(prm, ss_params_name(sp->param[0]), sp->values[0][p / n2(sp)]);
	if (sp->two)
		ss_params_set(prm, ss_params_name(sp->param[1]), sp->values[1][p % n2(sp)]);
}

void
ss_lyap_sweep_label(const ss_lyap_sweep_spec *sp, size_t p, char *s, size_t len)
{
	int l = snprintf(s, len, "%s = %.17g", ss_params_name(sp->param[0]),
			 sp->values[0][p / n2(sp)]);
	if (sp->two && l > 0 && (size_t)l < len)
		snprintf(s + l, len - (size_t)l, ", %s = %.17g", ss_params_name(sp->param[1]),
			 sp->values[1][p % n2(sp)]);
}

int
ss_lyap_sweep_check(ss_lyap_sweep_spec *sp, char *msg, size_t len)
{
	char why[512];
	if (sp->n[0] == 0 || !sp->values[0] || (sp->two && (sp->n[1] == 0 || !sp->values[1]))) {
		ss_msg(msg, len, "lyapunov sweep: no values");
		return SS_EINVAL;
	}
	for (int a = 0; a < 1 + (sp->two != 0); a++) {
		if (sp->param[a] >= ss_params_count()) {
			ss_msg(msg, len, "lyapunov sweep: param[%d] = %zu must be a parameter's index "
			       "(< %zu)", a, sp->param[a], ss_params_count());
			return SS_EINVAL;
		}
		for (size_t i = 0; i < sp->n[a]; i++) {
			ss_params q = sp->base;
			if (ss_params_set_msg(&q, ss_params_name(sp->param[a]), sp->values[a][i], why,
					      sizeof why) != SS_SUCCESS) {
				ss_msg(msg, len, "lyapunov sweep: values%d[%zu]: %s", a + 1, i, why);
				return SS_EINVAL;
			}
		}
	}
	if (sp->two && sp->param[0] == sp->param[1]) {
		ss_msg(msg, len, "lyapunov sweep: the two parameters must differ (both %s)",
		       ss_params_name(sp->param[0]));
		return SS_EINVAL;
	}
	if (sp->threads < 1) {
		ss_msg(msg, len, "lyapunov sweep: threads = %d must be >= 1", sp->threads);
		return SS_EINVAL;
	}
	if (!ss_all_finite(sp->y0, SS_MODEL_DIM)) {
		ss_msg(msg, len, "lyapunov sweep: y0 must be finite");
		return SS_EINVAL;
	}
	for (size_t i = 0; i < ss_params_count(); i++) {
		ss_params q = sp->base;
		if (i != sp->param[0] && !(sp->two && i == sp->param[1])
		    && ss_params_set_msg(&q, ss_params_name(i), ss_params_get(&sp->base, i), why,
					 sizeof why) != SS_SUCCESS) {
			ss_msg(msg, len, "lyapunov sweep: %s", why);
			return SS_EINVAL;
		}
	}
	return ss_lyap_job_check(&sp->job, msg, len);
}

typedef struct {
	ss_pool_poll_fn poll;
	void *poll_data;
} poll_ctx;

static int
on_interval(double done, double total, const double *running, size_t k, void *data)
{
	poll_ctx *pc = data;
	(void)done; (void)total; (void)running; (void)k;
	return pc->poll && pc->poll(pc->poll_data);   /* non-zero: SS_STOPPED (ss_common.h) */
}

static int
on_search(double t, double t_end, long candidates, void *data)
{
	poll_ctx *pc = data;
	(void)t; (void)t_end; (void)candidates;
	return pc->poll && pc->poll(pc->poll_data);
}

/* The steppers' own hook (ss_stepper_config.stop): polled every
 * SS_STOP_POLL_STEPS steps, so that a point whose steps come slowly -- a
 * search trajectory that never crosses the section, a transient far off
 * scale -- is abandoned as soon as the pool asks, not at its next crossing
 * or interval. */
static int
on_steps(void *data)
{
	poll_ctx *pc = data;
	return pc->poll && pc->poll(pc->poll_data);
}

static double
thread_cpu(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void
fill_nan(double *rec, size_t k)
{
	for (size_t i = 0; i < SS_LYAP_SWEEP_RECORD_LEN(k); i++)
		rec[i] = NAN;
}

/* The attractor shortcut for one point: 1 when it found one (rec filled
 * but for its index and CPU), 0 when not (the time average follows),
 * SS_STOPPED (the poll said to abandon it), or a negative status with the
 * reason in emsg. */
static int
orbit_point(const ss_lyap_job *job, ss_params *prm, const double y0[], double *rec, char *emsg,
	    size_t elen)
{
	size_t k = job->spec.k;
	ss_orbit_result *o = NULL;
	int st = ss_lyap_job_search(job, prm, y0, &o, emsg, elen);
	if (st != SS_SUCCESS || o->kind == SS_ORBIT_NONE) {
		ss_orbit_result_free(o);
		return st == SS_SUCCESS ? 0 : st;
	}
	fill_nan(rec, k);
	rec[SS_LSW_STATUS] = SS_SUCCESS;
	rec[SS_LSW_KIND] = o->lyap_kind;
	rec[SS_LSW_NPOS] = o->n_positive;
	rec[SS_LSW_NZERO] = o->n_zero;
	rec[SS_LSW_NNEG] = o->n_negative;
	rec[SS_LSW_KY] = o->ky_dim;
	rec[SS_LSW_DIV] = o->mean_div;
	rec[SS_LSW_DIV_SE] = 0;     /* exact, up to the error bars */
	rec[SS_LSW_SUMRES] = 0;     /* lambda_n is the sum rule's, or the eigenvalues' sum */
	rec[SS_LSW_SAT] = 0;
	rec[SS_LSW_STEPS] = (double)o->stats.steps;
	rec[SS_LSW_RHS] = (double)o->stats.rhs_evals;
	rec[SS_LSW_HOW] = o->kind;
	rec[SS_LSW_STOP] = 0;       /* SS_LSW_TAVG stays NaN: no time average */
	memcpy(rec + SS_LSW_YEND, o->y_end, SS_MODEL_DIM * sizeof(double));
	memcpy(rec + SS_LSW_EXP, o->exponents, k * sizeof(double));
	memcpy(rec + SS_LSW_EXP + k, o->error, k * sizeof(double));
	memcpy(rec + SS_LSW_EXP + 2 * k, o->tolerance, k * sizeof(double));
	ss_orbit_result_free(o);
	return 1;
}

/* The messages' room: a label of two %.17g values and the status name
 * beside the library's message, within the pool's SS_POOL_MSG. */
#define EMSG_LEN (SS_POOL_MSG - 128)

int
ss_lyap_sweep_point(const ss_lyap_sweep_spec *sp, size_t p, double *rec, char *msg, size_t len,
		    ss_pool_poll_fn poll, void *poll_data)
{
	ss_lyap_job job = sp->job;
	size_t k = job.spec.k;
	ss_params prm;
	ss_lyap_sweep_params(sp, p, &prm);
	poll_ctx pc = { poll, poll_data };
	job.progress = on_interval;
	job.search_progress = on_search;
	job.progress_data = &pc;
	if (!job.cfg.stop) {   /* the caller's own hook, if any, stays */
		job.cfg.stop = on_steps;
		job.cfg.stop_data = &pc;
	}
	char emsg[EMSG_LEN], label[128];
	emsg[0] = '\0';
	double c0 = thread_cpu();
	if (job.attractor) {
		int so = orbit_point(&job, &prm, sp->y0, rec, emsg, sizeof emsg);
		if (so == SS_STOPPED)
			return SS_POOL_ABANDONED;
		if (so == 1) {   /* found: the record is filled */
			rec[SS_LSW_INDEX] = (double)p;
			rec[SS_LSW_CPU] = thread_cpu() - c0;
			ss_msg(msg, len, "%s", "");
			return SS_SUCCESS;
		}
		if (so < 0) {
			ss_lyap_sweep_label(sp, p, label, sizeof label);
			fill_nan(rec, k);
			rec[SS_LSW_INDEX] = (double)p;
			rec[SS_LSW_STATUS] = so;
			rec[SS_LSW_CPU] = thread_cpu() - c0;
			ss_msg(msg, len, "%s: attractor search: %s (%s)", label, emsg, ss_status_name(so));
			return so == SS_EINVAL ? SS_EINVAL : SS_SUCCESS;
		}
	}
	ss_lyap_result *r = NULL;
	int st = ss_lyap_job_average(&job, &prm, sp->y0, &r, emsg, sizeof emsg);
	double cpu = thread_cpu() - c0;
	if (st == SS_STOPPED) {
		ss_lyap_result_free(r);
		return SS_POOL_ABANDONED;
	}
	fill_nan(rec, k);
	rec[SS_LSW_INDEX] = (double)p;
	rec[SS_LSW_STATUS] = st;
	rec[SS_LSW_CPU] = cpu;
	ss_msg(msg, len, "%s", "");
	if (st == SS_SUCCESS) {
		rec[SS_LSW_KIND] = r->kind;
		rec[SS_LSW_NPOS] = r->n_positive;
		rec[SS_LSW_NZERO] = r->n_zero;
		rec[SS_LSW_NNEG] = r->n_negative;
		rec[SS_LSW_KY] = r->ky_dim;
		rec[SS_LSW_DIV] = r->mean_div;
		rec[SS_LSW_DIV_SE] = r->mean_div_se;
		rec[SS_LSW_SUMRES] = r->sum_residual;
		rec[SS_LSW_SPREAD] = r->max_log_spread;
		rec[SS_LSW_SAT] = r->saturated;
		rec[SS_LSW_STEPS] = (double)(r->stats.steps + r->transient_stats.steps);
		rec[SS_LSW_RHS] = (double)(r->stats.rhs_evals + r->transient_stats.rhs_evals);
		rec[SS_LSW_HOW] = SS_ORBIT_NONE;
		rec[SS_LSW_TAVG] = r->t_end - r->t_start;
		rec[SS_LSW_STOP] = r->target_reached;
		memcpy(rec + SS_LSW_YEND, r->y_end, SS_MODEL_DIM * sizeof(double));
		memcpy(rec + SS_LSW_EXP, r->exponents, k * sizeof(double));
		memcpy(rec + SS_LSW_EXP + k, r->se, k * sizeof(double));
		memcpy(rec + SS_LSW_EXP + 2 * k, r->tolerance, k * sizeof(double));
		ss_lyap_result_free(r);
		return SS_SUCCESS;
	}
	ss_lyap_result_free(r);
	ss_lyap_sweep_label(sp, p, label, sizeof label);
	const char *e = strncmp(emsg, "lyapunov: ", 10) == 0 ? emsg + 10 : emsg;
	ss_msg(msg, len, "%s: %s (%s)", label, e, ss_status_name(st));
	/* a spec the checks let through would fail at every point: stop */
	return st == SS_EINVAL ? SS_EINVAL : SS_SUCCESS;
}

/* ss_pool_compute_fn: point i into its record. */
static int
pool_compute(size_t i, double *rec, char *msg, ss_pool_poll_fn poll, void *poll_data, void *ctx)
{
	return ss_lyap_sweep_point(ctx, i, rec, msg, SS_POOL_MSG, poll, poll_data);
}

/* The caller's hooks under the pool's (whose stop gets the pool's data,
 * as ss_sweep_run's): a non-zero return of either stops the run. */
typedef struct {
	ss_pool_done_fn done;
	int (*stop)(void *data);
	void *data;
} hooks;

static int
pool_done(const double *rec, const char *msg, void *data)
{
	hooks *k = data;
	return k->done(rec, msg, k->data) ? SS_POOL_STOPPED : 0;
}

static int
pool_stop(void *data)
{
	hooks *k = data;
	return k->stop(k->data);
}

int
ss_lyap_sweep_run(const ss_lyap_sweep_spec *sp, const unsigned char *todo, ss_pool_done_fn done,
		  int (*stop)(void *data), void *data, char *msg, size_t len)
{
	if (!done || sp->threads < 1) {
		ss_msg(msg, len, "lyapunov sweep: no done function, or threads < 1");
		return SS_EINVAL;
	}
	hooks k = { done, stop, data };
	ss_pool_spec f = {
		.n = ss_lyap_sweep_points(sp), .rec_len = SS_LYAP_SWEEP_RECORD_LEN(sp->job.spec.k),
		.todo = todo, .threads = sp->threads, .compute = pool_compute, .ctx = (void *)sp,
		.done = pool_done, .data = &k, .stop = stop ? pool_stop : NULL, .fingerprint = NULL,
	};
	int r = ss_pool_run(&f, msg, len);
	return r == SS_POOL_STOPPED ? SS_STOPPED : r;
}

void
ss_lyap_sweep_decode(size_t k, size_t npts, const double *records, const ss_lyap_sweep_fields *f)
{
	size_t rl = SS_LYAP_SWEEP_RECORD_LEN(k);
	for (size_t p = 0; p < npts; p++) {
		const double *rec = records + p * rl;
		long status = (long)rec[SS_LSW_STATUS];
		int ok = status == SS_SUCCESS;
#define LONGF(field, slot) if (f->field) f->field[p] = ok ? (long)rec[slot] : -1
		if (f->status)
			f->status[p] = status;
		LONGF(kind, SS_LSW_KIND);
		LONGF(n_positive, SS_LSW_NPOS);
		LONGF(n_zero, SS_LSW_NZERO);
		LONGF(n_negative, SS_LSW_NNEG);
		LONGF(saturated, SS_LSW_SAT);
		LONGF(steps, SS_LSW_STEPS);
		LONGF(attractor, SS_LSW_HOW);
		LONGF(stopped_by_target, SS_LSW_STOP);
#undef LONGF
#define DBLF(field, slot) if (f->field) f->field[p] = rec[slot]
		DBLF(cpu_seconds, SS_LSW_CPU);
		DBLF(ky_dim, SS_LSW_KY);
		DBLF(mean_divergence, SS_LSW_DIV);
		DBLF(mean_divergence_stderr, SS_LSW_DIV_SE);
		DBLF(sum_rule_residual, SS_LSW_SUMRES);
		DBLF(max_log_spread, SS_LSW_SPREAD);
		DBLF(t_averaged, SS_LSW_TAVG);
#undef DBLF
		if (f->y_end)
			memcpy(f->y_end + p * SS_MODEL_DIM, rec + SS_LSW_YEND, SS_MODEL_DIM * sizeof(double));
		if (f->exponents)
			memcpy(f->exponents + p * k, rec + SS_LSW_EXP, k * sizeof(double));
		if (f->std_error)
			memcpy(f->std_error + p * k, rec + SS_LSW_EXP + k, k * sizeof(double));
		if (f->zero_band)
			memcpy(f->zero_band + p * k, rec + SS_LSW_EXP + 2 * k, k * sizeof(double));
		/* the largest finite exponent and its error bar */
		double lmax = NAN, lmax_se = NAN;
		for (size_t i = 0; i < k; i++) {
			double e = rec[SS_LSW_EXP + i];
			if (isfinite(e) && !(e <= lmax)) {
				lmax = e;
				lmax_se = rec[SS_LSW_EXP + k + i];
			}
		}
		if (f->lambda_max)
			f->lambda_max[p] = lmax;
		if (f->lambda_max_stderr)
			f->lambda_max_stderr[p] = lmax_se;
	}
}
