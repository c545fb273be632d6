/* opts.h -- strict option parsing for the command-line drivers.
 *
 * Every parse reports a bad value as
 *   stickslip CMD: --OPTION: expected RANGE, got 'TEXT'
 * on stderr and returns -1; the caller then exits with EXIT_USAGE.
 */
#ifndef SS_CLI_OPTS_H
#define SS_CLI_OPTS_H

#include <stddef.h>
#include <stdio.h>

enum {
	EXIT_OK = 0,
	EXIT_USAGE = 2,      /* bad usage or bad input */
	EXIT_SOLVER = 3,     /* the integrator failed */
	EXIT_OUTPUT = 4,     /* the output could not be written */
	EXIT_INTERRUPT = 130 /* SIGINT or SIGTERM; nothing was left behind */
};

/* The command name used in messages ("trajectory"). */
void opts_set_command(const char *cmd);
/* "stickslip CMD: " + message, on stderr. */
void opts_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* Non-zero: opts_error prints nothing (the MPI ranks other than the master,
 * which parse the same options; ss_dist.h). */
void opts_set_silent(int silent);

/* A finite number; lo/hi bounds with open (excl) or closed ends. */
int opts_double(const char *opt, const char *text, double *out);
int opts_double_gt(const char *opt, const char *text, double lo, double *out);
int opts_double_ge(const char *opt, const char *text, double lo, double *out);
/* A whole number, in decimal digits or in exponent form when its value is
 * an exact integer ("1e7", "2.5e3"; not "1.5", "0x10"). */
int opts_long_ge(const char *opt, const char *text, long lo, long *out);
/* The same in lo..hi, both included. */
int opts_long_range(const char *opt, const char *text, long lo, long hi, long *out);
/* Exactly n finite numbers separated by commas; an empty field ("1,,2",
 * a leading or trailing comma, "") is refused, naming its position. */
int opts_double_list(const char *opt, const char *text, double *out, size_t n);
/* The fields of a comma-separated list: commas + 1. */
size_t opts_list_fields(const char *text);
/* One of two words: *out = 0 for a, 1 for b. */
int opts_choice(const char *opt, const char *text, const char *a, const char *b, int *out);

/* After a command's getopt_long loop: bad non-zero (a bad option, its
 * message printed) adds "Try 'stickslip CMD --help'."; left-over operands
 * (from optind on) are refused, no command takes any.  0, or -1. */
int opts_end(int bad, int argc, char **argv);

/* The model's names, asked of the library (ss_params_name,
 * ss_model_state_names), never typed again: in a help text passed to
 * opts_usage these markers stand for the parameters' names ("a1 a2 ...
 * v0"), the state's ("X1 Y1 ... V2") and the state's with commas. */
#define OPTS_PARAMS "\001"
#define OPTS_STATES "\002"
#define OPTS_STATES_CSV "\003"
/* Print a help text to f with the markers above filled in; a line that
 * then exceeds 79 columns is wrapped at spaces, continued at column 21. */
void opts_usage(const char *text, FILE *f);
void opts_param_names(char *out, size_t len);                 /* "a1 a2 ... v0" */
void opts_state_names(const char *sep, char *out, size_t len); /* "X1<sep>Y1..." */
/* The index of the model parameter called name, or -1 after "OPT: unknown
 * parameter 'NAME' (known: ...)". */
int opts_param_index(const char *opt, const char *name, size_t *out);
/* A value for parameter i, checked as the library checks it (finite; > 0
 * where ss_params_positive says so): 0, or -1 after a message. */
int opts_param_value(const char *opt, size_t i, const char *text, double *out);

/* The full command line, quoted for a shell where needed; transfer full. */
char *opts_command_line(int argc, char **argv);

#endif
