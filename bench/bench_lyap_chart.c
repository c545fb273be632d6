/* bench_lyap_chart.c -- a work-precision chart for Lyapunov spectra on the
 * chaotic rows of Table 1, and a check of the error bars' calibration
 * (issue 16, item 1).
 *
 * Chart (the default mode).  At V0 = 0.001, 0.002, 0.004, 0.01:
 *   reference  the paper's method (RK4 h = 0.001, classical Gram-Schmidt
 *              every 0.5, 8 vectors) at the paper's T = 1e5 after 1e4 from
 *              zero; computed once and kept in a CSV file (--ref FILE: read
 *              when it exists, else computed and written there);
 *   candidates every tangent-capable method at several tolerances,
 *              dt-ortho and numbers of vectors, at T = --t (default 2e4)
 *              after 1e4 from zero.
 * For each candidate and row the deviation of lambda_i from the reference
 * in combined standard errors,
 *   d_i = (lambda_i - lambda_i,ref) / sqrt(se_i^2 + se_i,ref^2),
 * the two being independent samples of the attractor (a chaotic
 * trajectory forgets its start within ~2e3 of the 1e4 transient, and two
 * methods' trajectories part within the same time).  With no bias each d_i
 * is ~N(0, 1) (a t with 31 degrees of freedom: batch means over 32
 * batches), so over the 7 exponents of a row max |d| is ~2.5 at worst one
 * time in ten and rms d ~1.  d_trace does the same for the mean divergence
 * <tr J> (a statistic of the trajectory alone, which shows a wrong
 * trajectory before the exponents do) and d_8 for lambda_8 by the sum rule.
 * Why this scale: the references cost ~50-80 s each (the paper's method, a
 * fixed step), the candidates 1-25 s at T = 2e4, so the whole chart is
 * ~12 min of CPU (~6 min wall on 2 free threads); the candidates' error bars
 * at 2e4 are sqrt(5) times the references', so a bias shows once it
 * exceeds ~3 sqrt(6) = 7 reference standard errors: a screen for the
 * gross biases (the CVODE rtol 1e-8 lambda_7 at V0 = 0.01 was
 * ~8 of them); the chosen method is then checked at the paper's T side by
 * side with the paper's method (bench_lyapunov --chaotic).
 *
 * Calibration (--calib).  At V0 = 0.002 and 0.01, N (default 24)
 * realizations from the initial states X1(0) = 1e-4 (r + 1), the rest zero,
 * each over T = --t after 1e4, with one candidate (--only NAME): for each
 * exponent the spread of z = (lambda_i - pooled mean) / se_i over the
 * realizations, sqrt(sum z^2 / (N - 1)), which is ~1 when the error bars
 * are right (1.03 for a t with 31 degrees of freedom), and the same with
 * the standard errors from 16 and 8 batches (pairs and quadruples of the
 * 32 merged: when the 32-batch error is optimistic because the batches
 * are too short, the longer batches give larger errors and a spread closer
 * to 1), and the lag-1 autocorrelation of the 32 batch means.
 *
 * CPU time is per thread (CLOCK_THREAD_CPUTIME_ID): two worker threads do
 * not charge each other, and under a loaded machine the ratios measured in
 * one run stay fair.
 *
 *   bench_lyap_chart [--ref FILE] [--csv FILE] [--t T] [--threads N]
 *                    [--rows 0.002,0.01] [--only SUBSTRING,SUBSTRING,...]
 *   bench_lyap_chart --calib [--only NAME] [--t T] [--n N] [--rows ...]
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/stickslip.h"
#include "bench_util.h"

#define NE SS_MODEL_DIM
#define MAXROWS 8
#define T_REF 1e5
#define T_TRANSIENT 1e4

typedef struct {
	const char *name;
	const char *base;       /* stepper type name of the transient */
	const char *ext;        /* of the tangent system (NULL: ss_stepper_type_tangent) */
	double rtol;            /* 0: fixed step */
	double h;
	double dt;
	int last_trace;         /* 7 vectors, lambda_8 by the sum rule */
} config;

/* The paper's method first: the reference, and a candidate at the
 * candidates' T (its d are the chart's null: the same method, only the
 * sample differs). */
static const config PAPER = { "rk4 h=1e-3 cgs/0.5 8qr (paper)", "rk4", NULL, 0, 1e-3, 0.5, 0 };

/* ext NULL: the base type's tangent type (cvode: cvode-block; dopri5-exp,
 * expo4, expo5: their -tangent types, each tangent vector's error relative
 * to its own size); the types named twice run the generic type on the
 * extended system (GSL's componentwise norm).  Left out: rodas4 (on the
 * extended system its Jacobian leaves out the second-derivative blocks,
 * which a Rosenbrock method cannot absorb: 321 s of CPU for 300 of tau,
 * 7.9e6 steps, at rtol 1e-8) and arkode-esdirk (its dense Newton on the
 * extended system: 7 ms of CPU per unit of tau, 17x the paper's method). */
static const config CONFIGS[] = {
	{ "rk4 h=1e-3 cgs/0.5 8qr (paper)", "rk4", NULL, 0, 1e-3, 0.5, 0 },
	{ "rk4 h=1e-3 cgs/10 7+tr", "rk4", NULL, 0, 1e-3, 10, 1 },
	{ "rk4 h=2e-3 cgs/10 7+tr", "rk4", NULL, 0, 2e-3, 10, 1 },
	{ "cvode-block 1e-6 cgs/10 7+tr", "cvode", NULL, 1e-6, 1e-3, 10, 1 },
	{ "cvode-block 1e-7 cgs/10 7+tr", "cvode", NULL, 1e-7, 1e-3, 10, 1 },
	{ "cvode-block 1e-8 cgs/10 7+tr", "cvode", NULL, 1e-8, 1e-3, 10, 1 },
	{ "cvode-block 1e-9 cgs/10 7+tr", "cvode", NULL, 1e-9, 1e-3, 10, 1 },
	{ "cvode-block 1e-10 cgs/10 7+tr", "cvode", NULL, 1e-10, 1e-3, 10, 1 },
	{ "cvode-block 1e-9 cgs/50 7+tr", "cvode", NULL, 1e-9, 1e-3, 50, 1 },
	{ "cvode-block 1e-8 cgs/0.5 8qr", "cvode", NULL, 1e-8, 1e-3, 0.5, 0 },
	{ "dopri5 1e-8 cgs/10 7+tr", "dopri5", NULL, 1e-8, 1e-3, 10, 1 },
	{ "rkck 1e-8 cgs/10 7+tr", "rkck", NULL, 1e-8, 1e-3, 10, 1 },
	{ "rk8pd 1e-9 cgs/10 7+tr", "rk8pd", NULL, 1e-9, 1e-3, 10, 1 },
	{ "expo5 (componentwise) 1e-7 cgs/10", "expo5", "expo5", 1e-7, 1e-3, 10, 1 },
	{ "dopri5-exp (componentwise) 1e-7", "dopri5-exp", "dopri5-exp", 1e-7, 1e-3, 10, 1 },
	{ "expo4-tangent 1e-7 cgs/10 7+tr", "expo4", NULL, 1e-7, 1e-3, 10, 1 },
	{ "expo4-tangent 1e-8 cgs/10 7+tr", "expo4", NULL, 1e-8, 1e-3, 10, 1 },
	{ "expo5-tangent 1e-6 cgs/10 7+tr", "expo5", NULL, 1e-6, 1e-3, 10, 1 },
	{ "expo5-tangent 1e-7 cgs/10 7+tr", "expo5", NULL, 1e-7, 1e-3, 10, 1 },
	{ "expo5-tangent 1e-8 cgs/10 7+tr", "expo5", NULL, 1e-8, 1e-3, 10, 1 },
	{ "expo5-tangent 1e-9 cgs/10 7+tr", "expo5", NULL, 1e-9, 1e-3, 10, 1 },
	{ "dopri5-exp-tangent 1e-5 cgs/10 7+tr", "dopri5-exp", NULL, 1e-5, 1e-3, 10, 1 },
	{ "dopri5-exp-tangent 1e-6 cgs/10 7+tr", "dopri5-exp", NULL, 1e-6, 1e-3, 10, 1 },
	{ "dopri5-exp-tangent 1e-7 cgs/10 7+tr", "dopri5-exp", NULL, 1e-7, 1e-3, 10, 1 },
	{ "dopri5-exp-tangent 1e-8 cgs/10 7+tr", "dopri5-exp", NULL, 1e-8, 1e-3, 10, 1 },
	{ "dopri5-exp-tangent 1e-9 cgs/10 7+tr", "dopri5-exp", NULL, 1e-9, 1e-3, 10, 1 },
	{ "dopri5-exp-tangent 1e-10 cgs/10 7+tr", "dopri5-exp", NULL, 1e-10, 1e-3, 10, 1 },
	{ "dopri5-exp-tangent 1e-8 cgs/2 7+tr", "dopri5-exp", NULL, 1e-8, 1e-3, 2, 1 },
	{ "dopri5-exp-tangent 1e-8 cgs/50 7+tr", "dopri5-exp", NULL, 1e-8, 1e-3, 50, 1 },
	{ "dopri5-exp-tangent 1e-8 cgs/0.5 8qr", "dopri5-exp", NULL, 1e-8, 1e-3, 0.5, 0 },
};
#define NCONFIGS (sizeof CONFIGS / sizeof CONFIGS[0])

static const double DEFAULT_ROWS[] = { 0.001, 0.002, 0.004, 0.01 };

/* One run's numbers (natural log per unit of tau). */
typedef struct {
	int ok;
	double v0, T, cpu, cpu_transient;
	long steps, rhs;
	double ex[NE], se[NE];      /* lambda_8: the sum rule's */
	double trace, trace_se;
	double lam8_qr;             /* the QR's lambda_8 when 8 vectors (else NaN) */
	double se16[NE], se8[NE];   /* from 16 and 8 batches (pairs, quadruples merged) */
	double rho1[NE];            /* lag-1 autocorrelation of the batch means */
	double spread;
} run_out;

typedef struct {
	double done_cpu;   /* thread CPU at the transient's end */
	double c0;
} prog_ctx;

static int
on_progress(double done, double total, const double *run, size_t k, void *data)
{
	prog_ctx *p = data;
	(void)total; (void)k;
	if (!run && done >= 0)   /* the transient's last piece */
		p->done_cpu = bench_thread_cpu() - p->c0;
	return 0;
}

/* Standard error of the weighted mean of nb batch means m[b] with lengths
 * w[b] (as the library's batch_stats: sum_b (w_b / W)^2 (m_b - mean)^2
 * nb / (nb - 1)). */
static double
se_of(const double *m, const double *w, size_t nb)
{
	double W = 0, mean = 0, v = 0;
	for (size_t b = 0; b < nb; b++)
		W += w[b];
	for (size_t b = 0; b < nb; b++)
		mean += m[b] * w[b] / W;
	for (size_t b = 0; b < nb; b++)
		v += (w[b] / W) * (w[b] / W) * (m[b] - mean) * (m[b] - mean);
	return sqrt(v * (double)nb / (double)(nb - 1));
}

static void
run_config(const config *c, double v0, double T, const double y0in[NE], run_out *o)
{
	memset(o, 0, sizeof *o);
	o->v0 = v0;
	o->T = T;
	ss_params p;
	ss_params_default(&p);
	p.v0 = v0;
	ss_system sys = ss_model_system(&p);
	ss_stepper_config cfg;
	ss_stepper_config_default(&cfg);
	cfg.h = c->h;
	if (c->rtol > 0)
		cfg.rtol = c->rtol;
	const ss_stepper_type *base = ss_stepper_type_by_name(c->base);
	const ss_stepper_type *ext = c->ext ? ss_stepper_type_by_name(c->ext)
					    : ss_stepper_type_tangent(base);
	if (!base || !ext) {
		fprintf(stderr, "bench_lyap_chart: unknown method in '%s'\n", c->name);
		return;
	}
	ss_lyap_spec sp;
	ss_lyap_spec_default(&sp, NE);
	sp.t_total = T;
	sp.t_transient = T_TRANSIENT;
	sp.dt_ortho = c->dt;
	sp.last_from_trace = c->last_trace;
	sp.n_running = 1;
	double y0[NE];
	memcpy(y0, y0in, sizeof y0);
	ss_lyap_result *r = NULL;
	char msg[2048];
	prog_ctx pc = { 0, bench_thread_cpu() };
	int st = ss_lyapunov_compute(base, ext, &cfg, &sys, ss_model_tangent, &sp, 0, y0,
				     on_progress, &pc, &r, msg, sizeof msg);
	o->cpu = bench_thread_cpu() - pc.c0;
	o->cpu_transient = pc.done_cpu;
	if (st != SS_SUCCESS) {
		fprintf(stderr, "V0 = %g, %s: %s\n", v0, c->name, msg);
		return;
	}
	o->ok = 1;
	o->steps = r->stats.steps + r->transient_stats.steps;
	o->rhs = r->stats.rhs_evals + r->transient_stats.rhs_evals;
	for (int i = 0; i < NE; i++) {
		o->ex[i] = r->exponents[i];
		o->se[i] = r->se[i];
	}
	o->lam8_qr = NAN;
	if (!c->last_trace) {
		o->lam8_qr = r->exponents[NE - 1];
		o->ex[NE - 1] = r->last_from_trace;
		o->se[NE - 1] = r->last_from_trace_se;
	}
	o->trace = r->mean_div;
	o->trace_se = r->mean_div_se;
	o->spread = r->max_log_spread;
	/* longer batches from the 32: pairs and quadruples merged, weighted by
	 * their lengths (T / dt need not be a multiple of 32: batches differ
	 * by at most one interval) */
	size_t B = r->n_blocks;
	for (int i = 0; i < NE - 1 && B == 32; i++) {
		double m32[32], w32[32], m16[16], w16[16], m8[8], w8[8];
		for (size_t b = 0; b < 32; b++) {
			m32[b] = r->block_means[b * NE + i];
			w32[b] = r->block_edges[b + 1] - r->block_edges[b];
		}
		for (size_t b = 0; b < 16; b++) {
			w16[b] = w32[2 * b] + w32[2 * b + 1];
			m16[b] = (m32[2 * b] * w32[2 * b] + m32[2 * b + 1] * w32[2 * b + 1]) / w16[b];
		}
		for (size_t b = 0; b < 8; b++) {
			w8[b] = w16[2 * b] + w16[2 * b + 1];
			m8[b] = (m16[2 * b] * w16[2 * b] + m16[2 * b + 1] * w16[2 * b + 1]) / w8[b];
		}
		o->se16[i] = se_of(m16, w16, 16);
		o->se8[i] = se_of(m8, w8, 8);
		double mean = 0, c0 = 0, c1 = 0;
		for (size_t b = 0; b < B; b++)
			mean += m32[b] / (double)B;
		for (size_t b = 0; b < B; b++) {
			double d = m32[b] - mean;
			c0 += d * d;
			if (b + 1 < B)
				c1 += d * (m32[b + 1] - mean);
		}
		o->rho1[i] = c0 > 0 ? c1 / c0 : 0;
	}
	ss_lyap_result_free(r);
}

/* --only: a comma-separated list of substrings of the configurations' names
 * (NULL: all). */
static int
selected(const char *name, const char *only)
{
	if (!only)
		return 1;
	const char *p = only;
	while (*p) {
		size_t n = strcspn(p, ",");
		char part[128];
		snprintf(part, sizeof part, "%.*s", (int)n, p);
		if (n > 0 && strstr(name, part))
			return 1;
		p += n;
		if (*p == ',')
			p++;
	}
	return 0;
}

/* ---- the job queue: two threads take jobs in order ---- */

typedef struct {
	const config *c;
	double v0, T;
	double y0[NE];
	run_out out;
} job;

typedef struct {
	job *jobs;
	size_t n, next;
	pthread_mutex_t lock;
	int verbose;
} queue;

static void *
worker(void *data)
{
	queue *q = data;
	for (;;) {
		pthread_mutex_lock(&q->lock);
		size_t i = q->next++;
		pthread_mutex_unlock(&q->lock);
		if (i >= q->n)
			return NULL;
		job *j = &q->jobs[i];
		run_config(j->c, j->v0, j->T, j->y0, &j->out);
		if (q->verbose) {
			pthread_mutex_lock(&q->lock);
			fprintf(stderr, "  [%zu/%zu] V0 = %-6g T = %-6g %-38s %7.2f s cpu%s\n", i + 1,
				q->n, j->v0, j->T, j->c->name, j->out.cpu, j->out.ok ? "" : " FAILED");
			pthread_mutex_unlock(&q->lock);
		}
	}
}

static void
run_queue(job *jobs, size_t n, int threads)
{
	queue q = { jobs, n, 0, PTHREAD_MUTEX_INITIALIZER, 1 };
	pthread_t th[16];
	if (threads < 1)
		threads = 1;
	if (threads > 16)
		threads = 16;
	for (int i = 0; i < threads; i++)
		pthread_create(&th[i], NULL, worker, &q);
	for (int i = 0; i < threads; i++)
		pthread_join(th[i], NULL);
}

/* ---- the reference file ---- */

static void
write_run_csv_header(FILE *f)
{
	fprintf(f, "v0,config,T,cpu,cpu_transient,steps,rhs,trace,trace_se,lam8_qr,spread");
	for (int i = 1; i <= NE; i++)
		fprintf(f, ",l%d", i);
	for (int i = 1; i <= NE; i++)
		fprintf(f, ",se%d", i);
	fprintf(f, "\n");
}

static void
write_run_csv(FILE *f, const char *name, const run_out *o)
{
	fprintf(f, "%.17g,\"%s\",%.17g,%.4f,%.4f,%ld,%ld,%.17g,%.17g,%.17g,%.4f", o->v0, name,
		o->T, o->cpu, o->cpu_transient, o->steps, o->rhs, o->trace, o->trace_se,
		o->lam8_qr, o->spread);
	for (int i = 0; i < NE; i++)
		fprintf(f, ",%.17g", o->ex[i]);
	for (int i = 0; i < NE; i++)
		fprintf(f, ",%.17g", o->se[i]);
	fprintf(f, "\n");
}

/* The reference rows from FILE (as write_run_csv wrote them); the number
 * read. */
static int
read_refs(const char *path, run_out *ref, const double *rows, size_t nrows)
{
	FILE *f = fopen(path, "r");
	if (!f)
		return 0;
	char line[8192];
	int got = 0;
	if (!fgets(line, sizeof line, f)) {
		fclose(f);
		return 0;
	}
	while (fgets(line, sizeof line, f)) {
		run_out o;
		memset(&o, 0, sizeof o);
		char *s = line, *e;
		o.v0 = strtod(s, &e);
		/* skip the quoted name */
		char *q = strchr(e, '"');
		q = q ? strchr(q + 1, '"') : NULL;
		if (!q)
			continue;
		s = q + 2;
		double *fields[] = { &o.T, &o.cpu, &o.cpu_transient };
		for (int i = 0; i < 3; i++) {
			*fields[i] = strtod(s, &e);
			s = e + 1;
		}
		o.steps = strtol(s, &e, 10);
		s = e + 1;
		o.rhs = strtol(s, &e, 10);
		s = e + 1;
		double *more[] = { &o.trace, &o.trace_se, &o.lam8_qr, &o.spread };
		for (int i = 0; i < 4; i++) {
			*more[i] = strtod(s, &e);
			s = e + 1;
		}
		for (int i = 0; i < NE; i++) {
			o.ex[i] = strtod(s, &e);
			s = e + 1;
		}
		for (int i = 0; i < NE; i++) {
			o.se[i] = strtod(s, &e);
			s = e + 1;
		}
		o.ok = 1;
		for (size_t r = 0; r < nrows; r++)
			if (o.v0 == rows[r] && !ref[r].ok) {
				ref[r] = o;
				got++;
			}
	}
	fclose(f);
	return got;
}

/* ---- the chart ---- */

typedef struct {
	double maxd, rmsd, dtr, d8;
	int imax;
} devs;

static devs
deviations(const run_out *c, const run_out *r)
{
	devs d = { 0, 0, 0, 0, 0 };
	double s2 = 0;
	for (int i = 0; i < NE - 1; i++) {
		double z = (c->ex[i] - r->ex[i]) / hypot(c->se[i], r->se[i]);
		s2 += z * z;
		if (fabs(z) > fabs(d.maxd)) {
			d.maxd = z;
			d.imax = i + 1;
		}
	}
	d.rmsd = sqrt(s2 / (NE - 1));
	d.dtr = (c->trace - r->trace) / hypot(c->trace_se, r->trace_se);
	d.d8 = (c->ex[NE - 1] - r->ex[NE - 1]) / hypot(c->se[NE - 1], r->se[NE - 1]);
	return d;
}

/* The paper's method's CPU per unit of tau among the candidates at v0 (0:
 * not run). */
static double
paper_us(const job *jobs, size_t n, double v0)
{
	for (size_t j = 0; j < n; j++)
		if (jobs[j].c == &CONFIGS[0] && jobs[j].v0 == v0 && jobs[j].out.ok)
			return 1e6 * jobs[j].out.cpu / (jobs[j].T + T_TRANSIENT);
	return 0;
}

static int
parse_rows(const char *s, double *rows, size_t *n)
{
	*n = 0;
	while (*s && *n < MAXROWS) {
		char *e;
		rows[(*n)++] = strtod(s, &e);
		if (e == s)
			return -1;
		s = *e == ',' ? e + 1 : e;
	}
	return *n > 0 ? 0 : -1;
}

static int
chart(const char *ref_path, const char *csv_path, double T, int threads, const double *rows,
      size_t nrows, const char *only)
{
	run_out ref[MAXROWS];
	memset(ref, 0, sizeof ref);
	int have = ref_path ? read_refs(ref_path, ref, rows, nrows) : 0;
	size_t ncand = 0;
	for (size_t c = 0; c < NCONFIGS; c++)
		ncand += selected(CONFIGS[c].name, only);
	job *jobs = calloc(nrows * (ncand + 1), sizeof *jobs);
	size_t nj = 0;
	if (!jobs)
		return 1;
	/* the references first: the longest jobs */
	for (size_t r = 0; r < nrows; r++)
		if (!ref[r].ok)
			jobs[nj++] = (job){ .c = &PAPER, .v0 = rows[r], .T = T_REF };
	size_t nref = nj;
	for (size_t c = 0; c < NCONFIGS; c++)
		for (size_t r = 0; r < nrows; r++)
			if (selected(CONFIGS[c].name, only))
				jobs[nj++] = (job){ .c = &CONFIGS[c], .v0 = rows[r], .T = T };
	fprintf(stderr, "bench_lyap_chart: %d of %zu references read from %s; %zu runs on %d "
		"threads\n", have, nrows, ref_path ? ref_path : "(none)", nj, threads);
	double w0 = bench_wall_now();
	run_queue(jobs, nj, threads);
	double wall = bench_wall_now() - w0;
	for (size_t j = 0, r = 0; j < nref; j++) {
		while (ref[r].ok)
			r++;
		ref[r] = jobs[j].out;
	}
	if (nref > 0 && ref_path) {
		FILE *f = fopen(ref_path, "w");
		if (f) {
			write_run_csv_header(f);
			for (size_t r = 0; r < nrows; r++)
				write_run_csv(f, PAPER.name, &ref[r]);
			fclose(f);
			fprintf(stderr, "bench_lyap_chart: references written to %s\n", ref_path);
		}
	}
	FILE *csv = csv_path ? fopen(csv_path, "w") : NULL;
	if (csv) {
		fprintf(csv, "# bench_lyap_chart --t %g; reference: %s at T = %g after %g\n", T,
			PAPER.name, T_REF, T_TRANSIENT);
		write_run_csv_header(csv);
		for (size_t r = 0; r < nrows; r++)
			write_run_csv(csv, "reference", &ref[r]);
	}
	printf("Work-precision chart of Lyapunov spectra (natural log per unit of tau)\n");
	printf("reference: %s, T = %g after %g from zero; candidates T = %g after %g\n", PAPER.name,
	       T_REF, T_TRANSIENT, T, T_TRANSIENT);
	printf("d = (lambda - lambda_ref) / sqrt(se^2 + se_ref^2); max|d| over lambda_1..7 "
	       "(which), rms d, d of <tr J>, d of lambda_8 (sum rule)\n\n");
	for (size_t r = 0; r < nrows; r++) {
		const run_out *R = &ref[r];
		if (!R->ok)
			continue;
		double us_ref = 1e6 * R->cpu / (R->T + T_TRANSIENT);
		/* the ratios: against the paper's method run in this run, at the
		 * candidates' T (the reference's CPU was measured in another run,
		 * under another load) */
		double us_paper = paper_us(jobs + nref, nj - nref, rows[r]);
		if (us_paper > 0)
			us_ref = us_paper;
		printf("V0 = %g: reference cpu %.1f s, lambda_1..7 = ", rows[r], R->cpu);
		for (int i = 0; i < NE - 1; i++)
			printf("%+.5f%s", R->ex[i], i < NE - 2 ? " " : "");
		printf("\n  se = ");
		for (int i = 0; i < NE - 1; i++)
			printf("%.5f%s", R->se[i], i < NE - 2 ? " " : "");
		printf("; <tr J> = %.2f +- %.2f, lambda_8 = %.2f +- %.2f\n", R->trace, R->trace_se,
		       R->ex[NE - 1], R->se[NE - 1]);
		printf("  paper's method in this run: %.1f us of CPU per unit of tau (ratio = it / "
		       "the method's)\n", us_ref);
		printf("  %-38s %8s %8s %6s %9s %6s %7s %7s\n", "method", "cpu s", "us/tau",
		       "ratio", "max|d|", "rms d", "d_trJ", "d_l8");
		for (size_t j = nref; j < nj; j++) {
			const job *J = &jobs[j];
			if (J->v0 != rows[r])
				continue;
			if (!J->out.ok) {
				printf("  %-38s FAILED\n", J->c->name);
				continue;
			}
			devs d = deviations(&J->out, R);
			double us = 1e6 * J->out.cpu / (J->T + T_TRANSIENT);
			printf("  %-38s %8.2f %8.1f %6.1f %+6.2f(%d) %6.2f %+7.2f %+7.2f%s\n",
			       J->c->name, J->out.cpu, us, us_ref / us, d.maxd, d.imax, d.rmsd, d.dtr,
			       d.d8, fabs(d.maxd) > 3 || fabs(d.dtr) > 3 ? "  <-- off" : "");
			if (csv)
				write_run_csv(csv, J->c->name, &J->out);
		}
		printf("\n");
	}
	/* per config over the rows */
	printf("Summary over the rows: worst max|d|, rms d over all rows' lambda_1..7, worst "
	       "|d_trJ|, the paper's method's CPU / the method's (both in this run)\n");
	printf("  %-38s %8s %7s %7s %8s\n", "method", "max|d|", "rms d", "|d_trJ|", "ratio");
	for (size_t c = 0; c < NCONFIGS; c++) {
		if (!selected(CONFIGS[c].name, only))
			continue;
		double worst = 0, s2 = 0, wtr = 0, cpu = 0, cpu_ref = 0;
		int n = 0, failed = 0;
		for (size_t j = nref; j < nj; j++) {
			const job *J = &jobs[j];
			if (J->c != &CONFIGS[c])
				continue;
			size_t r = 0;
			while (rows[r] != J->v0)
				r++;
			if (!J->out.ok || !ref[r].ok) {
				failed = 1;
				continue;
			}
			devs d = deviations(&J->out, &ref[r]);
			worst = fmax(worst, fabs(d.maxd));
			s2 += d.rmsd * d.rmsd * (NE - 1);
			n += NE - 1;
			wtr = fmax(wtr, fabs(d.dtr));
			cpu += J->out.cpu;
			double us_paper = paper_us(jobs + nref, nj - nref, J->v0);
			cpu_ref += us_paper > 0 ? 1e-6 * us_paper * (J->T + T_TRANSIENT)
				   : ref[r].cpu * (J->T + T_TRANSIENT) / (ref[r].T + T_TRANSIENT);
		}
		if (n == 0)
			continue;
		printf("  %-38s %8.2f %7.2f %7.2f %8.1f%s\n", CONFIGS[c].name, worst,
		       sqrt(s2 / n), wtr, cpu_ref / cpu, failed ? "  (a row failed)" : "");
	}
	printf("\nwall %.0f s on %d threads\n", wall, threads);
	if (csv)
		fclose(csv);
	free(jobs);
	return 0;
}

/* ---- calibration ---- */

static int
calib(const config *c, double T, int n, int threads, const double *rows, size_t nrows)
{
	job *jobs = calloc((size_t)n * nrows, sizeof *jobs);
	if (!jobs)
		return 1;
	size_t nj = 0;
	for (size_t r = 0; r < nrows; r++)
		for (int k = 0; k < n; k++) {
			jobs[nj] = (job){ .c = c, .v0 = rows[r], .T = T };
			jobs[nj].y0[SS_X1] = 1e-4 * (k + 1);
			nj++;
		}
	double w0 = bench_wall_now();
	run_queue(jobs, nj, threads);
	printf("Calibration of the error bars: %s, %d realizations X1(0) = 1e-4 (r + 1), "
	       "T = %g after %g\n", c->name, n, T, T_TRANSIENT);
	printf("spread = sqrt(sum_r z_r^2 / (N - 1)), z_r = (lambda_r - pooled mean) / se_r; "
	       "~1 (1.03) when the error bars are right\n\n");
	for (size_t r = 0; r < nrows; r++) {
		job *J = jobs + r * (size_t)n;
		int good = 0;
		for (int k = 0; k < n; k++)
			good += J[k].out.ok;
		if (good < 3) {
			printf("V0 = %g: too few runs succeeded\n", rows[r]);
			continue;
		}
		printf("V0 = %g (%d runs):\n  %-3s %11s %10s %10s %8s %8s %8s %9s %9s %7s\n", rows[r],
		       good, "i", "pooled", "sd runs", "mean se", "spr32", "spr16", "spr8",
		       "se16/se32", "se8/se32", "rho1");
		double tot[3] = { 0, 0, 0 };
		int cnt = 0;
		for (int i = 0; i < NE; i++) {
			double m = 0, sd = 0, mse = 0, z2[3] = { 0, 0, 0 }, r16 = 0, r8 = 0, rho = 0;
			for (int k = 0; k < n; k++)
				if (J[k].out.ok)
					m += J[k].out.ex[i] / good;
			for (int k = 0; k < n; k++) {
				if (!J[k].out.ok)
					continue;
				const run_out *o = &J[k].out;
				double d = o->ex[i] - m;
				sd += d * d / (good - 1);
				mse += o->se[i] / good;
				z2[0] += d * d / (o->se[i] * o->se[i]);
				if (i < NE - 1) {
					z2[1] += d * d / (o->se16[i] * o->se16[i]);
					z2[2] += d * d / (o->se8[i] * o->se8[i]);
					r16 += o->se16[i] / o->se[i] / good;
					r8 += o->se8[i] / o->se[i] / good;
					rho += o->rho1[i] / good;
				}
			}
			double s32 = sqrt(z2[0] / (good - 1)), s16 = sqrt(z2[1] / (good - 1)),
			       s8 = sqrt(z2[2] / (good - 1));
			if (i < NE - 1) {
				printf("  %-3d %+11.6f %10.6f %10.6f %8.2f %8.2f %8.2f %9.2f %9.2f %+7.2f\n",
				       i + 1, m, sqrt(sd), mse, s32, s16, s8, r16, r8, rho);
				tot[0] += z2[0];
				tot[1] += z2[1];
				tot[2] += z2[2];
				cnt += good - 1;
			} else {
				printf("  %-3d %+11.4f %10.4f %10.4f %8.2f   (lambda_8, sum rule)\n", i + 1,
				       m, sqrt(sd), mse, s32);
			}
		}
		double m = 0, sd = 0, mse = 0, z2 = 0;
		for (int k = 0; k < n; k++)
			if (J[k].out.ok)
				m += J[k].out.trace / good;
		for (int k = 0; k < n; k++) {
			if (!J[k].out.ok)
				continue;
			double d = J[k].out.trace - m;
			sd += d * d / (good - 1);
			mse += J[k].out.trace_se / good;
			z2 += d * d / (J[k].out.trace_se * J[k].out.trace_se);
		}
		printf("  trJ %+11.4f %10.4f %10.4f %8.2f\n", m, sqrt(sd), mse, sqrt(z2 / (good - 1)));
		printf("  pooled over lambda_1..7: spread %.3f (32 batches), %.3f (16), %.3f (8); "
		       "%d degrees of freedom\n\n", sqrt(tot[0] / cnt), sqrt(tot[1] / cnt),
		       sqrt(tot[2] / cnt), cnt);
	}
	printf("wall %.0f s on %d threads\n", bench_wall_now() - w0, threads);
	free(jobs);
	return 0;
}

int
main(int argc, char **argv)
{
	const char *ref = NULL, *csv = NULL, *only = NULL;
	double T = 2e4, rows[MAXROWS];
	size_t nrows = sizeof DEFAULT_ROWS / sizeof DEFAULT_ROWS[0];
	int threads = 2, do_calib = 0, n = 24, rows_given = 0;
	memcpy(rows, DEFAULT_ROWS, sizeof DEFAULT_ROWS);
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
		if (strcmp(a, "--calib") == 0) {
			do_calib = 1;
			continue;
		}
		if (!v) {
			fprintf(stderr, "bench_lyap_chart: %s needs a value\n", a);
			return 2;
		}
		i++;
		if (strcmp(a, "--ref") == 0)
			ref = v;
		else if (strcmp(a, "--csv") == 0)
			csv = v;
		else if (strcmp(a, "--only") == 0)
			only = v;
		else if (strcmp(a, "--t") == 0)
			T = atof(v);
		else if (strcmp(a, "--threads") == 0)
			threads = atoi(v);
		else if (strcmp(a, "--n") == 0)
			n = atoi(v);
		else if (strcmp(a, "--rows") == 0) {
			if (parse_rows(v, rows, &nrows)) {
				fprintf(stderr, "bench_lyap_chart: --rows: expected V0 values, got '%s'\n", v);
				return 2;
			}
			rows_given = 1;
		} else {
			fprintf(stderr, "Usage: bench_lyap_chart [--calib] [--ref FILE] [--csv FILE] "
				"[--t T] [--threads N] [--rows LIST] [--only NAME] [--n N]\n");
			return 2;
		}
	}
	double m = T / 50;   /* every configuration's dt-ortho divides 50 */
	if (!(T > 0) || fabs(m - nearbyint(m)) > 1e-9 * m) {
		fprintf(stderr, "bench_lyap_chart: --t: expected a multiple of 50, got %g\n", T);
		return 2;
	}
	if (do_calib) {
		const config *c = NULL;
		for (size_t i = 0; i < NCONFIGS && !c; i++)
			if (only ? strcmp(CONFIGS[i].name, only) == 0
				 : strcmp(CONFIGS[i].name, "cvode-block 1e-9 cgs/10 7+tr") == 0)
				c = &CONFIGS[i];
		if (!c) {
			fprintf(stderr, "bench_lyap_chart: --only: no configuration named '%s'\n", only);
			return 2;
		}
		if (!rows_given) {
			rows[0] = 0.002;
			rows[1] = 0.01;
			nrows = 2;
		}
		return calib(c, T, n, threads, rows, nrows);
	}
	return chart(ref, csv, T, threads, rows, nrows, only);
}
