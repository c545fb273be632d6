/* cont_out.c -- a continuation's branch (ss_continue.h) into an HDF5 file:
 * the points of the branch, their stability and the special points, each
 * dataset with its `units` (docs/hdf5-layout.md, `continue`).
 *
 * The layout, under GROUP (the command writes /continuation):
 *   PARAM            (count)      the parameter, named as given, its units
 *   x                (count, n)   the equilibrium or the point on the section
 *                                 (columns and per-column units when n is the
 *                                 model's dimension)
 *   period           (count)      tau (0 for equilibria)
 *   eigenvalues_re/_im  (count, m)  1/tau: equilibria, by Re decreasing
 *   multipliers_re/_im  (count, m)  1: periodic orbits, by |mu| decreasing
 *   n_unstable, stable, iterations (count)  1
 *   ds               (count)      1: the arclength step (the metric mixes the
 *                                 state's and the parameter's units)
 *   points/...       the special points: type (codes; attribute `names`
 *                    one a point, `type_codes`), PARAM, x, period, ev_re,
 *                    ev_im, after, bracket, changes
 * and the group's attributes: branch (equilibria / periodic), parameter,
 * crossings, end (ss_cont_end_name), end_status, the configuration.
 * Written here rather than in the command so that a C program that
 * continues a branch writes the same file (ss_io.h).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_io.h"

static int
join(char *buf, size_t len, const char *group, const char *name)
{
	int w = snprintf(buf, len, "%s/%s", group, name);
	return w < 0 || (size_t)w >= len ? -1 : 0;
}

/* A rank-1 or rank-2 dataset of doubles with its units (or state columns). */
static int
put(ss_h5out *h, const char *group, const char *name, const double *v, size_t rows,
    size_t cols, const char *units)
{
	char path[512];
	if (join(path, sizeof path, group, name))
		return -1;
	size_t dims[2] = { rows, cols };
	int e = cols ? ss_h5out_dataset_nd(h, path, 2, dims, v) : ss_h5out_dataset(h, path, v, rows);
	if (e)
		return e;
	if (!units)   /* a model state */
		return ss_io_state_columns(h, path);
	return ss_h5out_units(h, path, units);
}

static int
put_long(ss_h5out *h, const char *group, const char *name, const long *v, size_t n)
{
	char path[512];
	if (join(path, sizeof path, group, name))
		return -1;
	int e = ss_h5out_dataset_long(h, path, v, n);
	return e ? e : ss_h5out_units(h, path, "1");
}

int
ss_io_write_branch(ss_h5out *h, const char *group, const ss_cont_branch *b,
		   const ss_cont_config *cfg, const char *param, const char *param_units)
{
	if (!h || !group || !b || !param || !param_units)
		return -1;
	const size_t c = b->count, n = b->n, m = b->m, np = b->n_points;
	const int eq = b->kind == SS_CONT_EQUILIBRIA;
	/* the state's columns only for a state of the model */
	const char *xu = n == SS_MODEL_DIM ? NULL : "1";
	const size_t big = c > np ? c : np;
	long *iv = malloc((big ? big : 1) * sizeof *iv);
	double *dv = malloc((np * n + np + 1) * sizeof *dv);
	const char **names = malloc((np ? np : 1) * sizeof *names);
	if (!iv || !dv || !names) {
		free(iv);
		free(dv);
		free(names);
		return -1;
	}
	int e = put(h, group, param, b->p, c, 0, param_units);
	e |= put(h, group, "x", b->x, c, n, xu);
	e |= put(h, group, "period", b->period, c, 0, "tau");
	e |= put(h, group, eq ? "eigenvalues_re" : "multipliers_re", b->ev_re, c, m,
		 eq ? "1/tau" : "1");
	e |= put(h, group, eq ? "eigenvalues_im" : "multipliers_im", b->ev_im, c, m,
		 eq ? "1/tau" : "1");
	e |= put(h, group, "ds", b->ds, c, 0, "1");
	for (size_t i = 0; i < c; i++)
		iv[i] = b->n_unstable[i];
	e |= put_long(h, group, "n_unstable", iv, c);
	for (size_t i = 0; i < c; i++)
		iv[i] = ss_cont_stable(b, i);
	e |= put_long(h, group, "stable", iv, c);
	for (size_t i = 0; i < c; i++)
		iv[i] = b->iterations[i];
	e |= put_long(h, group, "iterations", iv, c);

	char pg[512];
	if (join(pg, sizeof pg, group, "points")) {
		e = -1;
		goto done;
	}
	for (size_t i = 0; i < np; i++) {
		iv[i] = b->points[i].type;
		names[i] = ss_cont_point_name(b->points[i].type);
	}
	e |= put_long(h, pg, "type", iv, np);
	char tp[600];
	snprintf(tp, sizeof tp, "%s/type", pg);
	if (np)
		e |= ss_h5out_attr_strings(h, tp, "names", names, np);
	e |= ss_h5out_attr_string(h, tp, "type_codes",
				  "1 fold, 2 Hopf, 3 period doubling, 4 Neimark-Sacker, 5 branch point");
#define POINT_FIELD(field) do { for (size_t i = 0; i < np; i++) dv[i] = b->points[i].field; } while (0)
	POINT_FIELD(p);
	e |= put(h, pg, param, dv, np, 0, param_units);
	for (size_t i = 0; i < np; i++)
		memcpy(dv + i * n, b->points[i].x, n * sizeof *dv);
	e |= put(h, pg, "x", dv, np, n, xu);
	POINT_FIELD(period);
	e |= put(h, pg, "period", dv, np, 0, "tau");
	POINT_FIELD(ev_re);
	e |= put(h, pg, "ev_re", dv, np, 0, eq ? "1/tau" : "1");
	POINT_FIELD(ev_im);
	e |= put(h, pg, "ev_im", dv, np, 0, eq ? "1/tau" : "1");
	POINT_FIELD(bracket);
	e |= put(h, pg, "bracket", dv, np, 0, "1");
#undef POINT_FIELD
	for (size_t i = 0; i < np; i++)
		iv[i] = (long)b->points[i].after;
	e |= put_long(h, pg, "after", iv, np);
	for (size_t i = 0; i < np; i++)
		iv[i] = b->points[i].changes;
	e |= put_long(h, pg, "changes", iv, np);

	e |= ss_h5out_attr_string(h, group, "branch", eq ? "equilibria" : "periodic");
	e |= ss_h5out_attr_string(h, group, "parameter", param);
	e |= ss_h5out_attr_long(h, group, "crossings", b->crossings);
	e |= ss_h5out_attr_string(h, group, "end", ss_cont_end_name(b->end));
	e |= ss_h5out_attr_long(h, group, "end_status", b->end_status);
	e |= ss_h5out_attr_string(h, group, "stability",
				  eq ? "stable: every eigenvalue has Re < 0"
				     : "stable: every multiplier but the trivial one has |mu| < 1");
	if (cfg) {
		e |= ss_h5out_attr_double(h, group, "p0", cfg->p0);
		e |= ss_h5out_attr_double(h, group, "p_min", cfg->p_min);
		e |= ss_h5out_attr_double(h, group, "p_max", cfg->p_max);
		e |= ss_h5out_attr_long(h, group, "direction", cfg->direction);
		e |= ss_h5out_attr_double(h, group, "ds_first", cfg->ds);
		e |= ss_h5out_attr_double(h, group, "ds_min", cfg->ds_min);
		e |= ss_h5out_attr_double(h, group, "ds_max", cfg->ds_max);
		e |= ss_h5out_attr_long(h, group, "max_points", cfg->max_points);
		e |= ss_h5out_attr_double(h, group, "newton_tol", cfg->newton_tol);
		e |= ss_h5out_attr_long(h, group, "max_newton", cfg->max_newton);
		e |= ss_h5out_attr_double(h, group, "locate_tol", cfg->locate_tol);
		e |= ss_h5out_attr_double(h, group, "fd_step", cfg->fd_step);
		e |= ss_h5out_attr_double(h, group, "max_period", cfg->max_period);
		/* only when on: files of branches run without it stay as they were */
		if (cfg->stop_at_instability)
			e |= ss_h5out_attr_long(h, group, "stop_at_instability", 1);
		e |= ss_h5out_attr_long(h, group, "max_halvings", cfg->max_halvings);
	}
	/* only for multiple shooting: single-shooting files stay as they were */
	if (b->kind == SS_CONT_PERIODIC && b->segments > 1)
		e |= ss_h5out_attr_long(h, group, "segments", b->segments);
done:
	free(iv);
	free(dv);
	free(names);
	return e ? -1 : 0;
}
