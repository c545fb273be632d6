/* continue_cascade.c -- the period-doubling cascade (ss_continue.h,
 * ss_continue_orbits_cascade): ss_continue_orbits_pd at every period
 * doubling of a branch and, breadth first, of the doubled branches, within
 * the bounds of ss_cont_cascade_config. */
#include <stdlib.h>
#include <string.h>

#include "cont_impl.h"

int
ss_cont_cascade_config_check(const ss_cont_cascade_config *cc, char *msg, size_t len)
{
	if (!cc) {
		ss_msg(msg, len, "cascade: no configuration");
		return SS_EINVAL;
	}
	if (cc->depth < 1 || cc->depth > 16) {
		ss_msg(msg, len, "cascade: depth = %d must lie in 1..16", cc->depth);
		return SS_EINVAL;
	}
	if (cc->max_crossings < 2 || cc->max_crossings > (1L << 20)) {
		ss_msg(msg, len, "cascade: max_crossings = %ld must lie in 2..1048576",
		       cc->max_crossings);
		return SS_EINVAL;
	}
	if (cc->max_branches < 1 || cc->max_branches > 1024) {
		ss_msg(msg, len, "cascade: max_branches = %zu must lie in 1..1024",
		       cc->max_branches);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

void
ss_cont_cascade_free(ss_cont_cascade *c)
{
	if (!c)
		return;
	for (size_t i = 1; i < c->count; i++)
		ss_cont_branch_free(c->branch[i]);
	free(c->branch);
	free(c->parent);
	free(c->parent_point);
	free(c->depth);
	free(c->from_switch);
	free(c->switches);
	free(c);
}

/* room for cap branches and cap_sw switches; 0 or SS_ENOMEM */
static int
grow(ss_cont_cascade *c, size_t cap, size_t cap_sw)
{
	void *p;
	if (!(p = realloc(c->branch, cap * sizeof *c->branch)))
		return SS_ENOMEM;
	c->branch = p;
	if (!(p = realloc(c->parent, cap * sizeof *c->parent)))
		return SS_ENOMEM;
	c->parent = p;
	if (!(p = realloc(c->parent_point, cap * sizeof *c->parent_point)))
		return SS_ENOMEM;
	c->parent_point = p;
	if (!(p = realloc(c->depth, cap * sizeof *c->depth)))
		return SS_ENOMEM;
	c->depth = p;
	if (!(p = realloc(c->from_switch, cap * sizeof *c->from_switch)))
		return SS_ENOMEM;
	c->from_switch = p;
	if (!(p = realloc(c->switches, cap_sw * sizeof *c->switches)))
		return SS_ENOMEM;
	c->switches = p;
	return SS_SUCCESS;
}

int
ss_continue_orbits_cascade(ss_stepper *base, ss_stepper *ext, const ss_orbit_spec *spec,
			   const ss_cont_config *cfg, const ss_cont_cascade_config *cc,
			   const ss_cont_branch *from, ss_cont_cascade **out, char *msg, size_t len)
{
	*out = NULL;
	ss_msg(msg, len, "%s", "");
	int st = ss_cont_cascade_config_check(cc, msg, len);
	if (st != SS_SUCCESS)
		return st;
	if ((st = ss_cont_config_check(cfg, msg, len)) != SS_SUCCESS)
		return st;
	if (!from || from->kind != SS_CONT_PERIODIC || from->count == 0) {
		ss_msg(msg, len, "cascade: the start branch must be a branch of periodic orbits "
		       "with at least one point");
		return SS_EINVAL;
	}
	ss_cont_cascade *c = calloc(1, sizeof *c);
	/* every branch's switches are bounded by its special points: grow as met */
	size_t cap = 8, cap_sw = 8 + from->n_points;
	if (!c || grow(c, cap, cap_sw) != SS_SUCCESS) {
		ss_cont_cascade_free(c);
		ss_msg(msg, len, "cascade: out of memory");
		return SS_ENOMEM;
	}
	c->branch[0] = (ss_cont_branch *)from;   /* borrowed: never freed here */
	c->parent[0] = -1;
	c->parent_point[0] = 0;
	c->depth[0] = 0;
	c->from_switch[0] = 0;
	c->count = 1;
	st = SS_SUCCESS;
	for (size_t i = 0; i < c->count && st == SS_SUCCESS; i++) {
		const ss_cont_branch *b = c->branch[i];
		for (size_t j = 0; j < b->n_points && st == SS_SUCCESS; j++) {
			const ss_cont_point *pt = &b->points[j];
			if (pt->type != SS_CONT_PERIOD_DOUBLING)
				continue;
			if (c->n_switches + 1 > cap_sw || c->count + 1 > cap) {
				size_t ncap = c->count + 1 > cap ? 2 * cap : cap;
				size_t nsw = c->n_switches + 1 > cap_sw ? 2 * cap_sw : cap_sw;
				if (grow(c, ncap, nsw) != SS_SUCCESS) {
					st = SS_ENOMEM;
					ss_msg(msg, len, "cascade: out of memory");
					break;
				}
				cap = ncap;
				cap_sw = nsw;
			}
			ss_cont_switch *sw = &c->switches[c->n_switches++];
			memset(sw, 0, sizeof *sw);
			sw->parent = i;
			sw->point = j;
			sw->branch = -1;
			sw->status = SS_SUCCESS;
			if (c->depth[i] >= cc->depth) {
				sw->skipped = 1;
				ss_msg(sw->msg, sizeof sw->msg, "not followed: the depth bound %d",
				       cc->depth);
				continue;
			}
			if (b->crossings > cc->max_crossings / 2) {
				sw->skipped = 1;
				ss_msg(sw->msg, sizeof sw->msg, "not followed: 2k = %ld crossings "
				       "would pass max_crossings %ld", 2 * b->crossings,
				       cc->max_crossings);
				continue;
			}
			if (cfg->max_period > 0 && 2 * pt->period > cfg->max_period) {
				sw->skipped = 1;
				ss_msg(sw->msg, sizeof sw->msg, "not followed: the doubled period "
				       "%.10g would pass max_period %.10g", 2 * pt->period,
				       cfg->max_period);
				continue;
			}
			if (c->count - 1 >= cc->max_branches) {
				sw->skipped = 1;
				ss_msg(sw->msg, sizeof sw->msg, "not followed: max_branches %zu "
				       "doubled branches computed", cc->max_branches);
				continue;
			}
			ss_cont_branch *d = NULL;
			int s2 = ss_continue_orbits_pd(base, ext, spec, cfg, b, j, &d, sw->msg,
						       sizeof sw->msg);
			if (d) {
				size_t k = c->count++;
				c->branch[k] = d;
				c->parent[k] = (long)i;
				c->parent_point[k] = j;
				c->depth[k] = c->depth[i] + 1;
				c->from_switch[k] = c->n_switches - 1;
				sw->branch = (long)k;
				if (d->end != SS_CONT_END_FAILURE)
					sw->msg[0] = '\0';
				if (d->end == SS_CONT_END_STOPPED) {
					st = s2;
					break;
				}
			} else {
				sw->status = s2;
				/* a hook's stop (a positive value: the statuses of a
				 * failure are negative) ends the cascade */
				if (s2 > 0) {
					st = s2;
					break;
				}
				if (s2 == SS_ENOMEM) {
					st = s2;
					ss_msg(msg, len, "cascade: out of memory");
				}
			}
		}
	}
	*out = c;
	return st;
}
