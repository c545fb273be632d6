/* pool.c -- the library's worker threads taking items on demand; see
 * ss_pool.h.
 *
 * The pool keeps a queue of indices given by its owner and a list of
 * finished records; workers pop an index, compute it outside the lock and
 * push the record.  A compute failure or an interrupt seen by a worker
 * makes every worker abandon its value (ss_pool_abandon), so a failing
 * sweep stops within one poll interval of its values, not at their end.
 */
#define _GNU_SOURCE   /* sched_getaffinity, CPU_COUNT */
#include <errno.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "stickslip/ss_pool.h"

struct ss_pool {
	const ss_pool_spec *f;
	pthread_mutex_t lock;
	pthread_cond_t work;     /* an index was queued, or the end */
	pthread_cond_t ready;    /* a record finished, or a worker ended */
	size_t *queue, qcap, qhead, qlen;
	int closed, abandon, stopped;
	int error;               /* first compute failure, an exit code */
	char errmsg[SS_POOL_MSG];
	size_t busy;             /* values under way */
	int alive;               /* workers not yet ended */
	ss_pool_item *head, *tail;  /* finished, not yet taken */
	pthread_t *tid;
	int nthreads;
};

static int
poll_abandon(void *data)
{
	ss_pool *p = data;
	pthread_mutex_lock(&p->lock);
	int a = p->abandon;
	pthread_mutex_unlock(&p->lock);
	return a || (p->f->stop && p->f->stop(p->f->data));
}

void
ss_pool_item_free(ss_pool_item *it)
{
	free(it);
}

static void *
worker(void *arg)
{
	ss_pool *p = arg;
	const ss_pool_spec *f = p->f;
	for (;;) {
		pthread_mutex_lock(&p->lock);
		while (p->qlen == 0 && !p->closed && !p->abandon)
			pthread_cond_wait(&p->work, &p->lock);
		if (p->abandon || p->qlen == 0) {
			pthread_mutex_unlock(&p->lock);
			break;
		}
		size_t i = p->queue[p->qhead];
		p->qhead = (p->qhead + 1) % p->qcap;
		p->qlen--;
		p->busy++;
		pthread_mutex_unlock(&p->lock);

		ss_pool_item *it = calloc(1, sizeof *it + f->rec_len * sizeof(double));
		int st;
		if (it) {
			st = f->compute(i, it->rec, it->msg, poll_abandon, p, f->ctx);
			it->msg[SS_POOL_MSG - 1] = '\0';
		} else
			st = SS_ENOMEM;

		pthread_mutex_lock(&p->lock);
		p->busy--;
		if (st == 0) {
			if (p->tail)
				p->tail->next = it;
			else
				p->head = it;
			p->tail = it;
		} else {
			if (st == SS_POOL_ABANDONED) {
				if (!p->abandon)   /* not told to: the stop hook fired */
					p->stopped = 1;
			} else if (!p->error) {
				p->error = st;
				snprintf(p->errmsg, sizeof p->errmsg, "%s",
					 it ? it->msg : "out of memory for a record");
			}
			p->abandon = 1;
			pthread_cond_broadcast(&p->work);
			free(it);
		}
		pthread_cond_signal(&p->ready);
		pthread_mutex_unlock(&p->lock);
	}
	pthread_mutex_lock(&p->lock);
	p->alive--;
	pthread_cond_signal(&p->ready);
	pthread_mutex_unlock(&p->lock);
	return NULL;
}

ss_pool *
ss_pool_start(const ss_pool_spec *f)
{
	ss_pool *p = calloc(1, sizeof *p);
	if (!p)
		return NULL;
	p->f = f;
	p->qcap = 16;
	p->queue = malloc(p->qcap * sizeof *p->queue);
	p->tid = calloc((size_t)f->threads, sizeof *p->tid);
	if (!p->queue || !p->tid) {
		free(p->queue);
		free(p->tid);
		free(p);
		return NULL;
	}
	pthread_mutex_init(&p->lock, NULL);
	pthread_condattr_t ca;
	pthread_condattr_init(&ca);
	pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);   /* timeouts immune to clock steps */
	pthread_cond_init(&p->ready, &ca);
	pthread_cond_init(&p->work, NULL);
	pthread_condattr_destroy(&ca);
	for (int k = 0; k < f->threads; k++) {
		if (pthread_create(&p->tid[p->nthreads], NULL, worker, p) != 0)
			break;
		p->nthreads++;
	}
	p->alive = p->nthreads;
	if (p->nthreads == 0) {
		ss_pool_free(p);
		return NULL;
	}
	return p;
}

void
ss_pool_give(ss_pool *p, size_t i)
{
	pthread_mutex_lock(&p->lock);
	if (p->qlen == p->qcap) {   /* grow the ring, keeping its order */
		size_t *q = malloc(2 * p->qcap * sizeof *q);
		if (!q) {
			if (!p->error) {
				p->error = SS_ENOMEM;
				snprintf(p->errmsg, sizeof p->errmsg, "out of memory for the queue");
			}
			p->abandon = 1;
			pthread_cond_broadcast(&p->work);
			pthread_cond_signal(&p->ready);
			pthread_mutex_unlock(&p->lock);
			return;
		}
		for (size_t k = 0; k < p->qlen; k++)
			q[k] = p->queue[(p->qhead + k) % p->qcap];
		free(p->queue);
		p->queue = q;
		p->qhead = 0;
		p->qcap *= 2;
	}
	p->queue[(p->qhead + p->qlen) % p->qcap] = i;
	p->qlen++;
	pthread_cond_signal(&p->work);
	pthread_mutex_unlock(&p->lock);
}

void
ss_pool_close(ss_pool *p)
{
	pthread_mutex_lock(&p->lock);
	p->closed = 1;
	pthread_cond_broadcast(&p->work);
	pthread_mutex_unlock(&p->lock);
}

size_t
ss_pool_pending(ss_pool *p)
{
	pthread_mutex_lock(&p->lock);
	size_t n = p->qlen + p->busy;
	pthread_mutex_unlock(&p->lock);
	return n;
}

int
ss_pool_next(ss_pool *p, double timeout, ss_pool_item **item)
{
	struct timespec until;
	clock_gettime(CLOCK_MONOTONIC, &until);
	long ns = until.tv_nsec + (long)(timeout * 1e9);
	until.tv_sec += ns / 1000000000L;
	until.tv_nsec = ns % 1000000000L;
	int r, timed_out = 0;
	pthread_mutex_lock(&p->lock);
	for (;;) {
		if (p->head) {
			*item = p->head;
			p->head = p->head->next;
			if (!p->head)
				p->tail = NULL;
			(*item)->next = NULL;
			r = SS_POOL_GOT;
			break;
		}
		if (p->error) {
			r = SS_POOL_FAILED;
			break;
		}
		if (p->stopped) {
			r = SS_POOL_STOP;
			break;
		}
		if (p->alive == 0 || (p->closed && p->qlen == 0 && p->busy == 0)) {
			r = SS_POOL_IDLE;
			break;
		}
		if (timeout <= 0 || timed_out) {
			r = SS_POOL_TIMEOUT;
			break;
		}
		/* then look once more: a record may have come with the timeout */
		timed_out = pthread_cond_timedwait(&p->ready, &p->lock, &until) == ETIMEDOUT;
	}
	pthread_mutex_unlock(&p->lock);
	return r;
}

int
ss_pool_error(ss_pool *p, const char **msg)
{
	pthread_mutex_lock(&p->lock);
	int e = p->error;
	pthread_mutex_unlock(&p->lock);
	if (msg)
		*msg = p->errmsg;   /* written once, before error is set */
	return e;
}

void
ss_pool_abandon(ss_pool *p)
{
	pthread_mutex_lock(&p->lock);
	p->abandon = 1;
	pthread_cond_broadcast(&p->work);
	pthread_mutex_unlock(&p->lock);
}

void
ss_pool_free(ss_pool *p)
{
	if (!p)
		return;
	ss_pool_abandon(p);
	for (int k = 0; k < p->nthreads; k++)
		pthread_join(p->tid[k], NULL);
	while (p->head) {
		ss_pool_item *it = p->head;
		p->head = it->next;
		free(it);
	}
	pthread_mutex_destroy(&p->lock);
	pthread_cond_destroy(&p->work);
	pthread_cond_destroy(&p->ready);
	free(p->queue);
	free(p->tid);
	free(p);
}

int
ss_pool_default_threads(void)
{
	cpu_set_t set;
	if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0)
		return CPU_COUNT(&set);
	long n = sysconf(_SC_NPROCESSORS_ONLN);
	return n > 0 ? (int)n : 1;
}

/* ---- one process ---------------------------------------------------- */

/* How long the caller sleeps between checks of the stop hook when nothing
 * finishes: an interrupt that comes while every worker is between polls is
 * seen within this time. */
#define IDLE_WAIT 0.25

int
ss_pool_run(const ss_pool_spec *f, char *msg, size_t len)
{
	if (msg && len)
		msg[0] = '\0';
	ss_pool *p = ss_pool_start(f);
	if (!p) {
		if (msg && len)
			snprintf(msg, len, "cannot start %d worker threads", f->threads);
		return SS_ENOMEM;
	}
	size_t next = 0, remaining = 0;
	for (size_t i = 0; i < f->n; i++)
		remaining += !f->todo || f->todo[i];
	int code = SS_SUCCESS;
	while (remaining > 0 && code == SS_SUCCESS) {
		/* one value queued beyond the workers, so none waits for the next */
		while (next < f->n && ss_pool_pending(p) < (size_t)f->threads + 1) {
			if (!f->todo || f->todo[next])
				ss_pool_give(p, next);
			next++;
		}
		if (next == f->n)
			ss_pool_close(p);
		ss_pool_item *it = NULL;
		const char *why;
		switch (ss_pool_next(p, IDLE_WAIT, &it)) {
		case SS_POOL_GOT:
			code = f->done(it->rec, it->msg, f->data);
			ss_pool_item_free(it);
			remaining--;
			break;
		case SS_POOL_STOP:
			code = SS_POOL_STOPPED;
			break;
		case SS_POOL_FAILED:
			code = ss_pool_error(p, &why);
			if (msg && len)
				snprintf(msg, len, "%s", why);
			break;
		case SS_POOL_IDLE:   /* every worker ended with values left: cannot be */
			if (msg && len)
				snprintf(msg, len, "the worker threads ended with %zu items to do",
					 remaining);
			code = SS_ENOMEM;
			break;
		default:
			if (f->stop && f->stop(f->data))
				code = SS_POOL_STOPPED;
			break;
		}
	}
	ss_pool_free(p);
	return code;
}
