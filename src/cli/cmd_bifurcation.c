/* cmd_bifurcation.c -- `stickslip bifurcation`: the paper's Fig. 5.
 *
 * For each of N values of V0, evenly spaced over [V0_MIN, V0_MAX] (ends
 * included), one Poincare section (V1 = 0 rising by default) from zero
 * initial conditions: the first SKIP crossings dropped, the next KEEP kept.
 * The paper gives no range; the default [0.001, 0.05] spans every V0 of its
 * Table 1 (0.001 ... 0.05) and N = 400 is its count.
 *
 * Values are shared out to threads (ss_sweep.h); each finished value goes to
 * the journal FILE.h5.partial at once (ss_journal.h), and when all are done the
 * HDF5 file is written from it and the journal removed.  --resume picks up
 * a journal left by a killed or interrupted run.
 *
 * Started by an MPI launcher (a -Dmpi=enabled build; ss_dist.h), every rank
 * parses the same options, rank 0 alone keeps the journal and writes the
 * file, and the values go to the ranks' threads on demand as farm records
 * (the journal's own record, ss_sweep_record_encode): each value is the same
 * ss_sweep_run computation as without MPI, so the datasets are identical.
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
#include "opts.h"
#include "run.h"
#include "sweep_cli.h"

static const char usage[] =
"Usage: stickslip bifurcation [OPTIONS] -o FILE.h5\n"
"\n"
"A bifurcation diagram of eq. (7) over V0 (the paper's Fig. 5) or any other\n"
"model parameter: for each of N values from A to B (or those listed), a\n"
"Poincare section from the initial state Y0 (zero by default, as the\n"
"paper); the first SKIP crossings are dropped and the next KEEP stored.\n"
"\n"
"Cost at the paper's scale (400 values x 1150 crossings, 2 cores, README):\n"
"the default (the cheapest measured at RK4's accuracy), dopri5-exp rtol 1e-9\n"
"atol 1e-11, sections ~2e-10 off in ~65 s;\n"
"--paper-method (RK4 h = 0.001) ~5e-10 off in ~15 min (13.6x the CPU);\n"
"--method rkck --rtol 1e-8 --atol 1e-10 ~5e-7 off in ~2 min.\n"
"\n"
COMMON_USAGE_MODEL
COMMON_USAGE_INTEGRATOR
COMMON_USAGE_PAPER_METHOD
"Sweep:\n"
"  --param P         the swept parameter (default v0): " OPTS_PARAMS "\n"
"  --from A --to B   its range, ends included (default 0.001 .. 0.05 for v0;\n"
"                    required for any other); B < A runs downwards\n"
"                    (hysteresis, with --start continue); A = B only with\n"
"                    --n 1\n"
"  --n N             number of values, 1..1e8 (default 400, the paper's)\n"
"  --values A,B,...  explicit values in this order, instead of --from, --to\n"
"                    and --n\n"
"  --v0-min V, --v0-max V\n"
"                    --from and --to of V0 (the older spelling)\n"
"  --start S         zero (default: every V0 from Y0, as the paper) or\n"
"                    continue (each V0 from the last state of the previous:\n"
"                    sequential, --threads does not apply)\n"
"  --threads N       worker threads, >= 1 (default: all cores); the results\n"
"                    do not depend on N; under mpirun/srun, per rank (default:\n"
"                    the cores the rank is bound to)\n"
"  --resume          continue the interrupted sweep in FILE.h5.partial (same\n"
"                    options and build; refused while another run holds it)\n";

/* the rest of the help (one string of it would pass C's 4095 bytes) */
static const char usage2[] =
"Section:\n"
SECTION_USAGE
"  (--n x --keep x 72 bytes of sections must fit in memory)\n"
"Output:\n"
"  -o, --output F    the HDF5 file to write (required)\n"
"  -q, --quiet       no progress on stderr\n"
"  -h, --help        this text\n"
"\n"
"Exit status: 0 success, 2 bad usage or input, 3 a solver failure at some V0\n"
"(the file is written, the failures are listed), 4 output error, 130\n"
"interrupted (finished values are kept in FILE.h5.partial: add --resume).\n";

enum {
	O_AXIS = O_COMMON_END, O_VMIN = O_AXIS + SWEEP_AXIS_NOPTS, O_VMAX, O_START, O_THREADS,
	O_RESUME, O_SECTION
};

static const struct option longopts[] = {
	COMMON_LONGOPTS,
	SWEEP_AXIS_LONGOPTS("", O_AXIS),
	{ "v0-min", required_argument, NULL, O_VMIN },
	{ "v0-max", required_argument, NULL, O_VMAX },
	{ "start", required_argument, NULL, O_START },
	{ "threads", required_argument, NULL, O_THREADS },
	{ "resume", no_argument, NULL, O_RESUME },
	SECTION_LONGOPTS(O_SECTION),
	{ "output", required_argument, NULL, 'o' },
	{ "quiet", no_argument, NULL, 'q' },
	{ "help", no_argument, NULL, 'h' },
	{ NULL, 0, NULL, 0 },
};

/* The results rank 0 holds, filled from the journal and as values finish. */
typedef struct {
	const ss_sweep_spec *sp;
	const char *name;        /* the swept parameter */
	double *t, *y, *t_reached, *y_end, *cpu;
	long *found, *kept, *status;
	size_t nshort;
} bif_ctx;

/* A record (ss_sweep_record_encode) into the arrays (sweep_run.store). */
static void
store(const double *rec, void *data)
{
	bif_ctx *c = data;
	ss_sweep_result r;
	ss_sweep_record_decode(c->sp->keep, rec, &r);
	const long keep = c->sp->keep;
	size_t i = r.index;
	for (long k = 0; k < keep; k++) {
		c->t[i * keep + k] = k < r.kept ? r.t[k] : NAN;
		for (int d = 0; d < SS_MODEL_DIM; d++)
			c->y[(i * keep + k) * SS_MODEL_DIM + d] =
				k < r.kept ? r.y[k * SS_MODEL_DIM + d] : NAN;
	}
	memcpy(c->y_end + i * SS_MODEL_DIM, r.y_end, sizeof r.y_end);
	c->t_reached[i] = r.t_reached;
	c->cpu[i] = r.cpu_seconds;
	c->found[i] = r.found;
	c->kept[i] = r.kept;
	c->status[i] = r.status;
	if (r.status == SS_SECTION_SHORT)
		c->nshort++;
}

/* "V0 = 0.015: why" (sweep_run.failure); V0 spelt as the paper does. */
static void
failure(const double *rec, const char *msg, char *out, size_t len, void *data)
{
	bif_ctx *c = data;
	snprintf(out, len, "%s = %.17g: %s", strcmp(c->name, "v0") == 0 ? "V0" : c->name,
		 c->sp->values[(size_t)rec[0]], msg);
}

/* Value i into its record (ss_pool_compute_fn), on any thread or rank:
 * exactly what ss_sweep_run computes for it within the whole sweep. */
static int
compute(size_t i, double *rec, char *msg, ss_pool_poll_fn poll, void *poll_data, void *ctx)
{
	const ss_sweep_spec *sp = ctx;
	int st = ss_sweep_value(sp, i, rec, msg, SS_POOL_MSG, poll, poll_data);
	if (st == SS_SUCCESS)
		return 0;
	if (st == SS_STOPPED)   /* poll said so */
		return SS_POOL_ABANDONED;
	snprintf(msg, SS_POOL_MSG, "%s = %.17g: %s", ss_params_name(sp->param), sp->values[i],
		 ss_status_name(st));
	return EXIT_SOLVER;
}

/* --start continue: the chain on this thread, each result as a record. */
typedef struct {
	sweep_run *run;
	double *rec;
	int code;   /* sweep_record's exit code when it stopped the chain */
} chain_ctx;

static int
chain_done(const ss_sweep_result *r, void *data)
{
	chain_ctx *c = data;
	const ss_sweep_spec *sp = ((bif_ctx *)c->run->data)->sp;
	ss_sweep_record_encode(sp->keep, r, c->rec);
	c->code = sweep_record(c->rec, r->message, c->run);
	return c->code;   /* non-zero: ss_sweep_run returns SS_STOPPED */
}

static int
chain(sweep_run *run, const unsigned char *todo)
{
	bif_ctx *bc = run->data;
	chain_ctx c = { run, malloc(run->farm.rec_len * sizeof(double)), EXIT_OK };
	if (!c.rec) {
		opts_error("out of memory");
		return EXIT_SOLVER;
	}
	int st = ss_sweep_run(bc->sp, todo, chain_done, sweep_stop_requested, &c);
	free(c.rec);
	if (st == SS_STOPPED)   /* chain_done's code, or the stop hook: an interrupt */
		return c.code != EXIT_OK ? c.code : EXIT_INTERRUPT;
	if (st < 0) {
		opts_error("the sweep failed: %s", ss_status_name(st));
		return EXIT_SOLVER;
	}
	return st;
}

/* The chain goes on from the last value done (sweep_run.prepare). */
static void
chain_resume(sweep_run *run)
{
	bif_ctx *bc = run->data;
	ss_sweep_spec *sp = (ss_sweep_spec *)bc->sp;
	for (size_t i = sp->n; i-- > 0;)
		if (run->done[i]) {
			memcpy(sp->y0, bc->y_end + i * SS_MODEL_DIM, sizeof sp->y0);
			break;
		}
}

/* The file: /bifurcation/P (the swept values, P the parameter: v0 for
 * Fig. 5), t, y, found, kept, status, t_reached, y_end, cpu_seconds. */
static int
write_result(const bif_settings *b, const bif_ctx *c, const sweep_run *run,
	     const char *command_line)
{
	const ss_sweep_spec *sp = c->sp;
	const common_settings *cs = &b->cs;
	const sweep_axis *ax = &b->axis;
	const char *out = b->out, *p = c->name;
	char err[1024];
	ss_h5out *h = ss_h5out_create(out, err, sizeof err);
	if (!h) {
		opts_error("-o %s: %s", out, err);
		return EXIT_OUTPUT;
	}
	ss_file_run fr = { .params = &cs->params, .type = cs->type, .cfg = &cs->cfg,
			   .command_line = command_line };
	ss_file_bifurcation fb = {
		.param = p, .values = sp->values, .n = sp->n, .lo = ax->lo, .hi = ax->hi,
		.order = sweep_axis_direction(ax),
		.start = sp->start, .y0 = sp->y0, .threads = sp->threads, .ranks = ss_dist_size(),
		.cpu_this_run = run->cpu, .component = sp->component, .direction = sp->direction,
		.skip = sp->skip, .keep = sp->keep, .t_max = sp->t_max, .failures = run->failures,
		.t = c->t, .y = c->y, .t_reached = c->t_reached, .y_end = c->y_end, .cpu = c->cpu,
		.found = c->found, .kept = c->kept, .status = c->status,
	};
	int r = ss_file_bifurcation_write(h, &fr, &fb);
	return run_commit(h, r, "-o", out);
}

/* The results rank 0 holds, t and y of every kept crossing, n x keep x
 * (1 + SS_MODEL_DIM) doubles, must fit in size_t and in the machine's
 * memory: a size that overflows would wrap (and the NaN fill write past
 * the buffer), one beyond the memory fail late or be killed.  0, or -1
 * after the message. */
static int
check_memory(size_t n, long keep)
{
	size_t bytes;
	if (__builtin_mul_overflow(n, (size_t)keep, &bytes)
	    || __builtin_mul_overflow(bytes, (1 + SS_MODEL_DIM) * sizeof(double), &bytes)) {
		opts_error("--n x --keep: %zu values x %ld crossings do not fit in memory", n, keep);
		return -1;
	}
	long pages = sysconf(_SC_PHYS_PAGES), psize = sysconf(_SC_PAGESIZE);
	double phys = pages > 0 && psize > 0 ? (double)pages * (double)psize : 0;
	if (phys > 0 && (double)bytes > phys) {
		opts_error("--n x --keep: %zu values x %ld crossings need %.3g GB for the "
			   "sections, more than this machine's %.3g GB of memory", n, keep,
			   1e-9 * (double)bytes, 1e-9 * phys);
		return -1;
	}
	return 0;
}

void
bif_defaults(bif_settings *b)
{
	memset(b, 0, sizeof *b);
	common_defaults(&b->cs);
	/* The default integrator, the library's (ss_analysis_integrator: the
	 * cheapest setting measured at least as accurate as the paper's RK4 h =
	 * 0.001 on a section, dopri5-exp rtol 1e-9 atol 1e-11; the measurements
	 * are in analysis.c).  --paper-method: RK4 h = 0.001. */
	ss_analysis_integrator(SS_ANALYSIS_BIFURCATION, &b->cs.type, &b->cs.cfg);
	/* the paper gives no range; [0.001, 0.05] spans every V0 of its
	 * Table 1, and 400 is its count (ss_analysis.h) */
	sweep_axis_init(&b->axis, "", "v0", SS_SWEEP_DEFAULT_FROM, SS_SWEEP_DEFAULT_TO,
			SS_SWEEP_DEFAULT_N);
	b->axis.aliases = "--v0-min and --v0-max";
	section_opts_defaults(&b->sec);
	b->start = SS_START_ZERO;
	b->threads = ss_pool_default_threads();
}

/* bif_run after its axis is made (b->axis.v allocated; bif_run frees it). */
static int
bif_run_values(bif_settings *b, const char *command_line)
{
	if (!b->out) {
		opts_error("missing -o FILE.h5 (try 'stickslip bifurcation --help')");
		return EXIT_USAGE;
	}
	int oc = sweep_check_output(b->out);
	if (oc != EXIT_OK)
		return oc;
	size_t nn = b->axis.count, keep = (size_t)b->sec.keep;
	if (check_memory(nn, b->sec.keep))
		return EXIT_USAGE;
	if (b->start == SS_START_CONTINUE && ss_dist_size() > 1) {
		opts_error("--start continue: a sequential chain, one value after the other; run "
			   "it without mpirun/srun");
		return EXIT_USAGE;
	}
	if (sweep_check_stepper(b->cs.type, &b->cs.params, &b->cs.cfg))
		return EXIT_USAGE;
	ss_sweep_spec sp = {
		.type = b->cs.type, .cfg = b->cs.cfg, .base = b->cs.params,
		.param = b->axis.param, .values = b->axis.v, .n = nn,
		.component = b->sec.comp, .direction = b->sec.dir, .skip = b->sec.skip,
		.keep = b->sec.keep, .t_max = b->sec.t_max, .start = b->start,
		.threads = b->start == SS_START_CONTINUE ? 1 : (int)b->threads,
	};
	memcpy(sp.y0, b->cs.y0, sizeof sp.y0);
	bif_ctx ctx = { .sp = &sp, .name = b->axis.name };
	sweep_run run = {
		.command = "bifurcation", .unit = "values", .out = b->out, .resume = b->resume,
		.quiet = b->quiet, .store = store, .failure = failure, .data = &ctx,
		.farm = { .n = nn, .rec_len = ss_sweep_record_len(sp.keep), .threads = sp.threads,
			  .compute = compute, .ctx = &sp },
	};
	if (sp.start == SS_START_CONTINUE) {
		run.local = chain;
		run.prepare = chain_resume;
	}
	char *header = ss_sweep_journal_header(&sp, b->axis.lo, b->axis.hi);
	int code = EXIT_OK;
	if (!header) {
		opts_error("out of memory");
		code = EXIT_USAGE;
		goto out;
	}
	run.header = header;
	if (ss_dist_rank() == 0) {
		ctx.t = malloc(nn * keep * sizeof(double));
		ctx.y = malloc(nn * keep * SS_MODEL_DIM * sizeof(double));
		ctx.t_reached = calloc(nn, sizeof(double));
		ctx.y_end = calloc(nn * SS_MODEL_DIM, sizeof(double));
		ctx.cpu = calloc(nn, sizeof(double));
		ctx.found = calloc(nn, sizeof(long));
		ctx.kept = calloc(nn, sizeof(long));
		ctx.status = calloc(nn, sizeof(long));
		if (!ctx.t || !ctx.y || !ctx.t_reached || !ctx.y_end || !ctx.cpu || !ctx.found
		    || !ctx.kept || !ctx.status) {
			opts_error("out of memory for %zu values of %ld crossings", nn, sp.keep);
			code = EXIT_USAGE;
			goto out;
		}
		for (size_t i = 0; i < nn * keep; i++)
			ctx.t[i] = NAN;
		for (size_t i = 0; i < nn * keep * SS_MODEL_DIM; i++)
			ctx.y[i] = NAN;
	}
	code = sweep_drive(&run);
	if (code != EXIT_OK || ss_dist_rank() > 0)
		goto out;
	code = write_result(b, &ctx, &run, command_line);
	if (code == EXIT_OK) {
		if (!b->quiet && ss_dist_mpi())
			fprintf(stderr, "bifurcation: %zu values in %.1f s on %d ranks x %d thread%s, "
				"%zu short, %zu failed: %s\n", nn, run_wall_seconds() - run.wall0,
				ss_dist_size(), sp.threads, sp.threads == 1 ? "" : "s", ctx.nshort,
				run.nfailed, b->out);
		else if (!b->quiet)
			fprintf(stderr, "bifurcation: %zu values in %.1f s (CPU %.1f s on %d "
				"thread%s), %zu short, %zu failed: %s\n", nn,
				run_wall_seconds() - run.wall0, run.cpu, sp.threads,
				sp.threads == 1 ? "" : "s", ctx.nshort, run.nfailed, b->out);
	}
out:
	sweep_finish(&run, code);
	if (code == EXIT_OK && run.nfailed)
		code = EXIT_SOLVER;
	free(header);
	free(ctx.t);
	free(ctx.y);
	free(ctx.t_reached);
	free(ctx.y_end);
	free(ctx.cpu);
	free(ctx.found);
	free(ctx.kept);
	free(ctx.status);
	return code;
}

int
bif_run(bif_settings *b, const char *command_line)
{
	if (b->threads > 1024) {
		opts_error("--threads: at most 1024 threads");
		return EXIT_USAGE;
	}
	if (sweep_axis_finish(&b->axis, &b->cs)) {
		sweep_axis_free(&b->axis);   /* a --values list refused after its parse */
		return EXIT_USAGE;
	}
	int code = bif_run_values(b, command_line);
	sweep_axis_free(&b->axis);   /* on every path, the early refusals included */
	return code;
}

static int
bifurcation(int argc, char **argv, const char *command_line)
{
	bif_settings b;
	bif_defaults(&b);
	int c, bad = 0, cont = 0, threads_given = 0;
	opts_set_command("bifurcation");
	optind = 1;
	while (!bad && (c = getopt_long(argc, argv, "o:qh", longopts, NULL)) != -1) {
		int r = common_option(c, optarg, &b.cs);
		if (!r)
			r = sweep_axis_option(&b.axis, O_AXIS, c, optarg);
		if (!r)
			r = section_option(&b.sec, O_SECTION, c, optarg);
		if (r) {
			bad = r < 0;
			continue;
		}
		switch (c) {
		case O_VMIN: bad = sweep_axis_alias(&b.axis, "--v0-min", 0, optarg) < 0; break;
		case O_VMAX: bad = sweep_axis_alias(&b.axis, "--v0-max", 1, optarg) < 0; break;
		case O_START:
			bad = opts_choice("--start", optarg, "zero", "continue", &cont);
			b.start = cont ? SS_START_CONTINUE : SS_START_ZERO;
			break;
		case O_THREADS:
			bad = opts_long_ge("--threads", optarg, 1, &b.threads);
			threads_given = 1;
			break;
		case O_RESUME: b.resume = 1; break;
		case 'o': b.out = optarg; break;
		case 'q': b.quiet = 1; break;
		case 'h':
			common_usage(stdout, usage);
			common_usage(stdout, usage2);
			return EXIT_OK;
		default: bad = 1; break;
		}
	}
	if (opts_end(bad, argc, argv))
		return EXIT_USAGE;
	b.cs.nonsmooth_ok = 1;
	if (common_validate(&b.cs))
		return EXIT_USAGE;
	if (b.cs.nonsmooth && b.axis.name && strcmp(b.axis.name, "eps") == 0) {
		opts_error("--param eps with --model nonsmooth: the limit has no eps to sweep");
		return EXIT_USAGE;
	}
	if (b.start == SS_START_CONTINUE && threads_given && b.threads > 1) {
		opts_error("--start continue and --threads %ld: the chain is sequential, one value "
			   "after the other, on one thread; drop --threads", b.threads);
		return EXIT_USAGE;
	}
	if ((b.axis.range_opt && (strcmp(b.axis.range_opt, "--v0-min") == 0
				  || strcmp(b.axis.range_opt, "--v0-max") == 0))
	    && strcmp(b.axis.name, "v0") != 0) {
		opts_error("%s: the range of V0 only; with --param %s give --from and --to",
			   b.axis.range_opt, b.axis.name);
		return EXIT_USAGE;
	}
	return bif_run(&b, command_line);
}

int
cmd_bifurcation(int argc, char **argv, const char *command_line)
{
	return sweep_main("bifurcation", bifurcation, argc, argv, command_line);
}
