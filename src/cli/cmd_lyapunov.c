/* cmd_lyapunov.c -- `stickslip lyapunov`: the Lyapunov spectrum of eq. (7)
 * with error bars, the sum rule, the Kaplan-Yorke dimension and a
 * classification (ss_lyapunov.h), as a table on stdout and, with -o, an
 * HDF5 file.
 *
 * Defaults: the fast method at the paper's T (lyap_default_method, with
 * the measurements that chose it): --attractor auto, else dopri5-exp
 * (dopri5-exp-tangent on the tangent system) at rtol 1e-8, 7 vectors and
 * lambda_8 by the sum rule, classical Gram-Schmidt every 10; T = 1e5, zero
 * initial conditions; the
 * transient (the paper: "after ignoring the initial motion", no length) is
 * 1e4, where its Fig. 2 window starts.  --paper-method: the paper's Section
 * 4/5 settings, RK4 with h = 0.001, all 8 exponents from the QR, Gram-
 * Schmidt every 0.5, no attractor shortcut.
 *
 * --replicas R: R independent time averages (ss_lyap_job_replicas, on the
 * library's pool with --threads), the error bar their spread (s / sqrt(R))
 * beside the batch means' and the ratio (docs/table1.md, "Error bars from
 * replicas"); the pooled file through ss_file_lyapunov_replicas_write.
 *
 * Exponents are natural logarithms per unit of tau.  The table also shows
 * lambda / ln 2, the units Table 1 turns out to be printed in (README,
 * "Lyapunov spectra": at the fixed points V0 = 0.04 and 0.05 Table 1 equals
 * the real parts of the Jacobian's eigenvalues divided by ln 2).
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmds.h"
#include "common.h"
#include "stickslip/ss_io.h"
#include "lyap_cli.h"
#include "opts.h"
#include "run.h"

static const char usage[] =
"Usage: stickslip lyapunov [OPTIONS] [-o FILE.h5]\n"
"\n"
"The Lyapunov spectrum of eq. (7) (Grzelczyk, Awrejcewicz & Kudra) by\n"
"re-orthonormalised tangent vectors, as the paper's Table 1: exponents\n"
"(natural log per unit of tau) with batch-means standard errors, the mean\n"
"divergence and the sum rule, the Kaplan-Yorke dimension and a\n"
"classification.  A table on stdout; with -o, everything to FILE.h5.\n"
"\n"
COMMON_USAGE_MODEL
"Defaults: --attractor auto (the exact exponents of a stable fixed point or\n"
"periodic orbit), else the time average by dopri5-exp rtol 1e-8, 7 vectors\n"
"and the sum rule, Gram-Schmidt every 10, T = 1e5 after 1e4: on Table 1's\n"
"chaotic rows 12-24x cheaper than the paper's method, the same exponents\n"
"within error bars (docs/table1.md).\n"
"\n"
"Integrator:\n"
"  --method M        the integrator (default dopri5-exp, on the tangent system\n"
"                    dopri5-exp-tangent; rk4 is the paper's; the implicit ones\n"
"                    but cvode work on the tangent system's dense (8 + 8k)^2\n"
"                    Jacobian: slow), one of:\n"
COMMON_USAGE_TANGENT_METHODS
"  --h H             rk4 step, > 0 (default 0.001, the paper's); first step of\n"
"                    the adaptive methods after each re-orthonormalisation\n"
"  --rtol R          relative tolerance of the adaptive methods, in (0, 1)\n"
"                    (default 1e-8)\n"
"  --atol A          absolute tolerance of the state, > 0 (default 1e-10)\n"
"  --max-steps N     adaptive steps allowed per interval (and per dt-ortho of\n"
"                    the transient; default 1e7)\n"
"  --tangent T       structured (default: the model's 15-term J v) or dense\n"
"                    (the generic n x n product, for comparison)\n"
COMMON_USAGE_PAPER_METHOD
"                    and Gram-Schmidt every 0.5 on 8 vectors (--last qr), T =\n"
"                    1e5 after 1e4, no --attractor (refused with it); an\n"
"                    explicit --dt-ortho, --last, --t-total, --t-transient kept\n"
"Spectrum:\n"
"  --t-transient T   time integrated before the tangent starts, >= 0\n"
"                    (default 1e4)\n"
"  --t-total T       averaging time, > 0, a multiple of dt-ortho (default 1e5)\n"
"  --dt-ortho D      re-orthonormalisation interval, > 0 (default 10; the\n"
"                    paper's 0.5 with --paper-method)\n"
"  --ortho O         cgs (default, the paper's Gram-Schmidt), mgs, householder\n"
"  --exponents K     the K leading exponents, 1..8 (default 8)\n"
"  --last L          trace or qr (default trace when all 8 exponents are\n"
"                    asked, else qr).  trace: lambda_8 = <tr J> - the sum of\n"
"                    the others, from 7 vectors, and dt-ortho no longer\n"
"                    limited by lambda_8's contraction; qr: lambda_8 from the\n"
"                    8th tangent vector (the paper's; with --paper-method)\n"
"  --precision P     double (default) or single: store the tangent vectors in\n"
"                    float at each re-orthonormalisation (an emulation, to\n"
"                    show what a single-precision program reports)\n"
"  --blocks B        batches for the standard errors, 2..min(1e6, T/dt-ortho)\n"
"                    (default 32, or T/dt-ortho when that is smaller)\n"
"  --running R       running estimates stored, 1..1e6, at most one per\n"
"                    interval (default 1000)\n"
"  --z Z             error-bar multiplier of the classification, > 0 (default 3)\n"
"";

static const char replicas_usage[] =
"Replicas (error bars from independent runs, not from one run's batches):\n"
"  --replicas R      R runs, 2..1000: replica r = 0..R-1 from Y0 with X1 +=\n"
"                    1e-4 (r + 1), each with its own transient; the exponents\n"
"                    are their mean, the error bar their standard deviation /\n"
"                    sqrt(R), shown beside the batch means' and the ratio of\n"
"                    the two (~1 where the batch means are right; ~1.8 at V0 =\n"
"                    0.01, docs/table1.md).  Without it, one run.  Costs R\n"
"                    runs; after --attractor auto's search, when it finds\n"
"                    nothing; not with --target-stderr\n"
"  --threads N       worker threads for the replicas, 1..1024 (without it: the\n"
"                    cores, at most R); the result does not depend on N\n"
"";

const char lyap_target_usage[] =
"Stopping rule:\n"
"  --target-stderr S run until the standard error of every exponent from the QR\n"
"                    (lambda_1..7 with --last trace or --model nonsmooth) is\n"
"                    <= S, > 0, in the table's lambda_i units (natural log per\n"
"                    unit of tau), checked each time the window has grown by\n"
"                    2 %, or until --t-total, whichever comes first; which\n"
"                    one is said (on stdout; attribute stopped_by).  A\n"
"                    stopped run is the run with --t-total set to its window\n"
"  --target-exponents J  hold only lambda_1..lambda_J to it (default: all from\n"
"                    the QR)\n"
"  --target-min-time T  no stop before T of the window, >= 0 and below\n"
"                    --t-total (default 1e4: on the model's chaotic rows the\n"
"                    batch means of a shorter window are not to be trusted)\n"
"";

const char lyap_attractor_usage[] =
"Attractor shortcut:\n"
"  --attractor A     auto (default; off with --paper-method): first look\n"
"                    for a stable fixed point or periodic orbit reached from Y0\n"
"                    within t-transient + t-total (section V1 = 0 rising, Newton\n"
"                    on the return map); when one is found its exact exponents\n"
"                    (Jacobian eigenvalues, Floquet multipliers) are the answer,\n"
"                    with error bars from a 100x looser rerun; otherwise the\n"
"                    time average above runs exactly as with off (the time\n"
"                    average alone)\n"
"  --orbit-rtol R    rtol of the orbit's maps (rk8pd), in [1e-14, 1e-6]\n"
"                    (default 1e-11; atol 1e-2 R); the search's trajectory is\n"
"                    dopri5-exp at --rtol and --atol\n"
"  --max-period K    longest cycle sought, in crossings, 1..1000 (default 400)\n"
"  --quiet-time Q    give up the search when no near-return has come for Q\n"
"                    after t-transient, >= 0, 0 = never (default 5000)\n"
"  --orbit-evals N   give up the search when the candidates' maps have taken N\n"
"                    evaluations of the right-hand side in all, a whole number\n"
"                    >= 0, 0 = never (default 5e7: ~8 s of CPU here; Table 1's\n"
"                    periodic rows need <= 2.4e7).  The search is so bounded by\n"
"                    its trajectory (t-transient + t-total of dopri5-exp) and its\n"
"                    maps (N evaluations), and then the time average runs\n"
"";

static const char usage2[] =
"Output:\n"
"  -o, --output F    the HDF5 file to write\n"
"  -q, --quiet       no progress on stderr\n"
"  -h, --help        this text\n"
"\n"
"Exit status: 0 success, 2 bad usage or input, 3 solver failure (the message\n"
"gives time and state), 4 output error, 130 interrupted.  Nothing is written\n"
"to FILE.h5 unless the run succeeds.\n";

enum { O_PRECISION = O_COMMON_END, O_RUNNING, O_REPLICAS, O_THREADS };

static const struct option longopts[] = {
	COMMON_LONGOPTS,
	LYAP_SPECTRUM_LONGOPTS,
	{ "precision", required_argument, NULL, O_PRECISION },
	{ "running", required_argument, NULL, O_RUNNING },
	{ "replicas", required_argument, NULL, O_REPLICAS },
	{ "threads", required_argument, NULL, O_THREADS },
	LYAP_ATTRACTOR_LONGOPTS,
	{ "output", required_argument, NULL, 'o' },
	{ "quiet", no_argument, NULL, 'q' },
	{ "help", no_argument, NULL, 'h' },
	{ NULL, 0, NULL, 0 },
};

int
lyap_spectrum_option(int c, const char *arg, lyap_job *job, long *kexp, long *blocks)
{
	ss_lyap_spec *sp = &job->spec;
	int bad;
	switch (c) {
	case O_TTRANS: bad = opts_double_ge("--t-transient", arg, 0, &sp->t_transient); break;
	case O_TTOTAL: bad = opts_double_gt("--t-total", arg, 0, &sp->t_total); break;
	case O_DTORTHO: bad = opts_double_gt("--dt-ortho", arg, 0, &sp->dt_ortho); break;
	case O_ORTHO: bad = lyap_ortho_parse(arg, &sp->ortho); break;
	case O_EXPONENTS: bad = lyap_exponents_parse(arg, kexp); break;
	case O_LAST: bad = opts_choice("--last", arg, "qr", "trace", &sp->last_from_trace); break;
	case O_TANGENT:
		bad = opts_choice("--tangent", arg, "structured", "dense", &job->dense_tangent);
		break;
	case O_BLOCKS: bad = opts_long_ge("--blocks", arg, 2, blocks); break;
	case O_Z: bad = opts_double_gt("--z", arg, 0, &sp->z); break;
	case O_TARGET: bad = opts_double_gt("--target-stderr", arg, 0, &sp->target_stderr); break;
	case O_TARGET_EXP: {
		long cnt = 0;
		bad = opts_long_ge("--target-exponents", arg, 1, &cnt);
		if (!bad && cnt > SS_MODEL_DIM) {
			opts_error("--target-exponents: expected a whole number in 1..8, got '%s'", arg);
			bad = 1;
		}
		sp->target_count = (size_t)cnt;
		break;
	}
	case O_TARGET_MIN:
		bad = opts_double_ge("--target-min-time", arg, 0, &sp->target_min_time);
		break;
	default: return 0;
	}
	return bad ? -1 : 1;
}

int
lyap_method_parse(const char *arg, lyap_method *m)
{
	m->name = arg;
	/* NAME: the type, its tangent type on the tangent system; NAME-dense
	 * (for a type whose tangent type is another): the type on both
	 * (ss_lyap_method) */
	if (ss_lyap_method(arg, &m->base, &m->ext) == SS_SUCCESS)
		return 0;
	return opts_method_refused(arg, 1);
}

int
lyap_ortho_parse(const char *arg, int *ortho)
{
	*ortho = ss_ortho_by_name(arg);
	if (*ortho >= 0)
		return 0;
	opts_error("--ortho: expected cgs, mgs or householder, got '%s'", arg);
	return -1;
}

int
lyap_exponents_parse(const char *arg, long *k)
{
	if (opts_long_ge("--exponents", arg, 1, k))
		return -1;
	if (*k > SS_MODEL_DIM) {
		opts_error("--exponents: expected a whole number in 1..8, got '%s'", arg);
		return -1;
	}
	return 0;
}

/* The exponents from the QR, those --target-exponents counts: the
 * limit's at most 7 (ss_nonsmooth_lyapunov: a stick projects the 8th away),
 * else k, or k - 1 with --last trace. */
static size_t
lyap_from_qr(const lyap_job *job)
{
	if (ss_stepper_type_has(job->method.base, SS_STEPPER_NONSMOOTH))
		return job->spec.k < SS_MODEL_DIM ? job->spec.k : SS_MODEL_DIM - 1;
	return ss_lyap_spec_vectors(&job->spec);
}

int
lyap_job_check(lyap_job *job, long kexp, long *blocks)
{
	job->spec.k = (size_t)kexp;
	if (job->spec.last_from_trace && kexp != SS_MODEL_DIM) {
		opts_error("--last: trace needs all 8 exponents (--exponents 8), got %ld; add "
			   "--last qr", kexp);
		return -1;
	}
	if (ss_stepper_type_has(job->method.base, SS_STEPPER_FIXED_STEP)) {
		/* an interval's end between two grid points costs a partial step,
		 * and from there the grid restarts: the trajectory would depend
		 * on dt-ortho */
		double q = job->spec.dt_ortho / job->cfg.h;
		if (fabs(q - nearbyint(q)) > 1e-9 * q) {
			opts_error("--dt-ortho: with --method rk4 expected a whole multiple of --h = "
				   "%g, got %g", job->cfg.h, job->spec.dt_ortho);
			return -1;
		}
	}
	if (job->cfg.jac != SS_JAC_ANALYTIC && job->method.ext != job->method.base
	    && ss_stepper_type_has(job->method.ext, SS_STEPPER_NEEDS_JAC)) {
		opts_error("--jacobian: the %s method needs the analytic Jacobian (its tangent type, "
			   "%s, uses the model's); fd is accepted with %s-dense", job->method.name,
			   ss_stepper_type_name(job->method.ext), job->method.name);
		return -1;
	}
	double m = job->spec.t_total / job->spec.dt_ortho;
	if (fabs(m - nearbyint(m)) > 1e-9 * m || m > 1e12) {
		opts_error("--t-total: expected a whole multiple of --dt-ortho = %g (at most 1e12 "
			   "intervals), got %g", job->spec.dt_ortho, job->spec.t_total);
		return -1;
	}
	long M = (long)nearbyint(m);
	ss_lyap_spec *sp = &job->spec;
	size_t from_qr = lyap_from_qr(job);
	if (sp->target_count && sp->target_stderr == 0) {
		opts_error("--target-exponents: it belongs to --target-stderr, which is not given");
		return -1;
	}
	if (sp->target_count > from_qr) {
		opts_error("--target-exponents: expected a whole number in 1..%zu (the exponents from "
			   "the QR%s), got %zu", from_qr, from_qr < sp->k
			   ? "; lambda_8 is the sum rule's" : "", sp->target_count);
		return -1;
	}
	if (sp->target_stderr > 0 && sp->target_min_time >= sp->t_total) {
		opts_error("--target-min-time: expected a time below --t-total = %g (the target is "
			   "checked only after it), got %g", sp->t_total, sp->target_min_time);
		return -1;
	}
	if (sp->target_stderr > 0 && M > SS_LYAP_TARGET_MAX_INTERVALS) {
		opts_error("--target-stderr: --t-total / --dt-ortho = %ld intervals, at most %ld with "
			   "a target (each is kept: 8 (K + 1) bytes)", M, SS_LYAP_TARGET_MAX_INTERVALS);
		return -1;
	}
	if (*blocks == 0)   /* the default, 32 batches, or one per interval when fewer */
		*blocks = M < 32 ? M : 32;
	if (*blocks < 2 || *blocks > M || *blocks > 1000000) {
		opts_error("--blocks: expected a whole number in 2..min(1e6, T/dt-ortho = %ld), "
			   "got %ld", M, *blocks);
		return -1;
	}
	job->spec.n_blocks = (size_t)*blocks;
	return 0;
}

typedef struct {
	const lyap_job *job;
	double wall0, next_report;
} progress_ctx;

/* The library's job (ss_analysis.h) of the command's (lyap_cli.h). */
void
lyap_job_core(const lyap_job *j, ss_lyap_job *c)
{
	memset(c, 0, sizeof *c);
	c->type = j->method.base;
	c->tangent_type = j->method.ext;
	c->cfg = j->cfg;
	c->spec = j->spec;
	c->dense_tangent = j->dense_tangent;
	c->attractor = j->attractor;
	c->orbit_rtol = j->orbit_rtol;
	c->max_period = j->max_period;
	c->quiet_time = j->quiet_time;
	c->orbit_evals = j->orbit_evals;
}

static int
on_progress(double done, double total, const double *run, size_t k, void *data)
{
	progress_ctx *c = data;
	(void)k;
	if (run_interrupted())
		return 1;   /* stop: ss_lyapunov_compute returns SS_STOPPED */
	if (!c->job->progress)
		return 0;
	double now = run_wall_seconds();
	if (!run) {   /* the transient: done is minus the time left of it */
		if (now >= c->next_report) {
			c->next_report = now + 0.5;
			fprintf(stderr, "\r%s%s: transient, %.6g left, %.1f s   ",
				c->job->label ? "V0 = " : "lyapunov", c->job->label ? c->job->label : "",
				-done, now - c->wall0);
			fflush(stderr);
		}
		return 0;
	}
	if (now < c->next_report && done < total)
		return 0;
	c->next_report = now + 0.5;   /* at most two lines a second */
	double frac = done / total, el = now - c->wall0;
	fprintf(stderr, "\r%s%s: tau = %.6g / %.6g (%3.0f%%), lambda_1 = %+.5f, %.1f s, ~%.1f s "
		"left   %s", c->job->label ? "V0 = " : "lyapunov", c->job->label ? c->job->label : "",
		done, total, 100 * frac,
		run[0], el, frac > 0 ? el * (1 - frac) / frac : 0, done >= total ? "\n" : "");
	fflush(stderr);
	return 0;
}

int
lyap_job_run(const lyap_job *job, ss_lyap_result **out, double *cpu)
{
	char msg[2048] = "";
	ss_params p = job->params;
	progress_ctx pc = { job, run_wall_seconds(), 0 };
	ss_lyap_job cj;
	lyap_job_core(job, &cj);
	cj.progress = on_progress;
	cj.progress_data = &pc;
	double c0 = run_thread_cpu_seconds();
	int st = ss_lyap_job_average(&cj, &p, job->y0, out, msg, sizeof msg);
	if (cpu)
		*cpu = run_thread_cpu_seconds() - c0;
	const char *pre = job->label ? job->label : "", *sep = job->label ? ": " : "";
	const char *m = strncmp(msg, "lyapunov: ", 10) == 0 ? msg + 10 : msg;
	if (st == SS_STOPPED) {   /* on_progress: an interrupt */
		if (job->progress)
			fputc('\n', stderr);
		opts_error("%s%sinterrupted; no output written", pre, sep);
		return EXIT_INTERRUPT;
	}
	if (st == SS_EINVAL) {
		opts_error("%s%s%s", pre, sep, m);
		return EXIT_USAGE;
	}
	if (st != SS_SUCCESS) {
		if (job->progress)
			fputc('\n', stderr);
		opts_error("%s%s%s (%s)", pre, sep, m, ss_status_name(st));
		return EXIT_SOLVER;
	}
	return EXIT_OK;
}

void
lyap_print(FILE *f, const lyap_job *job, const ss_lyap_result *r, double cpu)
{
	const ss_lyap_spec *sp = &job->spec;
	char meth[96];
	if (ss_stepper_type_has(job->method.base, SS_STEPPER_FIXED_STEP))
		snprintf(meth, sizeof meth, "%s h = %g", job->method.name, job->cfg.h);
	else
		snprintf(meth, sizeof meth, "%s rtol = %g atol = %g", job->method.name,
			 job->cfg.rtol, job->cfg.atol);
	const int ns = ss_stepper_type_has(job->method.base, SS_STEPPER_NONSMOOTH);
	if (ns)
		fprintf(f, "Lyapunov spectrum of the limit eps -> 0 of eq. (7) (--model nonsmooth), "
			"V0 = %g:\n%s (the tangent vectors by rk8pd, the saltation matrix at each "
			"switch),\n%s%s every %g, T = %g after a transient of %g (window [%g, %g])\n\n",
			job->params.v0, meth, ss_ortho_name(sp->ortho),
			sp->single_precision ? " (single precision)" : "", sp->dt_ortho, sp->t_total,
			sp->t_transient, r->t_start, r->t_end);
	else
		fprintf(f, "Lyapunov spectrum of eq. (7), V0 = %g: %s, %s%s every %g,\n"
			"T = %g after a transient of %g (window [%g, %g]), %s tangent\n\n",
			job->params.v0, meth, ss_ortho_name(sp->ortho),
			sp->single_precision ? " (single precision)" : "", sp->dt_ortho, sp->t_total,
			sp->t_transient, r->t_start, r->t_end,
			job->dense_tangent ? "dense" : "structured");
	fprintf(f, "   i      lambda_i        std. error   zero band     lambda_i/ln2\n");
	for (size_t i = 0; i < r->k; i++)
		fprintf(f, "  %2zu  %+14.7e   %.3e   %.3e   %+12.5f%s\n", i + 1, r->exponents[i],
			r->se[i], r->tolerance[i], r->exponents[i] / M_LN2,
			ns && i + 1 == SS_MODEL_DIM ? "   (8-dim. rule)"
			: sp->last_from_trace && i + 1 == r->k ? "   (sum rule)" : "");
	fprintf(f, "\n  lambda_i: natural log per unit of tau; std. error: batch means over %zu "
		"batches;\n  zero band: |lambda_i| within it counts as 0 (z = %g std. errors + the "
		"change\n  from the second half of the window).\n\n", r->n_blocks, sp->z);
	if (ns && r->k >= SS_MODEL_DIM - 1) {
		/* the limit's rule of the seven (docs/nonsmooth.md) */
		double s = 0;
		for (size_t i = 0; i < SS_MODEL_DIM - 1; i++)
			s += r->exponents[i];
		fprintf(f, "  7-volume rate (the adjoint)  = %+.7e +- %.2e\n", r->mean_div,
			r->mean_div_se);
		fprintf(f, "  sum of lambda_1..7           = %+.7e (residual %+.3e)\n", s,
			r->sum_residual);
		if (r->k == r->n)
			fprintf(f, "  lambda_8 = %s\n", isinf(r->exponents[r->k - 1])
				? "-inf: each stick entry projects the V2 direction away"
				: "finite: no stick entry in the window");
	} else if (ns) {
		fprintf(f, "  mean divergence              = %+.7e\n", r->mean_div);
	}
	if (!ns)
		fprintf(f, "  mean divergence <tr J>      = %+.7e +- %.2e\n", r->mean_div,
			r->mean_div_se);
	if (!ns && r->k == r->n) {
		double s = 0;
		for (size_t i = 0; i < r->k; i++)
			s += r->exponents[i];
		fprintf(f, "  sum of the exponents        = %+.7e (residual %+.3e)\n", s,
			r->sum_residual);
		if (!sp->last_from_trace)
			fprintf(f, "  lambda_%zu by the sum rule    = %+.7e +- %.2e\n", r->k,
				r->last_from_trace, r->last_from_trace_se);
	}
	fprintf(f, "  largest spread in one interval: max_i ln R_ii - min_i ln R_ii = %.2f%s\n",
		r->max_log_spread, r->saturated
		? "\n  WARNING: beyond 29.1 (9.7 in single precision) the smallest R_ii is rounding\n  noise: the last exponent"
		  "\n  is a floor set by dt-ortho, not a rate; use a smaller --dt-ortho or --last trace"
		: "");
	fprintf(f, "  Kaplan-Yorke dimension      = %.4f\n", r->ky_dim);
	fprintf(f, "  classification: %s (%d positive, %d zero, %d negative)\n",
		ss_lyap_kind_name(r->kind), r->n_positive, r->n_zero, r->n_negative);
	if (sp->target_stderr > 0) {
		double worst = 0;
		size_t nt = sp->target_count ? sp->target_count : lyap_from_qr(job);
		for (size_t i = 0; i < nt; i++)
			worst = fmax(worst, r->se[i]);
		if (r->target_reached)
			fprintf(f, "  stopped by the target: every std. error of lambda_1..%zu <= %g "
				"(largest %.3e)\n  after T = %g of --t-total %g\n", nt,
				sp->target_stderr, worst, r->t_end - r->t_start, sp->t_total);
		else
			fprintf(f, "  stopped at --t-total %g: the target %g not reached (largest "
				"std. error of\n  lambda_1..%zu %.3e)\n", sp->t_total,
				sp->target_stderr, nt, worst);
	}
	fprintf(f, "  cpu %.2f s; %ld steps, %ld rhs evaluations, %ld intervals\n", cpu,
		r->stats.steps + r->transient_stats.steps,
		r->stats.rhs_evals + r->transient_stats.rhs_evals, r->intervals);
}

void
lyap_attractor_defaults(lyap_job *job)
{
	ss_lyap_job d;
	ss_lyap_job_default(&d);   /* the library's (ss_analysis.h) */
	job->attractor = 0;
	job->orbit_rtol = d.orbit_rtol;
	job->max_period = d.max_period;
	job->quiet_time = d.quiet_time;
	job->orbit_evals = d.orbit_evals;
}

/* The default method, the library's (ss_lyap_job_default; analysis.c has
 * the measurements that chose it): --attractor auto, else the time average
 * by dopri5-exp (dopri5-exp-tangent on the tangent system) at rtol 1e-8, 7
 * vectors and lambda_8 by the sum rule, Gram-Schmidt every 10; the
 * stopping rule's target_min_time for --target-stderr.  --paper-method: the paper's own
 * (lyap_paper_method). */
void
lyap_default_method(lyap_job *job, ss_stepper_config *cfg)
{
	ss_lyap_job d;
	ss_lyap_job_default(&d);
	/* a type by its name (its tangent type on the tangent system): the
	 * name is the type's own, static */
	lyap_method_parse(ss_stepper_type_name(d.type), &job->method);
	cfg->rtol = d.cfg.rtol;
	job->attractor = d.attractor;
	job->spec.last_from_trace = d.spec.last_from_trace;
	job->spec.dt_ortho = d.spec.dt_ortho;
	job->spec.target_min_time = d.spec.target_min_time;
}

int
lyap_paper_method(lyap_job *job, const lyap_given *given)
{
	if (given->method || given->attractor) {
		opts_error("--paper-method and %s: the paper's method is rk4 with the time average; "
			   "give one of them", given->method ? "--method" : "--attractor");
		return -1;
	}
	/* the library's (ss_lyap_job_paper); h: common_validate's */
	ss_lyap_job c;
	lyap_job_core(job, &c);
	ss_lyap_job_paper(&c, SS_LYAP_KEEP_H | (given->dt_ortho ? SS_LYAP_KEEP_DT_ORTHO : 0)
			      | (given->last ? SS_LYAP_KEEP_LAST : 0)
			      | (given->t_total ? SS_LYAP_KEEP_T_TOTAL : 0)
			      | (given->t_transient ? SS_LYAP_KEEP_T_TRANSIENT : 0));
	lyap_method_parse(ss_stepper_type_name(c.type), &job->method);
	job->attractor = c.attractor;
	job->spec = c.spec;
	return 0;
}

void
lyap_job_defaults(lyap_job *job, lyap_given *given, common_settings *cs)
{
	common_defaults(cs);
	memset(job, 0, sizeof *job);
	memset(given, 0, sizeof *given);
	ss_lyap_spec_default(&job->spec, SS_MODEL_DIM);
	lyap_attractor_defaults(job);
	lyap_default_method(job, &cs->cfg);
}

int
lyap_option(int c, const char *arg, common_settings *cs, lyap_job *job, lyap_given *given,
	    long *kexp, long *blocks)
{
	given->method |= c == O_METHOD;
	given->attractor |= c == O_ATTRACTOR;
	given->dt_ortho |= c == O_DTORTHO;
	given->last |= c == O_LAST;
	given->t_total |= c == O_TTOTAL;
	given->t_transient |= c == O_TTRANS;
	if (c == O_METHOD)
		return lyap_method_parse(arg, &job->method) ? -1 : 1;
	int r = common_option(c, arg, cs);
	if (!r)
		r = lyap_spectrum_option(c, arg, job, kexp, blocks);
	if (!r)
		r = lyap_attractor_option(c, arg, job);
	return r;
}

int
lyap_options_done(common_settings *cs, lyap_job *job, const lyap_given *given, long kexp)
{
	if (common_validate(cs))
		return -1;
	if (cs->paper_method && lyap_paper_method(job, given))
		return -1;
	if (cs->nonsmooth && given->method) {
		opts_error("--model nonsmooth has its own integrator (nonsmooth-dopri5): drop "
			   "--method");
		return -1;
	}
	if (cs->nonsmooth) {   /* the limit's own time average and search */
		job->method.name = ss_stepper_type_name(ss_stepper_nonsmooth);
		job->method.base = job->method.ext = ss_stepper_nonsmooth;
	}
	if (!given->last && kexp != SS_MODEL_DIM)   /* the default trace needs all 8 */
		job->spec.last_from_trace = 0;
	return 0;
}

int
lyap_attractor_option(int c, const char *arg, lyap_job *job)
{
	switch (c) {
	case O_ATTRACTOR:
		return opts_choice("--attractor", arg, "off", "auto", &job->attractor) ? -1 : 1;
	case O_ORBIT_RTOL:
		if (opts_double_gt("--orbit-rtol", arg, 0, &job->orbit_rtol))
			return -1;
		if (!(job->orbit_rtol >= 1e-14 && job->orbit_rtol <= 1e-6)) {
			opts_error("--orbit-rtol: expected a number in [1e-14, 1e-6], got '%s'", arg);
			return -1;
		}
		return 1;
	case O_MAX_PERIOD:
		if (opts_long_ge("--max-period", arg, 1, &job->max_period))
			return -1;
		if (job->max_period > 1000) {
			opts_error("--max-period: expected a whole number in 1..1000, got '%s'", arg);
			return -1;
		}
		return 1;
	case O_QUIET:
		return opts_double_ge("--quiet-time", arg, 0, &job->quiet_time) ? -1 : 1;
	case O_ORBIT_EVALS: {
		double v;
		if (opts_double_ge("--orbit-evals", arg, 0, &v))
			return -1;
		if (v > 1e15 || v != floor(v)) {
			opts_error("--orbit-evals: expected a whole number in 0..1e15, got '%s'", arg);
			return -1;
		}
		job->orbit_evals = (long)v;
		return 1;
	}
	default:
		return 0;
	}
}

void
lyap_orbit_settings(const lyap_job *job, ss_orbit_spec *sp, ss_stepper_config *search,
		    ss_stepper_config *maps)
{
	ss_lyap_job c;
	lyap_job_core(job, &c);
	ss_lyap_job_orbit(&c, sp, search, maps);   /* the library's */
}

static int
orbit_progress(double t, double t_end, long candidates, void *data)
{
	progress_ctx *c = data;
	if (run_interrupted())
		return 1;   /* stop: ss_orbit_spectrum returns SS_STOPPED */
	if (!c->job->progress)
		return 0;
	double now = run_wall_seconds();
	if (now >= c->next_report) {
		c->next_report = now + 0.5;
		fprintf(stderr, "\r%s%s: attractor search, tau = %.6g of at most %.6g, %ld "
			"candidates, %.1f s   ", c->job->label ? "V0 = " : "lyapunov",
			c->job->label ? c->job->label : "", t, t_end, candidates, now - c->wall0);
		fflush(stderr);
	}
	return 0;
}

/* The steppers' stop (ss_stepper_config.stop): a single advance of the
 * search can take millions of tiny steps (an absurd --v0), far more than
 * the time between two calls of orbit_progress. */
static int
orbit_stop(void *data)
{
	(void)data;
	return run_interrupted();
}

int
lyap_orbit_run(const lyap_job *job, ss_orbit_result **out, double *cpu)
{
	char msg[2048];
	ss_params p = job->params;
	ss_lyap_job cj;
	lyap_job_core(job, &cj);
	cj.cfg.stop = orbit_stop;   /* the search's trajectory and its maps */
	progress_ctx pc = { job, run_wall_seconds(), 0 };
	cj.search_progress = orbit_progress;
	cj.progress_data = &pc;
	double c0 = run_thread_cpu_seconds();
	int st = ss_lyap_job_search(&cj, &p, job->y0, out, msg, sizeof msg);
	if (cpu)
		*cpu = run_thread_cpu_seconds() - c0;
	const char *pre = job->label ? job->label : "", *sep = job->label ? ": " : "";
	if (job->progress)
		fputc('\n', stderr);
	if (st == SS_STOPPED) {   /* orbit_progress or orbit_stop: an interrupt */
		opts_error("%s%sinterrupted; no output written", pre, sep);
		ss_orbit_result_free(*out);
		*out = NULL;
		return EXIT_INTERRUPT;
	}
	if (st == SS_EINVAL) {
		opts_error("%s%s%s", pre, sep, msg);
		ss_orbit_result_free(*out);
		*out = NULL;
		return EXIT_USAGE;
	}
	if (st != SS_SUCCESS) {
		opts_error("%s%sattractor search: %s (%s)", pre, sep, msg, ss_status_name(st));
		ss_orbit_result_free(*out);
		*out = NULL;
		return EXIT_SOLVER;
	}
	return EXIT_OK;
}

void
lyap_orbit_print(FILE *f, const lyap_job *job, const ss_orbit_result *r, double cpu)
{
	int periodic = r->kind == SS_ORBIT_PERIODIC;
	const int ns = ss_stepper_type_has(job->method.base, SS_STEPPER_NONSMOOTH);
	fprintf(f, "Lyapunov spectrum of %s, V0 = %g, from its attractor: a stable %s\n",
		ns ? "the limit eps -> 0 of eq. (7) (--model nonsmooth)" : "eq. (7)",
		job->params.v0, periodic ? "periodic orbit" : "fixed point");
	if (periodic)
		fprintf(f, "of period T = %.10g (%ld crossings of V1 = 0 rising), found at tau = %.6g\n"
			"(distance %.2e, %.2e four periods later; Newton residual %.2e after %d\n"
			"iterations); exponents ln|mu_i| / T from its Floquet multipliers mu_i%s.\n"
			"Maps: rk8pd rtol = %g; trajectory: %s rtol = %g.\n\n",
			r->period, r->crossings, r->t_found, r->distance, r->distance_later,
			r->residual, r->iterations,
			r->qr_repetitions > 0 ? " (by the periodic QR\nalgorithm: some are below "
			"the monodromy matrix's resolution)" : "", job->orbit_rtol,
			ns ? "nonsmooth-dopri5" : "dopri5-exp", job->cfg.rtol);
	else
		fprintf(f, "reached by tau = %.6g (distance %.2e; residual %.2e); exponents: the real\n"
			"parts of the Jacobian's eigenvalues there.\n\n", r->t_found, r->distance,
			r->residual);
	fprintf(f, "   i      lambda_i        error bar    zero band     lambda_i/ln2    %s\n",
		periodic ? "multiplier mu_i" : "eigenvalue");
	for (size_t i = 0; i < r->n; i++)
		fprintf(f, "  %2zu  %+14.7e   %.3e   %.3e   %+12.5f   %+.6e %+.6ei%s\n", i + 1,
			r->exponents[i], r->error[i], r->tolerance[i], r->exponents[i] / M_LN2,
			r->mult_re[i], r->mult_im[i],
			r->last_from_trace && i + 1 == r->n ? "   (sum rule)" : "");
	fprintf(f, "\n  error bar: %s\n  zero band: z = %g error bars%s.\n\n",
		periodic ? "the change when the maps' tolerances are 100x looser"
			 : "1e3 DBL_EPSILON ||J||_F (the eigenvalues' rounding)",
		job->spec.z, periodic ? " + |the trivial exponent| (0 in exact arithmetic)" : "");
	if (ns && periodic)
		fprintf(f, "  a stick phase a period: its multiplier is exactly 0, lambda = -inf\n");
	else
		fprintf(f, "  mean divergence <tr J>      = %+.7e\n", r->mean_div);
	fprintf(f, "  Kaplan-Yorke dimension      = %.4f\n", r->ky_dim);
	fprintf(f, "  classification: %s (%d positive, %d zero, %d negative)\n",
		ss_lyap_kind_name(r->lyap_kind), r->n_positive, r->n_zero, r->n_negative);
	fprintf(f, "  cpu %.2f s; %ld steps, %ld rhs evaluations, %ld candidates tried\n", cpu,
		r->stats.steps, r->stats.rhs_evals, r->candidates);
}

/* ---- --replicas ------------------------------------------------------ */

typedef struct {
	const lyap_job *job;
	double wall0, next_report;
	int threads;
} replicas_ctx;

static int
replicas_stop(void *data)
{
	(void)data;
	return run_interrupted();
}

static int
replicas_done(size_t r, size_t finished, size_t R, void *data)
{
	replicas_ctx *c = data;
	(void)r;
	if (run_interrupted())
		return 1;   /* stop: SS_STOPPED */
	if (!c->job->progress)
		return 0;
	double now = run_wall_seconds(), el = now - c->wall0;
	if (now < c->next_report && finished < R)
		return 0;
	c->next_report = now + 0.5;
	fprintf(stderr, "\rlyapunov: %zu of %zu replicas done on %d thread%s, %.1f s, ~%.1f s "
		"left   %s", finished, R, c->threads, c->threads == 1 ? "" : "s", el,
		el * (double)(R - finished) / (double)finished, finished == R ? "\n" : "");
	fflush(stderr);
	return 0;
}

/* The replicas of the time average (ss_lyap_job_replicas): an exit code
 * after any message; *out the result on EXIT_OK; *wall its wall time. */
static int
lyap_replicas_run(const lyap_job *job, ss_lyap_replica_spec *rs, ss_lyap_replicas **out,
		  double *wall)
{
	char msg[2048];
	ss_params p = job->params;
	ss_lyap_job cj;
	lyap_job_core(job, &cj);
	replicas_ctx rc = { job, run_wall_seconds(), 0, rs->threads };
	rs->stop = replicas_stop;
	rs->done = replicas_done;
	rs->data = &rc;
	if (job->progress) {
		fprintf(stderr, "lyapunov: %zu replicas on %d thread%s...", rs->replicas,
			rs->threads, rs->threads == 1 ? "" : "s");
		fflush(stderr);
	}
	int st = ss_lyap_job_replicas(&cj, &p, job->y0, rs, out, msg, sizeof msg);
	*wall = run_wall_seconds() - rc.wall0;
	const char *m = strncmp(msg, "lyapunov: ", 10) == 0 ? msg + 10 : msg;
	if (st == SS_STOPPED) {
		if (job->progress)
			fputc('\n', stderr);
		opts_error("interrupted; no output written");
		return EXIT_INTERRUPT;
	}
	if (st == SS_EINVAL) {
		opts_error("%s", m);
		return EXIT_USAGE;
	}
	if (st != SS_SUCCESS) {
		if (job->progress)
			fputc('\n', stderr);
		opts_error("%s (%s)", m, ss_status_name(st));
		return EXIT_SOLVER;
	}
	return EXIT_OK;
}

static void
lyap_replicas_print(FILE *f, const lyap_job *job, const ss_lyap_replicas *r,
		    const ss_lyap_replica_spec *rs, double cpu, double wall)
{
	const ss_lyap_spec *sp = &job->spec;
	char meth[96];
	if (ss_stepper_type_has(job->method.base, SS_STEPPER_FIXED_STEP))
		snprintf(meth, sizeof meth, "%s h = %g", job->method.name, job->cfg.h);
	else
		snprintf(meth, sizeof meth, "%s rtol = %g atol = %g", job->method.name,
			 job->cfg.rtol, job->cfg.atol);
	size_t R = r->replicas;
	const char *comp = ss_model_state_names()[rs->component];
	const int ns = ss_stepper_type_has(job->method.base, SS_STEPPER_NONSMOOTH);
	fprintf(f, "Lyapunov spectrum of %s, V0 = %g: %s, %s%s every %g,\n"
		"T = %g after a transient of %g (window [%g, %g]), %s tangent;\n"
		"%zu replicas: replica r = 0..%zu from Y0 with %s += %g (r + 1)\n\n",
		ns ? "the limit eps -> 0 of eq. (7) (--model nonsmooth)" : "eq. (7)",
		job->params.v0, meth, ss_ortho_name(sp->ortho),
		sp->single_precision ? " (single precision)" : "", sp->dt_ortho, sp->t_total,
		sp->t_transient, r->t_start, r->t_end, job->dense_tangent ? "dense" : "structured",
		R, R - 1, comp, rs->step);
	fprintf(f, "   i      lambda_i        std. error   batch means   ratio   zero band     "
		"lambda_i/ln2\n");
	for (size_t i = 0; i < r->k; i++)
		fprintf(f, "  %2zu  %+14.7e   %.3e    %.3e   %5.2f   %.3e   %+12.5f%s\n", i + 1,
			r->mean[i], r->mean_se[i], r->batch_se[i], r->ratio[i], r->tolerance[i],
			r->mean[i] / M_LN2, ns && i + 1 == SS_MODEL_DIM ? "   (8-dim. rule)"
			: sp->last_from_trace && i + 1 == r->k ? "   (sum rule)" : "");
	fprintf(f, "\n  lambda_i: the mean of the %zu replicas (natural log per unit of tau).\n"
		"  std. error (the error bar shown): the replicas' standard deviation / sqrt(%zu);\n"
		"  a 95 %% interval is lambda_i +- %.3f std. errors (Student's t, %zu degrees of\n"
		"  freedom).  batch means: the same standard error as each run's batch means\n"
		"  (%zu batches) predict it, sqrt(sum of their squares) / %zu.  ratio: std. error\n"
		"  / batch means, ~1 where the batch means are right (itself uncertain by ~%.0f %%\n"
		"  at %zu replicas).  zero band: z = %g std. errors + the change from the second\n"
		"  half of the window.\n\n", R, R, r->t95, R - 1, r->n_blocks, R,
		100 / sqrt(2.0 * (double)(R - 1)), R, sp->z);
	fprintf(f, "  %s = %+.7e +- %.2e (batch means %.2e, ratio %.2f)\n",
		ns && r->k >= SS_MODEL_DIM - 1 ? "7-volume rate (the adjoint)" :
		"mean divergence <tr J>     ", r->div, r->div_se, r->div_batch_se, r->div_ratio);
	if (ns && r->k >= SS_MODEL_DIM - 1) {
		double s = 0;
		for (size_t i = 0; i < SS_MODEL_DIM - 1; i++)
			s += r->mean[i];
		fprintf(f, "  sum of lambda_1..7          = %+.7e (residual %+.3e)\n", s,
			r->sum_residual_mean);
	} else if (r->k == r->n) {
		double s = 0;
		for (size_t i = 0; i < r->k; i++)
			s += r->mean[i];
		fprintf(f, "  sum of the exponents        = %+.7e (residual %+.3e)\n", s,
			r->sum_residual_mean);
	}
	fprintf(f, "  largest spread in one interval: max_i ln R_ii - min_i ln R_ii = %.2f%s\n",
		r->max_log_spread_max, r->saturated
		? "\n  WARNING: beyond 29.1 (9.7 in single precision) the smallest R_ii is rounding\n  noise: the last exponent"
		  "\n  is a floor set by dt-ortho, not a rate; use a smaller --dt-ortho or --last trace"
		: "");
	fprintf(f, "  Kaplan-Yorke dimension      = %.4f\n", r->ky_dim);
	fprintf(f, "  classification: %s (%d positive, %d zero, %d negative)\n",
		ss_lyap_kind_name(r->kind), r->n_positive, r->n_zero, r->n_negative);
	fprintf(f, "\n  replica  %-9s      lambda_1        std. error      <tr J>        cpu s\n",
		comp);
	for (size_t q = 0; q < R; q++)
		fprintf(f, "  %7zu  %-12.6g  %+14.7e   %.3e   %+12.5e  %7.2f\n", q,
			r->y0[q * r->n + rs->component], r->exponents[q * r->k], r->se[q * r->k],
			r->mean_div[q], r->cpu_seconds[q]);
	fprintf(f, "\n  cpu %.2f s (%.2f s wall on %d thread%s); %ld steps, %ld rhs evaluations, "
		"%ld intervals each\n", cpu, wall, rs->threads, rs->threads == 1 ? "" : "s",
		r->stats.steps + r->transient_stats.steps,
		r->stats.rhs_evals + r->transient_stats.rhs_evals, r->intervals);
}

/* The file of either answer (exactly one of r, orb non-NULL): the
 * library's layout (ss_file_lyapunov_write), commit; an exit code after
 * any message. */
static int
write_file(ss_h5out *h, const char *out, const lyap_job *job, const ss_lyap_result *r,
	   const ss_orbit_result *orb, double cpu, const char *command_line)
{
	ss_lyap_job cj;
	lyap_job_core(job, &cj);
	int e = ss_file_lyapunov_write(h, command_line, &cj, &job->params, job->y0, r, orb, cpu);
	return run_commit(h, e, "-o", out);
}


int
cmd_lyapunov(int argc, char **argv, const char *command_line)
{
	common_settings cs;
	lyap_job job;
	lyap_given given;
	lyap_job_defaults(&job, &given, &cs);   /* T = 1e5 after 1e4, the paper's */
	cs.nonsmooth_ok = 1;   /* the limit: ss_nonsmooth_lyapunov, ss_nonsmooth_orbit_find */
	const char *out = NULL;
	int quiet = 0, c, bad = 0;
	long kexp = SS_MODEL_DIM, blocks = 0, running = 1000;   /* blocks 0: the default */
	long replicas = 0, threads = 0;   /* 0: not given */
	opts_set_command("lyapunov");
	optind = 1;
	while (!bad && (c = getopt_long(argc, argv, "o:qh", longopts, NULL)) != -1) {
		int r = lyap_option(c, optarg, &cs, &job, &given, &kexp, &blocks);
		if (r) {
			bad = r < 0;
			continue;
		}
		switch (c) {
		case O_PRECISION: bad = opts_choice("--precision", optarg, "double", "single", &job.spec.single_precision); break;
		case O_RUNNING: bad = opts_long_ge("--running", optarg, 1, &running); break;
		case O_REPLICAS:
			bad = opts_long_range("--replicas", optarg, 2, SS_LYAP_REPLICAS_MAX, &replicas);
			break;
		case O_THREADS: bad = opts_long_range("--threads", optarg, 1, 1024, &threads); break;
		case 'o': out = optarg; break;
		case 'q': quiet = 1; break;
		case 'h':
			common_usage(stdout, usage);
			common_usage(stdout, replicas_usage);
			common_usage(stdout, lyap_target_usage);
			common_usage(stdout, lyap_attractor_usage);
			common_usage(stdout, usage2);
			return EXIT_OK;
		default: bad = 1; break;
		}
	}
	if (opts_end(bad, argc, argv) || lyap_options_done(&cs, &job, &given, kexp))
		return EXIT_USAGE;
	job.params = cs.params;
	job.cfg = cs.cfg;
	memcpy(job.y0, cs.y0, sizeof job.y0);
	if (lyap_job_check(&job, kexp, &blocks) != 0)
		return EXIT_USAGE;
	if (running > 1000000) {
		opts_error("--running: expected a whole number in 1..1e6, got %ld", running);
		return EXIT_USAGE;
	}
	if (threads && !replicas) {
		opts_error("--threads: it belongs to --replicas (one run is one thread), which is "
			   "not given");
		return EXIT_USAGE;
	}
	if (replicas && job.spec.target_stderr > 0) {
		opts_error("--replicas and --target-stderr: the stopping rule stops each run on its "
			   "own batch means, the error bars --replicas replaces; give one of them");
		return EXIT_USAGE;
	}
	int oc = out ? run_check_output("-o", out) : EXIT_OK;
	if (oc != EXIT_OK)
		return oc;
	job.spec.n_running = (size_t)running;
	job.progress = !quiet && isatty(STDERR_FILENO);
	job.label = NULL;   /* messages: "stickslip lyapunov: ..." already */
	char err[1024];
	run_install_signals();
	ss_h5out *h = NULL;
	if (out && !(h = ss_h5out_create(out, err, sizeof err))) {
		opts_error("-o %s: %s", out, err);
		return EXIT_OUTPUT;
	}
	ss_lyap_result *r = NULL;
	double cpu = 0, cpu_orbit = 0;
	int code;
	if (job.attractor) {
		ss_orbit_result *orb = NULL;
		code = lyap_orbit_run(&job, &orb, &cpu_orbit);
		if (code != EXIT_OK) {
			ss_h5out_abort(h);
			return code;
		}
		if (orb->kind != SS_ORBIT_NONE) {
			lyap_orbit_print(stdout, &job, orb, cpu_orbit);
			if (replicas)
				fprintf(stdout, "  --replicas %ld: not run (the exact exponents of an "
					"attractor are no time average)\n", replicas);
			code = h ? write_file(h, out, &job, NULL, orb, cpu_orbit, command_line) : EXIT_OK;
			ss_orbit_result_free(orb);
			return code;
		}
		fprintf(stdout, "attractor search: no stable fixed point or periodic orbit by tau = "
			"%.6g (%s; %.2f s): the time average follows\n\n", orb->t_end,
			orb->gave_up == 2 ? "the candidates' maps spent --orbit-evals"
			: orb->gave_up ? "no near-return for --quiet-time" : "t-transient + t-total",
			cpu_orbit);
		ss_orbit_result_free(orb);
	}
	if (replicas) {
		ss_lyap_replica_spec rs = SS_LYAP_REPLICA_SPEC_INIT;
		rs.replicas = (size_t)replicas;
		int cores = ss_pool_default_threads();
		rs.threads = threads ? (int)threads : cores < replicas ? cores : (int)replicas;
		ss_lyap_replicas *rr = NULL;
		double wall = 0;
		code = lyap_replicas_run(&job, &rs, &rr, &wall);
		if (code != EXIT_OK) {
			ss_h5out_abort(h);
			return code;
		}
		cpu = rr->cpu_total + cpu_orbit;
		lyap_replicas_print(stdout, &job, rr, &rs, cpu, wall);
		if (h) {
			ss_lyap_job cj;
			lyap_job_core(&job, &cj);
			int e = ss_file_lyapunov_replicas_write(h, command_line, &cj, &job.params,
								job.y0, rr, &rs, cpu);
			code = run_commit(h, e, "-o", out);
		}
		ss_lyap_replicas_free(rr);
		return code;
	}
	code = lyap_job_run(&job, &r, &cpu);
	if (code != EXIT_OK) {
		ss_h5out_abort(h);
		return code;
	}
	cpu += cpu_orbit;
	lyap_print(stdout, &job, r, cpu);
	code = h ? write_file(h, out, &job, r, NULL, cpu, command_line) : EXIT_OK;
	ss_lyap_result_free(r);
	return code;
}
