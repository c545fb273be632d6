/* journal_header.c -- the settings part of a sweep journal's header
 * (ss_journal.h): everything a sweep's records depend on, one "key = value"
 * a line, %.17g, written once here for the bifurcation sweep, the Lyapunov
 * sweep and the basins, so that the command, a C program and the Python
 * package resuming the same sweep build the same text and the journal
 * refuses the same other settings.  The texts are the ones the commands
 * built before they moved here (a journal they wrote resumes), but for
 * the basins' "period_check" line: see ss_journal.h.
 */
#include <stdio.h>
#include <stdlib.h>

#include "stickslip/ss_journal.h"

/* A text of at most cap bytes: s, len, cap, and ADD appends to it (the
 * length past cap is counted, so an overflow is seen at the end). */
typedef struct {
	char *s;
	size_t len, cap;
} text;

static int
text_init(text *t, size_t cap)
{
	t->s = malloc(cap);
	t->len = 0;
	t->cap = cap;
	return t->s != NULL;
}

#define ADD(t, ...) \
	((t)->len += (size_t)snprintf((t)->s + (t)->len, (t)->len < (t)->cap ? (t)->cap - (t)->len : 0, \
				      __VA_ARGS__))

/* The text, or NULL when it did not fit (freed). */
static char *
text_done(text *t)
{
	if (t->len >= t->cap) {
		free(t->s);
		return NULL;
	}
	return t->s;
}

char *
ss_sweep_journal_header(const ss_sweep_spec *sp, double vmin, double vmax)
{
	text t;
	if (!text_init(&t, 4096))
		return NULL;
	for (size_t i = 0; i < ss_params_count(); i++)
		if (i != sp->param)
			ADD(&t, "%s = %.17g\n", ss_params_name(i), ss_params_get(&sp->base, i));
	ADD(&t, "swept = %s\nmin = %.17g\nmax = %.17g\nn = %zu\n", ss_params_name(sp->param), vmin,
	    vmax, sp->n);
	/* the values themselves (an explicit list, or the range as computed),
	 * as their digest: a header of a few KiB whatever n */
	char digest[256];
	ss_journal_values_digest(sp->values, sp->n, digest, sizeof digest);
	ADD(&t, "values = %s\n", digest);
	ADD(&t, "method = %s\nh = %.17g\nrtol = %.17g\natol = %.17g\njacobian = %d\n",
	    ss_stepper_type_name(sp->type), sp->cfg.h, sp->cfg.rtol, sp->cfg.atol, sp->cfg.jac);
	ADD(&t, "max_steps = %ld\nh_max = %.17g\n", sp->cfg.max_steps, sp->cfg.h_max);
	ADD(&t, "var = %s\ndirection = %d\nskip = %ld\nkeep = %ld\nmax_time = %.17g\nstart = %s\n",
	    ss_model_state_names()[sp->component], sp->direction, sp->skip, sp->keep, sp->t_max,
	    sp->start == SS_START_CONTINUE ? "continue" : "zero");
	ADD(&t, "y0 =");
	for (int i = 0; i < SS_MODEL_DIM; i++)
		ADD(&t, " %.17g", sp->y0[i]);
	ADD(&t, "\n");
	return text_done(&t);
}

char *
ss_lyap_sweep_journal_header(const ss_lyap_sweep_spec *sp, const double from[2],
			     const double to[2], const int listed[2])
{
	text t;
	if (!text_init(&t, 8192))
		return NULL;
	const ss_lyap_job *j = &sp->job;
	const ss_lyap_spec *ls = &j->spec;
	ADD(&t, "kind = lyapunov-sweep\n");
	for (size_t i = 0; i < ss_params_count(); i++)
		if (i != sp->param[0] && !(sp->two && i == sp->param[1]))
			ADD(&t, "%s = %.17g\n", ss_params_name(i), ss_params_get(&sp->base, i));
	for (int a = 0; a < 1 + (sp->two != 0); a++) {
		ADD(&t, "swept%d = %s\nfrom%d = %.17g\nto%d = %.17g\nn%d = %zu\n", a + 1,
		    ss_params_name(sp->param[a]), a + 1, from[a], a + 1, to[a], a + 1, sp->n[a]);
		if (listed[a]) {   /* a list: its digest */
			char digest[256];
			ss_journal_values_digest(sp->values[a], sp->n[a], digest, sizeof digest);
			ADD(&t, "values%d = %s\n", a + 1, digest);
		}
	}
	char method[64];
	ss_lyap_method_name(j->type, j->tangent_type, method, sizeof method);
	ADD(&t, "method = %s\ntangent_stepper = %s\nh = %.17g\nrtol = %.17g\natol = %.17g\n",
	    method, ss_stepper_type_name(j->tangent_type), j->cfg.h, j->cfg.rtol, j->cfg.atol);
	ADD(&t, "jacobian = %d\nmax_steps = %ld\nh_max = %.17g\ntangent = %s\n", j->cfg.jac,
	    j->cfg.max_steps, j->cfg.h_max, j->dense_tangent ? "dense" : "structured");
	ADD(&t, "t_transient = %.17g\nt_total = %.17g\ndt_ortho = %.17g\nexponents = %zu\n",
	    ls->t_transient, ls->t_total, ls->dt_ortho, ls->k);
	ADD(&t, "attractor = %s\n", j->attractor ? "auto" : "off");
	if (j->attractor)
		ADD(&t, "orbit_rtol = %.17g\nmax_period = %ld\nquiet_time = %.17g\norbit_evals = %ld\n",
		    j->orbit_rtol, j->max_period, j->quiet_time, j->orbit_evals);
	if (ls->target_stderr > 0)
		ADD(&t, "target_stderr = %.17g\ntarget_exponents = %zu\ntarget_min_time = %.17g\n",
		    ls->target_stderr, ls->target_count, ls->target_min_time);
	ADD(&t, "ortho = %s\nlast = %s\nblocks = %zu\nz = %.17g\ny0 =", ss_ortho_name(ls->ortho),
	    ls->last_from_trace ? "trace" : "qr", ls->n_blocks, ls->z);
	for (int i = 0; i < SS_MODEL_DIM; i++)
		ADD(&t, " %.17g", sp->y0[i]);
	ADD(&t, "\n");
	return text_done(&t);
}

char *
ss_basins_journal_header(const ss_basins_spec *sp, const ss_params *p)
{
	text t;
	if (!text_init(&t, 4096))
		return NULL;
	const char *const *nm = ss_model_state_names();
	ADD(&t, "kind = basins\n");
	for (size_t i = 0; i < ss_params_count(); i++)
		ADD(&t, "%s = %.17g\n", ss_params_name(i), ss_params_get(p, i));
	ADD(&t, "x = %s\nx_from = %.17g\nx_to = %.17g\nnx = %zu\n", nm[sp->axis[0]], sp->lo[0],
	    sp->hi[0], sp->n[0]);
	ADD(&t, "y = %s\ny_from = %.17g\ny_to = %.17g\nny = %zu\n", nm[sp->axis[1]], sp->lo[1],
	    sp->hi[1], sp->n[1]);
	ADD(&t, "random = %zu\nseed = %llu\n", sp->random, sp->seed);
	ADD(&t, "var = %s\ndirection = %d\nmax_time = %.17g\nmax_period = %ld\ntol = %.17g\n",
	    nm[sp->component], sp->direction, sp->t_max, sp->max_period, sp->tol);
	ADD(&t, "confirm = %ld\ncheck_time = %.17g\n", sp->confirm, sp->t_check);
	/* the settling test's version: records of the test before the period
	 * check (ss_basins.h) label a cycle at a multiple of its period, and a
	 * file of both kinds would be no single run's */
	ADD(&t, "period_check = 1\n");
	ADD(&t, "method = %s\nh = %.17g\nrtol = %.17g\natol = %.17g\njacobian = %d\n",
	    ss_stepper_type_name(sp->type), sp->cfg.h, sp->cfg.rtol, sp->cfg.atol, sp->cfg.jac);
	ADD(&t, "max_steps = %ld\nh_max = %.17g\ny0 =", sp->cfg.max_steps, sp->cfg.h_max);
	for (int i = 0; i < SS_MODEL_DIM; i++)
		ADD(&t, " %.17g", sp->base[i]);
	ADD(&t, "\n");
	return text_done(&t);
}
