/* cmd_bifurcation.c -- `stickslip bifurcation`: the paper's Fig. 5.
 *
 * For each of N values of V0, evenly spaced over [V0_MIN, V0_MAX] (ends
 * included), one Poincare section (V1 = 0 rising by default) from zero
 * initial conditions: the first SKIP crossings dropped, the next KEEP kept.
 * The paper gives no range; the default [0.001, 0.05] spans every V0 of its
 * Table 1 (0.001 ... 0.05) and N = 400 is its count.
 *
 * Values are shared out to threads (ss_sweep.h); each finished value goes to
 * the journal FILE.h5.partial at once (journal.h), and when all are done the
 * HDF5 file is written from it and the journal removed.  --resume picks up
 * a journal left by a killed or interrupted run.
 *
 * Started by an MPI launcher (a -Dmpi=enabled build; dist.h), every rank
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
#include "dist.h"
#include "farm.h"
#include "stickslip/ss_io.h"
#include "stickslip/ss_journal.h"
#include "opts.h"
#include "run.h"
#include "sweep_cli.h"

static const char usage[] =
"Usage: stickslip bifurcation [OPTIONS] -o FILE.h5\n"
"\n"
"A bifurcation diagram of eq. (7) over V0 (the paper's Fig. 5): for each of N\n"
"values in [V0_MIN, V0_MAX], a Poincare section from the initial state Y0\n"
"(zero by default, as the paper); the first SKIP crossings are dropped and\n"
"the next KEEP stored.\n"
"\n"
"Cost at the paper's scale (400 values x 1150 crossings, 2 cores, README):\n"
"RK4 h = 0.001 ~15 min, sections ~5e-10 off; --method dopri5-exp --rtol 1e-9\n"
"--atol 1e-11 ~2e-10 off in ~65 s (13.6x less CPU than RK4); --method rkck\n"
"(rtol 1e-8) ~5e-7 off in ~2 min (7.4x less).\n"
"\n"
COMMON_USAGE_MODEL
COMMON_USAGE_INTEGRATOR
"Sweep:\n"
"  --v0-min V        first V0 (default 0.001)\n"
"  --v0-max V        last V0 (default 0.05); below --v0-min the sweep runs\n"
"                    downwards (hysteresis, with --start continue); equal to\n"
"                    it only with --n 1\n"
"  --n N             number of values, 1..1e8 (default 400, the paper's)\n"
"  --values A,B,...  explicit V0 values in this order, instead of --v0-min,\n"
"                    --v0-max and --n\n"
"  --start S         zero (default: every V0 from Y0, as the paper) or\n"
"                    continue (each V0 from the last state of the previous:\n"
"                    sequential, --threads does not apply)\n"
"  --threads N       worker threads, >= 1 (default: all cores); the results\n"
"                    do not depend on N; under mpirun/srun, per rank (default:\n"
"                    the cores the rank is bound to)\n"
"  --resume          continue the interrupted sweep in FILE.h5.partial (same\n"
"                    options and build; refused while another run holds it)\n"
"Section:\n"
"  --var VAR         " OPTS_STATES " (default V1)\n"
"  --direction D     rising (default), falling or either\n"
"  --skip N          crossings dropped first, 0..1e9 (default 1000)\n"
"  --keep N          crossings kept, 1..1e9 (default 150); --n x --keep x 72\n"
"                    bytes must fit in memory\n"
"  --max-time T      give up on a value at this time, > 0 (default 1e5)\n"
"Output:\n"
"  -o, --output F    the HDF5 file to write (required)\n"
"  -q, --quiet       no progress on stderr\n"
"  -h, --help        this text\n"
"\n"
"Exit status: 0 success, 2 bad usage or input, 3 a solver failure at some V0\n"
"(the file is written, the failures are listed), 4 output error, 130\n"
"interrupted (finished values are kept in FILE.h5.partial: add --resume).\n";

enum {
	O_VMIN = O_COMMON_END, O_VMAX, O_N, O_VALUES, O_START, O_THREADS, O_RESUME, O_VAR, O_DIR,
	O_SKIP, O_KEEP, O_MAXTIME
};

static const struct option longopts[] = {
	COMMON_LONGOPTS,
	{ "v0-min", required_argument, NULL, O_VMIN },
	{ "v0-max", required_argument, NULL, O_VMAX },
	{ "n", required_argument, NULL, O_N },
	{ "values", required_argument, NULL, O_VALUES },
	{ "start", required_argument, NULL, O_START },
	{ "threads", required_argument, NULL, O_THREADS },
	{ "resume", no_argument, NULL, O_RESUME },
	{ "var", required_argument, NULL, O_VAR },
	{ "direction", required_argument, NULL, O_DIR },
	{ "skip", required_argument, NULL, O_SKIP },
	{ "keep", required_argument, NULL, O_KEEP },
	{ "max-time", required_argument, NULL, O_MAXTIME },
	{ "output", required_argument, NULL, 'o' },
	{ "quiet", no_argument, NULL, 'q' },
	{ "help", no_argument, NULL, 'h' },
	{ NULL, 0, NULL, 0 },
};

/* Everything the results depend on, one "key = value" a line, %.17g: the
 * journal's header, compared on --resume. */
static char *
settings_text(const ss_sweep_spec *sp, double vmin, double vmax)
{
	size_t cap = 4096, len = 0;
	char *s = malloc(cap);
	if (!s)
		return NULL;
#define ADD(...) len += (size_t)snprintf(s + len, len < cap ? cap - len : 0, __VA_ARGS__)
	for (size_t i = 0; i < ss_params_count(); i++)
		if (i != sp->param)
			ADD("%s = %.17g\n", ss_params_name(i), ss_params_get(&sp->base, i));
	ADD("swept = %s\nmin = %.17g\nmax = %.17g\nn = %zu\n", ss_params_name(sp->param), vmin,
	    vmax, sp->n);
	/* the values themselves (an explicit list, or the range as computed),
	 * as their digest: a header of a few KiB whatever n (journal.h) */
	char digest[256];
	ss_journal_values_digest(sp->values, sp->n, digest, sizeof digest);
	ADD("values = %s\n", digest);
	ADD("method = %s\nh = %.17g\nrtol = %.17g\natol = %.17g\njacobian = %d\n",
	    sp->type->name, sp->cfg.h, sp->cfg.rtol, sp->cfg.atol, sp->cfg.jac);
	ADD("max_steps = %ld\nh_max = %.17g\n", sp->cfg.max_steps, sp->cfg.h_max);
	ADD("var = %s\ndirection = %d\nskip = %ld\nkeep = %ld\nmax_time = %.17g\nstart = %s\n",
	    ss_model_state_names()[sp->component], sp->direction, sp->skip, sp->keep, sp->t_max,
	    sp->start == SS_START_CONTINUE ? "continue" : "zero");
	ADD("y0 =");
	for (int i = 0; i < SS_MODEL_DIM; i++)
		ADD(" %.17g", sp->y0[i]);
	ADD("\n");
#undef ADD
	if (len >= cap) {   /* ~1 KiB of settings: cannot happen */
		free(s);
		return NULL;
	}
	return s;
}

typedef struct {
	const ss_sweep_spec *sp;
	ss_journal *j;
	/* all results, filled from the journal and as values finish */
	double *t, *y, *t_reached, *y_end, *cpu;
	long *found, *kept, *status;
	unsigned char *done;
	size_t ndone, nfailed, nshort, total_todo, finished_now;
	int progress;
	double wall0, next_report;
	char failures[4096];
} bif_ctx;

static void
store(bif_ctx *c, const ss_sweep_result *r)
{
	const long keep = c->sp->keep;
	size_t i = r->index;
	for (long k = 0; k < keep; k++) {
		c->t[i * keep + k] = k < r->kept ? r->t[k] : NAN;
		for (int d = 0; d < SS_MODEL_DIM; d++)
			c->y[(i * keep + k) * SS_MODEL_DIM + d] =
				k < r->kept ? r->y[k * SS_MODEL_DIM + d] : NAN;
	}
	memcpy(c->y_end + i * SS_MODEL_DIM, r->y_end, sizeof r->y_end);
	c->t_reached[i] = r->t_reached;
	c->cpu[i] = r->cpu_seconds;
	c->found[i] = r->found;
	c->kept[i] = r->kept;
	c->status[i] = r->status;
	if (!c->done[i])
		c->ndone++;
	c->done[i] = 1;
	if (r->status < 0)
		c->nfailed++;
	if (r->status == SS_SECTION_SHORT)
		c->nshort++;
}

static void
load(const ss_sweep_result *r, void *data)
{
	store(data, r);
}

static void
report_progress(bif_ctx *c, int final)
{
	run_sweep_progress("bifurcation", "values", c->ndone, c->sp->n, c->finished_now, c->total_todo,
			   c->wall0, &c->next_report, final);
}

static int
on_done(const ss_sweep_result *r, void *data)
{
	bif_ctx *c = data;
	if (r->status < 0) {
		fprintf(stderr, "%sstickslip bifurcation: V0 = %.17g: %s\n", c->progress ? "\n" : "",
			r->value, r->message);
		size_t l = strlen(c->failures);
		snprintf(c->failures + l, sizeof c->failures - l, "%sV0 = %.17g: %s",
			 l ? "; " : "", r->value, r->message);
	}
	if (ss_journal_append(c->j, r) != 0)
		return EXIT_OUTPUT;
	store(c, r);
	c->finished_now++;
	if (c->progress)
		report_progress(c, 0);
	return run_interrupted() ? EXIT_INTERRUPT : 0;
}

/* ---- values as farm records, for MPI ranks (dist.h) ---- */

typedef struct {
	double *rec;
	char *msg;
	long keep;
	size_t index;
	ss_pool_poll_fn poll;
	void *poll_data;
} one_value;

static int
one_done(const ss_sweep_result *r, void *data)
{
	one_value *o = data;
	ss_sweep_result copy = *r;
	copy.index = o->index;
	ss_sweep_record_encode(o->keep, &copy, o->rec);
	snprintf(o->msg, SS_POOL_MSG, "%s", r->message);
	return 0;
}

static int
one_stop(void *data)
{
	one_value *o = data;
	return o->poll(o->poll_data);
}

/* Value i alone: the sweep of one value, exactly what ss_sweep_run computes
 * for it within the whole sweep (values are independent from Y0). */
static int
farm_compute(size_t i, double *rec, char *msg, ss_pool_poll_fn poll, void *poll_data, void *ctx)
{
	const ss_sweep_spec *sp = ctx;
	ss_sweep_spec one = *sp;
	one.values = sp->values + i;
	one.n = 1;
	one.threads = 1;
	one_value o = { rec, msg, sp->keep, i, poll, poll_data };
	int st = ss_sweep_run(&one, NULL, one_done, one_stop, &o);
	if (st == SS_SUCCESS)
		return 0;
	if (poll(poll_data))
		return SS_POOL_ABANDONED;
	snprintf(msg, SS_POOL_MSG, "V0 = %.17g: %s", sp->values[i], ss_status_name(st));
	return EXIT_SOLVER;
}

static int
farm_done(const double *rec, const char *msg, void *data)
{
	bif_ctx *c = data;
	ss_sweep_result r;
	ss_sweep_record_decode(c->sp->keep, rec, &r);
	r.value = c->sp->values[r.index];
	r.message = msg;
	return on_done(&r, c);
}

static int
write_result(const char *out, bif_ctx *c, const common_settings *cs, const double *v0,
	     double vmin, double vmax, int explicit_values, int nthreads, double cpu, const char *command_line)
{
	const ss_sweep_spec *sp = c->sp;
	char err[1024];
	ss_h5out *h = ss_h5out_create(out, err, sizeof err);
	if (!h) {
		opts_error("-o %s: %s", out, err);
		return EXIT_OUTPUT;
	}
	size_t n = sp->n, keep = (size_t)sp->keep;
	size_t d2[2] = { n, keep }, d3[3] = { n, keep, SS_MODEL_DIM }, de[2] = { n, SS_MODEL_DIM };
	double total_cpu = 0;
	for (size_t i = 0; i < n; i++)
		total_cpu += c->cpu[i];
	int r = ss_h5out_dataset(h, "/bifurcation/v0", v0, n);
	r |= ss_h5out_dataset_nd(h, "/bifurcation/t", 2, d2, c->t);
	r |= ss_h5out_dataset_nd(h, "/bifurcation/y", 3, d3, c->y);
	r |= ss_h5out_attr_strings(h, "/bifurcation/y", "columns", ss_model_state_names(), SS_MODEL_DIM);
	r |= ss_h5out_dataset_long(h, "/bifurcation/found", c->found, n);
	r |= ss_h5out_dataset_long(h, "/bifurcation/kept", c->kept, n);
	r |= ss_h5out_dataset_long(h, "/bifurcation/status", c->status, n);
	r |= ss_h5out_dataset(h, "/bifurcation/t_reached", c->t_reached, n);
	r |= ss_h5out_dataset_nd(h, "/bifurcation/y_end", 2, de, c->y_end);
	r |= ss_h5out_dataset(h, "/bifurcation/cpu_seconds", c->cpu, n);
	r |= ss_io_write_provenance(h, "bifurcation", &cs->params, cs->type, &cs->cfg, command_line);
	/* V0 is swept: the single value in the provenance would mislead */
	r |= ss_h5out_attr_double(h, "/", "v0", NAN);
	r |= ss_h5out_attr_string(h, "/", "swept_parameter", "v0");
	/* v0_min <= v0_max whatever the order; the order is v0[]'s, and
	 * v0_first, v0_last and sweep_direction say it */
	r |= ss_h5out_attr_double(h, "/", "v0_min", fmin(vmin, vmax));
	r |= ss_h5out_attr_double(h, "/", "v0_max", fmax(vmin, vmax));
	r |= ss_h5out_attr_double(h, "/", "v0_first", v0[0]);
	r |= ss_h5out_attr_double(h, "/", "v0_last", v0[n - 1]);
	r |= ss_h5out_attr_string(h, "/", "sweep_direction",
			       explicit_values ? "as listed" : vmax < vmin ? "descending"
			       : n == 1 ? "single" : "ascending");
	r |= ss_h5out_attr_long(h, "/", "n", (long)n);
	r |= ss_h5out_attr_string(h, "/", "start", sp->start == SS_START_CONTINUE ? "continue" : "zero");
	r |= ss_h5out_attr_doubles(h, "/", "y0", sp->y0, SS_MODEL_DIM);
	r |= ss_h5out_attr_long(h, "/", "threads", nthreads);
	r |= ss_h5out_attr_long(h, "/", "ranks", dist_size());
	r |= ss_h5out_attr_double(h, "/", "cpu_seconds", total_cpu);
	r |= ss_h5out_attr_double(h, "/", "cpu_seconds_this_run", cpu);
	r |= ss_h5out_attr_string(h, "/bifurcation", "variable", ss_model_state_names()[sp->component]);
	r |= ss_h5out_attr_string(h, "/bifurcation", "direction", direction_name(sp->direction));
	r |= ss_h5out_attr_long(h, "/bifurcation", "skip", sp->skip);
	r |= ss_h5out_attr_long(h, "/bifurcation", "keep", sp->keep);
	r |= ss_h5out_attr_double(h, "/bifurcation", "max_time", sp->t_max);
	r |= ss_h5out_attr_string(h, "/bifurcation", "status_codes",
			       "0 complete, 2 short (max_time reached first), < 0 solver failure");
	r |= ss_h5out_attr_string(h, "/bifurcation", "failures", c->failures);
	return run_commit(h, r, "-o", out);
}

static int bifurcation(int argc, char **argv, const char *command_line);

/* The largest --n: 1e8 values (with the default keep, 1e8 x 150 x 72
 * bytes is 1 TB of results: no machine here holds more). */
#define MAX_VALUES 100000000L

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

int
cmd_bifurcation(int argc, char **argv, const char *command_line)
{
	return sweep_main("bifurcation", bifurcation, argc, argv, command_line);
}

static int
bifurcation(int argc, char **argv, const char *command_line)
{
	common_settings cs;
	common_defaults(&cs);
	ss_sweep_spec sp;
	memset(&sp, 0, sizeof sp);
	double vmin = 0.001, vmax = 0.05;
	long n = 400, threads = ss_pool_default_threads();
	int resume = 0, quiet = 0, c, bad = 0, cont = 0;
	const char *range_opt = NULL;   /* --v0-min, --v0-max or --n, if given */
	const char *out = NULL, *values_arg = NULL;
	sp.component = SS_V1;
	sp.direction = SS_EVENT_RISING;
	sp.skip = 1000;
	sp.keep = 150;
	sp.t_max = 1e5;
	sp.start = SS_START_ZERO;
	opts_set_command("bifurcation");
	optind = 1;
	while (!bad && (c = getopt_long(argc, argv, "o:qh", longopts, NULL)) != -1) {
		int r = common_option(c, optarg, &cs);
		if (r) {
			bad = r < 0;
			continue;
		}
		switch (c) {
		case O_VMIN: bad = opts_double("--v0-min", optarg, &vmin); range_opt = "--v0-min"; break;
		case O_VMAX: bad = opts_double("--v0-max", optarg, &vmax); range_opt = "--v0-max"; break;
		case O_N: bad = opts_long_range("--n", optarg, 1, MAX_VALUES, &n); range_opt = "--n"; break;
		case O_VALUES: values_arg = optarg; break;
		case O_START:
			bad = opts_choice("--start", optarg, "zero", "continue", &cont);
			sp.start = cont ? SS_START_CONTINUE : SS_START_ZERO;
			break;
		case O_THREADS: bad = opts_long_ge("--threads", optarg, 1, &threads); break;
		case O_RESUME: resume = 1; break;
		case O_VAR: bad = opts_section_var(optarg, &sp.component); break;
		case O_DIR: bad = opts_direction(optarg, &sp.direction); break;
		case O_SKIP: bad = opts_long_range("--skip", optarg, 0, SECTION_MAX_COUNT, &sp.skip); break;
		case O_KEEP: bad = opts_long_range("--keep", optarg, 1, SECTION_MAX_COUNT, &sp.keep); break;
		case O_MAXTIME: bad = opts_double_gt("--max-time", optarg, 0, &sp.t_max); break;
		case 'o': out = optarg; break;
		case 'q': quiet = 1; break;
		case 'h': opts_usage(usage, stdout); return EXIT_OK;
		default: bad = 1; break;
		}
	}
	if (opts_end(bad, argc, argv))
		return EXIT_USAGE;
	if (common_validate(&cs))
		return EXIT_USAGE;
	const char *v0_opt = common_param_given(&cs, "v0");
	if (v0_opt) {
		opts_error("%s%s: V0 is the swept parameter here; give its range with --v0-min "
			   "and --v0-max (or --values)", v0_opt, strcmp(v0_opt, "--set") ? "" : " v0");
		return EXIT_USAGE;
	}
	if (values_arg && range_opt) {
		opts_error("--values and %s: give the values either as a list (--values) or as a "
			   "range (--v0-min, --v0-max, --n), not both", range_opt);
		return EXIT_USAGE;
	}
	if (threads > 1024) {
		opts_error("--threads: at most 1024 threads");
		return EXIT_USAGE;
	}
	double *given = NULL;
	if (values_arg) {
		size_t count = opts_list_fields(values_arg);
		if (count > (size_t)MAX_VALUES) {
			opts_error("--values: at most 1e8 values, got %zu", count);
			return EXIT_USAGE;
		}
		given = malloc(count * sizeof(double));
		if (!given || opts_double_list("--values", values_arg, given, count)) {
			free(given);
			return EXIT_USAGE;
		}
		n = (long)count;
		vmin = vmax = given[0];   /* their range, for the record */
		for (size_t i = 0; i < count; i++) {
			vmin = fmin(vmin, given[i]);
			vmax = fmax(vmax, given[i]);
		}
	} else if (n == 1 && vmax != vmin) {
		opts_error("--n: 1 value needs --v0-min = --v0-max");
		return EXIT_USAGE;
	} else if (n > 1 && vmax == vmin) {
		opts_error("--n: %ld values need --v0-min != --v0-max (both %g); above or below, "
			   "the sweep runs up or down", n, vmin);
		return EXIT_USAGE;
	}
	if (!out) {
		opts_error("missing -o FILE.h5 (try 'stickslip bifurcation --help')");
		return EXIT_USAGE;
	}
	int oc = sweep_check_output(out);
	if (oc != EXIT_OK)
		return oc;
	if (check_memory((size_t)n, sp.keep))
		return EXIT_USAGE;
	if (sp.start == SS_START_CONTINUE && dist_size() > 1) {
		opts_error("--start continue: a sequential chain, one value after the other; run "
			   "it without mpirun/srun");
		return EXIT_USAGE;
	}
	if (sweep_check_stepper(cs.type, &cs.params, &cs.cfg))
		return EXIT_USAGE;
	double *v0 = malloc((size_t)n * sizeof(double));
	bif_ctx ctx;
	memset(&ctx, 0, sizeof ctx);
	size_t keep = (size_t)sp.keep, nn = (size_t)n;
	unsigned char *todo = NULL;
	int code = EXIT_OK;
	char *header = NULL, *jpath = NULL;
	if (!v0) {
		opts_error("out of memory for %ld values", n);
		code = EXIT_USAGE;
		goto out;
	}
	for (size_t i = 0; i < nn; i++)   /* i (vmax - vmin) / (n - 1): both ends exact */
		v0[i] = given ? given[i]
			      : n == 1 ? vmin : vmin + (vmax - vmin) * (double)i / (double)(n - 1);
	sp.type = cs.type;
	sp.cfg = cs.cfg;
	sp.base = cs.params;
	for (size_t i = 0; i < ss_params_count(); i++)
		if (strcmp(ss_params_name(i), "v0") == 0)
			sp.param = i;
	sp.values = v0;
	sp.n = nn;
	memcpy(sp.y0, cs.y0, sizeof sp.y0);
	sp.threads = sp.start == SS_START_CONTINUE ? 1 : (int)threads;
	ctx.sp = &sp;
	header = settings_text(&sp, fmin(vmin, vmax), fmax(vmin, vmax));
	if (!header) {
		opts_error("out of memory");
		code = EXIT_USAGE;
		goto out;
	}
	ss_pool_spec farm = { nn, ss_sweep_record_len(sp.keep), NULL, sp.threads, farm_compute, &sp,
			   farm_done, &ctx, sweep_stop_requested, header };
	if (dist_rank() > 0) {   /* an MPI worker rank: compute what rank 0 hands out */
		run_install_signals();
		code = dist_run(&farm);
		goto out;
	}
	ctx.t = malloc(nn * keep * sizeof(double));
	ctx.y = malloc(nn * keep * SS_MODEL_DIM * sizeof(double));
	ctx.t_reached = calloc(nn, sizeof(double));
	ctx.y_end = calloc(nn * SS_MODEL_DIM, sizeof(double));
	ctx.cpu = calloc(nn, sizeof(double));
	ctx.found = calloc(nn, sizeof(long));
	ctx.kept = calloc(nn, sizeof(long));
	ctx.status = calloc(nn, sizeof(long));
	ctx.done = calloc(nn, 1);
	todo = calloc(nn, 1);
	if (!ctx.t || !ctx.y || !ctx.t_reached || !ctx.y_end || !ctx.cpu || !ctx.found
	    || !ctx.kept || !ctx.status || !ctx.done || !todo) {
		opts_error("out of memory for %ld values of %ld crossings", n, sp.keep);
		code = EXIT_USAGE;
		goto out;
	}
	for (size_t i = 0; i < nn * keep; i++)
		ctx.t[i] = NAN;
	for (size_t i = 0; i < nn * keep * SS_MODEL_DIM; i++)
		ctx.y[i] = NAN;
	jpath = sweep_journal_path(out);
	if (!jpath) {
		opts_error("out of memory");
		code = EXIT_USAGE;
		goto out;
	}
	char err[1024];
	ctx.j = ss_journal_open(jpath, header, nn, sp.keep, resume, load, &ctx, err, sizeof err);
	if (!ctx.j) {
		code = sweep_journal_failed(err);
		goto out;
	}
	if (dist_size() > 1)   /* the appends of every rank: group commit (journal.h) */
		ss_journal_set_sync_interval(ctx.j, 1.0);
	ctx.total_todo = sweep_todo(ctx.done, nn, todo);
	sweep_journal_opened("bifurcation", "values", ctx.j, jpath, nn, ctx.total_todo, resume,
			     quiet);
	if (sp.start == SS_START_CONTINUE) {
		/* the chain goes on from the last value done */
		for (size_t i = nn; i-- > 0;)
			if (ctx.done[i]) {
				memcpy(sp.y0, ctx.y_end + i * SS_MODEL_DIM, sizeof sp.y0);
				break;
			}
	}
	ctx.progress = !quiet && isatty(STDERR_FILENO);
	ctx.wall0 = run_wall_seconds();
	run_install_signals();
	double cpu0 = run_cpu_seconds();
	int st, mpi_code = EXIT_OK;
	if (dist_mpi()) {   /* rank 0 of an MPI job: the master */
		farm.todo = todo;
		mpi_code = dist_run(&farm);
		st = mpi_code == EXIT_OK ? SS_SUCCESS : mpi_code;
	} else
		st = ctx.total_todo ? ss_sweep_run(&sp, todo, on_done, sweep_stop_requested, &ctx)
				    : SS_SUCCESS;
	double cpu = run_cpu_seconds() - cpu0;
	if (ctx.progress)
		report_progress(&ctx, 1);
	if (st != SS_SUCCESS) {
		if (mpi_code != EXIT_OK && mpi_code != EXIT_INTERRUPT && mpi_code != EXIT_OUTPUT) {
			/* a rank failed; the message named it */
			opts_error("the sweep stopped: %zu of %zu values are kept in %s; rerun with "
				   "--resume to finish", ctx.ndone, nn, jpath);
			code = mpi_code;
		} else if (st == EXIT_INTERRUPT || run_interrupted()) {
			opts_error("interrupted: %zu of %zu values are kept in %s; rerun with --resume "
				   "to finish", ctx.ndone, nn, jpath);
			code = EXIT_INTERRUPT;
		} else if (st == EXIT_OUTPUT) {
			opts_error("cannot write the journal %s: %s", jpath, strerror(errno));
			code = EXIT_OUTPUT;
		} else {
			opts_error("the sweep failed: %s", ss_status_name(st));
			code = EXIT_SOLVER;
		}
		ss_journal_close(ctx.j, 0);
		ctx.j = NULL;
		goto out;
	}
	code = write_result(out, &ctx, &cs, v0, vmin, vmax, given != NULL, sp.threads, cpu, command_line);
	ss_journal_close(ctx.j, code == EXIT_OK);
	ctx.j = NULL;
	if (code == EXIT_OK) {
		if (!quiet && dist_mpi())
			fprintf(stderr, "bifurcation: %zu values in %.1f s on %d ranks x %d thread%s, "
				"%zu short, %zu failed: %s\n", nn, run_wall_seconds() - ctx.wall0,
				dist_size(), sp.threads, sp.threads == 1 ? "" : "s", ctx.nshort,
				ctx.nfailed, out);
		else if (!quiet)
			fprintf(stderr, "bifurcation: %zu values in %.1f s (CPU %.1f s on %d "
				"thread%s), %zu short, %zu failed: %s\n", nn,
				run_wall_seconds() - ctx.wall0, cpu, sp.threads,
				sp.threads == 1 ? "" : "s", ctx.nshort, ctx.nfailed, out);
		if (ctx.nfailed)
			code = EXIT_SOLVER;
	}
out:
	ss_journal_close(ctx.j, 0);
	free(given);
	free(header);
	free(jpath);
	free(v0);
	free(ctx.t);
	free(ctx.y);
	free(ctx.t_reached);
	free(ctx.y_end);
	free(ctx.cpu);
	free(ctx.found);
	free(ctx.kept);
	free(ctx.status);
	free(ctx.done);
	free(todo);
	return code;
}
