/* h5out.h -- HDF5 output that never leaves a file that looks complete.
 *
 * h5out_create() writes to "PATH.tmp-PID" next to PATH; h5out_commit()
 * flushes, closes and renames it to PATH; h5out_abort() removes it.  Until
 * the rename nothing named PATH is touched, so a failed or interrupted run
 * leaves the previous PATH (if any) as it was.
 *
 * Every call returns 0 on success or -1 with a message in h5out_error().
 */
#ifndef SS_CLI_H5OUT_H
#define SS_CLI_H5OUT_H

#include <stddef.h>

typedef struct h5out h5out;
typedef struct h5series h5series;

h5out *h5out_create(const char *path, char *err, size_t len);
/* Frees h, also on failure (then err[len] says why and no file is left). */
int h5out_commit(h5out *h, char *err, size_t len);
void h5out_abort(h5out *h);          /* frees h; accepts NULL */
const char *h5out_error(const h5out *h);
const char *h5out_tmp_path(const h5out *h);

/* Attributes on the group at path ("/" for the root); groups are created
 * as needed. */
int h5out_attr_double(h5out *h, const char *group, const char *name, double v);
int h5out_attr_long(h5out *h, const char *group, const char *name, long v);
int h5out_attr_string(h5out *h, const char *group, const char *name, const char *v);
int h5out_attr_doubles(h5out *h, const char *group, const char *name,
		       const double *v, size_t n);
int h5out_attr_strings(h5out *h, const char *dset, const char *name,
		       const char *const *v, size_t n);   /* on a dataset */

/* A growing dataset of rows of ncols doubles (ncols = 1: a 1-D dataset),
 * chunked, written in blocks; owned by h, closed at commit.  rows_hint, the
 * rows expected (0: unknown), keeps chunks of small datasets small. */
h5series *h5out_series(h5out *h, const char *path, size_t ncols, size_t rows_hint);
int h5series_append(h5series *s, const double *row);

/* A fixed 1-D dataset of n doubles. */
int h5out_dataset(h5out *h, const char *path, const double *v, size_t n);
/* A fixed dataset of doubles of rank 1-3, row-major. */
int h5out_dataset_nd(h5out *h, const char *path, int rank, const size_t *dims,
		     const double *v);
/* A fixed 1-D dataset of n 64-bit integers. */
int h5out_dataset_long(h5out *h, const char *path, const long *v, size_t n);
/* A fixed dataset of 64-bit integers of rank 1-3, row-major. */
int h5out_dataset_long_nd(h5out *h, const char *path, int rank, const size_t *dims,
			  const long *v);

#endif
