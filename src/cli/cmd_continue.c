/* cmd_continue.c -- `stickslip continue`: a branch of equilibria or of
 * periodic orbits of eq. (7) followed through one model parameter by
 * pseudo-arclength continuation (ss_continue.h), its stability at every
 * point and the special points where that changes (fold, Hopf, period
 * doubling, Neimark-Sacker), as a table and an HDF5 file.  The command
 * parses, calls the library's job (ss_cont_job_run, ss_analysis.h: its
 * defaults and integrators are written there), writes through
 * ss_file_continuation_write, reports.
 *
 * Exit status: a branch that ends at its bound, its maximum number of
 * points, its maximum period or (--stop-at-instability) its first loss of
 * stability is a success (0); one that ends in a
 * failure of the corrector (below --ds-min or past --max-halvings) is
 * written (the points so far are a result)
 * and the command says where (the last point's parameter and state) and
 * why, and exits EXIT_SOLVER (3), as when there is no first point.
 */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmds.h"
#include "common.h"
#include "stickslip/ss_files.h"
#include "opts.h"
#include "run.h"

static const char usage[] =
"Usage: stickslip continue [OPTIONS] [-o FILE.h5]\n"
"\n"
"Follow a branch of equilibria or of periodic orbits (fixed points of the\n"
"k-th return map to the section V1 = 0 rising) of eq. (7) through one model\n"
"parameter by pseudo-arclength continuation; the stability at every point\n"
"(eigenvalues, or Floquet multipliers without the trivial one) and the\n"
"special points where it changes: fold, Hopf, period doubling,\n"
"Neimark-Sacker, branch point, located on the branch.\n"
"\n"
"Branch:\n"
"  --branch B        equilibrium (default) or orbit\n"
"  --param P         the parameter (" OPTS_PARAMS "; default v0)\n"
"  --from A          the start's value (v0 default 0.05)\n"
"  --to B            the branch ends at B (v0 default 0.001); B < A: towards\n"
"                    smaller values; A != B\n"
"  --start S         where the first point comes from: search (the attractor\n"
"                    reached from --y0: a stable fixed point or periodic\n"
"                    orbit; default for orbits) or y0 (equilibria: the root\n"
"                    finder from the guess --y0, default; orbits: Newton on\n"
"                    the return map from the state --y0)\n"
"  --crossings K     orbits with --start y0: crossings per period, 1..1000\n"
"                    (default 1)\n"
"  --search-time T   the attractor search's time, > 0 (default 1e5)\n"
"  --search-crossings K  longest cycle the search seeks, in crossings,\n"
"                    1..1000 (default 400)\n";

/* the steps and the switches: one literal would pass C99's 4095 characters */
static const char usage_steps[] =
"Steps:\n"
"  --ds S            first step along the branch (arclength in state and\n"
"                    parameter together), in (ds-min, ds-max] (default 1e-3,\n"
"                    orbits 1e-4)\n"
"  --ds-min S        smallest step before the branch ends in a failure, > 0\n"
"                    (default 1e-9)\n"
"  --max-halvings N  the branch ends in a failure when a failed try halves the\n"
"                    step for the (N+1)-th time since a step last converged\n"
"                    at its first length, 0..1000, 0: no cap, --ds-min alone\n"
"                    (default 4)\n"
"  --ds-max S        largest step, > 0 (default 1e-2, orbits 1e-3)\n"
"  --segments S      orbits: multiple shooting on min(S, k) segments of the\n"
"                    k crossings, 1..1000 (default 1: single shooting on\n"
"                    P^k; for long or strongly unstable orbits, where one\n"
"                    Newton step on P^k is ill conditioned)\n"
"  --max-points N    points of the branch, 2..1e7 (default 1000)\n"
"  --newton-tol T    the corrector's accepted step, in (0, 1) (default 1e-9,\n"
"                    orbits 1e3 x orbit-rtol)\n"
"  --locate-tol T    arclength bracket of a located special point, in (0, 1)\n"
"                    (default 1e-7)\n"
"  --max-period-time T  orbits: the branch ends when the period exceeds the\n"
"                    time T (in tau), > 0 (default: never); --max-period T is\n"
"                    its deprecated spelling (lyapunov's --max-period counts\n"
"                    crossings)\n"
"  --stop-at-instability  end the branch at its first loss of stability: the\n"
"                    special point is located and the first unstable point is\n"
"                    the last (a branch that starts unstable runs on until it\n"
"                    has been stable; default: run on past it)\n"
"  --switch-pd       orbits: at the branch's first period doubling, also\n"
"                    continue the doubled branch (2k crossings, from the\n"
"                    point along the critical eigenvector; same settings and\n"
"                    --from/--to bounds), written as /continuation_doubled\n"
"  --cascade N       orbits: switch at every period doubling of the branch and,\n"
"                    recursively, of the doubled branches, N levels deep\n"
"                    (1..16; 1: every doubling of the branch, 2: also those of\n"
"                    the 2k branches, ...): the first doubled branch as\n"
"                    /continuation_doubled, the others under\n"
"                    /continuation_cascade (instead of --switch-pd)\n"
"  --cascade-max-crossings M  no switch to a branch of more than M crossings,\n"
"                    2..1048576 (default 1024); --max-period-time bounds the\n"
"                    doubled periods too\n"
"  --cascade-max-branches B  doubled branches at most, 1..1024 (default 64)\n"
"\n";

/* the rest: one literal would pass C99's 4095 characters */
static const char usage2[] =
COMMON_USAGE_MODEL
"  (--v0 or --set of the continued parameter is refused: --from gives it)\n"
"  (--model nonsmooth: the limit eps -> 0; orbits: the maps' state by\n"
"                    nonsmooth-dopri5, their derivative through saltation\n"
"                    matrices (each mode by rk8pd at --orbit-rtol), the search\n"
"                    the limit's; equilibria: the slip mode's field, the branch\n"
"                    ends where it leaves the mode; docs/nonsmooth.md)\n"
"Integrator (orbits; equilibria integrate nothing):\n"
"  --orbit-rtol R    rtol of the return maps (rk8pd), in [1e-14, 1e-6]\n"
"                    (default 1e-11; atol 1e-2 R)\n"
"  --rtol R, --atol A  the attractor search's trajectory (rkck; default 1e-9,\n"
"                    1e-11)\n"
"  --max-steps N     adaptive steps allowed between two outputs (default 1e7)\n"
"  --paper-method    accepted, as by every command, and changes nothing here:\n"
"                    the return maps need rk8pd's accuracy\n"
"Output:\n"
"  -o, --output F    an HDF5 file with /continuation (the branch and its\n"
"                    special points)\n"
"  -q, --quiet       no table on stdout and no progress on stderr (errors\n"
"                    still on stderr)\n"
"  -h, --help        this text\n"
"\n"
"A branch that ends at --to, --max-points, --max-period-time or\n"
"--stop-at-instability is a success.\n"
"One that ends in a failure of the corrector is still written (its points so\n"
"far), the message says where (the last point's parameter and state) and why,\n"
"and the exit status is 3.\n"
"Exit status: 0 success, 2 bad usage or input, 3 no first point (root\n"
"finder, search or Newton failed) or the corrector failed along the branch,\n"
"4 output error, 130 interrupted (no file).\n";

enum {
	O_BRANCH = O_COMMON_END, O_PARAM, O_FROM, O_TO, O_START, O_CROSSINGS, O_STIME, O_SCROSS,
	O_DS, O_DSMIN, O_DSMAX, O_MAXPTS, O_NTOL, O_LTOL, O_MAXPER, O_MAXPERT, O_ORTOL,
	O_STOPUNST, O_MAXHALV, O_SWITCHPD,
	O_SEGMENTS,
	O_CASCADE, O_CASC_MAXK, O_CASC_MAXB
};

static const struct option longopts[] = {
	COMMON_LONGOPTS,
	{ "branch", required_argument, NULL, O_BRANCH },
	{ "param", required_argument, NULL, O_PARAM },
	{ "from", required_argument, NULL, O_FROM },
	{ "to", required_argument, NULL, O_TO },
	{ "start", required_argument, NULL, O_START },
	{ "crossings", required_argument, NULL, O_CROSSINGS },
	{ "search-time", required_argument, NULL, O_STIME },
	{ "search-crossings", required_argument, NULL, O_SCROSS },
	{ "ds", required_argument, NULL, O_DS },
	{ "ds-min", required_argument, NULL, O_DSMIN },
	{ "ds-max", required_argument, NULL, O_DSMAX },
	{ "max-points", required_argument, NULL, O_MAXPTS },
	{ "newton-tol", required_argument, NULL, O_NTOL },
	{ "locate-tol", required_argument, NULL, O_LTOL },
	{ "max-period-time", required_argument, NULL, O_MAXPERT },
	{ "max-period", required_argument, NULL, O_MAXPER },   /* deprecated */
	{ "orbit-rtol", required_argument, NULL, O_ORTOL },
	{ "stop-at-instability", no_argument, NULL, O_STOPUNST },
	{ "max-halvings", required_argument, NULL, O_MAXHALV },
	{ "switch-pd", no_argument, NULL, O_SWITCHPD },
	{ "segments", required_argument, NULL, O_SEGMENTS },
	{ "cascade", required_argument, NULL, O_CASCADE },
	{ "cascade-max-crossings", required_argument, NULL, O_CASC_MAXK },
	{ "cascade-max-branches", required_argument, NULL, O_CASC_MAXB },
	{ "output", required_argument, NULL, 'o' },
	{ "quiet", no_argument, NULL, 'q' },
	{ "help", no_argument, NULL, 'h' },
	{ NULL, 0, NULL, 0 },
};

typedef struct {
	const char *param;
	int quiet;
	double wall0, next;
	int shown;   /* a progress line is on stderr, not yet ended */
} progress_ctx;

static void
progress_end(progress_ctx *c)
{
	if (c->shown)
		fputc('\n', stderr);
	c->shown = 0;
}

static int
cont_progress(long point, double p, void *data)
{
	progress_ctx *c = data;
	if (run_interrupted())
		return EXIT_INTERRUPT;
	if (c->quiet)
		return 0;
	double now = run_wall_seconds();
	if (now >= c->next) {
		c->next = now + 0.5;
		c->shown = 1;
		fprintf(stderr, "\rcontinue: point %ld, %s = %.9g, %.1f s   ", point, c->param, p,
			now - c->wall0);
		fflush(stderr);
	}
	return 0;
}

static int
search_progress(double t, double t_end, long candidates, void *data)
{
	progress_ctx *c = data;
	if (run_interrupted())
		return EXIT_INTERRUPT;
	if (c->quiet)
		return 0;
	double now = run_wall_seconds();
	if (now >= c->next) {
		c->next = now + 0.5;
		c->shown = 1;
		fprintf(stderr, "\rcontinue: attractor search, tau = %.6g of at most %.6g, %ld "
			"candidates, %.1f s   ", t, t_end, candidates, now - c->wall0);
		fflush(stderr);
	}
	return 0;
}

/* The steppers' stop: one advance can take many steps. */
static int
stop_hook(void *data)
{
	(void)data;
	return run_interrupted() ? EXIT_INTERRUPT : 0;
}

static int print_nonsmooth;   /* the table's title names the limit */

static void
print_branch(const ss_cont_branch *b, const char *param, const ss_cont_config *cfg)
{
	const int eq = b->kind == SS_CONT_EQUILIBRIA;
	printf("Continuation of %s of %s in %s from %g towards %g: %zu points, %zu special\n",
	       eq ? "equilibria" : "periodic orbits",
	       print_nonsmooth ? "eq. (7) in the limit eps -> 0" : "eq. (7)", param, cfg->p0,
	       cfg->direction > 0 ? cfg->p_max : cfg->p_min, b->count, b->n_points);
	if (!eq && b->segments > 1)
		printf("(section V1 = 0 rising, %ld crossings a period, multiple shooting on %ld "
		       "segments)\n", b->crossings, b->segments);
	else if (!eq)
		printf("(section V1 = 0 rising, %ld crossing%s a period)\n", b->crossings,
		       b->crossings == 1 ? "" : "s");
	printf("\n      i  %-16s  stability     %s%s\n", param,
	       eq ? "max Re(lambda)   |lambda_1|" : "|mu_1|           period",
	       "");
	for (size_t i = 0; i < b->count; i++) {
		const double re = b->ev_re[i * b->m], im = b->ev_im[i * b->m];
		char stab[32];
		if (b->n_unstable[i])
			snprintf(stab, sizeof stab, "unstable %d", b->n_unstable[i]);
		else
			snprintf(stab, sizeof stab, "stable");
		if (eq)
			printf("  %5zu  %-16.10g  %-12s  %+.6e    %.6e\n", i, b->p[i], stab, re,
			       hypot(re, im));
		else
			printf("  %5zu  %-16.10g  %-12s  %.9f      %.6f\n", i, b->p[i], stab,
			       hypot(re, im), b->period[i]);
	}
	printf("\nSpecial points:%s\n", b->n_points ? "" : " none");
	if (b->n_points)
		printf("  type             %-16s  after  %-28s  |.|        changes\n", param,
		       eq ? "eigenvalue" : "multiplier");
	for (size_t j = 0; j < b->n_points; j++) {
		const ss_cont_point *pt = &b->points[j];
		printf("  %-15s  %-16.10g  %5zu  %+.9f %+.9fi  %.9f  %d\n",
		       ss_cont_point_name(pt->type), pt->p, pt->after, pt->ev_re, pt->ev_im,
		       hypot(pt->ev_re, pt->ev_im), pt->changes);
	}
	printf("\nThe branch ended: %s.\n", ss_cont_end_name(b->end));
}

/* A branch that ended in a failure: where (its last point, the failure is
 * the step from it) and why. */
static void
report_failure(const ss_cont_branch *b, const char *what, const char *param, const char *msg,
	       const char *out)
{
	const double *x = b->x + (b->count - 1) * b->n;
	char state[512];
	size_t w = 0;
	const char *const *names = ss_model_state_names();
	for (size_t i = 0; i < b->n && w < sizeof state; i++)
		w += (size_t)snprintf(state + w, sizeof state - w, "%s%s = %.10g", i ? ", " : "",
				      names[i], x[i]);
	opts_error("the %s ended in a failure after %zu points, at %s = %.10g, state (%s): %s "
		   "(%s)%s", what, b->count, param, b->p[b->count - 1], state, msg,
		   ss_status_name(b->end_status), out ? "; the points so far are written" : "");
}

/* ---- --cascade (ss_cont_job_run_cascade) ------------------------------ */

static int
cascade_option(int c, const char *arg, ss_cont_cascade_config *cc, int *given)
{
	long v;
	int bad;
	if (c == O_CASCADE) {
		bad = opts_long_range("--cascade", arg, 1, 16, &v);
		cc->depth = (int)v;
		*given = 1;
	} else if (c == O_CASC_MAXK) {
		bad = opts_long_range("--cascade-max-crossings", arg, 2, 1L << 20, &v);
		cc->max_crossings = v;
		if (!*given)
			*given = 2;
	} else {
		bad = opts_long_range("--cascade-max-branches", arg, 1, 1024, &v);
		cc->max_branches = (size_t)v;
		if (!*given)
			*given = 2;
	}
	return bad;
}

/* the options' combinations; 0 or 1 (said) */
static int
cascade_check(int given, int switch_pd, int orbit)
{
	if (given == 2) {
		opts_error("--cascade-max-crossings and --cascade-max-branches apply with "
			   "--cascade N only");
		return 1;
	}
	if (switch_pd) {
		opts_error("--switch-pd and --cascade: give one (--cascade 1 switches at every "
			   "period doubling of the branch, --switch-pd at its first)");
		return 1;
	}
	if (!orbit) {
		opts_error("--cascade applies to --branch orbit only (equilibria have no period "
			   "doubling)");
		return 1;
	}
	return 0;
}

static void
print_switches(const ss_cont_cascade *c, const char *param)
{
	printf("\nPeriod doublings of the cascade: %zu (branch 0 the start, %zu doubled)\n",
	       c->n_switches, c->count - 1);
	if (c->n_switches)
		printf("  branch  point  crossings  %-16s  doubled  note\n", param);
	for (size_t i = 0; i < c->n_switches; i++) {
		const ss_cont_switch *w = &c->switches[i];
		const ss_cont_branch *b = c->branch[w->parent];
		char to[32];
		if (w->branch >= 0)
			snprintf(to, sizeof to, "%ld", w->branch);
		else
			snprintf(to, sizeof to, "-");
		printf("  %6zu  %5zu  %9ld  %-16.10g  %7s  %s%s%s\n", w->parent, w->point,
		       b->crossings, b->points[w->point].p, to,
		       w->branch < 0 && !w->skipped ? ss_status_name(w->status) : "",
		       w->branch < 0 && !w->skipped && w->msg[0] ? ": " : "", w->msg);
	}
}

/* the run, the table, the file; the exit status */
static int
run_cascade(ss_cont_job *job, const ss_cont_cascade_config *cc, common_settings *cs,
	    progress_ctx *pc, const char *out, const char *command_line, int quiet)
{
	ss_orbit_result *r = NULL;
	ss_cont_branch *b = NULL;
	ss_cont_cascade *c = NULL;
	char msg[2048] = "";
	const char *param = job->param;
	int code = EXIT_OK;
	int st = ss_cont_job_run_cascade(job, &cs->params, cs->y0, cc, &b, &r, &c, msg,
					 sizeof msg);
	progress_end(pc);
	if (st == EXIT_INTERRUPT || run_interrupted()) {
		opts_error("interrupted; no output written");
		code = EXIT_INTERRUPT;
		goto done;
	}
	if (st == SS_ESOLVER && r && r->kind != SS_ORBIT_PERIODIC) {
		if (r->kind == SS_ORBIT_NONE)
			opts_error("%s = %g: %s", param, job->from, msg);
		else
			opts_error("%s = %g: %s: try --branch equilibrium", param, job->from, msg);
		code = EXIT_SOLVER;
		goto done;
	}
	if (st != SS_SUCCESS || !c) {
		opts_error("%s = %g: %s (%s)", param, job->from, msg, ss_status_name(st));
		code = st == SS_EINVAL ? EXIT_USAGE : EXIT_SOLVER;
		goto done;
	}
	if (!quiet)
		print_branch(b, param, &job->cont);
	if (b->end == SS_CONT_END_FAILURE) {
		report_failure(b, "branch", param, msg, out);
		code = EXIT_SOLVER;
	}
	for (size_t i = 1; i < c->count; i++) {
		const ss_cont_branch *d = c->branch[i];
		const ss_cont_switch *w = &c->switches[c->from_switch[i]];
		ss_cont_config c2 = job->cont;
		c2.p0 = c->branch[c->parent[i]]->points[c->parent_point[i]].p;
		c2.direction = d->p[d->count - 1] >= c2.p0 ? 1 : -1;
		if (!quiet) {
			printf("\nDoubled branch %zu (depth %d), from special point %zu of branch %ld "
			       "at %s = %.10g:\n", i, c->depth[i], c->parent_point[i], c->parent[i],
			       param, c2.p0);
			print_branch(d, param, &c2);
		}
		if (d->end == SS_CONT_END_FAILURE) {
			char what[64];
			snprintf(what, sizeof what, "doubled branch %zu", i);
			report_failure(d, what, param, w->msg, out);
			code = EXIT_SOLVER;
		}
	}
	for (size_t i = 0; i < c->n_switches; i++) {
		const ss_cont_switch *w = &c->switches[i];
		if (w->branch < 0 && !w->skipped) {
			opts_error("--cascade: the doubling at special point %zu of branch %zu: %s "
				   "(%s)", w->point, w->parent, w->msg, ss_status_name(w->status));
			code = EXIT_SOLVER;
		}
	}
	if (!quiet)
		print_switches(c, param);
	if (out) {
		char err[1024];
		ss_h5out *h = ss_h5out_create(out, err, sizeof err);
		if (!h) {
			opts_error("-o %s: %s", out, err);
			code = EXIT_OUTPUT;
			goto done;
		}
		int e = ss_file_continuation_write(h, command_line, job, &cs->params, cs->y0, b, msg,
						   run_cpu_seconds());
		if (!e)
			e = ss_file_continuation_cascade_write(h, job, cc, c);
		int cc2 = run_commit(h, e, "-o", out);
		if (cc2 != EXIT_OK)
			code = cc2;
	}
done:
	ss_cont_cascade_free(c);
	ss_cont_branch_free(b);
	ss_orbit_result_free(r);
	return code;
}

int
cmd_continue(int argc, char **argv, const char *command_line)
{
	common_settings cs;
	common_defaults(&cs);
	cs.cfg.rtol = 1e-9;
	cs.cfg.atol = 1e-11;
	ss_cont_job job;
	ss_cont_job_default(&job, SS_CONT_EQUILIBRIA);
	ss_cont_config cfg = job.cont;   /* the options' values; the kind's defaults below */
	cs.nonsmooth_ok = 1;   /* the limit: ss_nonsmooth_continue_orbits, _equilibria */
	const char *out = NULL, *param = "v0";
	double from = job.from, to = job.to, orbit_rtol = job.orbit_rtol,
	       search_time = job.search_time;
	long crossings = job.crossings, search_cross = job.search_crossings,
	     max_points = cfg.max_points;
	int c, bad = 0, quiet = 0, orbit = 0, start = -1;   /* start: 0 search, 1 y0 */
	int have_from = 0, have_to = 0, ds_given = 0, dsmax_given = 0, ntol_given = 0;
	int crossings_given = 0, switch_pd = 0;
	ss_cont_cascade_config casc = SS_CONT_CASCADE_INIT;
	int casc_given = 0;   /* 1: --cascade, 2: only its bounds */
	const char *from_text = NULL, *to_text = NULL, *maxper_opt = "--max-period-time";
	opts_set_command("continue");
	optind = 1;
	while (!bad && (c = getopt_long(argc, argv, "o:qh", longopts, NULL)) != -1) {
		if (c == O_METHOD || c == O_H || c == O_JAC) {
			opts_error("--method, --h and --jacobian do not apply: the return maps are "
				   "rk8pd (--orbit-rtol), the search rkck (--rtol, --atol)");
			bad = 1;
			continue;
		}
		int r = common_option(c, optarg, &cs);
		if (r) {
			bad = r < 0;
			continue;
		}
		switch (c) {
		case O_BRANCH: bad = opts_choice("--branch", optarg, "equilibrium", "orbit", &orbit);
			break;
		case O_PARAM: param = optarg; break;
		case O_FROM: from_text = optarg; have_from = 1; break;
		case O_TO: to_text = optarg; have_to = 1; break;
		case O_START: bad = opts_choice("--start", optarg, "search", "y0", &start); break;
		case O_CROSSINGS:
			bad = opts_long_range("--crossings", optarg, 1, 1000, &crossings);
			crossings_given = 1;
			break;
		case O_STIME: bad = opts_double_gt("--search-time", optarg, 0, &search_time); break;
		case O_SCROSS:
			bad = opts_long_range("--search-crossings", optarg, 1, 1000, &search_cross);
			break;
		case O_DS: bad = opts_double_gt("--ds", optarg, 0, &cfg.ds); ds_given = 1; break;
		case O_DSMIN: bad = opts_double_gt("--ds-min", optarg, 0, &cfg.ds_min); break;
		case O_DSMAX:
			bad = opts_double_gt("--ds-max", optarg, 0, &cfg.ds_max);
			dsmax_given = 1;
			break;
		case O_MAXPTS:
			bad = opts_long_range("--max-points", optarg, 2, 10000000L, &max_points);
			break;
		case O_NTOL:
			bad = opts_double_gt("--newton-tol", optarg, 0, &cfg.newton_tol);
			if (!bad && !(cfg.newton_tol < 1)) {
				opts_error("--newton-tol: expected a number in (0, 1), got '%s'", optarg);
				bad = 1;
			}
			ntol_given = 1;
			break;
		case O_LTOL:
			bad = opts_double_gt("--locate-tol", optarg, 0, &cfg.locate_tol);
			if (!bad && !(cfg.locate_tol < 1)) {
				opts_error("--locate-tol: expected a number in (0, 1), got '%s'", optarg);
				bad = 1;
			}
			break;
		case O_MAXPER:
			/* the old spelling: a time here, but crossings in lyapunov */
			opts_error("warning: --max-period is deprecated here: it is a time (tau) "
				   "in continue but a number of crossings in lyapunov; use "
				   "--max-period-time");
			maxper_opt = "--max-period";
			bad = opts_double_gt("--max-period", optarg, 0, &cfg.max_period);
			break;
		case O_MAXPERT:
			maxper_opt = "--max-period-time";
			bad = opts_double_gt("--max-period-time", optarg, 0, &cfg.max_period);
			break;
		case O_ORTOL:
			bad = opts_double_gt("--orbit-rtol", optarg, 0, &orbit_rtol);
			if (!bad && !(orbit_rtol >= 1e-14 && orbit_rtol <= 1e-6)) {
				opts_error("--orbit-rtol: expected a number in [1e-14, 1e-6], got '%s'",
					   optarg);
				bad = 1;
			}
			break;
		case O_STOPUNST: cfg.stop_at_instability = 1; break;
		case O_SWITCHPD: switch_pd = 1; break;
		case O_CASCADE: case O_CASC_MAXK: case O_CASC_MAXB:
			bad = cascade_option(c, optarg, &casc, &casc_given);
			break;
		case O_MAXHALV: {
			long mh;
			bad = opts_long_range("--max-halvings", optarg, 0, 1000, &mh);
			cfg.max_halvings = (int)mh;
			break;
		}
		case O_SEGMENTS: {
			long sg;
			bad = opts_long_range("--segments", optarg, 1, 1000, &sg);
			cfg.segments = (int)sg;
			break;
		}
		case 'o': out = optarg; break;
		case 'q': quiet = 1; break;
		case 'h':
			common_usage(stdout, usage);
			common_usage(stdout, usage_steps);
			common_usage(stdout, usage2);
			return EXIT_OK;
		default: bad = 1; break;
		}
	}
	if (opts_end(bad, argc, argv))
		return EXIT_USAGE;
	/* the parameter and its range */
	size_t pi;
	if (opts_param_index("--param", param, &pi))
		return EXIT_USAGE;
	param = ss_params_name(pi);
	const char *given = common_param_given(&cs, param);
	if (given) {
		opts_error("%s sets the continued parameter %s: give its start with --from", given,
			   param);
		return EXIT_USAGE;
	}
	if (strcmp(param, "v0") != 0 && !(have_from && have_to)) {
		opts_error("--param %s: give --from and --to (only v0 has a default range)", param);
		return EXIT_USAGE;
	}
	if ((from_text && opts_param_value("--from", pi, from_text, &from))
	    || (to_text && opts_param_value("--to", pi, to_text, &to)))
		return EXIT_USAGE;
	if (from == to) {
		opts_error("--from %g and --to %g: expected different values (the branch runs from "
			   "one to the other)", from, to);
		return EXIT_USAGE;
	}
	if (start < 0)
		start = orbit ? 0 : 1;
	if (crossings_given && !(orbit && start == 1)) {
		opts_error("--crossings applies to --branch orbit --start y0 only");
		return EXIT_USAGE;
	}
	if (switch_pd && !orbit) {
		opts_error("--switch-pd applies to --branch orbit only (equilibria have no period "
			   "doubling)");
		return EXIT_USAGE;
	}
	if (cfg.segments > 1 && !orbit) {
		opts_error("--segments applies to --branch orbit only (equilibria have no return map)");
		return EXIT_USAGE;
	}
	if (casc_given && cascade_check(casc_given, switch_pd, orbit))
		return EXIT_USAGE;
	if (cfg.max_period > 0 && !orbit) {
		opts_error("%s applies to --branch orbit only (equilibria have no period)",
			   maxper_opt);
		return EXIT_USAGE;
	}
	if (orbit) {   /* the orbits' defaults (ss_cont_job_default's) where not given */
		ss_cont_job od;
		ss_cont_job_default(&od, SS_CONT_PERIODIC);
		if (!ds_given)
			cfg.ds = od.cont.ds;
		if (!dsmax_given)
			cfg.ds_max = od.cont.ds_max;
		if (!ntol_given)
			cfg.newton_tol = 1e3 * orbit_rtol;
	}
	if (common_validate(&cs))
		return EXIT_USAGE;
	if (!(cfg.ds > cfg.ds_min && cfg.ds <= cfg.ds_max)) {
		opts_error("--ds %g: expected a step in (--ds-min, --ds-max] = (%g, %g]", cfg.ds,
			   cfg.ds_min, cfg.ds_max);
		return EXIT_USAGE;
	}
	cfg.max_points = max_points;
	job.kind = orbit ? SS_CONT_PERIODIC : SS_CONT_EQUILIBRIA;
	job.start = start == 0 ? SS_CONT_START_SEARCH : SS_CONT_START_Y0;
	job.param = param;
	job.from = from;
	job.to = to;
	job.crossings = crossings;
	job.search_time = search_time;
	job.search_crossings = search_cross;
	job.orbit_rtol = orbit_rtol;
	job.search = cs.cfg;
	job.search.stop = stop_hook;
	job.cont = cfg;
	job.nonsmooth = cs.nonsmooth;
	char msg[2048];
	if (ss_cont_job_check(&job, msg, sizeof msg) != SS_SUCCESS) {
		opts_error("%s", msg);
		return EXIT_USAGE;
	}
	int oc = out ? run_check_output("-o", out) : EXIT_OK;
	if (oc != EXIT_OK)
		return oc;
	run_install_signals();

	progress_ctx pc = { param, quiet, run_wall_seconds(), 0, 0 };
	job.cont.progress = cont_progress;
	job.cont.progress_data = &pc;
	job.search_progress = search_progress;
	job.search_progress_data = &pc;
	ss_orbit_result *r = NULL;
	ss_cont_branch *b = NULL, *b2 = NULL;
	int code = EXIT_OK, st2 = SS_SUCCESS;
	size_t pd_point = 0;
	char msg2[2048] = "";
	msg[0] = '\0';
	if (casc_given == 1) {
		code = run_cascade(&job, &casc, &cs, &pc, out, command_line, quiet);
		goto done;
	}
	int st = ss_cont_job_run_pd(&job, &cs.params, cs.y0, &b, &r, msg, sizeof msg,
				    switch_pd ? &b2 : NULL, &pd_point, &st2, msg2, sizeof msg2);
	progress_end(&pc);
	if (st == EXIT_INTERRUPT || run_interrupted()) {
		opts_error("interrupted; no output written");
		code = EXIT_INTERRUPT;
		goto done;
	}
	if (st == SS_ESOLVER && r && r->kind != (orbit ? SS_ORBIT_PERIODIC : SS_ORBIT_FIXED_POINT)) {
		if (r->kind == SS_ORBIT_NONE)
			opts_error("%s = %g: %s", param, from, msg);
		else
			opts_error("%s = %g: %s: try --branch %s", param, from, msg,
				   orbit ? "equilibrium" : "orbit");
		code = EXIT_SOLVER;
		goto done;
	}
	if (st != SS_SUCCESS) {
		opts_error("%s = %g: %s (%s)", param, from, msg, ss_status_name(st));
		code = st == SS_EINVAL ? EXIT_USAGE : EXIT_SOLVER;
		goto done;
	}
	if (st2 == EXIT_INTERRUPT || run_interrupted()) {
		opts_error("interrupted; no output written");
		code = EXIT_INTERRUPT;
		goto done;
	}
	print_nonsmooth = job.nonsmooth;
	if (!quiet)
		print_branch(b, param, &job.cont);
	if (b->end == SS_CONT_END_FAILURE) {
		report_failure(b, "branch", param, msg, out);
		code = EXIT_SOLVER;
	}
	if (b->end == SS_CONT_END_LEFT_MODE && !quiet)   /* the limit's equilibria: where, why */
		printf("%s\n", msg);
	if (switch_pd) {
		if (b2) {
			ss_cont_config c2 = job.cont;
			c2.p0 = b->points[pd_point].p;
			/* the doubled branch leaves the point on either side */
			c2.direction = b2->p[b2->count - 1] >= c2.p0 ? 1 : -1;
			if (!quiet) {
				printf("\nThe doubled branch, from the period doubling at %s = %.10g:\n",
				       param, c2.p0);
				print_branch(b2, param, &c2);
			}
			if (b2->end == SS_CONT_END_FAILURE) {
				report_failure(b2, "doubled branch", param, msg2, out);
				code = EXIT_SOLVER;
			}
		} else if (st2 != SS_SUCCESS) {
			opts_error("--switch-pd: %s (%s)", msg2, ss_status_name(st2));
			code = EXIT_SOLVER;
		} else {
			opts_error("--switch-pd: %s", msg2);
		}
	}
	if (out) {
		char err[1024];
		ss_h5out *h = ss_h5out_create(out, err, sizeof err);
		if (!h) {
			opts_error("-o %s: %s", out, err);
			code = EXIT_OUTPUT;
			goto done;
		}
		int e = ss_file_continuation_write(h, command_line, &job, &cs.params, cs.y0, b, msg,
						   run_cpu_seconds());
		if (!e && b2)
			e = ss_file_continuation_doubled_write(h, &job, b, pd_point, b2, msg2);
		int cc = run_commit(h, e, "-o", out);
		if (cc != EXIT_OK)
			code = cc;
	}
done:
	ss_cont_branch_free(b);
	ss_cont_branch_free(b2);
	ss_orbit_result_free(r);
	return code;
}
