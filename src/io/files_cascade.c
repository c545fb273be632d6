/* files_cascade.c -- the file of `stickslip continue --cascade N`
 * (ss_files.h, ss_file_continuation_cascade_write; docs/hdf5-layout.md):
 * the cascade's first doubled branch where --switch-pd writes its one,
 * /continuation_doubled (today's readers see it), the others under
 * /continuation_cascade/branch_I, and the table of the switches. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_files.h"

/* the cascade's branch i (>= 1) into group g, with its parent's attributes */
static int
put_branch(ss_h5out *h, const char *g, const ss_cont_job *job, size_t pi,
	   const ss_cont_cascade *c, size_t i)
{
	const ss_cont_branch *par = c->branch[c->parent[i]], *d = c->branch[i];
	const ss_cont_switch *sw = &c->switches[c->from_switch[i]];
	int e = 0;
	if (i == 1) {
		e |= ss_file_continuation_doubled_write(h, job, par, c->parent_point[i], d,
							sw->msg);
	} else {
		ss_cont_config cf = job->cont;
		cf.p0 = par->points[c->parent_point[i]].p;
		e |= ss_io_write_branch(h, g, d, &cf, ss_params_name(pi), ss_params_units(pi));
		e |= ss_h5out_attr_long(h, g, "from_point", (long)c->parent_point[i]);
		e |= ss_h5out_attr_long(h, g, "from_crossings", par->crossings);
		e |= ss_h5out_attr_string(h, g, "end_message",
					  d->end == SS_CONT_END_FAILURE ? sw->msg : "");
	}
	e |= ss_h5out_attr_long(h, g, "parent", c->parent[i]);
	e |= ss_h5out_attr_long(h, g, "depth", c->depth[i]);
	return e;
}

int
ss_file_continuation_cascade_write(ss_h5out *h, const ss_cont_job *job,
				   const ss_cont_cascade_config *cc, const ss_cont_cascade *c)
{
	size_t pi = 0;
	while (pi < ss_params_count() && strcmp(ss_params_name(pi), job->param) != 0)
		pi++;
	if (pi == ss_params_count() || !c || !cc || c->count < 1)
		return -1;
	int e = 0;
	char g[96];
	for (size_t i = 1; i < c->count && !e; i++) {
		if (i == 1)
			snprintf(g, sizeof g, "/continuation_doubled");
		else
			snprintf(g, sizeof g, "/continuation_cascade/branch_%zu", i);
		e |= put_branch(h, g, job, pi, c, i);
	}
	const char *cg = "/continuation_cascade";
	const size_t ns = c->n_switches;
	long *lv = malloc((ns ? ns : 1) * sizeof *lv);
	double *dv = malloc((ns ? ns : 1) * sizeof *dv);
	const char **sv = malloc((ns ? ns : 1) * sizeof *sv);
	if (!lv || !dv || !sv) {
		free(lv);
		free(dv);
		free(sv);
		return -1;
	}
#define SW_LONG(name, expr) do { \
		for (size_t i = 0; i < ns; i++) { const ss_cont_switch *w = &c->switches[i]; \
			lv[i] = (long)(expr); } \
		e |= ss_h5out_dataset_long(h, "/continuation_cascade/switches/" name, lv, ns); \
		e |= ss_h5out_units(h, "/continuation_cascade/switches/" name, "1"); \
	} while (0)
	SW_LONG("parent", w->parent);
	SW_LONG("point", w->point);
	SW_LONG("branch", w->branch);
	SW_LONG("status", w->status);
	SW_LONG("skipped", w->skipped);
	SW_LONG("crossings", c->branch[w->parent]->crossings);
#undef SW_LONG
	char pp[160];
	snprintf(pp, sizeof pp, "/continuation_cascade/switches/%s", ss_params_name(pi));
	for (size_t i = 0; i < ns; i++) {
		const ss_cont_switch *w = &c->switches[i];
		dv[i] = c->branch[w->parent]->points[w->point].p;
		sv[i] = w->msg;
	}
	e |= ss_h5out_dataset(h, pp, dv, ns);
	e |= ss_h5out_units(h, pp, ss_params_units(pi));
	if (ns)
		e |= ss_h5out_attr_strings(h, "/continuation_cascade/switches/branch", "messages",
					   sv, ns);
	free(lv);
	free(dv);
	free(sv);
	e |= ss_h5out_attr_long(h, cg, "depth", cc->depth);
	e |= ss_h5out_attr_long(h, cg, "max_crossings", cc->max_crossings);
	e |= ss_h5out_attr_long(h, cg, "max_branches", (long)cc->max_branches);
	e |= ss_h5out_attr_long(h, cg, "branches", (long)c->count);
	e |= ss_h5out_attr_string(h, cg, "meaning", "branch 0 is /continuation, branch 1 "
				  "/continuation_doubled, branch I >= 2 /continuation_cascade/"
				  "branch_I; switches: every period doubling met (parent branch, "
				  "its special point, the doubled branch or -1, status, skipped "
				  "by a bound; messages on switches/branch)");
	return e ? -1 : 0;
}
