/* opts.c -- strict option parsing; see opts.h. */
#include <errno.h>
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

int
opts_long_ge(const char *opt, const char *text, long lo, long *out)
{
	char *end;
	errno = 0;
	long v = strtol(text, &end, 10);
	if (end != text && *end == '\0' && errno == 0 && v >= lo) {
		*out = v;
		return 0;
	}
	opts_error("%s: expected a whole number >= %ld, got '%s'", opt, lo, text);
	return -1;
}

int
opts_double_list(const char *opt, const char *text, double *out, size_t n)
{
	char *copy = strdup(text);
	size_t k = 0;
	int bad = copy == NULL;
	char *save = NULL;
	for (char *tok = copy ? strtok_r(copy, ",", &save) : NULL; tok && !bad;
	     tok = strtok_r(NULL, ",", &save)) {
		if (k >= n || parse_finite(tok, &out[k]) != 0)
			bad = 1;
		k++;
	}
	free(copy);
	if (!bad && k == n)
		return 0;
	opts_error("%s: expected %zu finite numbers separated by commas, got '%s'", opt, n, text);
	return -1;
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
