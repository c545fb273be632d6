/* common.c -- see common.h. */
#include <assert.h>
#include <stdio.h>
#include <string.h>

#include "cmds.h"
#include "common.h"
#include "opts.h"

/* The names --method accepts: every registered type but the tangent-only
 * ones, and with tangent the NAME-dense variants (lyap_method_parse). */
static size_t
method_list(const char **names, char dense[][64], size_t max, int tangent)
{
	size_t n = 0;
	for (size_t i = 0; i < ss_stepper_type_count() && n < max; i++) {
		const ss_stepper_type *t = ss_stepper_type_at(i);
		if (ss_stepper_type_has(t, SS_STEPPER_TANGENT_ONLY))
			continue;
		names[n++] = ss_stepper_type_name(t);
		if (tangent && ss_stepper_type_tangent(t) != t && n < max) {
			snprintf(dense[n], 64, "%s%s", ss_stepper_type_name(t), OPTS_DENSE_SUFFIX);
			names[n] = dense[n];
			n++;
		}
	}
	return n;
}

#define MAX_METHODS 64

void
opts_method_names(char *buf, size_t len, int tangent)
{
	const char *names[MAX_METHODS];
	char dense[MAX_METHODS][64];
	size_t n = method_list(names, dense, MAX_METHODS, tangent);
	buf[0] = '\0';
	for (size_t i = 0; i < n; i++) {
		size_t used = strlen(buf);
		snprintf(buf + used, len - used, "%s%s", i == 0 ? "" : i + 1 < n ? ", " : " or ",
			 names[i]);
	}
}

int
opts_method_refused(const char *arg, int tangent)
{
	char names[768];
	opts_method_names(names, sizeof names, tangent);
	opts_error("--method: expected %s, got '%s'", names, arg);
	return -1;
}

/* text wrapped at 79 columns, the first line after `first` (padded to the
 * indent), the others indented by `indent` columns. */
static void
print_wrapped(FILE *f, const char *first, const char *text, int indent)
{
	int col = fprintf(f, "%-*s", indent, first);
	if (col >= indent && (int)strlen(first) >= indent) {   /* a long name: text below */
		fprintf(f, "\n%*s", indent, "");
		col = indent;
	}
	const char *p = text;
	while (*p) {
		while (*p == ' ')
			p++;
		size_t w = strcspn(p, " ");
		if (w == 0)
			break;
		if (col > indent && col + 1 + (int)w > 79) {
			fprintf(f, "\n%*s", indent, "");
			col = indent;
		} else if (col > indent) {
			fputc(' ', f);
			col++;
		}
		fprintf(f, "%.*s", (int)w, p);
		col += (int)w;
		p += w;
	}
	fputc('\n', f);
}

static void
print_methods(FILE *f, int tangent)
{
	char line[512], first[64];
	for (size_t i = 0; i < ss_stepper_type_count(); i++) {
		const ss_stepper_type *t = ss_stepper_type_at(i);
		if (ss_stepper_type_has(t, SS_STEPPER_TANGENT_ONLY))
			continue;
		const ss_stepper_type *tt = ss_stepper_type_tangent(t);
		snprintf(first, sizeof first, "    %s", ss_stepper_type_name(t));
		if (tangent && tt != t)
			snprintf(line, sizeof line, "%s; %s; the tangent system by %s (%s)",
				 ss_stepper_type_summary(t), ss_stepper_type_cost(t),
				 ss_stepper_type_name(tt), ss_stepper_type_summary(tt));
		else
			snprintf(line, sizeof line, "%s; %s", ss_stepper_type_summary(t),
				 ss_stepper_type_cost(t));
		print_wrapped(f, first, line, 20);
		if (tangent && tt != t) {
			snprintf(first, sizeof first, "    %s%s", ss_stepper_type_name(t),
				 OPTS_DENSE_SUFFIX);
			if (ss_stepper_type_has(t, SS_STEPPER_JACOBIAN))
				snprintf(line, sizeof line, "%s with its own dense solver on the "
					 "tangent system", ss_stepper_type_name(t));
			else
				snprintf(line, sizeof line, "%s itself on the tangent system: every "
					 "component's error against atol + rtol |z_i|",
					 ss_stepper_type_name(t));
			print_wrapped(f, first, line, 20);
		}
	}
}

void
common_usage(FILE *f, const char *text)
{
	const char *p = text;
	while (*p) {
		size_t n = strcspn(p, "\n");
		if (n == strlen("@METHODS@") && strncmp(p, "@METHODS@", n) == 0)
			print_methods(f, 0);
		else if (n == strlen("@TANGENT_METHODS@") && strncmp(p, "@TANGENT_METHODS@", n) == 0)
			print_methods(f, 1);
		else {   /* a line of text: opts_usage fills in the names and wraps it */
			char line[1024];
			snprintf(line, sizeof line, "%.*s\n", (int)n, p);
			opts_usage(line, f);
		}
		p += n;
		if (*p == '\n')
			p++;
	}
}

void
common_defaults(common_settings *cs)
{
	memset(cs, 0, sizeof *cs);
	ss_params_default(&cs->params);
	ss_stepper_config_default(&cs->cfg);
	cs->type = ss_stepper_rk4;
	assert(ss_params_count() <= COMMON_MAX_PARAMS);
}

/* Record that opt set the parameter name[n]; two different options setting
 * one parameter (--v0 0.01 --set v0=0.02) is refused, since one of them
 * would be ignored silently.  The same option twice: the last one holds,
 * as getopt's convention is. */
static int
mark_given(common_settings *cs, const char *name, size_t n, const char *opt)
{
	for (size_t i = 0; i < ss_params_count(); i++) {
		if (strlen(ss_params_name(i)) != n || strncmp(ss_params_name(i), name, n) != 0)
			continue;
		if (cs->given[i] && strcmp(cs->given[i], opt) != 0) {
			opts_error("%s and %s both set %s: give it once", cs->given[i], opt,
				   ss_params_name(i));
			return -1;
		}
		cs->given[i] = opt;
	}
	return 0;
}

const char *
common_param_given(const common_settings *cs, const char *name)
{
	for (size_t i = 0; i < ss_params_count(); i++)
		if (strcmp(ss_params_name(i), name) == 0)
			return cs->given[i];
	return NULL;
}

/* --v0 V, --eps E: the parameter called name, checked as the library does. */
static int
param_option(common_settings *cs, const char *name, const char *opt, const char *arg)
{
	size_t i;
	double v;
	if (opts_param_index(opt, name, &i) || opts_param_value(opt, i, arg, &v))
		return -1;
	return ss_params_set(&cs->params, name, v) == SS_SUCCESS ? 0 : -1;
}

int
common_option(int c, const char *arg, common_settings *cs)
{
	int bad;
	switch (c) {
	case O_V0: bad = param_option(cs, "v0", "--v0", arg); break;
	case O_EPS: bad = param_option(cs, "eps", "--eps", arg); break;
	case O_SET: bad = opts_model_set(&cs->params, arg); break;
	case O_Y0: bad = opts_double_list("--y0", arg, cs->y0, SS_MODEL_DIM); break;
	case O_METHOD: bad = opts_method(arg, &cs->type); cs->method_given = 1; break;
	case O_H: bad = opts_double_gt("--h", arg, 0, &cs->cfg.h); cs->h_given = 1; break;
	case O_RTOL: bad = opts_double_gt("--rtol", arg, 0, &cs->cfg.rtol); break;
	case O_ATOL: bad = opts_double_gt("--atol", arg, 0, &cs->cfg.atol); break;
	case O_JAC: bad = opts_jacobian(arg, &cs->cfg.jac); break;
	case O_MAXSTEPS: bad = opts_long_ge("--max-steps", arg, 1, &cs->cfg.max_steps); break;
	case O_PAPER: bad = 0; cs->paper_method = 1; break;
	case O_MODEL:
		bad = 0;
		if (strcmp(arg, "nonsmooth") == 0)
			cs->nonsmooth = 1;
		else if (strcmp(arg, "smooth") == 0)
			cs->nonsmooth = 0;
		else {
			opts_error("--model: expected smooth or nonsmooth, got '%s'", arg);
			bad = 1;
		}
		break;
	default: return 0;
	}
	if (!bad && c == O_V0)
		bad = mark_given(cs, "v0", 2, "--v0");
	else if (!bad && c == O_EPS)
		bad = mark_given(cs, "eps", 3, "--eps");
	else if (!bad && c == O_SET)
		bad = mark_given(cs, arg, strcspn(arg, "="), "--set");
	return bad ? -1 : 1;
}

int
common_validate(common_settings *cs)
{
	if (cs->cfg.rtol >= 1) {
		opts_error("--rtol: expected a number in (0, 1), got %g", cs->cfg.rtol);
		return -1;
	}
	if (cs->nonsmooth) {
		if (!cs->nonsmooth_ok) {
			opts_error("--model nonsmooth: not available in this command (section, "
				   "bifurcation, trajectory, basins, lyapunov, lyapunov-sweep, "
				   "continue and fixed-point take it)");
			return -1;
		}
		if (cs->method_given || cs->paper_method) {
			opts_error("--model nonsmooth has its own integrator (nonsmooth-dopri5): "
				   "drop --%s", cs->method_given ? "method" : "paper-method");
			return -1;
		}
		if (common_param_given(cs, "eps")) {
			opts_error("%s: the nonsmooth model has no smoothing (the limit eps -> 0); "
				   "drop it", common_param_given(cs, "eps"));
			return -1;
		}
		if (cs->cfg.jac != SS_JAC_ANALYTIC) {
			opts_error("--jacobian: the nonsmooth model's integrator is explicit and "
				   "uses none");
			return -1;
		}
		/* the command's tolerances stay: they mean the same for
		 * nonsmooth-dopri5 as for the smooth default (GSL's norm) */
		cs->type = ss_stepper_nonsmooth;
		return 0;
	}
	if (cs->paper_method) {
		if (cs->method_given) {
			opts_error("--paper-method and --method: the paper's method is rk4; give "
				   "one of them");
			return -1;
		}
		cs->type = ss_stepper_rk4;
		if (!cs->h_given)
			cs->cfg.h = COMMON_PAPER_H;
	}
	return 0;
}
