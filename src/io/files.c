/* files.c -- each analysis' HDF5 file (ss_files.h): the one place that
 * knows a file's layout (docs/hdf5-layout.md), written through ss_io.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_files.h"
#include "stickslip/ss_nonsmooth.h"

static const char *
direction_name(int dir)
{
	return dir > 0 ? "rising" : dir < 0 ? "falling" : "either";
}

/* The provenance and, when given, the counters. */
static int
run_attrs(ss_h5out *h, const char *kind, const ss_file_run *run)
{
	int r = ss_io_write_provenance(h, kind, run->params, run->type, run->cfg,
				       run->command_line);
	if (run->stats)
		r |= ss_io_write_stats(h, run->stats, run->cpu_seconds);
	return r ? -1 : 0;
}

/* ---- trajectory ------------------------------------------------------- */

int
ss_file_trajectory_open(ss_h5out *h, const ss_params *p, size_t rows, ss_file_trajectory *w)
{
	memset(w, 0, sizeof *w);
	w->params = p;
	w->t = ss_h5out_series(h, "/trajectory/t", 1, rows);
	w->y = ss_h5out_series(h, "/trajectory/y", SS_MODEL_DIM, rows);
	w->normal_force = ss_h5out_series(h, "/trajectory/normal_force", 1, rows);
	w->friction = ss_h5out_series(h, "/trajectory/friction", 1, rows);
	if (!w->t || !w->y || !w->normal_force || !w->friction
	    || ss_io_state_columns(h, "/trajectory/y")
	    || ss_h5out_units(h, "/trajectory/t", "tau")
	    || ss_h5out_units(h, "/trajectory/normal_force", "1")
	    || ss_h5out_units(h, "/trajectory/friction", "1"))
		return -1;
	return 0;
}

int
ss_file_trajectory_model(ss_file_trajectory *w, const ss_stepper_type *type)
{
	if (!type)
		return -1;
	w->nonsmooth = ss_stepper_type_has(type, SS_STEPPER_NONSMOOTH);
	return 0;
}

int
ss_file_trajectory_row(ss_file_trajectory *w, double t, const double y[])
{
	double n = ss_model_normal_force(w->params, y);
	double f = w->nonsmooth ? ss_nonsmooth_friction(w->params, y)
				: ss_model_friction(w->params, y);
	if (ss_h5series_append(w->t, &t) || ss_h5series_append(w->y, y)
	    || ss_h5series_append(w->normal_force, &n) || ss_h5series_append(w->friction, &f))
		return -1;
	return 0;
}

int
ss_file_trajectory_close(ss_h5out *h, const ss_file_run *run, const ss_trajectory_spec *sp,
			 const double y0[])
{
	int r = run_attrs(h, "trajectory", run);
	r |= ss_h5out_attr_double(h, "/", "t0", sp->t0);
	r |= ss_h5out_attr_double(h, "/", "t_out_start", sp->t_out_start);
	r |= ss_h5out_attr_double(h, "/", "t_end", sp->t_end);
	r |= ss_h5out_attr_double(h, "/", "dt_out", sp->dt_out);
	r |= ss_h5out_attr_doubles(h, "/", "y0", y0, SS_MODEL_DIM);
	return r ? -1 : 0;
}

/* ---- section ---------------------------------------------------------- */

int
ss_file_section_open(ss_h5out *h, size_t rows, ss_file_section *w)
{
	w->t = ss_h5out_series(h, "/section/t", 1, rows);
	w->y = ss_h5out_series(h, "/section/y", SS_MODEL_DIM, rows);
	if (!w->t || !w->y || ss_io_state_columns(h, "/section/y")
	    || ss_h5out_units(h, "/section/t", "tau"))
		return -1;
	return 0;
}

int
ss_file_section_crossing(ss_file_section *w, double t, const double y[])
{
	return ss_h5series_append(w->t, &t) || ss_h5series_append(w->y, y) ? -1 : 0;
}

int
ss_file_section_close(ss_h5out *h, const ss_file_run *run, const ss_file_section_info *s,
		      const double y0[])
{
	int r = run_attrs(h, "section", run);
	r |= ss_h5out_attr_string(h, "/section", "variable", ss_model_state_names()[s->component]);
	r |= ss_h5out_attr_string(h, "/section", "direction", direction_name(s->direction));
	r |= ss_h5out_attr_long(h, "/section", "skip", s->skip);
	r |= ss_h5out_attr_long(h, "/section", "keep", s->keep);
	r |= ss_h5out_attr_double(h, "/section", "max_time", s->t_max);
	r |= ss_h5out_attr_long(h, "/section", "found", s->res.found);
	r |= ss_h5out_attr_long(h, "/section", "kept", s->res.kept);
	r |= ss_h5out_attr_double(h, "/section", "t_reached", s->res.t_reached);
	r |= ss_h5out_attr_string(h, "/section", "status",
				  s->status == SS_SECTION_SHORT ? "short" : "complete");
	r |= ss_h5out_attr_doubles(h, "/", "y0", y0, SS_MODEL_DIM);
	return r ? -1 : 0;
}

/* ---- bifurcation ------------------------------------------------------ */

int
ss_file_bifurcation_write(ss_h5out *h, const ss_file_run *run, const ss_file_bifurcation *b)
{
	const char *p = b->param;
	char path[64], attr[64];
	size_t n = b->n, keep = (size_t)b->keep;
	size_t d2[2] = { n, keep }, d3[3] = { n, keep, SS_MODEL_DIM }, de[2] = { n, SS_MODEL_DIM };
	double total_cpu = 0;
	for (size_t i = 0; i < n; i++)
		total_cpu += b->cpu[i];
	snprintf(path, sizeof path, "/bifurcation/%s", p);
	/* each dataset, then its unit (docs/hdf5-layout.md) */
	size_t pi = ss_params_count();
	for (size_t i = 0; i < ss_params_count(); i++)
		if (strcmp(ss_params_name(i), p) == 0)
			pi = i;
	int r = ss_h5out_dataset(h, path, b->values, n);
	r |= ss_h5out_units(h, path, pi < ss_params_count() ? ss_params_units(pi) : "1");
	r |= ss_h5out_dataset_nd(h, "/bifurcation/t", 2, d2, b->t);
	r |= ss_h5out_units(h, "/bifurcation/t", "tau");
	r |= ss_h5out_dataset_nd(h, "/bifurcation/y", 3, d3, b->y);
	r |= ss_io_state_columns(h, "/bifurcation/y");
	r |= ss_h5out_dataset_long(h, "/bifurcation/found", b->found, n);
	r |= ss_h5out_units(h, "/bifurcation/found", "1");
	r |= ss_h5out_dataset_long(h, "/bifurcation/kept", b->kept, n);
	r |= ss_h5out_units(h, "/bifurcation/kept", "1");
	r |= ss_h5out_dataset_long(h, "/bifurcation/status", b->status, n);
	r |= ss_h5out_units(h, "/bifurcation/status", "1");
	r |= ss_h5out_dataset(h, "/bifurcation/t_reached", b->t_reached, n);
	r |= ss_h5out_units(h, "/bifurcation/t_reached", "tau");
	r |= ss_h5out_dataset_nd(h, "/bifurcation/y_end", 2, de, b->y_end);
	r |= ss_io_state_columns(h, "/bifurcation/y_end");
	r |= ss_h5out_dataset(h, "/bifurcation/cpu_seconds", b->cpu, n);
	r |= ss_h5out_units(h, "/bifurcation/cpu_seconds", "s");
	r |= ss_io_write_provenance(h, "bifurcation", run->params, run->type, run->cfg,
				    run->command_line);
	/* the swept parameter: the single value in the provenance would mislead */
	r |= ss_h5out_attr_double(h, "/", p, NAN);
	r |= ss_h5out_attr_string(h, "/", "swept_parameter", p);
	/* P_min <= P_max whatever the order; the order is the dataset's, and
	 * P_first, P_last and sweep_direction say it */
#define NAMED(suffix) (snprintf(attr, sizeof attr, "%s_" suffix, p), attr)
	r |= ss_h5out_attr_double(h, "/", NAMED("min"), b->lo);
	r |= ss_h5out_attr_double(h, "/", NAMED("max"), b->hi);
	r |= ss_h5out_attr_double(h, "/", NAMED("first"), b->values[0]);
	r |= ss_h5out_attr_double(h, "/", NAMED("last"), b->values[n - 1]);
#undef NAMED
	r |= ss_h5out_attr_string(h, "/", "sweep_direction", b->order);
	r |= ss_h5out_attr_long(h, "/", "n", (long)n);
	r |= ss_h5out_attr_string(h, "/", "start",
				  b->start == SS_START_CONTINUE ? "continue" : "zero");
	r |= ss_h5out_attr_doubles(h, "/", "y0", b->y0, SS_MODEL_DIM);
	r |= ss_h5out_attr_long(h, "/", "threads", b->threads);
	r |= ss_h5out_attr_long(h, "/", "ranks", b->ranks);
	r |= ss_h5out_attr_double(h, "/", "cpu_seconds", total_cpu);
	r |= ss_h5out_attr_double(h, "/", "cpu_seconds_this_run", b->cpu_this_run);
	r |= ss_h5out_attr_string(h, "/bifurcation", "variable",
				  ss_model_state_names()[b->component]);
	r |= ss_h5out_attr_string(h, "/bifurcation", "direction", direction_name(b->direction));
	r |= ss_h5out_attr_long(h, "/bifurcation", "skip", b->skip);
	r |= ss_h5out_attr_long(h, "/bifurcation", "keep", b->keep);
	r |= ss_h5out_attr_double(h, "/bifurcation", "max_time", b->t_max);
	r |= ss_h5out_attr_string(h, "/bifurcation", "status_codes",
				  "0 complete, 2 short (max_time reached first), < 0 solver failure");
	r |= ss_h5out_attr_string(h, "/bifurcation", "failures", b->failures ? b->failures : "");
	return r ? -1 : 0;
}

/* ---- lyapunov --------------------------------------------------------- */

/* The time average's settings under group (a single run's and the
 * replicas'). */
static int
lyap_spec_attrs(ss_h5out *h, const char *group, const ss_lyap_job *job, const char *method,
		const ss_params *p, const double y0[])
{
	const ss_lyap_spec *sp = &job->spec;
	int e = 0;
	e |= ss_h5out_attr_double(h, group, "dt_ortho", sp->dt_ortho);
	e |= ss_h5out_attr_string(h, group, "ortho", ss_ortho_name(sp->ortho));
	e |= ss_h5out_attr_string(h, group, "last", sp->last_from_trace ? "trace" : "qr");
	e |= ss_h5out_attr_string(h, group, "precision", sp->single_precision ? "single" : "double");
	e |= ss_h5out_attr_long(h, group, "n_blocks", (long)sp->n_blocks);
	e |= ss_h5out_attr_double(h, group, "z", sp->z);
	e |= ss_h5out_attr_string(h, group, "method", method);
	e |= ss_h5out_attr_string(h, group, "tangent_stepper", ss_stepper_type_name(job->tangent_type));
	e |= ss_h5out_attr_string(h, group, "tangent", job->dense_tangent ? "dense" : "structured");
	e |= ss_h5out_attr_double(h, group, "v0", p->v0);
	e |= ss_h5out_attr_doubles(h, group, "y0", y0, SS_MODEL_DIM);
	return e;
}

/* The time average under group. */
static int
lyap_average(ss_h5out *h, const char *group, const ss_lyap_job *job, const char *method,
	     const ss_params *p, const double y0[], const ss_lyap_result *r)
{
	char path[256];
	const ss_lyap_spec *sp = &job->spec;
	int e = 0;
	/* each dataset with its unit (docs/hdf5-layout.md) */
#define DSET(name, v, n, u) \
	(snprintf(path, sizeof path, "%s/%s", group, name), ss_h5out_dataset(h, path, v, n) \
	 | ss_h5out_units(h, path, u))
	e |= DSET("exponents", r->exponents, r->k, "1/tau");
	e |= DSET("stderr", r->se, r->k, "1/tau");
	e |= DSET("second_half", r->second_half, r->k, "1/tau");
	e |= DSET("zero_band", r->tolerance, r->k, "1/tau");
	e |= DSET("block_edges", r->block_edges, r->n_blocks + 1, "tau");
	e |= DSET("running_t", r->running_t, r->n_running, "tau");
#undef DSET
	snprintf(path, sizeof path, "%s/y_end", group);
	e |= ss_h5out_dataset(h, path, r->y_end, r->n);
	e |= ss_io_state_columns(h, path);
	size_t d2[2] = { r->n_blocks, r->k };
	snprintf(path, sizeof path, "%s/block_means", group);
	e |= ss_h5out_dataset_nd(h, path, 2, d2, r->block_means);
	e |= ss_h5out_units(h, path, "1/tau");
	size_t d3[2] = { r->n_running, r->k };
	snprintf(path, sizeof path, "%s/running", group);
	e |= ss_h5out_dataset_nd(h, path, 2, d3, r->running);
	e |= ss_h5out_units(h, path, "1/tau");
	e |= ss_h5out_attr_string(h, group, "units", "natural logarithm per unit of tau");
	e |= ss_h5out_attr_double(h, group, "mean_divergence", r->mean_div);
	e |= ss_h5out_attr_double(h, group, "mean_divergence_stderr", r->mean_div_se);
	e |= ss_h5out_attr_double(h, group, "sum_rule_residual", r->sum_residual);
	e |= ss_h5out_attr_double(h, group, "last_from_trace", r->last_from_trace);
	e |= ss_h5out_attr_double(h, group, "last_from_trace_stderr", r->last_from_trace_se);
	e |= ss_h5out_attr_double(h, group, "max_log_spread", r->max_log_spread);
	e |= ss_h5out_attr_long(h, group, "saturated", r->saturated);
	e |= ss_h5out_attr_double(h, group, "kaplan_yorke_dimension", r->ky_dim);
	e |= ss_h5out_attr_string(h, group, "classification", ss_lyap_kind_name(r->kind));
	e |= ss_h5out_attr_long(h, group, "n_positive", r->n_positive);
	e |= ss_h5out_attr_long(h, group, "n_zero", r->n_zero);
	e |= ss_h5out_attr_long(h, group, "n_negative", r->n_negative);
	e |= ss_h5out_attr_double(h, group, "t_start", r->t_start);
	e |= ss_h5out_attr_double(h, group, "t_end", r->t_end);
	e |= ss_h5out_attr_long(h, group, "intervals", r->intervals);
	e |= ss_h5out_attr_double(h, group, "t_transient", sp->t_transient);
	e |= ss_h5out_attr_double(h, group, "t_total", sp->t_total);
	if (sp->target_stderr > 0) {   /* without one, the file is as before it existed */
		e |= ss_h5out_attr_double(h, group, "t_averaged", r->t_end - r->t_start);
		e |= ss_h5out_attr_double(h, group, "target_stderr", sp->target_stderr);
		e |= ss_h5out_attr_long(h, group, "target_exponents",
					(long)(sp->target_count ? sp->target_count
								: ss_lyap_spec_vectors(sp)));
		e |= ss_h5out_attr_double(h, group, "target_min_time", sp->target_min_time);
		e |= ss_h5out_attr_string(h, group, "stopped_by",
					  r->target_reached ? "target_stderr" : "t_total");
	}
	e |= lyap_spec_attrs(h, group, job, method, p, y0);
	e |= ss_h5out_attr_long(h, group, "stats_steps", r->stats.steps);
	e |= ss_h5out_attr_long(h, group, "stats_rhs_evals", r->stats.rhs_evals);
	e |= ss_h5out_attr_long(h, group, "stats_jac_evals", r->stats.jac_evals);
	e |= ss_h5out_attr_long(h, group, "stats_err_test_fails", r->stats.err_test_fails);
	e |= ss_h5out_attr_long(h, group, "stats_conv_fails", r->stats.conv_fails);
	e |= ss_h5out_attr_long(h, group, "transient_steps", r->transient_stats.steps);
	e |= ss_h5out_attr_string(h, group, "attractor_search",
				  job->attractor ? "auto: nothing found, time average" : "off");
	return e ? -1 : 0;
}

/* What the attractor shortcut found, under group. */
static int
lyap_orbit(ss_h5out *h, const char *group, const ss_lyap_job *job, const char *method,
	   const ss_params *p, const double y0[], const ss_orbit_result *r)
{
	char path[256];
	int e = 0;
	/* each dataset with its unit (docs/hdf5-layout.md): Floquet multipliers
	 * are ratios, a fixed point's eigenvalues rates */
	const char *mult_u = r->kind == SS_ORBIT_PERIODIC ? "1" : "1/tau";
#define DSET(name, v, n, u) \
	(snprintf(path, sizeof path, "%s/%s", group, name), ss_h5out_dataset(h, path, v, n) \
	 | ss_h5out_units(h, path, u))
	e |= DSET("exponents", r->exponents, r->n, "1/tau");
	e |= DSET("stderr", r->error, r->n, "1/tau");
	e |= DSET("zero_band", r->tolerance, r->n, "1/tau");
	e |= DSET("multipliers_re", r->mult_re, r->n, mult_u);
	e |= DSET("multipliers_im", r->mult_im, r->n, mult_u);
#undef DSET
#define STATE(name, v) \
	(snprintf(path, sizeof path, "%s/%s", group, name), ss_h5out_dataset(h, path, v, r->n) \
	 | ss_io_state_columns(h, path))
	e |= STATE("orbit_point", r->x);
	e |= STATE("y_end", r->y_end);
#undef STATE
	e |= ss_h5out_attr_string(h, group, "units", "natural logarithm per unit of tau");
	e |= ss_h5out_attr_string(h, group, "attractor_search",
				  r->kind == SS_ORBIT_PERIODIC ? "auto: periodic orbit, Floquet exponents"
							       : "auto: fixed point, eigenvalues");
	e |= ss_h5out_attr_string(h, group, "stderr_meaning",
				  r->kind == SS_ORBIT_PERIODIC
				  ? "error bar: change when the maps' rtol and atol are 100x looser"
				  : "error bar: 1e3 DBL_EPSILON ||J||_F");
	e |= ss_h5out_attr_double(h, group, "period", r->period);
	e |= ss_h5out_attr_long(h, group, "crossings", r->crossings);
	e |= ss_h5out_attr_double(h, group, "t_found", r->t_found);
	e |= ss_h5out_attr_double(h, group, "distance", r->distance);
	e |= ss_h5out_attr_double(h, group, "distance_later", r->distance_later);
	e |= ss_h5out_attr_double(h, group, "residual", r->residual);
	e |= ss_h5out_attr_long(h, group, "iterations", r->iterations);
	e |= ss_h5out_attr_long(h, group, "candidates", r->candidates);
	e |= ss_h5out_attr_long(h, group, "qr_repetitions", r->qr_repetitions);
	e |= ss_h5out_attr_long(h, group, "last_from_trace", r->last_from_trace);
	e |= ss_h5out_attr_double(h, group, "mean_divergence", r->mean_div);
	e |= ss_h5out_attr_double(h, group, "kaplan_yorke_dimension", r->ky_dim);
	e |= ss_h5out_attr_string(h, group, "classification", ss_lyap_kind_name(r->lyap_kind));
	e |= ss_h5out_attr_long(h, group, "n_positive", r->n_positive);
	e |= ss_h5out_attr_long(h, group, "n_zero", r->n_zero);
	e |= ss_h5out_attr_long(h, group, "n_negative", r->n_negative);
	e |= ss_h5out_attr_double(h, group, "t_transient", job->spec.t_transient);
	e |= ss_h5out_attr_double(h, group, "t_total", job->spec.t_total);
	e |= ss_h5out_attr_double(h, group, "z", job->spec.z);
	e |= ss_h5out_attr_double(h, group, "orbit_rtol", job->orbit_rtol);
	e |= ss_h5out_attr_long(h, group, "max_period", job->max_period);
	e |= ss_h5out_attr_double(h, group, "quiet_time", job->quiet_time);
	e |= ss_h5out_attr_long(h, group, "orbit_evals", job->orbit_evals);
	e |= ss_h5out_attr_string(h, group, "method", method);
	e |= ss_h5out_attr_double(h, group, "v0", p->v0);
	e |= ss_h5out_attr_doubles(h, group, "y0", y0, SS_MODEL_DIM);
	return e ? -1 : 0;
}

int
ss_file_lyapunov_write(ss_h5out *h, const char *command_line, const ss_lyap_job *job,
		       const ss_params *p, const double y0[], const ss_lyap_result *r,
		       const ss_orbit_result *orb, double cpu)
{
	ss_stepper_stats st;
	char method[64];
	if ((r == NULL) == (orb == NULL))
		return -1;
	ss_lyap_method_name(job->type, job->tangent_type, method, sizeof method);
	if (r) {
		st = r->stats;
		st.steps += r->transient_stats.steps;
		st.rhs_evals += r->transient_stats.rhs_evals;
	} else {
		st = orb->stats;
	}
	/* the limit's file says so whichever answer it holds (model_kind) */
	const ss_stepper_type *pt = r || ss_stepper_type_has(job->type, SS_STEPPER_NONSMOOTH)
				    ? job->tangent_type : ss_stepper_rk8pd;
	int e = ss_io_write_provenance(h, "lyapunov", p, pt, &job->cfg, command_line);
	e |= ss_io_write_stats(h, &st, cpu);
	if (r)
		e |= lyap_average(h, "/lyapunov", job, method, p, y0, r);
	else
		e |= lyap_orbit(h, "/lyapunov", job, method, p, y0, orb);
	return e ? -1 : 0;
}

/* ---- lyapunov --replicas ---------------------------------------------- */

int
ss_file_lyapunov_replicas_write(ss_h5out *h, const char *command_line, const ss_lyap_job *job,
				const ss_params *p, const double y0[],
				const ss_lyap_replicas *r, const ss_lyap_replica_spec *rs,
				double cpu)
{
	char method[64], path[256];
	const char *g = "/lyapunov", *gr = "/lyapunov/replicas";
	const ss_lyap_spec *sp = &job->spec;
	size_t R = r->replicas, k = r->k, n = r->n;
	ss_lyap_method_name(job->type, job->tangent_type, method, sizeof method);
	ss_stepper_stats st = r->stats;
	st.steps += r->transient_stats.steps;
	st.rhs_evals += r->transient_stats.rhs_evals;
	int e = ss_io_write_provenance(h, "lyapunov", p, job->tangent_type, &job->cfg, command_line);
	e |= ss_io_write_stats(h, &st, cpu);
	/* each dataset with its unit (docs/hdf5-layout.md) */
#define DSET(grp, name, v, cnt, u) \
	(snprintf(path, sizeof path, "%s/%s", grp, name), ss_h5out_dataset(h, path, v, cnt) \
	 | ss_h5out_units(h, path, u))
#define DSET2(grp, name, v, cols, u) \
	(snprintf(path, sizeof path, "%s/%s", grp, name), \
	 ss_h5out_dataset_nd(h, path, 2, (size_t[2]){ R, cols }, v) | ss_h5out_units(h, path, u))
	e |= DSET(g, "exponents", r->mean, k, "1/tau");
	e |= DSET(g, "stderr", r->mean_se, k, "1/tau");
	e |= DSET(g, "stderr_batch_means", r->batch_se, k, "1/tau");
	e |= DSET(g, "stderr_ratio", r->ratio, k, "1");
	e |= DSET(g, "second_half", r->second_half_mean, k, "1/tau");
	e |= DSET(g, "zero_band", r->tolerance, k, "1/tau");
	e |= DSET2(gr, "exponents", r->exponents, k, "1/tau");
	e |= DSET2(gr, "stderr", r->se, k, "1/tau");
	e |= DSET2(gr, "second_half", r->second_half, k, "1/tau");
	e |= DSET(gr, "mean_divergence", r->mean_div, R, "1/tau");
	e |= DSET(gr, "mean_divergence_stderr", r->mean_div_se, R, "1/tau");
	e |= DSET(gr, "sum_rule_residual", r->sum_residual, R, "1/tau");
	e |= DSET(gr, "max_log_spread", r->max_log_spread, R, "1");
	e |= DSET(gr, "cpu_seconds", r->cpu_seconds, R, "s");
	snprintf(path, sizeof path, "%s/y0", gr);
	e |= ss_h5out_dataset_nd(h, path, 2, (size_t[2]){ R, n }, r->y0);
	e |= ss_io_state_columns(h, path);
	snprintf(path, sizeof path, "%s/y_end", gr);
	e |= ss_h5out_dataset_nd(h, path, 2, (size_t[2]){ R, n }, r->y_end);
	e |= ss_io_state_columns(h, path);
#undef DSET
#undef DSET2
	e |= ss_h5out_attr_string(h, g, "units", "natural logarithm per unit of tau");
	e |= ss_h5out_attr_long(h, g, "replicas", (long)R);
	e |= ss_h5out_attr_string(h, g, "replica_component", ss_model_state_names()[rs->component]);
	e |= ss_h5out_attr_double(h, g, "replica_step", rs->step);
	e |= ss_h5out_attr_string(h, g, "stderr_meaning",
				  "replicas: the sample standard deviation of the replicas' exponents "
				  "/ sqrt(replicas); stderr_batch_means: sqrt(sum of the replicas' "
				  "batch-means stderr^2) / replicas; stderr_ratio: stderr / "
				  "stderr_batch_means");
	e |= ss_h5out_attr_double(h, g, "t95", r->t95);
	e |= ss_h5out_attr_double(h, g, "mean_divergence", r->div);
	e |= ss_h5out_attr_double(h, g, "mean_divergence_stderr", r->div_se);
	e |= ss_h5out_attr_double(h, g, "mean_divergence_stderr_batch_means", r->div_batch_se);
	e |= ss_h5out_attr_double(h, g, "mean_divergence_stderr_ratio", r->div_ratio);
	e |= ss_h5out_attr_double(h, g, "sum_rule_residual", r->sum_residual_mean);
	e |= ss_h5out_attr_double(h, g, "max_log_spread", r->max_log_spread_max);
	e |= ss_h5out_attr_long(h, g, "saturated", r->saturated);
	e |= ss_h5out_attr_double(h, g, "kaplan_yorke_dimension", r->ky_dim);
	e |= ss_h5out_attr_string(h, g, "classification", ss_lyap_kind_name(r->kind));
	e |= ss_h5out_attr_long(h, g, "n_positive", r->n_positive);
	e |= ss_h5out_attr_long(h, g, "n_zero", r->n_zero);
	e |= ss_h5out_attr_long(h, g, "n_negative", r->n_negative);
	e |= ss_h5out_attr_double(h, g, "t_start", r->t_start);
	e |= ss_h5out_attr_double(h, g, "t_end", r->t_end);
	e |= ss_h5out_attr_long(h, g, "intervals", r->intervals);
	e |= ss_h5out_attr_double(h, g, "t_transient", sp->t_transient);
	e |= ss_h5out_attr_double(h, g, "t_total", sp->t_total);
	e |= lyap_spec_attrs(h, g, job, method, p, y0);
	e |= ss_h5out_attr_long(h, g, "threads", rs->threads);
	e |= ss_h5out_attr_long(h, g, "stats_steps", r->stats.steps);
	e |= ss_h5out_attr_long(h, g, "stats_rhs_evals", r->stats.rhs_evals);
	e |= ss_h5out_attr_long(h, g, "transient_steps", r->transient_stats.steps);
	e |= ss_h5out_attr_string(h, g, "attractor_search",
				  job->attractor ? "auto: nothing found, time average" : "off");
	return e ? -1 : 0;
}

/* ---- lyapunov-sweep --------------------------------------------------- */

int
ss_file_lyapunov_sweep_write(ss_h5out *h, const char *command_line, const ss_lyap_sweep_spec *m,
			     const double from[2], const double to[2], const double *records,
			     const char *failures, long threads, long ranks)
{
	const ss_lyap_job *job = &m->job;
	const ss_lyap_spec *sp = &job->spec;
	size_t np = ss_lyap_sweep_points(m), k = sp->k, n1 = m->two ? m->n[1] : 1;
	double *dbl = malloc(np * (9 + 3 * k + SS_MODEL_DIM) * sizeof(double));
	long *lng = malloc(np * 9 * sizeof(long));
	if (!dbl || !lng) {
		free(dbl);
		free(lng);
		return -1;
	}
	ss_lyap_sweep_fields f = {
		.lambda_max = dbl, .lambda_max_stderr = dbl + np, .ky_dim = dbl + 2 * np,
		.mean_divergence = dbl + 3 * np, .mean_divergence_stderr = dbl + 4 * np,
		.sum_rule_residual = dbl + 5 * np, .max_log_spread = dbl + 6 * np,
		.cpu_seconds = dbl + 7 * np, .exponents = dbl + 8 * np,
		.std_error = dbl + 8 * np + np * k, .zero_band = dbl + 8 * np + 2 * np * k,
		.y_end = dbl + 8 * np + 3 * np * k,
		.t_averaged = dbl + 8 * np + 3 * np * k + np * SS_MODEL_DIM,
		.n_positive = lng, .n_zero = lng + np, .n_negative = lng + 2 * np,
		.kind = lng + 3 * np, .status = lng + 4 * np, .saturated = lng + 5 * np,
		.steps = lng + 6 * np, .attractor = lng + 7 * np, .stopped_by_target = lng + 8 * np,
	};
	ss_lyap_sweep_decode(k, np, records, &f);
	double total_cpu = 0;
	for (size_t p = 0; p < np; p++)
		total_cpu += f.cpu_seconds[p];
	char method[64];
	ss_lyap_method_name(job->type, job->tangent_type, method, sizeof method);
	int rank = 1 + (m->two != 0);
	size_t d[3] = { m->n[0], n1, 0 }, dk[3] = { m->n[0], m->two ? n1 : k, k },
	       dy[3] = { m->n[0], m->two ? n1 : SS_MODEL_DIM, SS_MODEL_DIM };
	const char *g = "/lyapunov_sweep";
	/* each dataset with its unit (docs/hdf5-layout.md) */
	int r = ss_h5out_dataset(h, "/lyapunov_sweep/p1", m->values[0], m->n[0]);
	r |= ss_h5out_units(h, "/lyapunov_sweep/p1", ss_params_units(m->param[0]));
	r |= ss_h5out_attr_string(h, g, "p1_name", ss_params_name(m->param[0]));
	if (m->two) {
		r |= ss_h5out_dataset(h, "/lyapunov_sweep/p2", m->values[1], m->n[1]);
		r |= ss_h5out_units(h, "/lyapunov_sweep/p2", ss_params_units(m->param[1]));
		r |= ss_h5out_attr_string(h, g, "p2_name", ss_params_name(m->param[1]));
	}
#define D(name, v, u) (r |= ss_h5out_dataset_nd(h, "/lyapunov_sweep/" name, rank, d, v), \
		       r |= ss_h5out_units(h, "/lyapunov_sweep/" name, u))
#define L(name, v) (r |= ss_h5out_dataset_long_nd(h, "/lyapunov_sweep/" name, rank, d, v), \
		    r |= ss_h5out_units(h, "/lyapunov_sweep/" name, "1"))
	D("lambda_max", f.lambda_max, "1/tau");
	D("lambda_max_stderr", f.lambda_max_stderr, "1/tau");
	L("n_positive", f.n_positive);
	L("n_zero", f.n_zero);
	L("n_negative", f.n_negative);
	L("kind", f.kind);
	L("status", f.status);
	L("saturated", f.saturated);
	L("steps", f.steps);
	L("attractor", f.attractor);
	D("ky_dim", f.ky_dim, "1");
	D("mean_divergence", f.mean_divergence, "1/tau");
	D("mean_divergence_stderr", f.mean_divergence_stderr, "1/tau");
	D("sum_rule_residual", f.sum_rule_residual, "1/tau");
	D("max_log_spread", f.max_log_spread, "1");   /* a difference of natural logarithms */
	D("cpu_seconds", f.cpu_seconds, "s");
	if (sp->target_stderr > 0) {   /* without one, the file is as before it existed */
		D("t_averaged", f.t_averaged, "tau");
		L("stopped_by_target", f.stopped_by_target);
	}
#undef D
#undef L
	r |= ss_h5out_dataset_nd(h, "/lyapunov_sweep/exponents", rank + 1, dk, f.exponents);
	r |= ss_h5out_units(h, "/lyapunov_sweep/exponents", "1/tau");
	r |= ss_h5out_dataset_nd(h, "/lyapunov_sweep/stderr", rank + 1, dk, f.std_error);
	r |= ss_h5out_units(h, "/lyapunov_sweep/stderr", "1/tau");
	r |= ss_h5out_dataset_nd(h, "/lyapunov_sweep/zero_band", rank + 1, dk, f.zero_band);
	r |= ss_h5out_units(h, "/lyapunov_sweep/zero_band", "1/tau");
	r |= ss_h5out_dataset_nd(h, "/lyapunov_sweep/y_end", rank + 1, dy, f.y_end);
	r |= ss_io_state_columns(h, "/lyapunov_sweep/y_end");
	free(dbl);
	free(lng);
	r |= ss_io_write_provenance(h, "lyapunov-sweep", &m->base, job->tangent_type, &job->cfg,
				    command_line);
	for (int a = 0; a < rank; a++)   /* swept: the single value would mislead */
		r |= ss_h5out_attr_double(h, "/", ss_params_name(m->param[a]), NAN);
	r |= ss_h5out_attr_string(h, "/", "swept_parameter", ss_params_name(m->param[0]));
	if (m->two)
		r |= ss_h5out_attr_string(h, "/", "swept_parameter2", ss_params_name(m->param[1]));
	r |= ss_h5out_attr_doubles(h, "/", "y0", m->y0, SS_MODEL_DIM);
	r |= ss_h5out_attr_long(h, "/", "threads", threads);
	r |= ss_h5out_attr_long(h, "/", "ranks", ranks);
	r |= ss_h5out_attr_double(h, "/", "cpu_seconds", total_cpu);
	r |= ss_h5out_attr_double(h, g, "p1_from", from[0]);
	r |= ss_h5out_attr_double(h, g, "p1_to", to[0]);
	r |= ss_h5out_attr_long(h, g, "n1", (long)m->n[0]);
	if (m->two) {
		r |= ss_h5out_attr_double(h, g, "p2_from", from[1]);
		r |= ss_h5out_attr_double(h, g, "p2_to", to[1]);
		r |= ss_h5out_attr_long(h, g, "n2", (long)m->n[1]);
	}
	r |= ss_h5out_attr_string(h, g, "units", "natural logarithm per unit of tau");
	r |= ss_h5out_attr_string(h, g, "method", method);
	r |= ss_h5out_attr_string(h, g, "tangent_stepper", ss_stepper_type_name(job->tangent_type));
	r |= ss_h5out_attr_string(h, g, "tangent", job->dense_tangent ? "dense" : "structured");
	r |= ss_h5out_attr_double(h, g, "t_transient", sp->t_transient);
	r |= ss_h5out_attr_double(h, g, "t_total", sp->t_total);
	r |= ss_h5out_attr_double(h, g, "dt_ortho", sp->dt_ortho);
	r |= ss_h5out_attr_long(h, g, "exponents", (long)sp->k);
	r |= ss_h5out_attr_string(h, g, "ortho", ss_ortho_name(sp->ortho));
	r |= ss_h5out_attr_string(h, g, "last", sp->last_from_trace ? "trace" : "qr");
	r |= ss_h5out_attr_long(h, g, "n_blocks", (long)sp->n_blocks);
	r |= ss_h5out_attr_double(h, g, "z", sp->z);
	if (sp->target_stderr > 0) {
		r |= ss_h5out_attr_double(h, g, "target_stderr", sp->target_stderr);
		r |= ss_h5out_attr_long(h, g, "target_exponents",
					(long)(sp->target_count ? sp->target_count
								: ss_lyap_spec_vectors(sp)));
		r |= ss_h5out_attr_double(h, g, "target_min_time", sp->target_min_time);
		r |= ss_h5out_attr_string(h, g, "stopped_by_meaning", "per point: 1 the time "
					  "average ended by --target-stderr, 0 at --t-total or an "
					  "attractor's exact exponents, -1 failed; t_averaged: the "
					  "window averaged (NaN: exact exponents)");
	}
	r |= ss_h5out_attr_string(h, g, "attractor_search", job->attractor ? "auto" : "off");
	r |= ss_h5out_attr_string(h, g, "attractor_meaning", "per point: 0 time average, 1 stable "
				  "fixed point (eigenvalues), 2 stable periodic orbit (Floquet), -1 "
				  "failed; stderr then holds the error bars (lyapunov --attractor auto)");
	if (job->attractor) {
		r |= ss_h5out_attr_double(h, g, "orbit_rtol", job->orbit_rtol);
		r |= ss_h5out_attr_long(h, g, "max_period", job->max_period);
		r |= ss_h5out_attr_double(h, g, "quiet_time", job->quiet_time);
		r |= ss_h5out_attr_long(h, g, "orbit_evals", job->orbit_evals);
	}
	r |= ss_h5out_attr_string(h, g, "point_order", "p1 major: point (i, j) is p1[i], p2[j]");
	r |= ss_h5out_attr_string(h, g, "kind_codes", "-1 failed, 0 fixed point, 1 periodic, "
				  "2 quasi-periodic, 3 chaotic, 4 hyper-chaotic");
	r |= ss_h5out_attr_string(h, g, "status_codes", "0 complete, < 0 solver failure "
				  "(ss_status_name; the counts are -1, the numbers NaN)");
	r |= ss_h5out_attr_string(h, g, "failures", failures ? failures : "");
	return r ? -1 : 0;
}

/* ---- fixed point ------------------------------------------------------ */

int
ss_file_fixed_point_write(ss_h5out *h, const char *command_line, const ss_params *p,
			  const double y[], const double re[], const double im[], double res,
			  long iters, const double y0_guess[], double tol)
{
	int e = ss_h5out_attr_string(h, "/", "kind", "fixed_point");
	e |= ss_io_write_versions(h);
	e |= ss_h5out_attr_string(h, "/", "command_line", command_line ? command_line : "");
	for (size_t i = 0; i < ss_params_count(); i++)
		e |= ss_h5out_attr_double(h, "/", ss_params_name(i), ss_params_get(p, i));
	e |= ss_h5out_dataset(h, "/fixed_point/y", y, SS_MODEL_DIM);
	e |= ss_io_state_columns(h, "/fixed_point/y");
	e |= ss_h5out_dataset(h, "/fixed_point/eigenvalues_re", re, SS_MODEL_DIM);
	e |= ss_h5out_units(h, "/fixed_point/eigenvalues_re", "1/tau");
	e |= ss_h5out_dataset(h, "/fixed_point/eigenvalues_im", im, SS_MODEL_DIM);
	e |= ss_h5out_units(h, "/fixed_point/eigenvalues_im", "1/tau");
	e |= ss_h5out_attr_double(h, "/fixed_point", "residual", res);
	e |= ss_h5out_attr_long(h, "/fixed_point", "iterations", iters);
	e |= ss_h5out_attr_double(h, "/fixed_point", "normal_force", ss_model_normal_force(p, y));
	e |= ss_h5out_attr_doubles(h, "/fixed_point", "y0_guess", y0_guess, SS_MODEL_DIM);
	e |= ss_h5out_attr_double(h, "/fixed_point", "tol", tol);
	return e ? -1 : 0;
}

int
ss_file_nonsmooth_fixed_point_write(ss_h5out *h, const char *command_line, const ss_params *p,
				    const double y[], const double re[], const double im[],
				    double res, long iters, const double y0_guess[], double tol,
				    int mode)
{
	int e = ss_file_fixed_point_write(h, command_line, p, y, re, im, res, iters, y0_guess,
					  tol);
	/* as ss_io_write_provenance says it for the limit; eps is not used */
	e |= ss_h5out_attr_string(h, "/", "model",
				  "Grzelczyk, Awrejcewicz & Kudra eq. (7) with eqs. (8)-(9) "
				  "in the limit eps -> 0 (nonsmooth: slip, stick, no contact)");
	e |= ss_h5out_attr_string(h, "/", "model_kind", "nonsmooth");
	e |= ss_h5out_attr_string(h, "/fixed_point", "mode", ss_nonsmooth_mode_name(mode));
	return e ? -1 : 0;
}

/* ---- basins ----------------------------------------------------------- */

int
ss_file_basins_write(ss_h5out *h, const char *command_line, const ss_params *p,
		     const ss_basins_spec *sp, const ss_basins_result *r, double t_fit,
		     const char *failures, long threads, long ranks)
{
	const size_t N = r->n_starts, n = r->dim, na = r->n_attractors;
	if (n != SS_MODEL_DIM)
		return -1;
	const char *const *names = ss_model_state_names();
	size_t d2[2] = { r->n[0], r->n[1] }, d3[3] = { r->n[0], r->n[1], n },
	       da[2] = { na, n };
	long *lng = malloc((N ? N : 1) * sizeof(long));
	double *surv_t = malloc((N ? N : 1) * sizeof(double)),
	       *surv_s = malloc((N ? N : 1) * sizeof(double)),
	       *av = malloc((na ? na : 1) * 4 * n * sizeof(double)),
	       *ad = malloc((na ? na : 1) * sizeof(double));
	long *al = malloc((na ? na : 1) * 4 * sizeof(long));
	int e = 0;
	if (!lng || !surv_t || !surv_s || !av || !ad || !al)
		e = -1;
	const char *g = "/basins";
	double total_cpu = 0;
	for (size_t i = 0; i < N; i++)
		total_cpu += r->cpu[i];
	if (!e) {
		if (sp->random == 0) {   /* the grid's axes */
			double *ax = malloc((r->n[0] + r->n[1]) * sizeof(double));
			if (!ax) {
				e = -1;
			} else {
				for (size_t i = 0; i < r->n[0]; i++)
					ax[i] = r->x[i * r->n[1]];
				for (size_t j = 0; j < r->n[1]; j++)
					ax[r->n[0] + j] = r->y[j];
				e |= ss_h5out_dataset(h, "/basins/x", ax, r->n[0]);
				e |= ss_h5out_dataset(h, "/basins/y", ax + r->n[0], r->n[1]);
				e |= ss_h5out_units(h, "/basins/x", ss_model_state_units()[sp->axis[0]]);
				e |= ss_h5out_units(h, "/basins/y", ss_model_state_units()[sp->axis[1]]);
				free(ax);
			}
		}
		e |= ss_h5out_dataset_nd(h, "/basins/start_x", 2, d2, r->x);
		e |= ss_h5out_units(h, "/basins/start_x", ss_model_state_units()[sp->axis[0]]);
		e |= ss_h5out_dataset_nd(h, "/basins/start_y", 2, d2, r->y);
		e |= ss_h5out_units(h, "/basins/start_y", ss_model_state_units()[sp->axis[1]]);
#define LI(name, src) do { for (size_t i = 0; i < N; i++) lng[i] = (long)(src)[i];       \
		e |= ss_h5out_dataset_long_nd(h, "/basins/" name, 2, d2, lng);              \
		e |= ss_h5out_units(h, "/basins/" name, "1"); } while (0)
		LI("label", r->label);
		LI("kind", r->kind);
		LI("status", r->status);
		LI("crossings_per_period", r->k);
		LI("crossings", r->crossings);
		LI("steps", r->steps);
#undef LI
#define DB(name, src, u) (e |= ss_h5out_dataset_nd(h, "/basins/" name, 2, d2, src), \
			  e |= ss_h5out_units(h, "/basins/" name, u))
		DB("t_settle", r->t_settle, "tau");
		DB("t_end", r->t_end, "tau");
		DB("period", r->period, "tau");
		DB("cpu_seconds", r->cpu, "s");
#undef DB
		e |= ss_h5out_dataset_nd(h, "/basins/y_end", 3, d3, r->y_end);
		e |= ss_io_state_columns(h, "/basins/y_end");
	}
	if (!e) {   /* the attractors, in label order */
		for (size_t a = 0; a < na; a++) {
			const ss_basin_attractor *at = &r->attractors[a];
			memcpy(av + a * n, at->point, n * sizeof(double));
			memcpy(av + (na + a) * n, at->min, n * sizeof(double));
			memcpy(av + (2 * na + a) * n, at->max, n * sizeof(double));
			memcpy(av + (3 * na + a) * n, at->mean, n * sizeof(double));
			ad[a] = at->period;
			al[a] = at->kind;
			al[na + a] = at->k;
			al[2 * na + a] = (long)at->count;
			al[3 * na + a] = (long)at->first;
		}
		const char *sets[4] = { "point", "min", "max", "mean" };
		char path[96];
		for (int q = 0; q < 4; q++) {
			snprintf(path, sizeof path, "/basins/attractors/%s", sets[q]);
			e |= ss_h5out_dataset_nd(h, path, 2, da, av + (size_t)q * na * n);
			e |= ss_io_state_columns(h, path);
		}
		e |= ss_h5out_dataset(h, "/basins/attractors/period", ad, na);
		e |= ss_h5out_units(h, "/basins/attractors/period", "tau");
		const char *ln[4] = { "kind", "crossings_per_period", "count", "first" };
		for (int q = 0; q < 4; q++) {
			snprintf(path, sizeof path, "/basins/attractors/%s", ln[q]);
			e |= ss_h5out_dataset_long(h, path, al + (size_t)q * na, na);
			e |= ss_h5out_units(h, path, "1");
		}
		/* one line each, for legends: "0: cycle of 2 crossings, period
		 * 41.26, X1 in [0.00749, 0.0144], 812 starts" */
		char **desc = malloc((na ? na : 1) * sizeof(char *));
		char *buf = malloc((na ? na : 1) * 160);
		if (!desc || !buf) {
			e = -1;
		} else {
			for (size_t a = 0; a < na; a++) {
				const ss_basin_attractor *at = &r->attractors[a];
				desc[a] = buf + a * 160;
				if (at->kind == SS_SETTLE_CYCLE)
					snprintf(desc[a], 160, "%zu: cycle of %ld crossing%s, period %.6g, "
						 "%s in [%.4g, %.4g], %zu starts", a, at->k,
						 at->k == 1 ? "" : "s", at->period, names[sp->axis[0]],
						 at->min[sp->axis[0]], at->max[sp->axis[0]], at->count);
				else
					snprintf(desc[a], 160, "%zu: equilibrium, %s = %.4g, %zu starts", a,
						 names[sp->axis[0]], at->point[sp->axis[0]], at->count);
			}
			e |= ss_h5out_attr_strings(h, "/basins/attractors/kind", "description",
						   (const char *const *)desc, na);
		}
		free(desc);
		free(buf);
	}
	/* the transients */
	ss_transient_stats ts;
	size_t used = 0;
	if (!e) {
		int tr = ss_basins_transients(sp, r, t_fit, &ts, surv_t, surv_s, &used);
		if (tr == SS_ENOMEM)
			e = -1;
		const char *t = "/transients";
		e |= ss_h5out_dataset(h, "/transients/lengths", surv_t, used);
		e |= ss_h5out_units(h, "/transients/lengths", "tau");
		e |= ss_h5out_dataset(h, "/transients/survival", surv_s, used);
		e |= ss_h5out_units(h, "/transients/survival", "1");
		e |= ss_h5out_attr_long(h, t, "n", (long)ts.n);
		e |= ss_h5out_attr_long(h, t, "n_settled", (long)ts.n_settled);
		e |= ss_h5out_attr_long(h, t, "n_censored", (long)ts.n_censored);
		e |= ss_h5out_attr_double(h, t, "t_censor", sp->t_max);
		e |= ss_h5out_attr_double(h, t, "t_fit", ts.t_fit);
		e |= ss_h5out_attr_double(h, t, "mean", ts.mean);
		e |= ss_h5out_attr_double(h, t, "mean_stderr", ts.mean_se);
		e |= ss_h5out_attr_double(h, t, "median", ts.median);
		e |= ss_h5out_attr_double(h, t, "rate", ts.rate);
		e |= ss_h5out_attr_double(h, t, "rate_stderr", ts.rate_se);
		e |= ss_h5out_attr_double(h, t, "mle_mean", ts.mle_mean);
		e |= ss_h5out_attr_double(h, t, "mle_mean_stderr", ts.mle_mean_se);
		e |= ss_h5out_attr_long(h, t, "n_tail", (long)ts.n_tail);
		e |= ss_h5out_attr_long(h, t, "n_events", (long)ts.n_events);
		e |= ss_h5out_attr_double(h, t, "ks", ts.ks);
		e |= ss_h5out_attr_double(h, t, "ks_sqrt_n", ts.ks_n);
		e |= ss_h5out_attr_string(h, t, "meaning", "settle times of the starts that did not "
					  "fail (lengths sorted, censored ones at t_censor; survival S "
					  "just after each); rate: the censored maximum-likelihood rate "
					  "of the exponential tail beyond t_fit (1/tau)");
	}
	free(lng);
	free(surv_t);
	free(surv_s);
	free(av);
	free(ad);
	free(al);
	if (e)
		return -1;
	e |= ss_io_write_provenance(h, "basins", p, sp->type, &sp->cfg, command_line);
	e |= ss_h5out_attr_doubles(h, "/", "y0", sp->base, SS_MODEL_DIM);
	e |= ss_h5out_attr_long(h, "/", "threads", threads);
	e |= ss_h5out_attr_long(h, "/", "ranks", ranks);
	e |= ss_h5out_attr_double(h, "/", "cpu_seconds", total_cpu);
	e |= ss_h5out_attr_string(h, g, "x_variable", names[sp->axis[0]]);
	e |= ss_h5out_attr_string(h, g, "y_variable", names[sp->axis[1]]);
	e |= ss_h5out_attr_double(h, g, "x_from", sp->lo[0]);
	e |= ss_h5out_attr_double(h, g, "x_to", sp->hi[0]);
	e |= ss_h5out_attr_double(h, g, "y_from", sp->lo[1]);
	e |= ss_h5out_attr_double(h, g, "y_to", sp->hi[1]);
	e |= ss_h5out_attr_long(h, g, "nx", (long)r->n[0]);
	e |= ss_h5out_attr_long(h, g, "ny", (long)r->n[1]);
	e |= ss_h5out_attr_long(h, g, "random", (long)sp->random);
	e |= ss_h5out_attr_long(h, g, "seed", (long)sp->seed);
	e |= ss_h5out_attr_string(h, g, "starts", sp->random ? "random (SplitMix64 of seed)"
							     : "grid, ends included");
	e |= ss_h5out_attr_string(h, g, "variable", names[sp->component]);
	e |= ss_h5out_attr_string(h, g, "direction", direction_name(sp->direction));
	e |= ss_h5out_attr_double(h, g, "max_time", sp->t_max);
	e |= ss_h5out_attr_long(h, g, "max_period", sp->max_period);
	e |= ss_h5out_attr_double(h, g, "tol", sp->tol);
	e |= ss_h5out_attr_long(h, g, "confirm", sp->confirm);
	e |= ss_h5out_attr_double(h, g, "match_tol", sp->match_tol);
	e |= ss_h5out_attr_double(h, g, "check_time", sp->t_check);
	e |= ss_h5out_attr_long(h, g, "n_attractors", (long)na);
	e |= ss_h5out_attr_long(h, g, "n_unsettled", (long)r->n_unsettled);
	e |= ss_h5out_attr_long(h, g, "n_failed", (long)r->n_failed);
	e |= ss_h5out_attr_string(h, g, "label_meaning", ">= 0 the attractor (/basins/attractors "
				  "row), -1 not settled by max_time, -2 the integrator failed");
	e |= ss_h5out_attr_string(h, g, "kind_codes", "0 not settled, 1 cycle, 2 equilibrium, "
				  "-1 failed");
	e |= ss_h5out_attr_string(h, g, "point_order", "x major: start (i, j) is x[i], y[j] "
				  "(random starts: n x 1)");
	e |= ss_h5out_attr_string(h, g, "failures", failures ? failures : "");
	return e ? -1 : 0;
}

int
ss_file_continuation_doubled_write(ss_h5out *h, const ss_cont_job *job,
				   const ss_cont_branch *from, size_t from_point,
				   const ss_cont_branch *d, const char *end_message)
{
	size_t pi = 0;
	while (pi < ss_params_count() && strcmp(ss_params_name(pi), job->param) != 0)
		pi++;
	if (pi == ss_params_count() || !d || d->count == 0 || !from || from_point >= from->n_points)
		return -1;
	ss_cont_config c = job->cont;
	c.p0 = from->points[from_point].p;
	const char *g = "/continuation_doubled";
	int e = ss_io_write_branch(h, g, d, &c, ss_params_name(pi), ss_params_units(pi));
	e |= ss_h5out_attr_long(h, g, "from_point", (long)from_point);
	e |= ss_h5out_attr_long(h, g, "from_crossings", from->crossings);
	e |= ss_h5out_attr_string(h, g, "end_message",
				  d->end == SS_CONT_END_FAILURE && end_message ? end_message : "");
	return e ? -1 : 0;
}

int
ss_file_continuation_write(ss_h5out *h, const char *command_line, const ss_cont_job *job,
			   const ss_params *p, const double y0[], const ss_cont_branch *b,
			   const char *end_message, double cpu_seconds)
{
	size_t pi = 0;
	while (pi < ss_params_count() && strcmp(ss_params_name(pi), job->param) != 0)
		pi++;
	if (pi == ss_params_count() || !b)
		return -1;
	const char *param = ss_params_name(pi);
	const int orbit = job->kind == SS_CONT_PERIODIC;
	int e = 0;
	ss_stepper_config mc;
	ss_cont_job_maps(job, &mc);
	if (orbit) {
		/* the limit's maps: the state by nonsmooth-dopri5 (model_kind
		 * nonsmooth), each mode's variational equations by rk8pd */
		e |= ss_io_write_provenance(h, "continuation", p,
					    job->nonsmooth ? ss_stepper_nonsmooth : ss_stepper_rk8pd,
					    &mc, command_line);
		if (job->nonsmooth)
			e |= ss_h5out_attr_string(h, "/", "variational_method", "rk8pd");
	} else {   /* no integrator: fixed-point's root attributes */
		e |= ss_h5out_attr_string(h, "/", "kind", "continuation");
		e |= ss_io_write_versions(h);
		e |= ss_h5out_attr_string(h, "/", "command_line", command_line ? command_line : "");
		for (size_t i = 0; i < ss_params_count(); i++)
			e |= ss_h5out_attr_double(h, "/", ss_params_name(i), ss_params_get(p, i));
	}
	/* the continued parameter varies along the branch (as bifurcation's) */
	e |= ss_h5out_attr_double(h, "/", param, NAN);
	e |= ss_h5out_attr_string(h, "/", "continued_parameter", param);
	e |= ss_h5out_attr_doubles(h, "/", "y0", y0, SS_MODEL_DIM);
	e |= ss_h5out_attr_string(h, "/", "start",
				  job->start == SS_CONT_START_SEARCH ? "search" : "y0");
	if (orbit)
		e |= ss_h5out_attr_double(h, "/", "orbit_rtol", job->orbit_rtol);
	if (job->nonsmooth && !orbit) {
		/* as ss_io_write_provenance says it for the limit; eps is not used */
		e |= ss_h5out_attr_string(h, "/", "model",
					  "Grzelczyk, Awrejcewicz & Kudra eq. (7) with eqs. (8)-(9) "
					  "in the limit eps -> 0 (nonsmooth: slip, stick, no contact)");
		e |= ss_h5out_attr_string(h, "/", "model_kind", "nonsmooth");
	}
	e |= ss_io_write_branch(h, "/continuation", b, &job->cont, param, ss_params_units(pi));
	if (job->nonsmooth && !orbit && b->count > 0) {
		/* the mode whose field the branch's roots are (its first point's) */
		ss_params q = *p;
		ss_params_set(&q, param, b->p[0]);
		e |= ss_h5out_attr_string(h, "/continuation", "mode",
					  ss_nonsmooth_mode_name(ss_nonsmooth_mode_of(&q, b->x)));
	}
	e |= ss_h5out_attr_string(h, "/continuation", "end_message",
				  (b->end == SS_CONT_END_FAILURE || b->end == SS_CONT_END_LEFT_MODE)
				  && end_message ? end_message : "");
	if (orbit)
		e |= ss_io_write_stats(h, &b->stats, cpu_seconds);
	return e ? -1 : 0;
}
