/* sweep_cli.c -- see sweep_cli.h. */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dist.h"
#include "journal.h"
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

/* FNV-1a, 64 bits: the name's digest in a shortened journal name. */
static unsigned long long
name_digest(const char *s)
{
	unsigned long long h = 14695981039346656037ULL;
	for (; *s; s++) {
		h ^= (unsigned char)*s;
		h *= 1099511628211ULL;
	}
	return h;
}

/* The journal's name is OUT.partial, and journal.c first writes it as
 * OUT.partial.XXXXXX: so a base name of up to NAME_MAX - 15 bytes keeps it.
 * A longer one (every legal -o must work) is cut to leave room for
 * "~" + 16 hex digits of the whole base name's digest: deterministic, so
 * that the same -o finds the same journal on --resume, and distinct for
 * names that share the kept prefix.  The cut backs off to a UTF-8
 * character boundary. */
#define JOURNAL_SUFFIX ".partial"
#define JOURNAL_TMP_SUFFIX 7   /* ".XXXXXX", journal.c's temporary name */

char *
sweep_journal_path(const char *out)
{
	const char *slash = strrchr(out, '/'), *base = slash ? slash + 1 : out;
	size_t dirlen = (size_t)(base - out), blen = strlen(base);
	size_t room = NAME_MAX - JOURNAL_TMP_SUFFIX - strlen(JOURNAL_SUFFIX);   /* 240 */
	size_t len = strlen(out) + strlen(JOURNAL_SUFFIX) + 1;
	char *path = malloc(len);
	if (!path)
		return NULL;
	if (blen <= room) {
		snprintf(path, len, "%s" JOURNAL_SUFFIX, out);
		return path;
	}
	size_t keep = room - 17;   /* "~" and 16 hex digits */
	while (keep > 0 && ((unsigned char)base[keep] & 0xC0) == 0x80)
		keep--;   /* not inside a UTF-8 sequence */
	snprintf(path, len, "%.*s%.*s~%016llx" JOURNAL_SUFFIX, (int)dirlen, out, (int)keep, base,
		 name_digest(base));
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
sweep_journal_opened(const char *command, const char *unit, const journal *j, const char *path,
		     size_t n, size_t todo, int resume, int quiet)
{
	if (!resume)
		return;
	size_t bad = journal_damaged(j), torn = journal_torn_bytes(j);
	if (bad)
		fprintf(stderr, "%s: %zu damaged record%s in %s skipped (the file is repaired); "
			"their %s are computed again\n", command, bad, bad == 1 ? "" : "s", path,
			unit);
	if (torn && !quiet)
		fprintf(stderr, "%s: a torn last record (%zu bytes, a write cut short) cut off "
			"from %s\n", command, torn, path);
	if (!quiet)
		fprintf(stderr, "%s: resumed %zu of %zu %s from the journal %s; computing %zu\n",
			command, journal_loaded(j), n, unit, path, todo);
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
