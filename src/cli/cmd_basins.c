/* cmd_basins.c -- `stickslip basins`: where the starts of a 2-D slice of
 * initial conditions of eq. (7) end (ss_basins.h): a grid of two state
 * components, the others at --y0, each start integrated with the Poincare
 * section until its section points repeat (a cycle of k crossings) or
 * its motion stops (an equilibrium), the attractors labelled by their
 * section fingerprints in start order; with --random N, N seeded random
 * starts in the same box, for the statistics of transient lengths (the
 * survival function, the mean, the exponential tail's rate: the
 * "transients" mode).  The command parses, calls, reports.
 *
 * The integrator is the sections' (ss_analysis_integrator(SS_ANALYSIS_
 * BIFURCATION): dopri5-exp at rtol 1e-9, its measurements in analysis.c).
 * Each start is one record of the pool (threads), of the MPI ranks under
 * mpirun with a -Dmpi=enabled build, and of the journal FILE.h5.partial,
 * as the sweeps' values are (sweep_cli.h), so a basin image survives an
 * interrupt (--resume) and does not depend on threads or ranks; the
 * labels are given after the last start, in start order.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmds.h"
#include "common.h"
#include "opts.h"
#include "run.h"
#include "stickslip/ss_dist.h"
#include "stickslip/ss_io.h"
#include "stickslip/ss_journal.h"
#include "sweep_cli.h"

static const char usage[] =
"Usage: stickslip basins [OPTIONS] -o FILE.h5\n"
"\n"
"Basins of attraction of eq. (7) over a 2-D slice of initial conditions:\n"
"two state variables over a grid, the others at --y0.  Each start is\n"
"integrated with the Poincare section until its section points repeat (a\n"
"cycle of k crossings: 'confirm' crossings in a row each within --tol of\n"
"the one k before, and converging) or its motion stops (an equilibrium),\n"
"or until --max-time (not settled: chaotic, or a transient longer than\n"
"that).  The attractors are told apart by their section fingerprints and\n"
"numbered in start order; each start's label and settle time (the\n"
"transient's length) go to FILE.h5 (python -m stickslip.plot.basins FILE.h5).\n"
"With --random N: N random starts in the same box instead of the grid, and\n"
"the statistics of their transient lengths (survival function, mean,\n"
"exponential tail's rate) on stdout and in the file.\n"
"\n"
"Slice:\n"
"  --x VAR           the first varied state variable (default X1): " OPTS_STATES "\n"
"  --x-range A,B     its range, A <= B, ends included (default:\n"
"                    -0.05,0.05)\n"
"  --nx N            grid points along it, 1..1e5 (default 20)\n"
"  --y VAR           the second (default X2), not --x\n"
"  --y-range A,B     its range (default: -0.05,0.05)\n"
"  --ny N            (default 20); at most 1e7 starts in all\n"
"  --random N        N random starts uniform in the box instead of the grid,\n"
"                    1..1e7 (the transient statistics)\n"
"  --seed S          the random starts' seed, 0..2^63-1 (default 1)\n"
"Settling:\n"
"  --max-time T      give up on a start at this time, > 0 (default 1e5)\n"
"  --max-period K    longest cycle, in crossings, 1..1000 (default 64)\n"
"  --tol D           near-return of the section points (relative max-norm),\n"
"                    in (0, 1) (default 1e-6: 1e3 x the section's accuracy)\n"
"  --confirm N       crossings in a row that settle a start (at least 3 per\n"
"                    period), 2..1e6 (default 64)\n"
"  --match-tol D     two fingerprints are one attractor, in (0, 1) (default\n"
"                    1e-3)\n"
"  --check-time T    the equilibrium test's interval, > 0 (default 100)\n"
"  --fit-from T      the transients' exponential fit from this length on,\n"
"                    >= 0 (default: the shortest transient)\n"
"Section:\n"
"  --var VAR         the section's variable: " OPTS_STATES " (default V1)\n"
"  --direction D     rising (default), falling or either\n"
"\n";

static const char usage2[] =
COMMON_USAGE_MODEL
"  (--y0 sets the components not varied; the varied two are ignored)\n"
COMMON_USAGE_INTEGRATOR
"                    (default dopri5-exp, rtol 1e-9, atol 1e-11: the sections')\n"
COMMON_USAGE_PAPER_METHOD
"Run:\n"
"  --threads N       worker threads, >= 1 (default: all cores; under\n"
"                    mpirun/srun per rank); the results do not depend on N,\n"
"                    nor on the number of ranks\n"
"  --resume          continue the interrupted run in FILE.h5.partial (same\n"
"                    options and build)\n"
"Output:\n"
"  -o, --output F    the HDF5 file to write (required)\n"
"  -q, --quiet       no table on stdout and no progress on stderr\n"
"  -h, --help        this text\n"
"\n"
"Exit status: 0 success, 2 bad usage or input, 3 a solver failure at some\n"
"start (the file is written, the failures are listed) or a failed MPI rank,\n"
"4 output error, 130 interrupted (finished starts are kept in\n"
"FILE.h5.partial: add --resume).\n";

enum {
	O_X = O_COMMON_END, O_XRANGE, O_NX, O_Y, O_YRANGE, O_NY, O_RANDOM, O_SEED, O_MAXTIME,
	O_MAXPER, O_TOL, O_CONFIRM, O_MATCH, O_CHECK, O_FIT, O_VAR, O_DIR, O_THREADS, O_RESUME
};

static const struct option longopts[] = {
	COMMON_LONGOPTS,
	{ "x", required_argument, NULL, O_X },
	{ "x-range", required_argument, NULL, O_XRANGE },
	{ "nx", required_argument, NULL, O_NX },
	{ "y", required_argument, NULL, O_Y },
	{ "y-range", required_argument, NULL, O_YRANGE },
	{ "ny", required_argument, NULL, O_NY },
	{ "random", required_argument, NULL, O_RANDOM },
	{ "seed", required_argument, NULL, O_SEED },
	{ "max-time", required_argument, NULL, O_MAXTIME },
	{ "max-period", required_argument, NULL, O_MAXPER },
	{ "tol", required_argument, NULL, O_TOL },
	{ "confirm", required_argument, NULL, O_CONFIRM },
	{ "match-tol", required_argument, NULL, O_MATCH },
	{ "check-time", required_argument, NULL, O_CHECK },
	{ "fit-from", required_argument, NULL, O_FIT },
	{ "var", required_argument, NULL, O_VAR },
	{ "direction", required_argument, NULL, O_DIR },
	{ "threads", required_argument, NULL, O_THREADS },
	{ "resume", no_argument, NULL, O_RESUME },
	{ "output", required_argument, NULL, 'o' },
	{ "quiet", no_argument, NULL, 'q' },
	{ "help", no_argument, NULL, 'h' },
	{ NULL, 0, NULL, 0 },
};

/* A state variable by name for option opt: 0, or -1 after the message. */
static int
state_var(const char *opt, const char *arg, size_t *comp)
{
	for (size_t i = 0; i < SS_MODEL_DIM; i++)
		if (strcmp(arg, ss_model_state_names()[i]) == 0) {
			*comp = i;
			return 0;
		}
	char names[128];
	opts_state_names(" ", names, sizeof names);
	opts_error("%s: expected one of %s, got '%s'", opt, names, arg);
	return -1;
}

/* "A,B" with A <= B: 0, or -1 after the message. */
static int
range(const char *opt, const char *arg, double *lo, double *hi)
{
	double v[2];
	if (opts_double_list(opt, arg, v, 2))
		return -1;
	if (!(v[0] <= v[1])) {
		opts_error("%s: expected A,B with A <= B, got '%s'", opt, arg);
		return -1;
	}
	*lo = v[0];
	*hi = v[1];
	return 0;
}

/* A number in (0, 1): 0, or -1 after the message. */
static int
unit_interval(const char *opt, const char *arg, double *out)
{
	if (opts_double_gt(opt, arg, 0, out))
		return -1;
	if (!(*out < 1)) {
		opts_error("%s: expected a number in (0, 1), got '%s'", opt, arg);
		return -1;
	}
	return 0;
}

typedef struct {
	ss_basins_spec sp;
	ss_params params;
	ss_system sys;
	double *records;   /* by index (rank 0) */
	size_t rl;
} basins_ctx;

/* Start p into its record (ss_pool_compute_fn); a stepper the library
 * cannot make stops the job (exit 2: the checks let through a setting it
 * refuses). */
static int
compute_start(size_t p, double *rec, char *msg, ss_pool_poll_fn poll, void *poll_data, void *ctx)
{
	const basins_ctx *c = ctx;
	int st = ss_basins_point(&c->sp, p, rec, msg, SS_POOL_MSG, poll, poll_data);
	return st == SS_EINVAL ? EXIT_USAGE : st == SS_ENOMEM ? EXIT_SOLVER : st;
}

static void
store(const double *rec, void *data)
{
	basins_ctx *c = data;
	size_t p = (size_t)rec[SS_BR_INDEX];
	memcpy(c->records + p * c->rl, rec, c->rl * sizeof(double));
}

static void
failure(const double *rec, const char *msg, char *out, size_t len, void *data)
{
	(void)rec; (void)data;
	snprintf(out, len, "%s", msg);
}

static void
print_result(const ss_basins_spec *sp, const ss_basins_result *r, double t_fit)
{
	const char *const *nm = ss_model_state_names();
	printf("Basins of eq. (7)%s over %s x %s, %zu starts (%s), section %s = 0 %s:\n",
	       ss_stepper_type_has(sp->type, SS_STEPPER_NONSMOOTH) ? " in the limit eps -> 0" : "",
	       nm[sp->axis[0]], nm[sp->axis[1]], r->n_starts, sp->random ? "random" : "grid",
	       nm[sp->component], sp->direction > 0 ? "rising" : sp->direction < 0 ? "falling"
										 : "either");
	printf("\n  label  kind         k  period        starts  fraction  %s of its point\n",
	       nm[sp->axis[0]]);
	for (size_t a = 0; a < r->n_attractors; a++) {
		const ss_basin_attractor *at = &r->attractors[a];
		printf("  %5zu  %-11s %3ld  %-12.6g  %6zu  %8.4f  %.6g\n", a,
		       ss_settle_kind_name(at->kind), at->k, at->period, at->count,
		       (double)at->count / (double)r->n_starts, at->point[sp->axis[0]]);
	}
	printf("     -1  not settled by tau = %g: %zu starts (%.4f)\n", sp->t_max, r->n_unsettled,
	       (double)r->n_unsettled / (double)r->n_starts);
	if (r->n_failed)
		printf("     -2  integrator failed: %zu starts\n", r->n_failed);
	ss_transient_stats ts;
	size_t used = 0;
	if (ss_basins_transients(sp, r, t_fit, &ts, NULL, NULL, &used) != SS_SUCCESS
	    || ts.n_settled == 0) {
		printf("\nTransients: none settled.\n");
		return;
	}
	printf("\nTransient lengths (settle times) of %zu starts, %zu not settled by %g "
	       "(censored):\n", ts.n, ts.n_censored, ts.t_censor);
	printf("  mean of the settled   %.6g +- %.2g (standard error%s)\n", ts.mean, ts.mean_se,
	       ts.n_censored ? "; a lower bound: some are censored" : "");
	printf("  median                %.6g\n", ts.median);
	printf("  exponential tail from %.6g: rate %.6g +- %.2g per tau, mean lifetime %.6g +- "
	       "%.2g\n", ts.t_fit, ts.rate, ts.rate_se, ts.mle_mean, ts.mle_mean_se);
	printf("  (%zu starts in the tail, %zu settled; KS distance %.3g, sqrt(n) KS %.3g: "
	       "below 1.36 the exponential law is not rejected at 5%%)\n", ts.n_tail, ts.n_events,
	       ts.ks, ts.ks_n);
}

static int basins(int argc, char **argv, const char *command_line);

int
cmd_basins(int argc, char **argv, const char *command_line)
{
	return sweep_main("basins", basins, argc, argv, command_line);
}

static int
basins(int argc, char **argv, const char *command_line)
{
	common_settings cs;
	common_defaults(&cs);
	ss_analysis_integrator(SS_ANALYSIS_BIFURCATION, &cs.type, &cs.cfg);
	cs.nonsmooth_ok = 1;   /* --model nonsmooth: the limit's basins */
	basins_ctx c;
	memset(&c, 0, sizeof c);
	ss_basins_spec *sp = &c.sp;
	ss_basins_spec_default(sp);
	sp->axis[0] = SS_X1;
	sp->axis[1] = SS_X2;
	sp->lo[0] = sp->lo[1] = -0.05;
	sp->hi[0] = sp->hi[1] = 0.05;
	sp->component = SS_SECTION_DEFAULT_COMPONENT;
	sp->direction = SS_SECTION_DEFAULT_DIRECTION;
	long nx = 20, ny = 20, random = 0, seed = 1, threads = ss_pool_default_threads();
	long maxper = sp->max_period, confirm = sp->confirm;
	double t_fit = -1;
	const char *out = NULL;
	int c_opt, bad = 0, quiet = 0, resume = 0, grid_given = 0;
	opts_set_command("basins");
	optind = 1;
	while (!bad && (c_opt = getopt_long(argc, argv, "o:qh", longopts, NULL)) != -1) {
		int r = common_option(c_opt, optarg, &cs);
		if (r) {
			bad = r < 0;
			continue;
		}
		switch (c_opt) {
		case O_X: bad = state_var("--x", optarg, &sp->axis[0]); break;
		case O_Y: bad = state_var("--y", optarg, &sp->axis[1]); break;
		case O_XRANGE: bad = range("--x-range", optarg, &sp->lo[0], &sp->hi[0]); break;
		case O_YRANGE: bad = range("--y-range", optarg, &sp->lo[1], &sp->hi[1]); break;
		case O_NX: bad = opts_long_range("--nx", optarg, 1, 100000, &nx); grid_given = 1; break;
		case O_NY: bad = opts_long_range("--ny", optarg, 1, 100000, &ny); grid_given = 1; break;
		case O_RANDOM: bad = opts_long_range("--random", optarg, 1, 10000000L, &random); break;
		case O_SEED: bad = opts_long_ge("--seed", optarg, 0, &seed); break;
		case O_MAXTIME: bad = opts_double_gt("--max-time", optarg, 0, &sp->t_max); break;
		case O_MAXPER: bad = opts_long_range("--max-period", optarg, 1, 1000, &maxper); break;
		case O_TOL: bad = unit_interval("--tol", optarg, &sp->tol); break;
		case O_CONFIRM: bad = opts_long_range("--confirm", optarg, 2, 1000000L, &confirm); break;
		case O_MATCH: bad = unit_interval("--match-tol", optarg, &sp->match_tol); break;
		case O_CHECK: bad = opts_double_gt("--check-time", optarg, 0, &sp->t_check); break;
		case O_FIT: bad = opts_double_ge("--fit-from", optarg, 0, &t_fit); break;
		case O_VAR: bad = state_var("--var", optarg, &sp->component); break;
		case O_DIR: bad = opts_direction(optarg, &sp->direction); break;
		case O_THREADS: bad = opts_long_range("--threads", optarg, 1, 1024, &threads); break;
		case O_RESUME: resume = 1; break;
		case 'o': out = optarg; break;
		case 'q': quiet = 1; break;
		case 'h':
			common_usage(stdout, usage);
			common_usage(stdout, usage2);
			printf("\nThis build: %s.\n", ss_dist_build());
			return EXIT_OK;
		default: bad = 1; break;
		}
	}
	if (opts_end(bad, argc, argv) || common_validate(&cs))
		return EXIT_USAGE;
	if (sp->axis[0] == sp->axis[1]) {
		opts_error("--y: expected another variable than --x, got %s twice",
			   ss_model_state_names()[sp->axis[0]]);
		return EXIT_USAGE;
	}
	if (random && grid_given) {
		opts_error("--random: a set of random starts has no grid: drop --nx and --ny");
		return EXIT_USAGE;
	}
	if (!random && (double)nx * (double)ny > 1e7) {
		opts_error("--nx x --ny: at most 1e7 starts, got %ld x %ld", nx, ny);
		return EXIT_USAGE;
	}
	if (t_fit >= sp->t_max) {
		opts_error("--fit-from %g: expected a length below --max-time %g", t_fit, sp->t_max);
		return EXIT_USAGE;
	}
	if (!out) {
		opts_error("missing -o FILE.h5 (try 'stickslip basins --help')");
		return EXIT_USAGE;
	}
	sp->n[0] = (size_t)nx;
	sp->n[1] = (size_t)ny;
	sp->random = (size_t)random;
	sp->seed = (unsigned long long)seed;
	sp->max_period = maxper;
	sp->confirm = confirm;
	sp->threads = (int)threads;
	c.params = cs.params;
	c.sys = ss_model_system_for(cs.type, &c.params);
	sp->sys = &c.sys;
	sp->type = cs.type;
	sp->cfg = cs.cfg;
	sp->base = cs.y0;
	char msg[1024];
	if (ss_basins_check(sp, msg, sizeof msg) != SS_SUCCESS) {
		opts_error("%s", msg);
		return EXIT_USAGE;
	}
	int code = sweep_check_output(out);
	if (code != EXIT_OK)
		return code;
	if (sweep_check_stepper(sp->type, &c.params, &sp->cfg))
		return EXIT_USAGE;
	size_t N = ss_basins_starts(sp);
	c.rl = SS_BASINS_RECORD_LEN(SS_MODEL_DIM);
	char *header = ss_basins_journal_header(sp, &c.params);
	ss_basins_result *res = NULL;
	sweep_run run;
	memset(&run, 0, sizeof run);
	if (!header) {
		opts_error("out of memory");
		code = EXIT_USAGE;
		goto out;
	}
	if (ss_dist_rank() == 0) {
		c.records = malloc(N * c.rl * sizeof(double));
		if (!c.records) {
			opts_error("out of memory for %zu starts", N);
			code = EXIT_USAGE;
			goto out;
		}
	}
	run = (sweep_run){
		.command = "basins", .unit = "starts", .out = out, .resume = resume, .quiet = quiet,
		.header = header, .store = store, .failure = failure, .data = &c,
		.farm = { .n = N, .rec_len = c.rl, .threads = (int)threads,
			  .compute = compute_start, .ctx = &c },
	};
	code = sweep_drive(&run);
	if (code != EXIT_OK || ss_dist_rank() > 0)
		goto out;
	int st = ss_basins_classify(sp, c.records, &res, msg, sizeof msg);
	if (st != SS_SUCCESS) {
		opts_error("%s", msg);
		code = st == SS_ENOMEM ? EXIT_OUTPUT : EXIT_USAGE;
		goto out;
	}
	if (!quiet)
		print_result(sp, res, t_fit);
	char err[1024];
	ss_h5out *h = ss_h5out_create(out, err, sizeof err);
	if (!h) {
		opts_error("-o %s: %s", out, err);
		code = EXIT_OUTPUT;
		goto out;
	}
	int e = ss_file_basins_write(h, command_line, &c.params, sp, res, t_fit, run.failures,
				     threads, ss_dist_size());
	code = run_commit(h, e, "-o", out);
	if (code == EXIT_OK && !quiet) {
		double cpu = 0;
		for (size_t p = 0; p < N; p++)
			cpu += res->cpu[p];
		fprintf(stderr, "basins: %zu starts in %.1f s (CPU %.1f s in the starts; %d rank%s x "
			"%ld thread%s), %zu attractor%s, %zu not settled, %zu failed: %s\n", N,
			run_wall_seconds() - run.wall0, cpu, ss_dist_size(),
			ss_dist_size() == 1 ? "" : "s", threads, threads == 1 ? "" : "s",
			res->n_attractors, res->n_attractors == 1 ? "" : "s", res->n_unsettled,
			res->n_failed, out);
	}
out:
	sweep_finish(&run, code);
	if (code == EXIT_OK && run.nfailed)
		code = EXIT_SOLVER;
	ss_basins_result_free(res);
	free(c.records);
	free(header);
	return code;
}
