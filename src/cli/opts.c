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
