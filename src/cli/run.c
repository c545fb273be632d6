/* run.c -- see run.h. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <hdf5.h>

#include "h5out.h"
#include "cmds.h"
#include "opts.h"
#include "run.h"

static volatile sig_atomic_t interrupted;

static void
on_signal(int sig)
{
	(void)sig;
	interrupted = 1;
}

void
run_install_signals(void)
{
	struct sigaction sa;
	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
}

int
run_interrupted(void)
{
	return interrupted != 0;
}

double
run_cpu_seconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double
run_wall_seconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double
run_thread_cpu_seconds(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void
run_sweep_progress(const char *label, const char *unit, size_t done, size_t total,
		   size_t finished_now, size_t todo, double wall0, double *next_report, int final)
{
	double now = run_wall_seconds();
	if (!final && now < *next_report)
		return;
	*next_report = now + 0.5;
	double el = now - wall0;
	double eta = finished_now ? el * (double)(todo - finished_now) / (double)finished_now : 0;
	fprintf(stderr, "\r%s: %zu / %zu %s, %.1f s elapsed, ~%.0f s left   %s", label, done,
		total, unit, el, eta, final ? "\n" : "");
	fflush(stderr);
}

int
run_write_provenance(struct h5out *h, const char *kind, const ss_params *p,
		     const ss_stepper_type *type, const ss_stepper_config *cfg,
		     const char *command_line)
{
	char when[64];
	time_t now = time(NULL);
	unsigned maj, min, rel;
	char hdf5v[32];
	H5get_libversion(&maj, &min, &rel);
	snprintf(hdf5v, sizeof hdf5v, "%u.%u.%u", maj, min, rel);
	strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", gmtime(&now));
	int r = 0;
	r |= h5out_attr_string(h, "/", "kind", kind);
	r |= h5out_attr_string(h, "/", "stickslip_version", ss_version());
	r |= h5out_attr_string(h, "/", "hdf5_version", hdf5v);
	r |= h5out_attr_string(h, "/", "command_line", command_line ? command_line : "");
	r |= h5out_attr_string(h, "/", "created_utc", when);
	r |= h5out_attr_string(h, "/", "model",
			       "Grzelczyk, Awrejcewicz & Kudra eq. (7) with eqs. (8)-(9)");
	for (size_t i = 0; i < ss_params_count(); i++)
		r |= h5out_attr_double(h, "/", ss_params_name(i), ss_params_get(p, i));
	r |= h5out_attr_string(h, "/", "method", ss_stepper_type_name(type));
	r |= h5out_attr_double(h, "/", "h", cfg->h);   /* the fixed step, else the first */
	if (ss_stepper_type_has(type, SS_STEPPER_ADAPTIVE)) {
		r |= h5out_attr_double(h, "/", "rtol", cfg->rtol);
		r |= h5out_attr_double(h, "/", "atol", cfg->atol);
		if (ss_stepper_type_has(type, SS_STEPPER_JACOBIAN))
			r |= h5out_attr_string(h, "/", "jacobian",
					       cfg->jac == SS_JAC_FD ? "fd" : "analytic");
		r |= h5out_attr_long(h, "/", "max_steps", cfg->max_steps);
		r |= h5out_attr_double(h, "/", "h_max", cfg->h_max);
	}
	return r ? -1 : 0;
}

int
run_commit(struct h5out *h, int failed, const char *opt, const char *path)
{
	char err[1024];
	const char *sep = opt ? " " : "";
	opt = opt ? opt : "";
	if (failed) {
		/* the message is h's: read it before h5out_abort frees h */
		opts_error("%s%s%s: %s", opt, sep, path, h5out_error(h));
		h5out_abort(h);
		return EXIT_OUTPUT;
	}
	if (h5out_commit(h, err, sizeof err) != 0) {
		opts_error("%s%s%s: %s", opt, sep, path, err);
		return EXIT_OUTPUT;
	}
	return EXIT_OK;
}

int
run_check_output(const char *opt, const char *path)
{
	char err[1024];
	int r = h5out_check_path(path, err, sizeof err);
	if (r == 0)
		return EXIT_OK;
	opts_error("%s '%s': %s", opt, path, err);
	return r == H5OUT_BAD_NAME ? EXIT_USAGE : EXIT_OUTPUT;
}

int
run_write_stats(struct h5out *h, const ss_stepper_stats *st, double cpu_s)
{
	int r = 0;
	r |= h5out_attr_long(h, "/", "stats_steps", st->steps);
	r |= h5out_attr_long(h, "/", "stats_rhs_evals", st->rhs_evals);
	r |= h5out_attr_long(h, "/", "stats_jac_evals", st->jac_evals);
	r |= h5out_attr_long(h, "/", "stats_lin_setups", st->lin_setups);
	r |= h5out_attr_long(h, "/", "stats_err_test_fails", st->err_test_fails);
	r |= h5out_attr_long(h, "/", "stats_conv_fails", st->conv_fails);
	r |= h5out_attr_double(h, "/", "stats_last_h", st->last_h);
	r |= h5out_attr_double(h, "/", "cpu_seconds", cpu_s);
	return r ? -1 : 0;
}

/* Sink codes: positive, so that they never collide with stepper errors. */
enum { SINK_IO = 1, SINK_INTERRUPT = 2 };

typedef struct {
	const traj_job *job;
	h5out *h;
	h5series *t, *y, *nf, *fr;
	int progress;
	double t_start, wall0, next_report;
} sink_ctx;

static void
report_progress(sink_ctx *c, double t, int final)
{
	const ss_trajectory_spec *sp = &c->job->spec;
	double now = run_wall_seconds();
	if (!final && now < c->next_report)
		return;
	c->next_report = now + 0.5;   /* at most two lines a second */
	double frac = (t - sp->t0) / (sp->t_end - sp->t0);
	double el = now - c->wall0;
	double eta = frac > 0 ? el * (1 - frac) / frac : 0;
	fprintf(stderr, "\r%s: t = %.6g / %.6g (%3.0f%%), %.1f s elapsed, ~%.1f s left   %s",
		c->job->label ? c->job->label : "trajectory", t, sp->t_end, 100 * frac, el, eta, final ? "\n" : "");
	fflush(stderr);
}

static int
sink(double t, const double y[], void *data)
{
	sink_ctx *c = data;
	const ss_params *p = &c->job->params;
	double n = ss_model_normal_force(p, y), f = ss_model_friction(p, y);
	if (interrupted)
		return SINK_INTERRUPT;
	if (h5series_append(c->t, &t) || h5series_append(c->y, y)
	    || h5series_append(c->nf, &n) || h5series_append(c->fr, &f))
		return SINK_IO;
	if (c->progress)
		report_progress(c, t, 0);
	return 0;
}

int
run_trajectory(const traj_job *job)
{
	char err[1024];
	ss_params p = job->params;
	ss_system sys = ss_model_system(&p);
	ss_stepper *s = ss_stepper_alloc(job->type, &sys, &job->cfg, err, sizeof err);
	if (!s) {
		opts_error("%s", err);
		return EXIT_USAGE;
	}
	h5out *h = h5out_create(job->out_path, err, sizeof err);
	if (!h) {
		opts_error("-o %s: %s", job->out_path, err);
		ss_stepper_free(s);
		return EXIT_OUTPUT;
	}
	sink_ctx c = { .job = job, .h = h };
	c.progress = !job->quiet && isatty(STDERR_FILENO);
	c.wall0 = run_wall_seconds();
	size_t rows = (size_t)ss_trajectory_count(&job->spec);
	c.t = h5out_series(h, "/trajectory/t", 1, rows);
	c.y = h5out_series(h, "/trajectory/y", SS_MODEL_DIM, rows);
	c.nf = h5out_series(h, "/trajectory/normal_force", 1, rows);
	c.fr = h5out_series(h, "/trajectory/friction", 1, rows);
	if (!c.t || !c.y || !c.nf || !c.fr
	    || h5out_attr_strings(h, "/trajectory/y", "columns", ss_cli_columns, SS_MODEL_DIM)) {
		opts_error("%s", h5out_error(h));
		h5out_abort(h);
		ss_stepper_free(s);
		return EXIT_OUTPUT;
	}
	const char *pre = job->label ? job->label : "", *sep = job->label ? ": " : "";
	double cpu0 = run_cpu_seconds();
	int st = ss_trajectory_run(s, &job->spec, job->y0, sink, &c);
	double cpu = run_cpu_seconds() - cpu0;
	int code = EXIT_OK;
	if (st == SINK_INTERRUPT) {
		opts_error("%s%sinterrupted; no output written", pre, sep);
		code = EXIT_INTERRUPT;
	} else if (st == SINK_IO) {
		opts_error("-o %s: %s", job->out_path, h5out_error(h));
		code = EXIT_OUTPUT;
	} else if (st != SS_SUCCESS) {
		opts_error("%s%s%s (%s)", pre, sep, ss_stepper_error(s), ss_status_name(st));
		code = EXIT_SOLVER;
	}
	if (code != EXIT_OK) {
		h5out_abort(h);
		ss_stepper_free(s);
		return code;
	}
	if (c.progress)
		report_progress(&c, job->spec.t_end, 1);
	ss_stepper_stats stats;
	ss_stepper_get_stats(s, &stats);
	ss_stepper_free(s);
	const ss_trajectory_spec *sp = &job->spec;
	int r = run_write_provenance(h, "trajectory", &p, job->type, &job->cfg, job->command_line);
	r |= run_write_stats(h, &stats, cpu);
	r |= h5out_attr_double(h, "/", "t0", sp->t0);
	r |= h5out_attr_double(h, "/", "t_out_start", sp->t_out_start);
	r |= h5out_attr_double(h, "/", "t_end", sp->t_end);
	r |= h5out_attr_double(h, "/", "dt_out", sp->dt_out);
	r |= h5out_attr_doubles(h, "/", "y0", job->y0, SS_MODEL_DIM);
	return run_commit(h, r, "-o", job->out_path);
}
