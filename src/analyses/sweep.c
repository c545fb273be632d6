/* sweep.c -- bifurcation sweeps over threads (ss_sweep.h).
 *
 * Workers take the next value to do from a shared counter (values differ
 * in cost: a chaotic V0 crosses the section at other rates than a periodic
 * one), compute its section with their own stepper into a fresh result, and
 * queue it; the calling thread pops the queue and hands each result to the
 * caller, so the caller's I/O needs no locks.
 */
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stickslip/ss_sweep.h"

typedef struct item {
	ss_sweep_result r;
	double *buf;            /* t and y of r */
	char message[1024];
	struct item *next;
} item;

typedef struct {
	const ss_sweep_spec *spec;
	const unsigned char *todo;
	ss_sweep_stop_fn stop;
	void *data;
	pthread_mutex_t lock;
	pthread_cond_t ready;
	size_t next;            /* next index to hand out */
	item *head, *tail;      /* finished, not yet reported */
	int abandon;            /* the caller stopped the sweep */
	int running;            /* workers still alive */
} pool;

typedef struct {
	item *it;
	long kept;
	pool *p;
} sink_ctx;

static int
keep_crossing(long k, double t, const double y[], void *data)
{
	sink_ctx *c = data;
	item *it = c->it;
	it->buf[k] = t;
	memcpy(it->buf + c->p->spec->keep + k * SS_MODEL_DIM, y, SS_MODEL_DIM * sizeof(double));
	c->kept = k + 1;
	return 0;
}

/* Returned through the section's progress hook to abandon a value. */
#define STOPPED 77

static int
poll_stop(double t, long found, void *data)
{
	pool *p = data;
	(void)t; (void)found;
	int a;
	pthread_mutex_lock(&p->lock);
	a = p->abandon;
	pthread_mutex_unlock(&p->lock);
	if (!a && p->stop && p->stop(p->data))
		a = 1;
	return a ? STOPPED : 0;
}

static double
cpu_now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* One value from y0; NULL when abandoned or out of memory (then *err). */
static item *
compute(pool *p, size_t i, const double y0[], int *err)
{
	const ss_sweep_spec *sp = p->spec;
	item *it = calloc(1, sizeof *it);
	double *buf = malloc((size_t)sp->keep * (SS_MODEL_DIM + 1) * sizeof(double));
	if (!it || !buf) {
		free(it);
		free(buf);
		*err = SS_ENOMEM;
		return NULL;
	}
	double cpu0 = cpu_now();
	it->buf = buf;
	ss_params prm = sp->base;
	ss_params_set(&prm, ss_params_name(sp->param), sp->values[i]);
	ss_system sys = ss_model_system(&prm);
	char msg[512];
	ss_stepper *s = ss_stepper_alloc(sp->type, &sys, &sp->cfg, msg, sizeof msg);
	if (!s) {
		free(it);
		free(buf);
		*err = SS_EINVAL;
		return NULL;
	}
	size_t comp = sp->component;
	ss_section_spec sec = {
		ss_event_component, sp->direction, &comp, sp->skip, sp->keep, sp->t_max,
		0, poll_stop, p,
	};
	sink_ctx c = { it, 0, p };
	ss_section_result res;
	int st = ss_section_run(s, 0.0, y0, &sec, keep_crossing, &c, &res, it->r.y_end);
	if (st == STOPPED) {
		ss_stepper_free(s);
		free(it);
		free(buf);
		*err = STOPPED;
		return NULL;
	}
	snprintf(it->message, sizeof it->message, "%s", st < 0 ? ss_stepper_error(s) : "");
	ss_stepper_free(s);
	it->r.index = i;
	it->r.value = sp->values[i];
	it->r.status = st;
	it->r.found = res.found;
	it->r.kept = res.kept;
	it->r.t_reached = res.t_reached;
	it->r.t = buf;
	it->r.y = buf + sp->keep;
	it->r.message = it->message;
	it->r.cpu_seconds = cpu_now() - cpu0;
	return it;
}

static void
push(pool *p, item *it)
{
	pthread_mutex_lock(&p->lock);
	if (p->tail)
		p->tail->next = it;
	else
		p->head = it;
	p->tail = it;
	pthread_cond_signal(&p->ready);
	pthread_mutex_unlock(&p->lock);
}

static void *
worker(void *arg)
{
	pool *p = arg;
	const ss_sweep_spec *sp = p->spec;
	for (;;) {
		pthread_mutex_lock(&p->lock);
		while (p->next < sp->n && p->todo && !p->todo[p->next])
			p->next++;
		size_t i = p->next < sp->n && !p->abandon ? p->next++ : sp->n;
		pthread_mutex_unlock(&p->lock);
		if (i == sp->n)
			break;
		int err = 0;
		item *it = compute(p, i, sp->y0, &err);
		if (!it)
			break;   /* abandoned or out of memory: the caller is told */
		push(p, it);
	}
	pthread_mutex_lock(&p->lock);
	p->running--;
	pthread_cond_signal(&p->ready);
	pthread_mutex_unlock(&p->lock);
	return NULL;
}

static void
free_item(item *it)
{
	free(it->buf);
	free(it);
}

static int
check_spec(const ss_sweep_spec *sp, const unsigned char *todo)
{
	if (!sp->type || sp->n == 0 || !sp->values || sp->param >= ss_params_count()
	    || sp->component >= SS_MODEL_DIM || sp->skip < 0 || sp->keep < 1 || sp->threads < 1
	    || (sp->start != SS_START_ZERO && sp->start != SS_START_CONTINUE))
		return SS_EINVAL;
	/* a value's buffer, keep x (1 + SS_MODEL_DIM) doubles (compute()),
	 * must have a size that size_t holds: a wrapped size would be a short
	 * buffer written past its end */
	if ((unsigned long)sp->keep > SIZE_MAX / ((SS_MODEL_DIM + 1) * sizeof(double)))
		return SS_EINVAL;
	/* A chain resumes only from its end: no done value after one to do. */
	if (sp->start == SS_START_CONTINUE && todo)
		for (size_t i = 1; i < sp->n; i++)
			if (todo[i - 1] && !todo[i])
				return SS_EINVAL;
	return SS_SUCCESS;
}

/* SS_START_CONTINUE: one chain on the calling thread. */
static int
run_chain(pool *p, const unsigned char *todo, ss_sweep_done_fn done, void *data)
{
	const ss_sweep_spec *sp = p->spec;
	double y0[SS_MODEL_DIM];
	memcpy(y0, sp->y0, sizeof y0);
	for (size_t i = 0; i < sp->n; i++) {
		if (todo && !todo[i])
			continue;
		int err = 0;
		item *it = compute(p, i, y0, &err);
		if (!it)
			return err == STOPPED ? 1 : err;
		memcpy(y0, it->r.y_end, sizeof y0);
		int r = done(&it->r, data);
		free_item(it);
		if (r)
			return r;
	}
	return SS_SUCCESS;
}

int
ss_sweep_run(const ss_sweep_spec *sp, const unsigned char *todo, ss_sweep_done_fn done,
	     ss_sweep_stop_fn stop, void *data)
{
	if (check_spec(sp, todo) != SS_SUCCESS || !done)
		return SS_EINVAL;
	pool p;
	memset(&p, 0, sizeof p);
	p.spec = sp;
	p.todo = todo;
	p.stop = stop;
	p.data = data;
	pthread_mutex_init(&p.lock, NULL);
	pthread_cond_init(&p.ready, NULL);
	if (sp->start == SS_START_CONTINUE) {
		int r = run_chain(&p, todo, done, data);
		pthread_mutex_destroy(&p.lock);
		pthread_cond_destroy(&p.ready);
		return r;
	}
	size_t remaining = 0;
	for (size_t i = 0; i < sp->n; i++)
		remaining += !todo || todo[i];
	int nt = sp->threads;
	pthread_t *tid = calloc((size_t)nt, sizeof *tid);
	if (!tid)
		return SS_ENOMEM;
	p.running = 0;
	/* under the lock: a worker may finish its values, and decrement running,
	 * before pthread_create returns here */
	pthread_mutex_lock(&p.lock);
	for (int k = 0; k < nt; k++)
		if (pthread_create(&tid[k], NULL, worker, &p) == 0)
			p.running++;
		else
			tid[k] = 0;
	int result = p.running ? SS_SUCCESS : SS_ENOMEM;
	while (remaining > 0 && result == SS_SUCCESS) {
		while (!p.head && p.running > 0)
			pthread_cond_wait(&p.ready, &p.lock);
		item *it = p.head;
		if (!it)
			break;   /* every worker ended without finishing: stopped */
		p.head = it->next;
		if (!p.head)
			p.tail = NULL;
		pthread_mutex_unlock(&p.lock);
		int r = done(&it->r, data);
		free_item(it);
		remaining--;
		pthread_mutex_lock(&p.lock);
		if (r) {
			result = r;
			p.abandon = 1;
		}
	}
	if (result == SS_SUCCESS && remaining > 0) {
		/* the workers stopped early: the stop hook fired, or memory ran out */
		result = stop && stop(data) ? 1 : SS_ENOMEM;
	}
	p.abandon = 1;
	pthread_mutex_unlock(&p.lock);
	for (int k = 0; k < nt; k++)
		if (tid[k])
			pthread_join(tid[k], NULL);
	while (p.head) {
		item *it = p.head;
		p.head = it->next;
		free_item(it);
	}
	free(tid);
	pthread_mutex_destroy(&p.lock);
	pthread_cond_destroy(&p.ready);
	return result;
}
