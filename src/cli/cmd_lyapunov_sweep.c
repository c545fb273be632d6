/* cmd_lyapunov_sweep.c -- `stickslip lyapunov-sweep`: the Lyapunov spectrum
 * of eq. (7) (ss_lyapunov.h) over a line or a grid of one or two model
 * parameters, for maps of the largest exponent and of the number of
 * positive exponents (python -m stickslip.plot.lyapmap).
 *
 * Each point is one ss_lyapunov_compute() from Y0 (zero by default, as the
 * paper) with the swept parameters set: an independent problem.  Points go
 * to worker threads on demand (their costs differ 10x: a fixed point is
 * cheap for CVODE, a chaotic orbit is not) -- and under mpirun/srun with a
 * -Dmpi=enabled build to the threads of every rank (ss_dist.h) -- so the
 * result does not depend on how many threads or ranks there are.  Points
 * are numbered p = i n2 + j over (P1[i], P2[j]) (row-major; n2 = 1 for a
 * line); each finished one is a record of the journal FILE.h5.partial
 * (ss_journal.h) at once, and the HDF5 file is written from them at the end.
 *
 * Defaults: the method of `stickslip lyapunov` (lyap_default_method in
 * cmd_lyapunov.c, with the measurements that chose it: --attractor auto,
 * else dopri5-exp (dopri5-exp-tangent on the tangent system) at rtol 1e-8,
 * 7 tangent vectors with lambda_8 from the sum rule, Gram-Schmidt every
 * 10), over a map's shorter
 * window, T = 5e3 after a transient of 5e3; the error bars and zero bands
 * stored with each point say what the short T costs.  --attractor auto
 * costs a map nothing and makes it exact where it can (README "Lyapunov
 * maps": `--n 24 --threads 1` 20.2 s of CPU with and without it, 14 of
 * the 24 values then exact, 10 of them called quasi-periodic by the short
 * time average).  --paper-method: the
 * paper's settings, RK4 h = 0.001, Gram-Schmidt every 0.5 on 8 vectors, no
 * attractor shortcut, T = 1e5 after 1e4 (lyap_paper_method).
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmds.h"
#include "common.h"
#include "stickslip/ss_dist.h"
#include "stickslip/ss_io.h"
#include "stickslip/ss_journal.h"
#include "lyap_cli.h"
#include "opts.h"
#include "run.h"
#include "sweep_cli.h"

static const char usage[] =
"Usage: stickslip lyapunov-sweep [OPTIONS] -o FILE.h5\n"
"\n"
"Lyapunov spectra of eq. (7) over N values of one model parameter, or an\n"
"N x N2 grid of two: for maps of the largest exponent and of the number of\n"
"positive exponents (python -m stickslip.plot.lyapmap FILE.h5).\n"
"Every point starts from Y0 (zero by default, as the paper).\n"
"\n"
"The defaults: the method of 'stickslip lyapunov' (--attractor auto, else\n"
"dopri5-exp rtol 1e-8, --last trace, --dt-ortho 10) over --t-total 5e3 after\n"
"--t-transient 5e3.  --paper-method: the paper's, rk4 h = 0.001,\n"
"--dt-ortho 0.5 --last qr --attractor off --t-total 1e5 --t-transient 1e4\n"
"(an explicit --h, --dt-ortho, --last, --t-total, --t-transient is kept).\n"
"\n"
COMMON_USAGE_MODEL
"Integrator:\n"
"  --method M        the integrator (default dopri5-exp; rk4 the paper's), one\n"
"                    of:\n"
COMMON_USAGE_TANGENT_METHODS
"  --h H             rk4 step, > 0 (default 0.001); first step of the adaptive\n"
"                    methods after each re-orthonormalisation\n"
"  --rtol R          relative tolerance, in (0, 1) (default 1e-8)\n"
"  --atol A          absolute tolerance of the state, > 0 (default 1e-10)\n"
"  --max-steps N     adaptive steps allowed per interval (default 1e7)\n"
"  --tangent T       structured (default) or dense J v\n"
COMMON_USAGE_PAPER_METHOD
"                    and the paper's spectrum settings (above)\n"
"Sweep:\n"
"  --param NAME      the swept parameter (default v0): " OPTS_PARAMS "\n"
"  --from A --to B   its range, ends included (default 0.001 .. 0.05 for v0;\n"
"                    required for any other); B < A runs downwards; A = B\n"
"                    only with --n 1\n"
"  --n N             number of values, 1..1e8 (default 50)\n"
"  --values A,B,...  explicit values in this order, instead of --from, --to\n"
"                    and --n\n"
"  --param2 NAME     a second parameter for a 2-D map, with --from2 A --to2 B\n"
"                    (required) and --n2 N (default 10), or --values2 LIST\n"
"  --threads N       worker threads, >= 1 (default: all cores; under\n"
"                    mpirun/srun per rank: the cores it is bound to); the\n"
"                    results do not depend on N, nor on the number of ranks\n"
"  --resume          continue the interrupted sweep in FILE.h5.partial (same\n"
"                    options and build; refused while another run holds it)\n"
"Spectrum (as 'stickslip lyapunov'):\n"
"  --t-transient T   time before the tangent starts, >= 0 (default 5e3)\n"
"  --t-total T       averaging time, a multiple of dt-ortho (default 5e3)\n"
"  --dt-ortho D      re-orthonormalisation interval, > 0 (default 10)\n"
"  --ortho O         cgs (default), mgs, householder\n"
"  --exponents K     the K leading exponents, 1..8 (default 8)\n"
"  --last L          trace or qr (default trace when all 8 exponents are\n"
"                    asked, else qr; trace: lambda_8 by the sum rule, 7\n"
"                    vectors)\n"
"  --blocks B        batches for the standard errors (default\n"
"                    min(32, T/dt-ortho))\n"
"  --z Z             error-bar multiplier of the classification (default 3)\n";

static const char usage2[] =
"Output:\n"
"  -o, --output F    the HDF5 file to write (required)\n"
"  -q, --quiet       no progress on stderr\n"
"  -h, --help        this text\n"
"\n"
"Exit status: 0 success, 2 bad usage or input, 3 a solver failure at some\n"
"point (the file is written, the failures are listed) or a failed MPI rank,\n"
"4 output error, 130 interrupted (finished points are kept in\n"
"FILE.h5.partial: add --resume).\n";

enum {
	O_AXIS1 = O_COMMON_END, O_AXIS2 = O_AXIS1 + SWEEP_AXIS_NOPTS,
	O_THREADS = O_AXIS2 + SWEEP_AXIS_NOPTS, O_RESUME
};

static const struct option longopts[] = {
	COMMON_LONGOPTS,
	LYAP_SPECTRUM_LONGOPTS,
	SWEEP_AXIS_LONGOPTS("", O_AXIS1),
	SWEEP_AXIS_LONGOPTS("2", O_AXIS2),
	{ "threads", required_argument, NULL, O_THREADS },
	{ "resume", no_argument, NULL, O_RESUME },
	LYAP_ATTRACTOR_LONGOPTS,
	{ "output", required_argument, NULL, 'o' },
	{ "quiet", no_argument, NULL, 'q' },
	{ "help", no_argument, NULL, 'h' },
	{ NULL, 0, NULL, 0 },
};

/* A point's record is the library's (ss_analysis.h: SS_LSW_*,
 * SS_LYAP_SWEEP_RECORD_LEN), and so is its computation
 * (ss_lyap_sweep_point). */
#define REC_LEN(k) SS_LYAP_SWEEP_RECORD_LEN(k)

typedef struct {
	lyap_job job;          /* the base parameters, integrator and spectrum */
	int two;               /* a 2-D map */
	size_t param[2];       /* the swept parameters */
	double from[2], to[2]; /* the ends (of a list: its first and last) */
	size_t n[2];           /* values of each; n[1] = 1 for a line */
	double *v[2];
	const char *listed[2]; /* --values, --values2 (NULL: a range) */
	size_t npts;           /* n[0] n[1] */
	ss_lyap_sweep_spec lsp;   /* the library's spec of the same (lyap_sweep_spec) */
} map_spec;

/* The library's spec from the command's (after every check). */
static void
lyap_sweep_spec(map_spec *m, int threads)
{
	ss_lyap_sweep_spec *l = &m->lsp;
	memset(l, 0, sizeof *l);
	lyap_job_core(&m->job, &l->job);
	l->base = m->job.params;
	for (int a = 0; a < 2; a++) {
		l->param[a] = m->param[a];
		l->values[a] = m->v[a];
		l->n[a] = m->n[a];
	}
	l->two = m->two;
	memcpy(l->y0, m->job.y0, sizeof l->y0);
	l->threads = threads;
}

/* The options a message of ss_lyap_sweep_check is about, by the field it
 * names (the first that occurs in it): the library names its spec's fields,
 * the user gave options. */
static const char *
check_options(const char *msg)
{
	static const struct { const char *field, *options; } map[] = {
		{ "two parameters", "--param, --param2" },
		{ "param[", "--param, --param2" },
		{ "values1", "--values, --from, --to" },
		{ "values2", "--values2, --from2, --to2" },
		{ "threads", "--threads" },
		{ "y0", "--y0" },
		{ "attractor search", "--attractor, --orbit-rtol, --max-period, --quiet-time" },
		{ "orbit_rtol", "--orbit-rtol" },
		{ "quiet_time", "--quiet-time" },
		{ "orbit_evals", "--orbit-evals" },
		{ "target_stderr", "--target-stderr" },
		{ "last_from_trace", "--last, --exponents" },
		{ "k = ", "--exponents" },
		{ "n_blocks", "--blocks" },
		{ "t_total", "--t-total, --dt-ortho" },
		{ "dt_ortho", "--dt-ortho" },
		{ "analytic Jacobian", "--jacobian, --method" },
	};
	for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
		if (strstr(msg, map[i].field))
			return map[i].options;
	return "the model and integrator options";   /* a parameter's, a stepper's */
}

/* The library's check of the whole job (ss_lyap_sweep_check): 0, or the
 * message naming the options, and -1. */
static int
check_job(map_spec *m)
{
	char msg[1024];
	if (ss_lyap_sweep_check(&m->lsp, msg, sizeof msg) == SS_SUCCESS)
		return 0;
	opts_error("%s: %s", check_options(msg), msg);
	return -1;
}

/* Point p into its record (ss_pool_compute_fn): the library's, a spec the
 * checks let through but the library refuses stopping the job (exit 2). */
static int
compute_point(size_t p, double *rec, char *msg, ss_pool_poll_fn poll, void *poll_data, void *ctx)
{
	const map_spec *m = ctx;
	int st = ss_lyap_sweep_point(&m->lsp, p, rec, msg, SS_POOL_MSG, poll, poll_data);
	return st == SS_EINVAL ? EXIT_USAGE : st;
}

/* ---- rank 0: the results, the journal, the file ---- */

typedef struct {
	const map_spec *m;
	size_t k;
	double *records;   /* npts x REC_LEN(k), by index */
} map_ctx;

/* A point's record (sweep_run.store), kept by its index: the file's
 * datasets are made of them (ss_file_lyapunov_sweep_write). */
static void
store(const double *rec, void *data)
{
	map_ctx *c = data;
	size_t p = (size_t)rec[SS_LSW_INDEX], rl = REC_LEN(c->k);
	memcpy(c->records + p * rl, rec, rl * sizeof(double));
}

/* The message names the point already (sweep_run.failure). */
static void
failure(const double *rec, const char *msg, char *out, size_t len, void *data)
{
	(void)rec; (void)data;
	snprintf(out, len, "%s", msg);
}

static int
write_result(const char *out, map_ctx *c, const sweep_run *run, int threads,
	     const char *command_line)
{
	const map_spec *m = c->m;
	char err[1024];
	ss_h5out *h = ss_h5out_create(out, err, sizeof err);
	if (!h) {
		opts_error("-o %s: %s", out, err);
		return EXIT_OUTPUT;
	}
	int r = ss_file_lyapunov_sweep_write(h, command_line, &m->lsp, m->from, m->to, c->records,
					     run->failures, threads, ss_dist_size());
	return run_commit(h, r, "-o", out);
}

static int lyapunov_sweep(int argc, char **argv, const char *command_line);

int
cmd_lyapunov_sweep(int argc, char **argv, const char *command_line)
{
	return sweep_main("lyapunov-sweep", lyapunov_sweep, argc, argv, command_line);
}

static void
free_ctx(map_ctx *c)
{
	free(c->records);
}

static int
lyapunov_sweep(int argc, char **argv, const char *command_line)
{
	common_settings cs;
	map_spec m;
	memset(&m, 0, sizeof m);
	lyap_job *job = &m.job;
	lyap_given given;
	lyap_job_defaults(job, &given, &cs);   /* as `lyapunov`'s; a map's shorter window: */
	job->spec.t_transient = 5e3;
	job->spec.t_total = 5e3;
	cs.nonsmooth_ok = 1;   /* the limit: each point as `lyapunov --model nonsmooth` */
	const char *out = NULL;
	int quiet = 0, c, bad = 0, resume = 0;
	long kexp = SS_MODEL_DIM, blocks = 0, threads = ss_pool_default_threads();
	sweep_axis ax[2];
	sweep_axis_init(&ax[0], "", "v0", 0.001, 0.05, 50);
	sweep_axis_init(&ax[1], "2", NULL, 0, 0, 10);
	opts_set_command("lyapunov-sweep");
	optind = 1;
	while (!bad && (c = getopt_long(argc, argv, "o:qh", longopts, NULL)) != -1) {
		int r = lyap_option(c, optarg, &cs, job, &given, &kexp, &blocks);
		if (!r)
			r = sweep_axis_option(&ax[0], O_AXIS1, c, optarg);
		if (!r)
			r = sweep_axis_option(&ax[1], O_AXIS2, c, optarg);
		if (r) {
			bad = r < 0;
			continue;
		}
		switch (c) {
		case O_THREADS: bad = opts_long_ge("--threads", optarg, 1, &threads); break;
		case O_RESUME: resume = 1; break;
		case 'o': out = optarg; break;
		case 'q': quiet = 1; break;
		case 'h':
			common_usage(stdout, usage);
			common_usage(stdout, lyap_target_usage);
			common_usage(stdout, lyap_attractor_usage);
			common_usage(stdout, usage2);
			printf("\nThis build: %s.\n", ss_dist_build());
			return EXIT_OK;
		default: bad = 1; break;
		}
	}
	if (opts_end(bad, argc, argv) || lyap_options_done(&cs, job, &given, kexp))
		return EXIT_USAGE;
	m.two = ax[1].have_param;
	if (!m.two && (ax[1].range_opt || ax[1].values_arg)) {
		opts_error("--from2/--to2/--n2/--values2: they belong to --param2, which is not "
			   "given");
		return EXIT_USAGE;
	}
	int code = EXIT_OK;
	char *header = NULL;
	map_ctx ctx;
	memset(&ctx, 0, sizeof ctx);
	sweep_run run;
	memset(&run, 0, sizeof run);
	if (sweep_axis_finish(&ax[0], &cs) || (m.two && sweep_axis_finish(&ax[1], &cs))) {
		code = EXIT_USAGE;
		goto out;
	}
	for (int a = 0; a < 1 + m.two; a++) {
		m.param[a] = ax[a].param;
		m.from[a] = ax[a].from;
		m.to[a] = ax[a].to;
		m.n[a] = ax[a].count;
		m.v[a] = ax[a].v;
		m.listed[a] = ax[a].listed ? ax[a].values_arg : NULL;
	}
	if (!m.two) {
		m.n[1] = 1;
		ax[1].v = m.v[1] = malloc(sizeof(double));
		if (m.v[1])
			m.v[1][0] = NAN;
	}
	if ((double)m.n[0] * (double)m.n[1] > 1e8 || threads > 1024) {
		opts_error("%s", threads > 1024 ? "--threads: at most 1024"
						: "--n x --n2: at most 1e8 points");
		code = EXIT_USAGE;
		goto out;
	}
	m.npts = m.n[0] * m.n[1];
	job->params = cs.params;
	job->cfg = cs.cfg;
	memcpy(job->y0, cs.y0, sizeof job->y0);
	job->spec.n_running = 1;   /* a map keeps no running estimates */
	if (lyap_job_check(job, kexp, &blocks) != 0) {
		code = EXIT_USAGE;
		goto out;
	}
	if (!out) {
		opts_error("missing -o FILE.h5 (try 'stickslip lyapunov-sweep --help')");
		code = EXIT_USAGE;
		goto out;
	}
	if ((code = sweep_check_output(out)) != EXIT_OK)
		goto out;
	if (sweep_check_stepper(job->method.base, &job->params, &job->cfg)) {
		code = EXIT_USAGE;
		goto out;
	}
	lyap_sweep_spec(&m, (int)threads);
	if (check_job(&m)) {
		code = EXIT_USAGE;
		goto out;
	}
	ctx.m = &m;
	ctx.k = job->spec.k;
	int listed[2] = { m.listed[0] != NULL, m.listed[1] != NULL };
	header = m.v[1] ? ss_lyap_sweep_journal_header(&m.lsp, m.from, m.to, listed) : NULL;
	if (!header) {
		opts_error("out of memory");
		code = EXIT_USAGE;
		goto out;
	}
	size_t np = m.npts, k = ctx.k;
	run = (sweep_run){
		.command = "lyapunov-sweep", .unit = "points", .out = out, .resume = resume,
		.quiet = quiet, .header = header, .store = store, .failure = failure,
		.data = &ctx,
		.farm = { .n = np, .rec_len = REC_LEN(k), .threads = (int)threads,
			  .compute = compute_point, .ctx = &m },
	};
	if (ss_dist_rank() == 0) {
		ctx.records = calloc(np * REC_LEN(k), sizeof(double));
		if (!ctx.records) {
			opts_error("out of memory for %zu points", np);
			code = EXIT_USAGE;
			goto out;
		}
	}
	code = sweep_drive(&run);
	if (code != EXIT_OK || ss_dist_rank() > 0)
		goto out;
	code = write_result(out, &ctx, &run, (int)threads, command_line);
	if (code == EXIT_OK && !quiet) {
		double cpu = 0;
		for (size_t p = 0; p < np; p++)
			cpu += ctx.records[p * REC_LEN(k) + SS_LSW_CPU];
		fprintf(stderr, "lyapunov-sweep: %zu points in %.1f s (CPU %.1f s in the "
			"points; %d rank%s x %ld thread%s), %zu failed: %s\n", np,
			run_wall_seconds() - run.wall0, cpu, ss_dist_size(),
			ss_dist_size() == 1 ? "" : "s", threads, threads == 1 ? "" : "s",
			run.nfailed, out);
	}
out:
	sweep_finish(&run, code);
	if (code == EXIT_OK && run.nfailed)
		code = EXIT_SOLVER;
	free_ctx(&ctx);
	free(header);
	sweep_axis_free(&ax[0]);
	sweep_axis_free(&ax[1]);
	return code;
}
