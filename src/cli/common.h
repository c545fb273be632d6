/* common.h -- the model and integrator options every subcommand shares
 * (their help: print it with opts_usage, which fills in the names):
 * --v0 --eps --set --y0 --method --h --rtol --atol --jacobian --max-steps. */
#ifndef SS_CLI_COMMON_H
#define SS_CLI_COMMON_H

#include <getopt.h>
#include "stickslip/stickslip.h"
#include "opts.h"   /* OPTS_PARAMS, OPTS_STATES_CSV in the usage */

/* Room for ss_params_count() (17 today); common_defaults checks it. */
#define COMMON_MAX_PARAMS 32

typedef struct {
	ss_params params;
	const ss_stepper_type *type;
	ss_stepper_config cfg;
	double y0[SS_MODEL_DIM];
	/* given[i]: the option that set parameter i ("--v0", "--eps", "--set"),
	 * NULL when left at its default; the sweeps refuse a swept parameter
	 * that was also set. */
	const char *given[COMMON_MAX_PARAMS];
} common_settings;

enum {
	O_V0 = 256, O_EPS, O_SET, O_Y0, O_METHOD, O_H, O_RTOL, O_ATOL, O_JAC, O_MAXSTEPS,
	O_COMMON_END   /* first value free for a command's own options */
};

#define COMMON_LONGOPTS                                             \
	{ "v0", required_argument, NULL, O_V0 },                    \
	{ "eps", required_argument, NULL, O_EPS },                  \
	{ "set", required_argument, NULL, O_SET },                  \
	{ "y0", required_argument, NULL, O_Y0 },                    \
	{ "method", required_argument, NULL, O_METHOD },            \
	{ "h", required_argument, NULL, O_H },                      \
	{ "rtol", required_argument, NULL, O_RTOL },                \
	{ "atol", required_argument, NULL, O_ATOL },                \
	{ "jacobian", required_argument, NULL, O_JAC },             \
	{ "max-steps", required_argument, NULL, O_MAXSTEPS }

#define COMMON_USAGE_MODEL                                                          \
	"Model:\n"                                                                  \
	"  --v0 V            belt velocity V0 (default 0.015)\n"                    \
	"  --eps E           smoothing width of eqs. (8)-(9), > 0 (default 1e-4)\n" \
	"  --set NAME=VALUE  any model parameter (" OPTS_PARAMS "); repeatable\n"   \
	"  --y0 A,B,...      the 8 initial values " OPTS_STATES_CSV "\n"             \
	"                    (default: all zero, as the paper)\n"

#define COMMON_USAGE_INTEGRATOR                                                     \
	"Integrator:\n"                                                             \
	"  --method M        rk4 (default: fixed step, the paper's), cvode (BDF), rkck,\n" \
	"                    rk8pd, rkf45 (GSL's adaptive explicit pairs), dopri5\n" \
	"                    (Dormand-Prince 5(4), hand-written, GSL's error norm),\n" \
	"                    rodas4 (Rosenbrock 4(3), L-stable: for eps <= 1e-5),\n" \
	"                    expo4, expo5 (exponential RK, stiff order 4 and 5: the\n" \
	"                    friction's stiffness exactly), dopri5-exp (dopri5, and\n" \
	"                    expo5's steps while stiff: sticking), arkode-erk,\n"    \
	"                    arkode-esdirk (ARKODE)\n"                               \
	"  --h H             rk4 step, > 0 (default 0.001, the paper's); first trial\n" \
	"                    step of the adaptive pairs\n"                          \
	"  --rtol R          relative tolerance of the adaptive methods, in (0, 1)\n" \
	"                    (default 1e-8)\n"                                      \
	"  --atol A          absolute tolerance of the adaptive methods, > 0\n"     \
	"                    (default 1e-10)\n"                                     \
	"  --jacobian J      Jacobian of the implicit methods (cvode, rodas4,\n"    \
	"                    arkode-esdirk): analytic (default) or fd; expo4, expo5\n" \
	"                    and dopri5-exp always use the analytic one\n"         \
	"  --max-steps N     adaptive steps allowed between two outputs (default 1e7)\n"

/* The paper's model, RK4 at h = 0.001, zero initial conditions. */
void common_defaults(common_settings *cs);

/* Handle option c if it is a common one: 1 handled, -1 bad (message
 * printed), 0 not a common option. */
int common_option(int c, const char *arg, common_settings *cs);

/* The option that set the parameter called name, or NULL. */
const char *common_param_given(const common_settings *cs, const char *name);

/* Checks that need all options: 0 or -1 after a message. */
int common_validate(const common_settings *cs);

#endif
