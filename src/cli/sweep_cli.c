/* sweep_cli.c -- see sweep_cli.h. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dist.h"
#include "stickslip/ss_journal.h"
#include "opts.h"
#include "run.h"
#include "sweep_cli.h"

int
sweep_main(const char *command, int (*body)(int, char **, const char *), int argc,
	   char **argv, const char *command_line)
{
	int code = dist_begin(command);
	if (code == EXIT_OK)
		code = body(argc, argv, command_line);
	return dist_end(code);
}

int
sweep_check_stepper(const ss_stepper_type *type, const ss_params *p,
		    const ss_stepper_config *cfg)
{
	char err[1024];
	ss_params q = *p;   /* the system points at its parameters */
	ss_system sys = ss_model_system(&q);
	ss_stepper *s = ss_stepper_alloc(type, &sys, cfg, err, sizeof err);
	if (!s) {
		opts_error("%s", err);
		return -1;
	}
	ss_stepper_free(s);
	return 0;
}

int
sweep_stop_requested(void *data)
{
	(void)data;
	return run_interrupted();
}

int
sweep_check_output(const char *out)
{
	int r = run_check_output("-o", out);
	if (r != EXIT_OK)
		return r;
	char *j = sweep_journal_path(out);
	if (!j) {
		opts_error("out of memory");
		return EXIT_USAGE;
	}
	const char *slash = strrchr(j, '/'), *base = slash ? slash + 1 : j;
	char *dir = slash ? strndup(j, (size_t)(slash - j)) : strdup(".");
	long m = dir ? pathconf(dir, _PC_NAME_MAX) : -1;
	size_t nmax = m > 0 ? (size_t)m : NAME_MAX;
	if (strlen(base) > nmax) {
		opts_error("-o '%s': the sweep's journal '%s' would be a name of %zu bytes, more "
			   "than the %zu its file system takes; use a shorter -o", out, base,
			   strlen(base), nmax);
		r = EXIT_USAGE;
	}
	free(dir);
	free(j);
	return r;
}

char *
sweep_journal_path(const char *out)
{
	size_t len = strlen(out) + 16;
	char *path = malloc(len);
	if (path)
		snprintf(path, len, "%s.partial", out);
	return path;
}

int
sweep_journal_failed(const char *err)
{
	opts_error("%s", err);
	/* "cannot create/repair" (journal.c): the disk; anything else (the file
	 * is another sweep's, or no journal): the options */
	return strstr(err, "cannot ") ? EXIT_OUTPUT : EXIT_USAGE;
}

void
sweep_journal_opened(const char *command, const char *unit, const ss_journal *j, const char *path,
		     size_t n, size_t todo, int resume, int quiet)
{
	if (!resume)
		return;
	size_t bad = ss_journal_damaged(j), torn = ss_journal_torn_bytes(j);
	if (bad)
		fprintf(stderr, "%s: %zu damaged record%s in %s skipped (the file is repaired); "
			"their %s are computed again\n", command, bad, bad == 1 ? "" : "s", path,
			unit);
	if (torn && !quiet)
		fprintf(stderr, "%s: a torn last record (%zu bytes, a write cut short) cut off "
			"from %s\n", command, torn, path);
	if (!quiet)
		fprintf(stderr, "%s: resumed %zu of %zu %s from the journal %s; computing %zu\n",
			command, ss_journal_loaded(j), n, unit, path, todo);
}

size_t
sweep_todo(const unsigned char *done, size_t n, unsigned char *todo)
{
	size_t count = 0;
	for (size_t i = 0; i < n; i++) {
		todo[i] = !done[i];
		count += todo[i];
	}
	return count;
}
