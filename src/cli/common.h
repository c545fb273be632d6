/* common.h -- the model and integrator options every subcommand shares
 * (their help: print it with opts_usage, which fills in the names and the
 * method lists): --v0 --eps --set --y0 --method --h --rtol --atol
 * --jacobian --max-steps --paper-method. */
#ifndef SS_CLI_COMMON_H
#define SS_CLI_COMMON_H

#include <getopt.h>
#include <stdio.h>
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
	/* --paper-method was given; and which integrator options were (the
	 * switch refuses --method, keeps an explicit --h) */
	int paper_method, method_given, h_given;
	/* --model nonsmooth was given; the command takes it (set by the
	 * command before common_validate: section, bifurcation, trajectory,
	 * basins, lyapunov, lyapunov-sweep; fixed-point reads it itself) */
	int nonsmooth, nonsmooth_ok;
} common_settings;

enum {
	O_V0 = 256, O_EPS, O_SET, O_Y0, O_METHOD, O_H, O_RTOL, O_ATOL, O_JAC, O_MAXSTEPS,
	O_PAPER, O_MODEL,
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
	{ "max-steps", required_argument, NULL, O_MAXSTEPS },        \
	{ "paper-method", no_argument, NULL, O_PAPER },              \
	{ "model", required_argument, NULL, O_MODEL }

#define COMMON_USAGE_MODEL                                                          \
	"Model:\n"                                                                  \
	"  --v0 V            belt velocity V0 (default 0.015)\n"                    \
	"  --eps E           smoothing width of eqs. (8)-(9), > 0 (default 1e-4)\n" \
	"  --set NAME=VALUE  any model parameter (" OPTS_PARAMS "); repeatable\n"   \
	"  --y0 A,B,...      the 8 initial values " OPTS_STATES_CSV "\n"             \
	"                    (default: all zero, as the paper)\n"                  \
	"  --model M         smooth (default: eqs. (8)-(9) at --eps) or nonsmooth (the\n" \
	"                    limit eps -> 0, event-driven: section, bifurcation,\n" \
	"                    trajectory, basins, lyapunov, lyapunov-sweep, continue\n" \
	"                    and fixed-point; docs/nonsmooth.md)\n"

/* The integrator options; each command states its own default method and
 * tolerances (chosen from data/work_precision: see the command's file)
 * above this text, and COMMON_USAGE_PAPER_METHOD below it. */
#define COMMON_USAGE_INTEGRATOR                                                     \
	"Integrator:\n"                                                             \
	"  --method M        the integrator (this command's default is named in\n"  \
	"                    this text), one of:\n"                                \
	COMMON_USAGE_METHODS                                                        \
	"  --h H             rk4 step, > 0 (default 0.001, the paper's); first trial\n" \
	"                    step of the adaptive pairs\n"                          \
	"  --rtol R          relative tolerance of the adaptive methods, in (0, 1)\n" \
	"  --atol A          absolute tolerance of the adaptive methods, > 0\n"     \
	"  --jacobian J      Jacobian of the implicit methods (cvode, rodas4,\n"    \
	"                    arkode-esdirk): analytic (default) or fd; expo4, expo5\n" \
	"                    and dopri5-exp always use the analytic one\n"         \
	"  --max-steps N     adaptive steps allowed between two outputs (default 1e7)\n"

/* A usage text's line that is exactly this stands for the list of the
 * registered stepper types (ss_stepper_type_at), each with its summary and
 * cost, written out by common_usage; COMMON_USAGE_TANGENT_METHODS adds
 * the NAME-dense variants of the tangent commands (lyap_method_parse). */
#define COMMON_USAGE_METHODS "@METHODS@\n"
#define COMMON_USAGE_TANGENT_METHODS "@TANGENT_METHODS@\n"
/* NAME-dense: a type whose tangent type is another on the tangent system
 * too (cvode-dense: CVODE's dense solver instead of cvode-block's). */
#define OPTS_DENSE_SUFFIX "-dense"

/* Print a usage text to f with the method lists expanded. */
void common_usage(FILE *f, const char *text);

/* "rk4, cvode, ... or arkode-esdirk" (tangent: with the NAME-dense
 * variants) into buf[len], for --method's messages. */
void opts_method_names(char *buf, size_t len, int tangent);
/* "--method: expected NAMES, got 'arg'" (opts_error); returns -1. */
int opts_method_refused(const char *arg, int tangent);

/* --paper-method, the same switch in every command. */
#define COMMON_USAGE_PAPER_METHOD                                                   \
	"  --paper-method    the paper's own method instead of the default: rk4 with\n" \
	"                    h = 0.001 (an explicit --h is kept; --method is refused)\n"

/* The paper's model, RK4 at h = 0.001, zero initial conditions; each
 * command then sets its own default method and tolerances. */
void common_defaults(common_settings *cs);

/* Handle option c if it is a common one: 1 handled, -1 bad (message
 * printed), 0 not a common option. */
int common_option(int c, const char *arg, common_settings *cs);

/* The option that set the parameter called name, or NULL. */
const char *common_param_given(const common_settings *cs, const char *name);

/* Checks that need all options, and --paper-method applied (RK4, h =
 * 0.001 unless --h was given; with --method: an error): 0 or -1 after a
 * message. */
int common_validate(common_settings *cs);

/* The paper's integrator, RK4 at h = 0.001 (Section 4 of the paper). */
#define COMMON_PAPER_H SS_PAPER_H

#endif
