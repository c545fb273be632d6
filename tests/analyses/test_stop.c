/* test_stop.c -- the hook contract (ss_common.h, "Hooks"): every stepper
 * and analysis that takes a hook returns SS_STOPPED when the hook asks it
 * to stop, whatever the non-zero value, and leaves what it was given
 * usable.
 *
 * Each hook here counts its calls and returns 99 (not 1, not SS_STOPPED:
 * a run that passes the hook's value on instead of SS_STOPPED fails) at
 * call k.  For each of
 *   1. a stepper's stop (ss_stepper_config.stop; dopri5 and rodas4, one
 *      explicit and one implicit one-step type on the shared driver; rk4
 *      with its own loop; cvode and ARKODE's two, polled from the
 *      right-hand side),
 *   2. ss_trajectory_run's sink,
 *   3. ss_section_run's sink, its progress, and the stepper's stop under it,
 *   4. ss_sweep_run's stop on 2 threads and in a chain, ss_sweep_value's,
 *   5. ss_lyapunov_compute's progress in the transient and in the window,
 *      ss_lyapunov_run's with the caller's steppers,
 *   6. ss_orbit_spectrum's progress and the search stepper's stop,
 *      ss_orbit_find's with the caller's steppers,
 * the run returns SS_STOPPED after exactly k calls (the hook is not called
 * again), says how far it came where its header promises it, and what it
 * was given runs again: the same stepper reset (or the same spec) gives,
 * bitwise, what a fresh one gives.  Nothing leaks: the sanitizer build runs
 * this test with LeakSanitizer (.ci/run), which fails it on any block a
 * stopped run leaves allocated.
 *
 * Defects caught: a run that returns the hook's own value (a caller's exit
 * code leaking into the library's statuses, the state before SS_STOPPED),
 * a stop swallowed on the way up (a Newton step inside the orbit search
 * that ignores its stepper's stop; a sweep value recorded with the hook's
 * value as its status), a hook called again after it said stop, a stopped
 * run that leaks its buffers or leaves a stepper that no longer reproduces
 * a fresh one's run.
 */
#include <stdlib.h>

#include "../common/check.h"
#include "../common/systems.h"

#define HOOK_STOP_VALUE 99   /* what every hook returns to stop: not SS_STOPPED */

typedef struct {
	int calls, stop_at;   /* stop at call stop_at (0: never) */
} counter;

static int
count(counter *c)
{
	c->calls++;
	return c->stop_at && c->calls == c->stop_at ? HOOK_STOP_VALUE : 0;
}

static int
stop_hook(void *data)
{
	return count(data);
}

static const ss_params *
model_params(double v0)
{
	static ss_params p;
	ss_params_default(&p);
	p.v0 = v0;
	return &p;
}

/* ---- 1. the stepper's stop ---------------------------------------------- */

/* per_rhs: the type polls its stop every SS_STOP_POLL_STEPS right-hand
 * sides (the SUNDIALS types), not steps, so the step count at the stop is
 * not a fixed multiple of them; still exactly 3 calls, a time inside the
 * run, and a reset stepper that reproduces a fresh one. */
static void
test_stepper_stop_as(const ss_stepper_type *type, int per_rhs)
{
	const char *name = ss_stepper_type_name(type);
	ss_params p = *model_params(0.015);
	ss_system sys = ss_model_system(&p);
	counter c = { 0, 3 };
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.stop = stop_hook;
	cfg.stop_data = &c;
	char msg[256] = "";
	ss_stepper *s = ss_stepper_alloc(type, &sys, &cfg, msg, sizeof msg);
	ss_stepper *fresh = ss_stepper_alloc(type, &sys, NULL, msg, sizeof msg);
	CHECK(s && fresh, "%s: alloc: %s", name, msg);
	if (!s || !fresh) {
		ss_stepper_free(s);
		ss_stepper_free(fresh);
		return;
	}
	double y0[SS_MODEL_DIM] = { 0 }, y[SS_MODEL_DIM], t = -1;
	memcpy(y, y0, sizeof y);
	ss_stepper_reset(s, 0.0, y);
	int st = ss_stepper_advance(s, 1e4, &t, y);
	ss_stepper_stats stats;
	ss_stepper_get_stats(s, &stats);
	CHECK(st == SS_STOPPED && c.calls == 3, "%s: stop: status %s after %d calls", name,
	      ss_status_name(st), c.calls);
	CHECK(t > 0 && t < 1e4
	      && (per_rhs ? stats.rhs_evals >= 3 * SS_STOP_POLL_STEPS
			  : stats.steps == 3 * SS_STOP_POLL_STEPS),
	      "%s: stopped at t = %.17g after %ld steps, want %d", name, t, stats.steps,
	      3 * SS_STOP_POLL_STEPS);
	CHECK(strstr(ss_stepper_error(s), "stopped") != NULL, "%s: message '%s'", name,
	      ss_stepper_error(s));
	/* the stepper runs again: reset, no stop, the same as a fresh one */
	c.stop_at = 0;
	double ya[SS_MODEL_DIM], yb[SS_MODEL_DIM], ta = -1, tb = -2;
	memcpy(ya, y0, sizeof ya);
	memcpy(yb, y0, sizeof yb);
	int sa = ss_stepper_reset(s, 0.0, ya);
	if (sa == SS_SUCCESS)
		sa = ss_stepper_advance(s, 200.0, &ta, ya);
	int sb = ss_stepper_reset(fresh, 0.0, yb);
	if (sb == SS_SUCCESS)
		sb = ss_stepper_advance(fresh, 200.0, &tb, yb);
	CHECK(sa == SS_SUCCESS && sb == SS_SUCCESS, "%s: rerun %s, fresh %s", name,
	      ss_status_name(sa), ss_status_name(sb));
	CHECK(ta == tb && memcmp(ya, yb, sizeof ya) == 0,
	      "%s: after a stop the stepper does not reproduce a fresh one (|dy| = %.3g)", name,
	      max_abs_diff(ya, yb, SS_MODEL_DIM));
	ss_stepper_free(s);
	ss_stepper_free(fresh);
}

static void
test_stepper_stop(const ss_stepper_type *type)
{
	test_stepper_stop_as(type, 0);
}

/* ---- 2. the trajectory's sink ------------------------------------------- */

typedef struct {
	counter c;
	double t, y[SS_MODEL_DIM];   /* the last sample */
} sample_sink;

static int
take_sample(double t, const double y[], void *data)
{
	sample_sink *k = data;
	k->t = t;
	memcpy(k->y, y, sizeof k->y);
	return count(&k->c);
}

static void
test_trajectory(void)
{
	ss_params p = *model_params(0.015);
	ss_system sys = ss_model_system(&p);
	char msg[256] = "";
	ss_stepper *s = ss_stepper_alloc(ss_stepper_dopri5, &sys, NULL, msg, sizeof msg);
	ss_stepper *fresh = ss_stepper_alloc(ss_stepper_dopri5, &sys, NULL, msg, sizeof msg);
	CHECK(s && fresh, "trajectory: alloc: %s", msg);
	if (s && fresh) {
		const double y0[SS_MODEL_DIM] = { 0 };
		ss_trajectory_spec sp = { .t0 = 0, .t_out_start = 0, .t_end = 50, .dt_out = 1 };
		sample_sink k = { { 0, 7 }, 0, { 0 } };
		int st = ss_trajectory_run(s, &sp, y0, take_sample, &k);
		CHECK(st == SS_STOPPED && k.c.calls == 7 && k.t == 6.0,
		      "trajectory: sink stop: status %s after %d samples, last at %g",
		      ss_status_name(st), k.c.calls, k.t);
		sample_sink a = { { 0, 0 }, 0, { 0 } }, b = a;
		int sa = ss_trajectory_run(s, &sp, y0, take_sample, &a);
		int sb = ss_trajectory_run(fresh, &sp, y0, take_sample, &b);
		CHECK(sa == SS_SUCCESS && sb == SS_SUCCESS && a.c.calls == 51 && b.c.calls == 51
		      && a.t == b.t && memcmp(a.y, b.y, sizeof a.y) == 0,
		      "trajectory: rerun after a stop: %s, %d samples; fresh %s, %d",
		      ss_status_name(sa), a.c.calls, ss_status_name(sb), b.c.calls);
	}
	ss_stepper_free(s);
	ss_stepper_free(fresh);
}

/* ---- 3. the section's sink, progress and stepper stop -------------------- */

typedef struct {
	counter c;
	double t[8];
} crossing_sink;

static int
take_crossing(long k, double t, const double y[], void *data)
{
	crossing_sink *cs = data;
	(void)y;
	if (k < 8)
		cs->t[k] = t;
	return count(&cs->c);
}

static int
section_progress(double t, long found, void *data)
{
	(void)t; (void)found;
	return count(data);
}

static void
test_section(void)
{
	ss_params p = *model_params(0.015);
	ss_system sys = ss_model_system(&p);
	size_t v1 = SS_V1;
	const double y0[SS_MODEL_DIM] = { 0 };
	char msg[256] = "";
	counter stop = { 0, 0 };
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	cfg.stop = stop_hook;
	cfg.stop_data = &stop;
	ss_stepper *s = ss_stepper_alloc(ss_stepper_dopri5, &sys, &cfg, msg, sizeof msg);
	ss_stepper *fresh = ss_stepper_alloc(ss_stepper_dopri5, &sys, NULL, msg, sizeof msg);
	CHECK(s && fresh, "section: alloc: %s", msg);
	if (!s || !fresh) {
		ss_stepper_free(s);
		ss_stepper_free(fresh);
		return;
	}
	counter prog = { 0, 0 };
	ss_section_spec sp = { .g = ss_event_component, .direction = SS_EVENT_RISING,
			       .g_data = &v1, .skip = 2, .keep = 8, .t_max = 1e4, .chunk = 10,
			       .progress = section_progress, .progress_data = &prog };
	ss_section_result res;

	/* the sink at its 3rd crossing */
	crossing_sink k = { { 0, 3 }, { 0 } };
	int st = ss_section_run(s, 0.0, y0, &sp, take_crossing, &k, &res, NULL);
	CHECK(st == SS_STOPPED && k.c.calls == 3 && res.kept == 3 && res.found == 5,
	      "section: sink stop: status %s after %d calls, kept %ld, found %ld",
	      ss_status_name(st), k.c.calls, res.kept, res.found);

	/* progress at its 2nd call: t_reached on its grid, 2 chunks */
	k = (crossing_sink){ { 0, 0 }, { 0 } };
	prog = (counter){ 0, 2 };
	st = ss_section_run(s, 0.0, y0, &sp, take_crossing, &k, &res, NULL);
	CHECK(st == SS_STOPPED && prog.calls == 2 && res.t_reached == 20.0,
	      "section: progress stop: status %s after %d calls, at t = %.17g",
	      ss_status_name(st), prog.calls, res.t_reached);

	/* the stepper's own stop, under the section */
	prog = (counter){ 0, 0 };
	stop = (counter){ 0, 2 };
	sp.chunk = 1e4;   /* one advance: only the stepper's stop can end it early */
	st = ss_section_run(s, 0.0, y0, &sp, take_crossing, &k, &res, NULL);
	CHECK(st == SS_STOPPED && stop.calls == 2, "section: stepper stop: status %s after %d "
	      "calls", ss_status_name(st), stop.calls);

	/* the same stepper runs the whole section again, as a fresh one */
	stop = (counter){ 0, 0 };
	crossing_sink a = { { 0, 0 }, { 0 } }, b = a;
	ss_section_result ra, rb;
	int sa = ss_section_run(s, 0.0, y0, &sp, take_crossing, &a, &ra, NULL);
	int sb = ss_section_run(fresh, 0.0, y0, &sp, take_crossing, &b, &rb, NULL);
	CHECK(sa == SS_SUCCESS && sb == SS_SUCCESS && ra.kept == 8 && rb.kept == 8
	      && memcmp(a.t, b.t, sizeof a.t) == 0 && ra.t_reached == rb.t_reached,
	      "section: rerun after stops: %s kept %ld; fresh %s kept %ld", ss_status_name(sa),
	      ra.kept, ss_status_name(sb), rb.kept);
	ss_stepper_free(s);
	ss_stepper_free(fresh);
}

/* ---- 4. the sweep -------------------------------------------------------- */

#define SWEEP_N 4
static const double sweep_values[SWEEP_N] = { 0.012, 0.015, 0.02, 0.03 };

typedef struct {
	int reported;
} sweep_count;

static int
sweep_done(const ss_sweep_result *r, void *data)
{
	sweep_count *k = data;
	(void)r;
	k->reported++;
	return 0;
}

static ss_sweep_spec
sweep_spec(int start, int threads)
{
	ss_sweep_spec sp = {
		.type = ss_stepper_dopri5, .cfg = SS_STEPPER_CONFIG_INIT,
		.base = *model_params(0.015), .param = 0, .values = sweep_values, .n = SWEEP_N,
		.component = SS_V1, .direction = SS_EVENT_RISING,
		/* 100 crossings skipped: ~2000 time units, past the first poll
		 * at 1000 (ss_sweep.h) */
		.skip = 100, .keep = 3, .t_max = 1e4, .start = start, .threads = threads,
	};
	for (size_t i = 0; i < ss_params_count(); i++)
		if (strcmp(ss_params_name(i), "v0") == 0)
			sp.param = i;
	return sp;
}

/* The workers' stop, polled from both threads at once: stateless, so it
 * needs no lock. */
static int
stop_always(void *data)
{
	(void)data;
	return HOOK_STOP_VALUE;
}

static void
test_sweep(void)
{
	for (int start = SS_START_ZERO; start <= SS_START_CONTINUE; start++) {
		const char *what = start == SS_START_ZERO ? "sweep (2 threads)" : "sweep (chain)";
		ss_sweep_spec sp = sweep_spec(start, 2);
		sweep_count k = { 0 };
		int st = ss_sweep_run(&sp, NULL, sweep_done, stop_always, NULL);
		CHECK(st == SS_STOPPED, "%s: stop: status %s", what, ss_status_name(st));
		st = ss_sweep_run(&sp, NULL, sweep_done, NULL, &k);
		CHECK(st == SS_SUCCESS && k.reported == SWEEP_N, "%s: the same spec after a stop: "
		      "%s, %d of %d values", what, ss_status_name(st), k.reported, SWEEP_N);
	}
	/* one value: the record is not filled, the spec runs it again */
	ss_sweep_spec sp = sweep_spec(SS_START_ZERO, 1);
	size_t len = ss_sweep_record_len(sp.keep);
	double *rec = malloc(len * sizeof(double)), *again = malloc(len * sizeof(double));
	char msg[512];
	counter c = { 0, 1 };
	int st = ss_sweep_value(&sp, 1, rec, msg, sizeof msg, stop_hook, &c);
	CHECK(st == SS_STOPPED && c.calls == 1, "sweep value: stop: status %s after %d calls",
	      ss_status_name(st), c.calls);
	int s1 = ss_sweep_value(&sp, 1, rec, msg, sizeof msg, NULL, NULL);
	int s2 = ss_sweep_value(&sp, 1, again, msg, sizeof msg, NULL, NULL);
	/* every field but [5], the value's CPU time */
	CHECK(s1 == SS_SUCCESS && s2 == SS_SUCCESS && rec[1] == SS_SUCCESS
	      && memcmp(rec, again, 5 * sizeof(double)) == 0
	      && memcmp(rec + 6, again + 6, (len - 6) * sizeof(double)) == 0,
	      "sweep value after a stop: %s, %s, status %g", ss_status_name(s1),
	      ss_status_name(s2), rec[1]);
	free(rec);
	free(again);
}

/* ---- 5. Lyapunov spectra ------------------------------------------------- */

static int
lyap_progress(double t_done, double t_total, const double *running, size_t k, void *data)
{
	(void)t_done; (void)t_total; (void)running; (void)k;
	return count(data);
}

static ss_lyap_spec
lorenz_spec(void)
{
	ss_lyap_spec sp = SS_LYAP_SPEC_INIT(3);
	sp.t_transient = 2;
	sp.t_total = 5;
	sp.dt_ortho = 0.5;
	sp.n_blocks = 2;
	sp.n_running = 4;
	return sp;
}

static void
test_lyapunov(void)
{
	ss_system sys = lorenz_system();
	ss_lyap_spec sp = lorenz_spec();
	const double y0[3] = { 1, 1, 20 };
	char msg[512] = "";
	ss_stepper_config cfg = SS_STEPPER_CONFIG_INIT;
	/* the transient's 4 pieces call progress first: 2 is in the transient,
	 * 4 + 3 in the window */
	for (int at = 2; at <= 7; at += 5) {
		counter c = { 0, at };
		ss_lyap_result *r = NULL;
		int st = ss_lyapunov_compute(ss_stepper_dopri5, NULL, &cfg, &sys, NULL, &sp, 0, y0,
					     lyap_progress, &c, &r, msg, sizeof msg);
		CHECK(st == SS_STOPPED && c.calls == at && r == NULL,
		      "lyapunov: progress stop at call %d: status %s after %d calls, result %p",
		      at, ss_status_name(st), c.calls, (void *)r);
		ss_lyap_result_free(r);
	}
	/* ss_lyapunov_run with the caller's steppers: they run again */
	ss_tangent *tg = ss_tangent_create(&sys, 3, NULL, msg, sizeof msg);
	ss_stepper *sb = tg ? ss_stepper_alloc(ss_stepper_dopri5, &sys, &cfg, msg, sizeof msg) : NULL;
	ss_stepper *se = sb ? ss_stepper_alloc(ss_stepper_dopri5, ss_tangent_system(tg), &cfg, msg,
					       sizeof msg) : NULL;
	CHECK(se != NULL, "lyapunov: steppers: %s", msg);
	if (se) {
		counter c = { 0, 6 };
		ss_lyap_result *r = NULL, *again = NULL, *fresh = NULL;
		int st = ss_lyapunov_run(sb, se, tg, &sp, 0, y0, lyap_progress, &c, &r, NULL, msg,
					 sizeof msg);
		CHECK(st == SS_STOPPED && c.calls == 6 && r == NULL, "lyapunov run: stop: %s "
		      "after %d calls", ss_status_name(st), c.calls);
		int s1 = ss_lyapunov_run(sb, se, tg, &sp, 0, y0, NULL, NULL, &again, NULL, msg,
					 sizeof msg);
		int s2 = ss_lyapunov_compute(ss_stepper_dopri5, NULL, &cfg, &sys, NULL, &sp, 0, y0,
					     NULL, NULL, &fresh, msg, sizeof msg);
		CHECK(s1 == SS_SUCCESS && s2 == SS_SUCCESS && again && fresh
		      && memcmp(again->exponents, fresh->exponents, 3 * sizeof(double)) == 0,
		      "lyapunov run: the steppers after a stop: %s, fresh %s", ss_status_name(s1),
		      ss_status_name(s2));
		ss_lyap_result_free(r);
		ss_lyap_result_free(again);
		ss_lyap_result_free(fresh);
	}
	ss_stepper_free(sb);
	ss_stepper_free(se);
	ss_tangent_free(tg);
}

/* ---- 6. periodic orbits -------------------------------------------------- */

static int
orbit_progress(double t, double t_end, long candidates, void *data)
{
	(void)t; (void)t_end; (void)candidates;
	return count(data);
}

static void
orbit_setup(ss_orbit_spec *sp, ss_stepper_config *sc, ss_stepper_config *oc)
{
	*sp = (ss_orbit_spec)SS_ORBIT_SPEC_INIT;
	sp->index = 0;          /* Lorenz's x = 0, crossed at each switch of lobe */
	sp->t_search = 2500;    /* chaotic: the search runs to its end */
	*sc = (ss_stepper_config)SS_STEPPER_CONFIG_INIT;
	sc->rtol = 1e-8;
	sc->atol = 1e-10;
	*oc = *sc;
	oc->rtol = 1e-10;
	oc->atol = 1e-12;
}

static void
test_orbit(void)
{
	ss_system sys = lorenz_system();
	const double y0[3] = { 1, 1, 20 };
	char msg[1024] = "";
	ss_orbit_spec sp;
	ss_stepper_config sc, oc;

	/* progress at its 2nd call (t = 2000): what the search reached is in *out */
	orbit_setup(&sp, &sc, &oc);
	counter c = { 0, 2 };
	sp.progress = orbit_progress;
	sp.progress_data = &c;
	ss_orbit_result *r = NULL;
	int st = ss_orbit_spectrum(&sys, NULL, ss_stepper_rkck, &sc, ss_stepper_rk8pd, &oc, &sp,
				   3.0, 0, y0, &r, msg, sizeof msg);
	CHECK(st == SS_STOPPED && c.calls == 2 && r && r->t_end == 2000,
	      "orbit: progress stop: status %s after %d calls, search at %g (%s)",
	      ss_status_name(st), c.calls, r ? r->t_end : -1, msg);
	ss_orbit_result_free(r);

	/* a stepper's stop: the search's (at its 4th poll), and the maps' (at
	 * its 1st: inside a Newton step of the search) */
	for (int maps = 0; maps <= 1; maps++) {
		orbit_setup(&sp, &sc, &oc);
		counter k = { 0, maps ? 1 : 4 };
		ss_stepper_config *which = maps ? &oc : &sc;
		which->stop = stop_hook;
		which->stop_data = &k;
		r = NULL;
		st = ss_orbit_spectrum(&sys, NULL, ss_stepper_rkck, &sc, ss_stepper_rk8pd, &oc, &sp,
				       3.0, 0, y0, &r, msg, sizeof msg);
		CHECK(st == SS_STOPPED && k.calls == k.stop_at, "orbit: the %s stepper's stop: "
		      "status %s after %d calls (%s)", maps ? "maps'" : "search's",
		      ss_status_name(st), k.calls, msg);
		ss_orbit_result_free(r);
	}

	/* ss_orbit_find with the caller's steppers: they search again */
	orbit_setup(&sp, &sc, &oc);
	ss_tangent *tg = ss_tangent_create(&sys, 3, NULL, msg, sizeof msg);
	ss_stepper *srch = tg ? ss_stepper_alloc(ss_stepper_rkck, &sys, &sc, msg, sizeof msg) : NULL;
	ss_stepper *base = srch ? ss_stepper_alloc(ss_stepper_rk8pd, &sys, &oc, msg, sizeof msg)
				: NULL;
	ss_stepper *ext = base ? ss_stepper_alloc(ss_stepper_rk8pd, ss_tangent_system(tg), &oc,
						  msg, sizeof msg) : NULL;
	ss_stepper *srch2 = ext ? ss_stepper_alloc(ss_stepper_rkck, &sys, &sc, msg, sizeof msg)
				: NULL;
	CHECK(srch2 != NULL, "orbit: steppers: %s", msg);
	if (srch2) {
		c = (counter){ 0, 1 };
		sp.progress = orbit_progress;
		sp.progress_data = &c;
		r = NULL;
		st = ss_orbit_find(srch, base, ext, tg, &sp, 0, y0, &r, msg, sizeof msg);
		CHECK(st == SS_STOPPED && c.calls == 1 && r && r->t_end == 1000,
		      "orbit find: stop: %s after %d calls", ss_status_name(st), c.calls);
		ss_orbit_result_free(r);
		sp.progress = NULL;
		ss_orbit_result *a = NULL, *b = NULL;
		int sa = ss_orbit_find(srch, base, ext, tg, &sp, 0, y0, &a, msg, sizeof msg);
		int sb = ss_orbit_find(srch2, base, ext, tg, &sp, 0, y0, &b, msg, sizeof msg);
		CHECK(sa == SS_SUCCESS && sb == SS_SUCCESS && a && b && a->kind == b->kind
		      && a->t_end == b->t_end && a->candidates == b->candidates
		      && memcmp(a->y_end, b->y_end, 3 * sizeof(double)) == 0,
		      "orbit find: the steppers after a stop: %s, t_end %g; fresh %s, t_end %g",
		      ss_status_name(sa), a ? a->t_end : -1, ss_status_name(sb), b ? b->t_end : -1);
		ss_orbit_result_free(a);
		ss_orbit_result_free(b);
	}
	ss_stepper_free(srch);
	ss_stepper_free(srch2);
	ss_stepper_free(base);
	ss_stepper_free(ext);
	ss_tangent_free(tg);
}

int
main(void)
{
	CHECK(strcmp(ss_status_name(SS_STOPPED), "SS_STOPPED") == 0, "ss_status_name: '%s'",
	      ss_status_name(SS_STOPPED));
	CHECK(SS_STOPPED > 0, "SS_STOPPED = %d: information, not an error", SS_STOPPED);
	test_stepper_stop(ss_stepper_dopri5);
	test_stepper_stop(ss_stepper_rodas4);
	test_stepper_stop(ss_stepper_rk4);   /* fixed steps: polled per step too */
	test_stepper_stop_as(ss_stepper_cvode, 1);
	test_stepper_stop_as(ss_stepper_arkode_esdirk, 1);
	test_stepper_stop_as(ss_stepper_arkode_erk, 1);
	test_trajectory();
	test_section();
	test_sweep();
	test_lyapunov();
	test_orbit();
	return check_done("test_stop");
}
