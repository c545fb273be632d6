/* ss_journal.h -- the append-only checkpoint of a long sweep.
 *
 * A sweep writes each finished value as one fixed-size record to
 * FILE.h5.partial; --resume reads the records back and computes only the
 * values that have none.  The file, format 2:
 *
 *   u64 L | header text, L bytes | u64 FNV-1a of the text | record | record ...
 *
 * all integers and doubles in the machine's byte order.  The text is
 * "stickslip sweep journal 2\n", then the build that wrote it (stickslip
 * version, compiler, C library, byte order: one "key = value" a line), then
 * the caller's settings (everything the results depend on, %.17g; a long
 * list of values appears as its count, ends and digest, so the header is a
 * few KiB whatever the number of values), then the record size.  A record is rec_len
 * 8-byte fields, the first the value's index, and a 64-bit FNV-1a checksum
 * of them.  The bifurcation's record: index, status, found, kept, t_reached,
 * cpu_seconds, y_end[8], t[keep], y[keep][8].
 *
 * FAILURE CONTRACT (what a --resume finds after ...).  A resume says
 * "resumed K of N values from the journal FILE; computing M" (N - K = M);
 * --resume with no journal starts one.
 *
 * - an interrupt (SIGINT, SIGTERM), a kill, SIGKILL or a crash of the
 *   process: every record whose write(2) returned is kept; only the values
 *   under way are computed again.  A record the process died in the middle
 *   of writing is torn: shorter than a record, at the end; it is cut off at
 *   the resume (which says so unless -q).
 * - a power loss or a crash of the machine: every record appended before
 *   the last fdatasync is kept.  By default that is after every record (a
 *   power loss loses at most the value being written); with group commit
 *   (ss_journal_set_sync_interval: the master rank of an MPI job, 1 s) the
 *   records of the last interval may be lost, and are computed again.  The
 *   journal's name is on disk (directory fsync) before its first record.
 *   A disk that acknowledges a flush it has not done voids this.
 * - a full disk (or any failed write or fdatasync): the append fails, the
 *   sweep stops with exit 4 and says so; a partial record is cut back to the
 *   last whole one, so the file stays a valid journal; free space, resume.
 * - a damaged record (a wrong checksum or an impossible index, anywhere in
 *   the file): it is skipped, every other record is kept, and the resume
 *   says on stderr how many records were damaged (their values are computed
 *   again).  The file is compacted at once (the good records moved over the
 *   damaged ones, then cut to length; every good record exists at least once
 *   at every moment of it, and a duplicate left by a crash mid-compaction is
 *   identical and read once), so a further resume finds a clean journal.
 *   Damage that adds or removes bytes in the middle misaligns every record
 *   after it: they are counted damaged and computed again.
 * - a damaged header (its checksum): the resume is refused with a message
 *   (exit 2), the file is left as it is; remove it to start again.
 * - a concurrent run: the journal is locked (flock, exclusive, for as long
 *   as it is open).  A second --resume of it is refused at once (exit 2,
 *   naming the file and that another run holds it) and changes nothing; a
 *   second run without --resume is refused because the file exists.  A new
 *   journal is written under a temporary name (FILE.h5.partial.XXXXXX),
 *   locked, and linked to its name only once its header is complete, so no
 *   run ever sees a half-written header; a run killed during that can leave
 *   the temporary file (empty or header only), safe to remove.  This needs
 *   a file system with hard links and locks: local ones, or NFS (where
 *   Linux has emulated flock with fcntl locks since 2.6.12).
 * - a resume with other settings (options, values, record size): refused
 *   with the first line that differs, now and in the journal (exit 2); the
 *   journal is kept.
 * - a resume by another build: refused, naming both.  A journal of another
 *   format (format 1: before this header had versions) cannot be read by
 *   this build.  A different stickslip version, compiler or C library is
 *   refused too, not warned about: the steppers' results are bitwise
 *   reproducible only within one build (a new stickslip may change a
 *   stepper, a new libm its last bits), the finished file names one
 *   stickslip_version in its provenance, and the promise of --resume is the
 *   file an uninterrupted run would have written; a file mixing two builds
 *   would break that silently.  The journal is kept: finish the sweep with
 *   the build that wrote it, or remove the file.  Not in the header, so not
 *   checked: the SUNDIALS and GSL versions (libstickslip does not report
 *   them) and two builds of one stickslip version from different sources.
 *
 * Messages that begin "cannot " (ss_journal_open*) are input/output errors
 * (exit 4, sweep_journal_failed); the others are the user's to resolve
 * (exit 2).
 */
#ifndef STICKSLIP_SS_JOURNAL_H
#define STICKSLIP_SS_JOURNAL_H

#include <stddef.h>
#include "ss_common.h"
#include "ss_sweep.h"
#include "ss_analysis.h"
#include "ss_basins.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ss_journal ss_journal;

/* The journal format this build reads and writes (the header's first line). */
#define SS_JOURNAL_FORMAT 2

/* Open path for a sweep whose settings are `header` with n values of
 * `keep` crossings.  resume = 0: the file must not exist (else NULL with a
 * message); resume = 1: an existing journal is read (its build and header
 * must equal this build's and `header`), a missing one is created.  For
 * every valid record, load() is called once per index (it may be NULL).
 * The journal is locked until ss_journal_close.  Returns NULL with err[len] on
 * failure (the file is then left as it was, but for a torn tail). */
SS_API ss_journal *ss_journal_open(const char *path, const char *header, size_t n, long keep, int resume,
		      void (*load)(const ss_sweep_result *r, void *data), void *data,
		      char *err, size_t len);

/* Append a result and flush it to disk; 0 or -1 (errno set; the file is
 * then cut back to its last whole record). */
SS_API int ss_journal_append(ss_journal *j, const ss_sweep_result *r);

/* The same journal for any sweep: records of rec_len doubles (the
 * checksum comes on top), the first the value's index (an integer < n).
 * load() gets each valid record.  ss_journal_open above is this with the
 * bifurcation's record (ss_sweep_record_encode). */
SS_API ss_journal *ss_journal_open_records(const char *path, const char *header, size_t n, size_t rec_len,
			      int resume, void (*load)(const double *rec, void *data), void *data,
			      char *err, size_t len);
SS_API int ss_journal_append_record(ss_journal *j, const double *rec);

/* The bifurcation's record, as listed at the top, is the sweep's own:
 * ss_sweep_record_len, _encode, _decode (ss_sweep.h). */

/* The journal of the output file out: "OUT.partial", or, when OUT's base
 * name is too long for that (and the temporary OUT.partial.XXXXXX) to fit
 * in NAME_MAX, its first bytes, "~" and a 16-hex digest of the whole base
 * name, then ".partial" (the same for the same out, so a resume finds it).
 * Transfer full (free() it); NULL when out of memory. */
SS_API char *ss_journal_path(const char *out);

/* A list of values in a header: "count, first, last, FNV-1a of their bits"
 * into out[len] (no newline), so that a header does not grow with n and a
 * different list still differs.  FNV-1a's 64 bits make an accidental
 * collision of two lists a 2^-64 event. */
SS_API void ss_journal_values_digest(const double *v, size_t n, char *out, size_t len);

/* The settings part of the header (the `header` argument of
 * ss_journal_open*) of each sweep the library runs: everything its records
 * depend on, one "key = value" a line, %.17g, a list of values as its
 * digest (ss_journal_values_digest).  The commands build theirs with these,
 * so a C program or the Python package resuming a sweep gets the same text,
 * and a journal of other settings is refused the same way (the first line
 * that differs).  Transfer full (free() it); NULL when out of memory.
 *  - ss_sweep_journal_header: the bifurcation sweep (ss_sweep_run) over
 *    sp->values, vmin and vmax the range's ends as the command has them
 *    (min and max of --from/--to, or of a --values list);
 *  - ss_lyap_sweep_journal_header: the Lyapunov sweep (ss_lyap_sweep_run),
 *    from[a], to[a] axis a's ends as given (a list's first and last),
 *    listed[a] non-zero when its values were a list (its digest is added);
 *  - ss_basins_journal_header: the basins (ss_basins_run) of the model at
 *    parameters p (sp->sys's).  Its line "period_check = 1" is newer than
 *    the others: a journal written before the settling test's period check
 *    (ss_basins.h) holds records of the older test and is refused; the
 *    other two texts are unchanged since format 2, so their journals of any
 *    build of the same version resume. */
SS_API char *ss_sweep_journal_header(const ss_sweep_spec *sp, double vmin, double vmax);
SS_API char *ss_lyap_sweep_journal_header(const ss_lyap_sweep_spec *sp, const double from[2],
					  const double to[2], const int listed[2]);
SS_API char *ss_basins_journal_header(const ss_basins_spec *sp, const ss_params *p);

/* Group commit: fdatasync after an append only when `seconds` have passed
 * since the last one (0, the default: after every append).  A record is
 * written (write(2)) at once either way, so a killed or interrupted process
 * loses none; only a crash of the machine itself can lose those appended
 * since the last sync.  For the master rank of an MPI job, whose appends
 * come at the rate of all ranks together: one fdatasync costs ~4 ms here,
 * which would cap the job at ~250 values a second. */
SS_API void ss_journal_set_sync_interval(ss_journal *j, double seconds);

/* What ss_journal_open found: the values read back (distinct indices), the
 * records skipped as damaged (their values are to be computed again; the
 * file has been compacted), and the bytes of a torn last record cut off. */
SS_API size_t ss_journal_loaded(const ss_journal *j);
SS_API size_t ss_journal_damaged(const ss_journal *j);
SS_API size_t ss_journal_torn_bytes(const ss_journal *j);

/* Close (and unlock); remove the file when `remove_file` (the sweep
 * completed).  NULL is accepted. */
SS_API void ss_journal_close(ss_journal *j, int remove_file);

#ifdef __cplusplus
}
#endif
#endif
