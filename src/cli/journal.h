/* journal.h -- the append-only checkpoint of a long sweep.
 *
 * A sweep writes each finished value as one fixed-size record to
 * FILE.h5.partial, flushed to disk (fdatasync) before the next is taken, so
 * a killed job loses at most the values under way.  The journal opens with
 * the sweep's full settings as text; a resume checks them line by line.
 * Each record ends with an FNV-1a checksum: a torn last record (the job
 * died mid-write) is detected and cut off.
 *
 * Record: index, status, found, kept, t_reached, cpu_seconds, y_end[8],
 * t[keep], y[keep][8] -- all as 8-byte fields.
 */
#ifndef SS_CLI_JOURNAL_H
#define SS_CLI_JOURNAL_H

#include <stddef.h>
#include "stickslip/ss_sweep.h"

typedef struct journal journal;

/* Open path for a sweep whose settings are `header` with n values of
 * `keep` crossings.  resume = 0: the file must not exist (else -1 with a
 * message); resume = 1: an existing journal is read (its header must equal
 * `header`), a missing one is created.  For every valid record, load() is
 * called (it may be NULL).  Returns NULL with err[len] on failure. */
journal *journal_open(const char *path, const char *header, size_t n, long keep, int resume,
		      void (*load)(const ss_sweep_result *r, void *data), void *data,
		      char *err, size_t len);

/* Append a result and flush it to disk; 0 or -1 (errno set). */
int journal_append(journal *j, const ss_sweep_result *r);

/* The same journal for any sweep: records of rec_len doubles (the
 * checksum comes on top), the first the value's index (< n).  load() gets
 * each valid record.  journal_open above is this with the bifurcation's
 * record (journal_sweep_encode). */
journal *journal_open_records(const char *path, const char *header, size_t n, size_t rec_len,
			      int resume, void (*load)(const double *rec, void *data), void *data,
			      char *err, size_t len);
int journal_append_record(journal *j, const double *rec);

/* The bifurcation's record, as listed at the top: its length for `keep`
 * crossings, and the result to and from it (decode: r->t and r->y point
 * into rec, r->message is ""). */
size_t journal_sweep_fields(long keep);
void journal_sweep_encode(long keep, const ss_sweep_result *r, double *rec);
void journal_sweep_decode(long keep, const double *rec, ss_sweep_result *r);

/* Group commit: fdatasync after an append only when `seconds` have passed
 * since the last one (0, the default: after every append).  A record is
 * written (write(2)) at once either way, so a killed or interrupted process
 * loses none; only a crash of the machine itself can lose those appended
 * since the last sync.  For the master rank of an MPI job, whose appends
 * come at the rate of all ranks together: one fdatasync costs ~4 ms here,
 * which would cap the job at ~250 values a second. */
void journal_set_sync_interval(journal *j, double seconds);

/* Number of records read at open. */
size_t journal_loaded(const journal *j);

/* Close; remove the file when `remove_file` (the sweep completed). */
void journal_close(journal *j, int remove_file);

#endif
