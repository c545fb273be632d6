/* common.c -- see common.h. */
#include <assert.h>
#include <stdio.h>
#include <string.h>

#include "cmds.h"
#include "common.h"
#include "opts.h"

void
common_defaults(common_settings *cs)
{
	memset(cs, 0, sizeof *cs);
	ss_params_default(&cs->params);
	ss_stepper_config_default(&cs->cfg);
	cs->type = ss_stepper_rk4;
	assert(ss_params_count() <= COMMON_MAX_PARAMS);
}

static void
mark_given(common_settings *cs, const char *name, size_t n, const char *opt)
{
	for (size_t i = 0; i < ss_params_count(); i++)
		if (strlen(ss_params_name(i)) == n && strncmp(ss_params_name(i), name, n) == 0)
			cs->given[i] = opt;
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
	case O_METHOD: bad = opts_method(arg, &cs->type); break;
	case O_H: bad = opts_double_gt("--h", arg, 0, &cs->cfg.h); break;
	case O_RTOL: bad = opts_double_gt("--rtol", arg, 0, &cs->cfg.rtol); break;
	case O_ATOL: bad = opts_double_gt("--atol", arg, 0, &cs->cfg.atol); break;
	case O_JAC: bad = opts_jacobian(arg, &cs->cfg.jac); break;
	case O_MAXSTEPS: bad = opts_long_ge("--max-steps", arg, 1, &cs->cfg.max_steps); break;
	default: return 0;
	}
	if (!bad && c == O_V0)
		mark_given(cs, "v0", 2, "--v0");
	else if (!bad && c == O_EPS)
		mark_given(cs, "eps", 3, "--eps");
	else if (!bad && c == O_SET)
		mark_given(cs, arg, strcspn(arg, "="), "--set");
	return bad ? -1 : 1;
}

int
common_validate(const common_settings *cs)
{
	if (cs->cfg.rtol >= 1) {
		opts_error("--rtol: expected a number in (0, 1), got %g", cs->cfg.rtol);
		return -1;
	}
	return 0;
}
