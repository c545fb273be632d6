/* opts.c -- strict option parsing; see opts.h. */
#include <errno.h>
#include <limits.h>
#include <getopt.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "opts.h"
#include "stickslip/ss_model.h"

static const char *command = "";

void
opts_set_command(const char *cmd)
{
	command = cmd;
}

static int silent;

void
opts_set_silent(int s)
{
	silent = s;
}

void
opts_error(const char *fmt, ...)
{
	va_list ap;
	if (silent)
		return;
	fprintf(stderr, "stickslip%s%s: ", command[0] ? " " : "", command);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
}

/* strtod on the whole string, finite only ("nan", "inf", "1e999" refused). */
static int
parse_finite(const char *text, double *out)
{
	char *end;
	errno = 0;
	double v = strtod(text, &end);
	if (end == text || *end != '\0' || errno == ERANGE || !isfinite(v))
		return -1;
	*out = v;
	return 0;
}

int
opts_double(const char *opt, const char *text, double *out)
{
	if (parse_finite(text, out) == 0)
		return 0;
	opts_error("%s: expected a finite number, got '%s'", opt, text);
	return -1;
}

int
opts_double_gt(const char *opt, const char *text, double lo, double *out)
{
	double v;
	if (parse_finite(text, &v) == 0 && v > lo) {
		*out = v;
		return 0;
	}
	opts_error("%s: expected a finite number > %g, got '%s'", opt, lo, text);
	return -1;
}

int
opts_double_ge(const char *opt, const char *text, double lo, double *out)
{
	double v;
	if (parse_finite(text, &v) == 0 && v >= lo) {
		*out = v;
		return 0;
	}
	opts_error("%s: expected a finite number >= %g, got '%s'", opt, lo, text);
	return -1;
}

/* A whole number: decimal digits (strtol), or a number in exponent form
 * whose value is an exact integer ("1e7", "2.5e3": --help shows defaults
 * that way).  Hexadecimal, which strtod would take, is refused: only
 * [0-9+-.eE] may appear.  |v| < 2^63 keeps the conversion to long exact
 * and defined (on LP64; the ranges the options accept are far smaller). */
static int
parse_whole(const char *text, long *out)
{
	char *end;
	errno = 0;
	long v = strtol(text, &end, 10);
	if (end != text && *end == '\0' && errno == 0) {
		*out = v;
		return 0;
	}
	if (text[strspn(text, "0123456789+-.eE")] != '\0')
		return -1;
	double d;
	if (parse_finite(text, &d) != 0 || d != floor(d) || fabs(d) >= 0x1p63
	    || d > (double)LONG_MAX || d < (double)LONG_MIN)
		return -1;
	*out = (long)d;
	return 0;
}

/* hi as the help texts write it: "1e9" for a power of ten, else digits. */
static void
format_bound(long hi, char *s, size_t len)
{
	int k = 0;
	long p = hi;
	while (p >= 10 && p % 10 == 0) {
		p /= 10;
		k++;
	}
	if (p == 1 && k >= 4)
		snprintf(s, len, "1e%d", k);
	else
		snprintf(s, len, "%ld", hi);
}

int
opts_long_ge(const char *opt, const char *text, long lo, long *out)
{
	long v;
	if (parse_whole(text, &v) == 0 && v >= lo) {
		*out = v;
		return 0;
	}
	opts_error("%s: expected a whole number >= %ld, got '%s'", opt, lo, text);
	return -1;
}

int
opts_long_range(const char *opt, const char *text, long lo, long hi, long *out)
{
	long v;
	char h[32];
	if (parse_whole(text, &v) == 0 && v >= lo && v <= hi) {
		*out = v;
		return 0;
	}
	format_bound(hi, h, sizeof h);
	opts_error("%s: expected a whole number in %ld..%s, got '%s'", opt, lo, h, text);
	return -1;
}

int
opts_double_list(const char *opt, const char *text, double *out, size_t n)
{
	/* Fields split at every comma, empty ones included ("1,,2", "1,2,"
	 * and "" are refused; strtok would have swallowed them). */
	size_t k = 0;
	int bad = 0;
	const char *f = text;
	char field[512];
	for (;;) {
		size_t w = strcspn(f, ",");
		double v;
		if (w == 0) {
			opts_error("%s: empty field %zu in '%s' (expected %zu finite numbers "
				   "separated by single commas)", opt, k + 1, text, n);
			return -1;
		}
		if (w >= sizeof field) {
			bad = 1;
		} else {
			memcpy(field, f, w);
			field[w] = '\0';
			if (parse_finite(field, &v) != 0)
				bad = 1;
			else if (k < n)
				out[k] = v;
		}
		k++;
		if (f[w] == '\0')
			break;
		f += w + 1;
	}
	if (!bad && k == n)
		return 0;
	opts_error("%s: expected %zu finite numbers separated by commas, got '%s'", opt, n, text);
	return -1;
}

size_t
opts_list_fields(const char *text)
{
	size_t count = 1;
	for (; *text; text++)
		count += *text == ',';
	return count;
}

int
opts_choice(const char *opt, const char *text, const char *a, const char *b, int *out)
{
	if (strcmp(text, a) == 0)
		*out = 0;
	else if (strcmp(text, b) == 0)
		*out = 1;
	else {
		opts_error("%s: expected %s or %s, got '%s'", opt, a, b, text);
		return -1;
	}
	return 0;
}

int
opts_end(int bad, int argc, char **argv)
{
	if (bad) {
		if (!silent)   /* as opts_error: only the MPI master says it */
			fprintf(stderr, "Try 'stickslip %s --help'.\n", command);
		return -1;
	}
	if (optind < argc) {
		opts_error("unexpected argument '%s'", argv[optind]);
		return -1;
	}
	return 0;
}

static int
needs_quotes(const char *s)
{
	if (!*s)
		return 1;
	for (; *s; s++)
		if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
			    "0123456789-_=.,/:+@%", *s))
			return 1;
	return 0;
}

char *
opts_command_line(int argc, char **argv)
{
	size_t len = 1;
	for (int i = 0; i < argc; i++)
		len += 4 * strlen(argv[i]) + 3;
	char *out = malloc(len), *p = out;
	if (!out)
		return NULL;
	for (int i = 0; i < argc; i++) {
		if (i)
			*p++ = ' ';
		if (!needs_quotes(argv[i])) {
			p += sprintf(p, "%s", argv[i]);
			continue;
		}
		*p++ = '\'';
		for (const char *c = argv[i]; *c; c++) {
			if (*c == '\'')
				p += sprintf(p, "'\\''");
			else
				*p++ = *c;
		}
		*p++ = '\'';
	}
	*p = '\0';
	return out;
}

/* ---- the model's names, from the library (ss_model.h) ---------------- */

/* names[0..n-1] joined by sep into out[len]. */
static void
join(const char *const *names, size_t n, const char *sep, char *out, size_t len)
{
	size_t l = 0;
	out[0] = '\0';
	for (size_t i = 0; i < n && l < len; i++)
		l += (size_t)snprintf(out + l, len - l, "%s%s", i ? sep : "", names[i]);
}

void
opts_param_names(char *out, size_t len)
{
	const char *names[64];
	size_t n = ss_params_count() < 64 ? ss_params_count() : 64;
	for (size_t i = 0; i < n; i++)
		names[i] = ss_params_name(i);
	join(names, n, " ", out, len);
}

void
opts_state_names(const char *sep, char *out, size_t len)
{
	join(ss_model_state_names(), SS_MODEL_DIM, sep, out, len);
}

int
opts_param_index(const char *opt, const char *name, size_t *out)
{
	for (size_t i = 0; i < ss_params_count(); i++)
		if (strcmp(ss_params_name(i), name) == 0) {
			*out = i;
			return 0;
		}
	char known[512];
	opts_param_names(known, sizeof known);
	opts_error("%s: unknown parameter '%s' (known: %s)", opt, name, known);
	return -1;
}

int
opts_param_value(const char *opt, size_t i, const char *text, double *out)
{
	return ss_params_positive(i) ? opts_double_gt(opt, text, 0, out)
				     : opts_double(opt, text, out);
}

/* Help lines are at most this wide; a longer one is wrapped at spaces,
 * its continuation indented to the descriptions' column. */
#define USAGE_WIDTH 79
#define USAGE_INDENT 20

static void
put_wrapped(const char *line, size_t n, FILE *f)
{
	size_t start = 0;
	int first = 1;
	while (start < n) {
		size_t room = USAGE_WIDTH - (first ? 0 : USAGE_INDENT);
		if (!first)
			while (start < n && line[start] == ' ')
				start++;
		size_t end = n;
		if (n - start > room) {   /* the last space that keeps it in room */
			end = start + room;
			while (end > start && line[end] != ' ')
				end--;
			if (end == start)   /* one word longer than a line */
				end = start + room;
		}
		if (!first)
			fprintf(f, "%*s", USAGE_INDENT, "");
		fwrite(line + start, 1, end - start, f);
		fputc('\n', f);
		start = end;
		first = 0;
	}
}

void
opts_usage(const char *text, FILE *f)
{
	char params[512], states[128], states_csv[128];
	opts_param_names(params, sizeof params);
	opts_state_names(" ", states, sizeof states);
	opts_state_names(",", states_csv, sizeof states_csv);
	const char *p = text;
	while (*p) {
		const char *nl = strchr(p, '\n');
		size_t n = nl ? (size_t)(nl - p) : strlen(p);
		char line[1024];
		size_t l = 0;
		for (size_t i = 0; i < n && l + 1 < sizeof line; i++) {
			const char *put = p[i] == OPTS_PARAMS[0] ? params
					: p[i] == OPTS_STATES[0] ? states
					: p[i] == OPTS_STATES_CSV[0] ? states_csv : NULL;
			if (put)
				l += (size_t)snprintf(line + l, sizeof line - l, "%s", put);
			else
				line[l++] = p[i];
			if (l >= sizeof line)
				l = sizeof line - 1;
		}
		if (l > USAGE_WIDTH)
			put_wrapped(line, l, f);
		else {
			fwrite(line, 1, l, f);
			if (nl)
				fputc('\n', f);
		}
		p += n + (nl != NULL);
	}
}
