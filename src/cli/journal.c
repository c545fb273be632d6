/* journal.c -- see journal.h. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "journal.h"

#define MAGIC "stickslip sweep journal 1\n"

struct journal {
	int fd;
	char *path;
	size_t n;
	long keep;            /* journal_open's records; 0 for journal_open_records */
	size_t rec_doubles;   /* 8-byte fields per record, checksum included */
	double *buf;
	size_t loaded;
	double sync_interval; /* journal_set_sync_interval; 0: every record */
	double last_sync;     /* CLOCK_MONOTONIC seconds */
	int dirty;            /* written since the last fdatasync */
};

static double
monotonic(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static uint64_t
fnv1a(const void *p, size_t len)
{
	const unsigned char *c = p;
	uint64_t h = 1469598103934665603ULL;
	for (size_t i = 0; i < len; i++) {
		h ^= c[i];
		h *= 1099511628211ULL;
	}
	return h;
}

/* 6 scalars + y_end + t[keep] + y[keep][8]; the checksum comes on top */
size_t
journal_sweep_fields(long keep)
{
	return 6 + SS_MODEL_DIM + (size_t)keep * (1 + SS_MODEL_DIM);
}

void
journal_sweep_encode(long keep, const ss_sweep_result *r, double *b)
{
	memset(b, 0, journal_sweep_fields(keep) * sizeof(double));
	b[0] = (double)r->index;   /* exact: indices < 2^53 */
	b[1] = r->status;
	b[2] = (double)r->found;
	b[3] = (double)r->kept;
	b[4] = r->t_reached;
	b[5] = r->cpu_seconds;
	memcpy(b + 6, r->y_end, sizeof r->y_end);
	double *t = b + 6 + SS_MODEL_DIM, *y = t + keep;
	for (long k = 0; k < keep; k++) {
		t[k] = k < r->kept ? r->t[k] : NAN;
		for (int c = 0; c < SS_MODEL_DIM; c++)
			y[k * SS_MODEL_DIM + c] = k < r->kept ? r->y[k * SS_MODEL_DIM + c] : NAN;
	}
}

void
journal_sweep_decode(long keep, const double *b, ss_sweep_result *r)
{
	memset(r, 0, sizeof *r);
	r->index = (size_t)b[0];
	r->status = (int)b[1];
	r->found = (long)b[2];
	r->kept = (long)b[3];
	r->t_reached = b[4];
	r->cpu_seconds = b[5];
	memcpy(r->y_end, b + 6, sizeof r->y_end);
	r->t = b + 6 + SS_MODEL_DIM;
	r->y = r->t + keep;
	r->message = "";
}

static int
write_all(int fd, const void *p, size_t len)
{
	const char *c = p;
	while (len > 0) {
		ssize_t w = write(fd, c, len);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			return -1;
		}
		c += w;
		len -= (size_t)w;
	}
	return 0;
}

static ssize_t
read_all(int fd, void *p, size_t len)
{
	char *c = p;
	size_t got = 0;
	while (got < len) {
		ssize_t r = read(fd, c + got, len - got);
		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			break;
		got += (size_t)r;
	}
	return (ssize_t)got;
}

static void
free_journal(journal *j)
{
	if (!j)
		return;
	if (j->fd >= 0)
		close(j->fd);
	free(j->path);
	free(j->buf);
	free(j);
}

/* First line where a and b differ, for the message. */
static void
first_difference(const char *a, const char *b, char *out, size_t len)
{
	for (;;) {
		const char *ea = strchr(a, '\n'), *eb = strchr(b, '\n');
		size_t la = ea ? (size_t)(ea - a) : strlen(a), lb = eb ? (size_t)(eb - b) : strlen(b);
		if (la != lb || strncmp(a, b, la) != 0 || !ea || !eb) {
			snprintf(out, len, "'%.*s' now, '%.*s' in the journal", (int)la, a, (int)lb, b);
			return;
		}
		a = ea + 1;
		b = eb + 1;
	}
}

journal *
journal_open_records(const char *path, const char *header, size_t n, size_t rec_len,
		     int resume, void (*load)(const double *rec, void *data), void *data,
		     char *err, size_t len)
{
	journal *j = calloc(1, sizeof *j);
	if (!j || !(j->path = strdup(path))) {
		snprintf(err, len, "out of memory");
		free_journal(j);
		return NULL;
	}
	j->fd = -1;
	j->n = n;
	j->rec_doubles = rec_len + 1;
	j->buf = malloc(j->rec_doubles * sizeof(double));
	if (!j->buf) {
		snprintf(err, len, "out of memory");
		free_journal(j);
		return NULL;
	}
	size_t hlen = strlen(MAGIC) + strlen(header);
	char *full = malloc(hlen + 1);
	if (!full) {
		snprintf(err, len, "out of memory");
		free_journal(j);
		return NULL;
	}
	snprintf(full, hlen + 1, "%s%s", MAGIC, header);
	struct stat st;
	int exists = stat(path, &st) == 0;
	if (exists && !resume) {
		snprintf(err, len, "'%s' exists: an interrupted sweep; add --resume to continue it "
			 "or remove the file to start again", path);
		free(full);
		free_journal(j);
		return NULL;
	}
	if (!exists) {
		j->fd = open(path, O_RDWR | O_CREAT | O_EXCL, 0666);
		uint64_t hl = hlen;
		if (j->fd < 0 || write_all(j->fd, &hl, sizeof hl) || write_all(j->fd, full, hlen)
		    || fdatasync(j->fd)) {
			snprintf(err, len, "cannot create '%s': %s", path, strerror(errno));
			if (j->fd >= 0)
				unlink(path);
			free(full);
			free_journal(j);
			return NULL;
		}
		free(full);
		return j;
	}
	j->fd = open(path, O_RDWR);
	uint64_t hl = 0;
	char *old = NULL;
	if (j->fd < 0 || read_all(j->fd, &hl, sizeof hl) != sizeof hl || hl > (1u << 20)
	    || !(old = calloc(1, hl + 1)) || read_all(j->fd, old, hl) != (ssize_t)hl
	    || strncmp(old, MAGIC, strlen(MAGIC)) != 0) {
		snprintf(err, len, "'%s' is not a stickslip sweep journal (or is damaged in its "
			 "header); remove it to start again", path);
		free(old);
		free(full);
		free_journal(j);
		return NULL;
	}
	if (strcmp(old, full) != 0) {
		char diff[512];
		first_difference(full, old, diff, sizeof diff);
		snprintf(err, len, "--resume: the settings differ from those of the sweep in '%s' "
			 "(%s); rerun with the same options, or remove the file", path, diff);
		free(old);
		free(full);
		free_journal(j);
		return NULL;
	}
	free(old);
	free(full);
	off_t good = (off_t)(sizeof hl + hl);
	size_t rec_bytes = j->rec_doubles * sizeof(double);
	for (;;) {
		if (read_all(j->fd, j->buf, rec_bytes) != (ssize_t)rec_bytes)
			break;   /* end, or a torn last record */
		uint64_t sum;
		memcpy(&sum, &j->buf[j->rec_doubles - 1], sizeof sum);
		if (sum != fnv1a(j->buf, rec_bytes - sizeof sum))
			break;
		if (!(j->buf[0] >= 0 && j->buf[0] < (double)n))
			break;
		if (load)
			load(j->buf, data);
		j->loaded++;
		good += (off_t)rec_bytes;
	}
	/* cut a torn tail, so that appends follow the last good record */
	if (ftruncate(j->fd, good) != 0 || lseek(j->fd, good, SEEK_SET) != good) {
		snprintf(err, len, "cannot repair '%s': %s", path, strerror(errno));
		free_journal(j);
		return NULL;
	}
	return j;
}

typedef struct {
	long keep;
	void (*load)(const ss_sweep_result *r, void *data);
	void *data;
} sweep_loader;

static void
load_sweep_record(const double *rec, void *data)
{
	sweep_loader *l = data;
	ss_sweep_result r;
	journal_sweep_decode(l->keep, rec, &r);
	l->load(&r, l->data);
}

journal *
journal_open(const char *path, const char *header, size_t n, long keep, int resume,
	     void (*load)(const ss_sweep_result *r, void *data), void *data, char *err,
	     size_t len)
{
	sweep_loader l = { keep, load, data };
	journal *j = journal_open_records(path, header, n, journal_sweep_fields(keep), resume,
					  load ? load_sweep_record : NULL, &l, err, len);
	if (j)
		j->keep = keep;
	return j;
}

int
journal_append(journal *j, const ss_sweep_result *r)
{
	journal_sweep_encode(j->keep, r, j->buf);
	return journal_append_record(j, j->buf);
}

int
journal_append_record(journal *j, const double *rec)
{
	double *b = j->buf;
	if (rec != b)
		memcpy(b, rec, (j->rec_doubles - 1) * sizeof(double));
	size_t rec_bytes = j->rec_doubles * sizeof(double);
	uint64_t sum = fnv1a(b, rec_bytes - sizeof sum);
	memcpy(&b[j->rec_doubles - 1], &sum, sizeof sum);
	if (write_all(j->fd, b, rec_bytes) != 0)
		return -1;
	if (j->sync_interval > 0) {   /* group commit: see journal_set_sync_interval */
		double now = monotonic();
		if (now - j->last_sync < j->sync_interval) {
			j->dirty = 1;
			return 0;
		}
		j->last_sync = now;
	}
	j->dirty = 0;
	return fdatasync(j->fd) != 0 ? -1 : 0;
}

void
journal_set_sync_interval(journal *j, double seconds)
{
	j->sync_interval = seconds;
	j->last_sync = monotonic();
}

size_t
journal_loaded(const journal *j)
{
	return j->loaded;
}

void
journal_close(journal *j, int remove_file)
{
	if (!j)
		return;
	if (remove_file)
		unlink(j->path);
	else if (j->dirty)
		fdatasync(j->fd);
	free_journal(j);
}
