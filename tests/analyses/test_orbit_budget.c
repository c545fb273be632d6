/* test_orbit_budget.c -- the attractor search's bound on its maps
 * (ss_orbit_spec.map_evals, issue 16).
 *
 * At V0 = 0.0108 the motion comes back near its earlier crossings without
 * settling on a stable orbit, so the search makes candidates whose Newton
 * maps (rk8pd on the 73-dimensional tangent system, up to max_period
 * crossings each) took minutes of CPU before the bound (its first
 * candidate, at tau = 2222, needs ~1e7 evaluations a Newton iteration).
 * With a budget the search must give up (gave_up = 2, nothing found)
 * having spent at most the budget plus what the maps' stop hook lets
 * through: it is polled every SS_STOP_POLL_STEPS steps of one stepper,
 * each step at most 13 evaluations (rk8pd) and twice that for a rejected
 * step's retry, so 2 * 13 * SS_STOP_POLL_STEPS beyond the budget.  Two
 * budgets: 3e6, below the first iteration's estimate (Newton is not
 * begun), and 9e6, which lets the first iteration run and stops the
 * second.  Without a budget (0) the search is the minutes the bound
 * removes, not run here.
 *
 * Defects caught: a budget that is not checked inside a map (a single
 * candidate's monodromy spends 1e8 evaluations), one that is not summed
 * over the candidates, a search that runs on after the budget instead of
 * giving up, a gave_up that does not say why.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../common/check.h"
#include "stickslip/stickslip.h"

/* The limit's search (ss_nonsmooth_orbit_find, issue 18) has the same
 * budget.  At V0 = 0.011 the limit's motion from the zero state is chaotic
 * near periodic windows: without a budget its search tries 4 candidates
 * whose maps take 1.04e8 evaluations (24 s of CPU, 2026-12-21) and finds
 * nothing.  Two budgets: 2e5, below the first Newton iteration's cost
 * (> 6e5: a budget of 6e5 still cuts it), which only the check inside the
 * maps can hold, and 1e7, which lets iterations run and stops one by the
 * estimate of its cost.  Each must give up (gave_up 2, nothing found)
 * before t_search, having spent at most the budget plus what one advance
 * lets through between two polls of the hook (SS_STOP_POLL_STEPS steps,
 * at most 13 evaluations a step for rk8pd and twice that with a rejected
 * step's retry; the limit's maps check again between segments and
 * crossings).  Catches: a budget ignored by the limit's search (the 1e8
 * evaluations), one checked only between candidates (the first candidate
 * alone takes over 3e7) or only between iterations (2e5), a gave_up that
 * does not say why. */
static void
test_limit(void)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = 0.011;
	ss_stepper_config sc, oc;
	ss_stepper_config_default(&sc);
	sc.rtol = 1e-8;
	sc.atol = 1e-10;
	oc = sc;
	oc.rtol = 1e-11;
	oc.atol = 1e-13;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = SS_V1;
	sp.max_period = 400;
	sp.t_search = 1.1e5;
	sp.t_quiet = 5000;
	sp.t_quiet_after = 1e4;
	const long budgets[2] = { 200000, 10000000 };
	double y0[SS_MODEL_DIM] = { 0 };
	char msg[2048];
	for (int b = 0; b < 2; b++) {
		ss_orbit_result *r = NULL;
		sp.map_evals = budgets[b];
		int st = ss_nonsmooth_orbit_find(&p, &sc, &oc, &sp, 3.0, y0, &r, msg, sizeof msg);
		CHECK(st == SS_SUCCESS && r, "limit, budget %ld: the search failed: %s", budgets[b],
		      msg);
		if (r) {
			long slack = 2L * 13 * SS_STOP_POLL_STEPS;
			CHECK(r->kind == SS_ORBIT_NONE && r->gave_up == 2 && r->candidates >= 1,
			      "limit, budget %ld: kind %s, gave_up %d (expected 2), %ld candidates",
			      budgets[b], ss_orbit_kind_name(r->kind), r->gave_up, r->candidates);
			CHECK(r->map_evals > 0 && r->map_evals <= budgets[b] + slack,
			      "limit, budget %ld: the maps took %ld evaluations (+ %ld allowed)",
			      budgets[b], r->map_evals, slack);
			CHECK(r->t_end < sp.t_search, "limit, budget %ld: the search ran on to %g",
			      budgets[b], sp.t_search);
		}
		ss_orbit_result_free(r);
	}
	ss_orbit_result *r = NULL;
	sp.map_evals = -1;
	int st = ss_nonsmooth_orbit_find(&p, &sc, &oc, &sp, 3.0, y0, &r, msg, sizeof msg);
	CHECK(st == SS_EINVAL && strstr(msg, "map_evals"), "limit, map_evals = -1: status %d, '%s'",
	      st, msg);
	ss_orbit_result_free(r);
}

int
main(void)
{
	test_limit();
	ss_params p;
	ss_params_default(&p);
	p.v0 = 0.0108;
	ss_system sys = ss_model_system(&p);
	ss_stepper_config sc, oc;
	ss_stepper_config_default(&sc);
	sc.rtol = 1e-8;
	sc.atol = 1e-10;
	oc = sc;
	oc.rtol = 1e-11;
	oc.atol = 1e-13;
	ss_orbit_spec sp;
	ss_orbit_spec_default(&sp);
	sp.index = SS_V1;
	sp.max_period = 400;
	sp.t_search = 1.1e5;   /* lyapunov's default: t_transient + t_total */
	sp.t_quiet = 5000;
	sp.t_quiet_after = 1e4;
	const long budgets[2] = { 3000000, 9000000 };
	double y0[SS_MODEL_DIM] = { 0 };
	ss_orbit_result *r = NULL;
	char msg[2048];
	int st;
	for (int b = 0; b < 2; b++) {
		sp.map_evals = budgets[b];
		st = ss_orbit_spectrum(&sys, ss_model_tangent, ss_stepper_rkck, &sc,
				       ss_stepper_rk8pd, &oc, &sp, 3.0, 0, y0, &r, msg, sizeof msg);
		CHECK(st == SS_SUCCESS, "budget %ld: the search failed: %s", budgets[b], msg);
		if (r) {
			CHECK(r->kind == SS_ORBIT_NONE, "budget %ld: found a %s at V0 = 0.0108",
			      budgets[b], ss_orbit_kind_name(r->kind));
			CHECK(r->gave_up == 2, "budget %ld: gave_up = %d, expected 2 (the maps' "
			      "budget)", budgets[b], r->gave_up);
			CHECK(r->candidates >= 1, "budget %ld: no candidate was tried", budgets[b]);
			long slack = 2L * 13 * SS_STOP_POLL_STEPS;
			CHECK(r->map_evals > 0 && r->map_evals <= budgets[b] + slack,
			      "budget %ld: the maps took %ld evaluations (+ %ld allowed)", budgets[b],
			      r->map_evals, slack);
			CHECK(r->t_end < sp.t_search, "budget %ld: the search ran on to t_search = %g "
			      "after the budget", budgets[b], sp.t_search);
		}
		ss_orbit_result_free(r);
		r = NULL;
	}
	sp.map_evals = -1;
	st = ss_orbit_spectrum(&sys, ss_model_tangent, ss_stepper_rkck, &sc, ss_stepper_rk8pd, &oc,
			       &sp, 3.0, 0, y0, &r, msg, sizeof msg);
	CHECK(st == SS_EINVAL && strstr(msg, "map_evals"), "map_evals = -1: status %d, '%s'", st,
	      msg);
	ss_orbit_result_free(r);
	return check_done("test_orbit_budget");
}
