/* bench_lyapunov.c -- Table 1 at the paper's settings: the paper's method
 * against our fastest method with the same exponents, in one run.
 *
 *   paper  RK4, h = 0.001, classical Gram-Schmidt every 0.5, 8 tangent
 *          vectors with the model's structured J v (tangent.c), the state
 *          transient 1e4 by RK4;
 *   fast   `stickslip lyapunov`'s default: first the attractor shortcut
 *          (ss_lyap_job_search, as `stickslip lyapunov --attractor auto`):
 *          the trajectory by dopri5-exp at rtol 1e-8 from zero, looking for a
 *          stable fixed point or periodic orbit (section V1 = 0 rising,
 *          cycles of up to 400 crossings) within the transient + T, giving
 *          up when no near-return comes for 5000 after the transient; when
 *          one is found, its exact exponents (Jacobian eigenvalues, Floquet
 *          multipliers by rk8pd at rtol 1e-11) are the answer.  Otherwise
 *          the time average by dopri5-exp on the tangent system
 *          (dopri5-exp-tangent: every tangent vector held to rtol of its own
 *          size), rtol 1e-8, atol 1e-10, 7 vectors re-orthonormalised every
 *          10 and lambda_8 by the sum rule, the transient by dopri5-exp.
 *          --fast cvode: the same with CVODE and the block linear solver
 *          (cvode_block.c) at rtol 1e-8 in the time average, the default
 *          until issue 16.
 * Both at the paper's T = 1e5 (5e5 for V0 = 0.03), zero initial conditions;
 * V0 = 0.005 with a transient of 3e5 (its chaotic transient, README).  The
 * rows run on 2 threads (this machine's cores); CPU time is per thread
 * (CLOCK_THREAD_CPUTIME_ID), so the two threads do not charge each other.
 *
 * "The same exponents": lambda_1..7 of the two runs within 3 combined
 * standard errors sqrt(se_p^2 + se_f^2) where the motion is chaotic (the
 * two are independent samples of the attractor), within the combined zero
 * bands sqrt(b_p^2 + b_f^2) where it is not (both converge on the same
 * orbit from the same start, so the O(1/T) biases are alike); lambda_8 by
 * the sum rule in both (the paper method's QR lambda_8 is printed too: it
 * sticks at the double-precision floor, ln(eps)/0.5, see README).
 *
 * Modes:
 *   bench_lyapunov            both methods, all 12 rows at the paper's T
 *                             (~15 min on 2 cores: the paper method is
 *                             ~900 s of CPU)
 *   bench_lyapunov --subset F the paper method on a fraction F of each T
 *                             and transient (its cost is linear in the
 *                             time integrated: a fixed step), the
 *                             CPU extrapolated by 1/F and its exponents not
 *                             compared; the fast method as in full mode
 *   bench_lyapunov --chaotic  both methods on the four chaotic rows only
 *                             (0.001, 0.002, 0.004, 0.01; ~6 min of CPU)
 *   bench_lyapunov --fast-only  the fast table alone: each row's CPU and the
 *                             wall time on 2 threads (~20 s)
 *   --order table             the rows in table order instead of longest
 *                             first (ORDER_FAST: the schedule's effect)
 *   bench_lyapunov --methods  the cost per unit time of every way to get
 *                             the spectrum, at V0 = 0.002 over 2000
 *                             (bench_lyap_chart.c measures their accuracy)
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "stickslip/stickslip.h"
#include "bench_util.h"

#define NROWS 12
#define NE SS_MODEL_DIM

static const double V0S[NROWS] = { 0.001, 0.002, 0.004, 0.005, 0.01, 0.015, 0.02, 0.025,
				   0.03, 0.032, 0.04, 0.05 };
static const int CHAOTIC[NROWS] = { 1, 1, 1, 0, 1, 0, 0, 0, 0, 0, 0, 0 };

/* The order the two threads take the rows in: longest first (the classic
 * LPT schedule: on 2 threads it ends within 4/3 of the best), by the CPU
 * each method's rows took (docs/table1.md, "The fast method").  Taken in
 * table order, the fast table's longest row (V0 = 0.03, 5e5 of tau, ~9 s)
 * started after 8 others and ended alone: 23.7 s of wall time for 43.6 s of
 * CPU on 2 threads.  --order table restores that order, for comparison. */
static const size_t ORDER_PAPER[NROWS] = { 8, 3, 0, 1, 2, 4, 6, 5, 9, 10, 11, 7 };
static const size_t ORDER_FAST[NROWS] = { 8, 4, 2, 3, 1, 0, 9, 7, 6, 5, 10, 11 };
static const size_t ORDER_TABLE[NROWS] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11 };
static int table_order;   /* --order table */

typedef struct {
	const char *name;
	const ss_stepper_type *base, *ext;
	double rtol;
	double dt;
	int last_trace, dense;
	int attractor;           /* the attractor shortcut first */
	const char *base_name;   /* the time average's types by name (NULL: rk4, or as
				    base/ext) */
	const char *ext_name;
} method;

static const method PAPER = { "paper: rk4 h=0.001, cgs/0.5, 8 vectors", NULL, NULL, 0, 0.5, 0, 0,
			      0, NULL, NULL };
static const method FAST = { "fast (cvode): attractor shortcut (rk8pd 1e-11 maps, dopri5-exp 1e-8 "
			     "search), else cvode-block rtol 1e-8, cgs/10, 7 vectors + sum rule",
			     NULL, NULL, 1e-8, 10, 1, 0, 1, "cvode", "cvode-block" };
static const method NEW = { "fast (dopri5-exp): attractor shortcut (rk8pd 1e-11 maps, dopri5-exp "
			    "1e-8 search), else dopri5-exp-tangent rtol 1e-8, cgs/10, 7 vectors "
			    "+ sum rule", NULL, NULL, 1e-8, 10, 1, 0, 1, "dopri5-exp",
			    "dopri5-exp-tangent" };
/* the fast method the table compares (--fast cvode|dopri5-exp) */
static const method *fast = &NEW;

/* A row's answer, from either path. */
typedef struct {
	double ex[NE], se[NE], tol[NE];
	int orbit;               /* SS_ORBIT_*: how the fast method got it */
	ss_lyap_result *lyap;    /* the time average's, when it ran */
} answer;

static void
answer_free(answer *a)
{
	if (a)
		ss_lyap_result_free(a->lyap);
	free(a);
}

static ss_lyap_result *run_average(const method *m, double v0, double T, double t_tr,
				   double *cpu);

/* The fast method's attractor shortcut, `lyapunov`'s (ss_lyap_job_search
 * with ss_lyap_job_default's settings and the search's rtol); NULL when it
 * found nothing (or failed, with a message). */
static answer *
run_orbit(double v0, double T, double t_tr, double rtol, double *cpu)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = v0;
	ss_lyap_job job;
	ss_lyap_job_default(&job);
	job.cfg.rtol = rtol;
	job.spec.t_total = T;
	job.spec.t_transient = t_tr;
	double y0[NE] = { 0 };
	ss_orbit_result *r = NULL;
	char msg[2048];
	double c0 = bench_thread_cpu();
	int st = ss_lyap_job_check(&job, msg, sizeof msg);
	if (st == SS_SUCCESS)
		st = ss_lyap_job_search(&job, &p, y0, &r, msg, sizeof msg);
	*cpu = bench_thread_cpu() - c0;
	answer *a = NULL;
	if (st != SS_SUCCESS)
		fprintf(stderr, "V0 = %g, attractor search: %s\n", v0, msg);
	else if (r->kind != SS_ORBIT_NONE && (a = calloc(1, sizeof *a))) {
		for (int i = 0; i < NE; i++) {
			a->ex[i] = r->exponents[i];
			a->se[i] = r->error[i];
			a->tol[i] = r->tolerance[i];
		}
		a->orbit = r->kind;
	}
	ss_orbit_result_free(r);
	return a;
}

static answer *
run(const method *m, double v0, double T, double t_tr, double *cpu)
{
	double c_orbit = 0;
	if (m->attractor) {
		answer *a = run_orbit(v0, T, t_tr, m->rtol, &c_orbit);
		if (a) {
			*cpu = c_orbit;
			return a;
		}
	}
	ss_lyap_result *r = run_average(m, v0, T, t_tr, cpu);
	*cpu += c_orbit;
	if (!r)
		return NULL;
	answer *a = calloc(1, sizeof *a);
	if (!a) {
		ss_lyap_result_free(r);
		return NULL;
	}
	for (int i = 0; i < NE; i++) {
		a->ex[i] = r->exponents[i];
		a->se[i] = r->se[i];
		a->tol[i] = r->tolerance[i];
	}
	a->orbit = SS_ORBIT_NONE;
	a->lyap = r;
	return a;
}

static ss_lyap_result *
run_average(const method *m, double v0, double T, double t_tr, double *cpu)
{
	ss_params p;
	ss_params_default(&p);
	p.v0 = v0;
	ss_system sys = ss_model_system(&p);
	ss_stepper_config cfg;
	ss_stepper_config_default(&cfg);
	if (m->rtol > 0)
		cfg.rtol = m->rtol;
	ss_lyap_spec sp;
	ss_lyap_spec_default(&sp, NE);
	sp.t_total = T;
	sp.t_transient = t_tr;
	sp.dt_ortho = m->dt;
	sp.last_from_trace = m->last_trace;
	const ss_stepper_type *base = m->base ? m->base : ss_stepper_rk4;
	const ss_stepper_type *ext = m->ext ? m->ext : base;
	if (m->base_name) {
		base = ss_stepper_type_by_name(m->base_name);
		ext = ss_stepper_type_by_name(m->ext_name);
	}
	double y0[NE] = { 0 };
	ss_lyap_result *r = NULL;
	char msg[2048];
	double c0 = bench_thread_cpu();
	int st = ss_lyapunov_compute(base, ext, &cfg, &sys, m->dense ? NULL : ss_model_tangent,
				     &sp, 0, y0, NULL, NULL, &r, msg, sizeof msg);
	*cpu = bench_thread_cpu() - c0;
	if (st != SS_SUCCESS)
		fprintf(stderr, "V0 = %g, %s: %s\n", v0, m->name, msg);
	return r;
}

typedef struct {
	int chaotic_only;       /* the four chaotic rows only (--chaotic) */
	double frac;            /* the paper method's share of T (1: full) */
	answer *res[2][NROWS];
	double cpu[2][NROWS];
	size_t next;
	pthread_mutex_t lock;
} table_state;

static double
row_T(size_t r)
{
	return V0S[r] == 0.03 ? 5e5 : 1e5;
}

static double
row_transient(size_t r)
{
	return V0S[r] == 0.005 ? 3e5 : 1e4;
}

static void *
table_worker(void *data)
{
	table_state *s = data;
	for (;;) {
		pthread_mutex_lock(&s->lock);
		size_t i = s->next++;
		pthread_mutex_unlock(&s->lock);
		if (i >= 2 * NROWS)
			return NULL;
		/* the long paper runs first, so the two threads end together;
		 * within each method longest first */
		int which = i < NROWS ? 0 : 1;
		size_t r = (table_order ? ORDER_TABLE : which ? ORDER_FAST : ORDER_PAPER)[i % NROWS];
		double T = row_T(r) * (which == 0 ? s->frac : 1);
		double cpu;
		/* subset: the transient shrinks with T, so that the paper method's
		 * cost (linear in the time integrated: a fixed step) extrapolates
		 * by 1 / frac as a whole */
		double t_tr = row_transient(r) * (which == 0 ? s->frac : 1);
		if (s->chaotic_only && !CHAOTIC[r])
			continue;
		answer *res = run(which == 0 ? &PAPER : fast, V0S[r], T, t_tr, &cpu);
		pthread_mutex_lock(&s->lock);
		s->res[which][r] = res;
		s->cpu[which][r] = cpu;
		fprintf(stderr, "  V0 = %-5g %-5s T = %-7g %7.1f s cpu %s\n", V0S[r],
			which ? "fast" : "paper", T, cpu,
			!res ? "FAILED" : res->orbit == SS_ORBIT_PERIODIC ? "(periodic orbit)"
			: res->orbit == SS_ORBIT_FIXED_POINT ? "(fixed point)" : "(time average)");
		pthread_mutex_unlock(&s->lock);
	}
}

static const char *
how(const answer *b)
{
	static char buf[96];
	if (b->orbit == SS_ORBIT_PERIODIC)
		return "periodic orbit (Floquet)";
	if (b->orbit == SS_ORBIT_FIXED_POINT)
		return "fixed point (eigenvalues)";
	snprintf(buf, sizeof buf, "time average (%s)", fast->ext_name);
	return buf;
}

/* The wall time 2 free cores would take for rows costing cpu[] handed out in
 * the order ord (each row to the thread that comes free first): the measured
 * wall time under load, with other jobs on the cores, is longer. */
static double
makespan(const double cpu[NROWS], const size_t ord[NROWS], int chaotic_only)
{
	double th[2] = { 0, 0 };
	for (size_t i = 0; i < NROWS; i++) {
		size_t r = ord[i];
		if (chaotic_only && !CHAOTIC[r])
			continue;
		int t = th[1] < th[0];
		th[t] += cpu[r];
	}
	return fmax(th[0], th[1]);
}

/* The fast table alone on 2 threads: its own wall time and each row's CPU
 * (--fast-only prints only this). */
static double
fast_alone(table_state *f, int chaotic_only)
{
	memset(f, 0, sizeof *f);
	f->frac = 0;
	f->chaotic_only = chaotic_only;
	f->next = NROWS;   /* fast items only */
	pthread_mutex_init(&f->lock, NULL);
	pthread_t th[2];
	double w1 = bench_wall_now();
	for (int i = 0; i < 2; i++)
		pthread_create(&th[i], NULL, table_worker, f);
	for (int i = 0; i < 2; i++)
		pthread_join(th[i], NULL);
	return bench_wall_now() - w1;
}

static int
fast_only(int chaotic_only)
{
	table_state f;
	double w_fast = fast_alone(&f, chaotic_only);
	printf("\nTable 1 at the paper's settings (T = 1e5, 5e5 at V0 = 0.03)%s, the fast method "
	       "alone on 2 threads (%s)\n  %s\n\n", chaotic_only ? ", its chaotic rows" : "",
	       table_order ? "rows in table order" : "rows longest first", fast->name);
	printf("  V0      cpu fast   fast by\n");
	double cf = 0;
	int failed = 0;
	for (size_t r = 0; r < NROWS; r++) {
		if (chaotic_only && !CHAOTIC[r])
			continue;
		if (!f.res[1][r]) {
			failed = 1;
			continue;
		}
		cf += f.cpu[1][r];
		printf("  %-6g %9.1f s   %s\n", V0S[r], f.cpu[1][r], how(f.res[1][r]));
	}
	printf("\n  total  %9.1f s of CPU, %.1f s of wall time on 2 threads\n", cf, w_fast);
	printf("  wall time on 2 free cores from the rows' CPU: %.1f s longest first, %.1f s in "
	       "table order\n", makespan(f.cpu[1], ORDER_FAST, chaotic_only),
	       makespan(f.cpu[1], ORDER_TABLE, chaotic_only));
	for (size_t r = 0; r < NROWS; r++)
		answer_free(f.res[1][r]);
	return failed;
}

static int
table(double frac, int chaotic_only)
{
	table_state s;
	memset(&s, 0, sizeof s);
	s.frac = frac;
	s.chaotic_only = chaotic_only;
	pthread_mutex_init(&s.lock, NULL);
	double w0 = bench_wall_now();
	pthread_t th[2];
	for (int i = 0; i < 2; i++)
		pthread_create(&th[i], NULL, table_worker, &s);
	for (int i = 0; i < 2; i++)
		pthread_join(th[i], NULL);
	double w_all = bench_wall_now() - w0;
	/* the fast table alone on 2 threads: its own wall time */
	table_state f;
	double w_fast = fast_alone(&f, chaotic_only);

	printf("\nTable 1 at the paper's settings (T = 1e5, 5e5 at V0 = 0.03)%s, %s\n",
	       chaotic_only ? ", its chaotic rows" : "",
	       frac < 1 ? "the paper method on a subset, extrapolated" : "both methods in full");
	printf("  %s\n  %s\n\n", PAPER.name, fast->name);
	printf("  max |dev|: the largest |lambda_paper - lambda_fast| over lambda_1..8 (8: the sum "
	       "rule's) in units of\n  3 combined standard errors (chaotic rows) or of the combined "
	       "zero bands (the others): <= 1 is the same;\n  d_trJ: the mean divergence <tr J>'s "
	       "difference in combined standard errors (chaotic rows)\n\n");
	printf("  cpu fast: beside the paper's method (the ratio's); alone: the fast table alone\n\n");
	printf("  V0      cpu paper   cpu fast   ratio   alone   max |dev|          d_trJ   fast by\n");
	double cp = 0, cf = 0, ca = 0;
	int all_same = 1;
	for (size_t r = 0; r < NROWS; r++) {
		if (chaotic_only && !CHAOTIC[r])
			continue;
		ss_lyap_result *a = s.res[0][r] ? s.res[0][r]->lyap : NULL;
		answer *b = s.res[1][r];
		if (!a || !b) {
			fprintf(stderr, "bench_lyapunov: V0 = %g failed (see above)\n", V0S[r]);
			return 1;
		}
		double cpu_p = s.cpu[0][r] / frac, cpu_f = s.cpu[1][r];
		cp += cpu_p;
		cf += cpu_f;
		ca += f.cpu[1][r];
		double worst = 0;
		int worst_i = 0;
		if (frac >= 1) {
			for (int i = 0; i < NE; i++) {
				double xa = i == NE - 1 ? a->last_from_trace : a->exponents[i];
				double sa = i == NE - 1 ? a->last_from_trace_se : a->se[i];
				double tol = CHAOTIC[r] ? 3 * hypot(sa, b->se[i])
							: hypot(a->tolerance[i], b->tol[i]);
				double dv = fabs(xa - b->ex[i]) / tol;
				if (dv > worst) {
					worst = dv;
					worst_i = i + 1;
				}
			}
			all_same &= worst <= 1;
			char dtr[32] = "";
			if (b->lyap)
				snprintf(dtr, sizeof dtr, "%+6.2f", (b->lyap->mean_div - a->mean_div)
					 / hypot(b->lyap->mean_div_se, a->mean_div_se));
			printf("  %-6g %9.1f s %9.1f s %7.1f %5.1f s   %.2f (lambda_%d)%s %8s   %s\n",
			       V0S[r], cpu_p, cpu_f, cpu_p / cpu_f, f.cpu[1][r], worst, worst_i,
			       worst <= 1 ? "        " : " DIFFERS", dtr, how(b));
		} else {
			printf("  %-6g %9.1f s %9.1f s %7.1f %5.1f s   (not compared: subset)   %s\n",
			       V0S[r], cpu_p, cpu_f, cpu_p / cpu_f, f.cpu[1][r], how(b));
		}
	}
	printf("\n  total  %9.1f s %9.1f s %7.1f %5.1f s   CPU ratio paper / fast\n", cp, cf,
	       cp / cf, ca);
	printf("  wall time of the fast table alone on 2 threads (%s): %.1f s\n",
	       table_order ? "rows in table order" : "rows longest first", w_fast);
	printf("  wall time on 2 free cores from the rows' CPU alone: %.1f s longest first, %.1f s "
	       "in table order\n", makespan(f.cpu[1], ORDER_FAST, chaotic_only),
	       makespan(f.cpu[1], ORDER_TABLE, chaotic_only));
	printf("  wall time of this run: %.1f s\n", w_all + w_fast);
	if (frac >= 1) {
		printf("  exponents: %s\n", all_same ? "the same within error bars in every row"
			       : "DIFFER in a row (see above)");
		printf("\n  lambda_8 (log2 units): paper method QR | paper sum rule | fast sum rule\n");
		for (size_t r = 0; r < NROWS; r++)
			if (!chaotic_only || CHAOTIC[r])
				printf("  %-6g %9.2f %12.2f %12.2f\n", V0S[r],
				       s.res[0][r]->lyap->exponents[NE - 1] / M_LN2,
				       s.res[0][r]->lyap->last_from_trace / M_LN2,
				       s.res[1][r]->ex[NE - 1] / M_LN2);
	}
	for (size_t r = 0; r < NROWS; r++) {
		answer_free(s.res[0][r]);
		answer_free(s.res[1][r]);
		answer_free(f.res[1][r]);
	}
	return 0;
}

/* The ways to compute the spectrum, per unit time, at V0 = 0.002 (chaotic:
 * the most sticking, the hardest) over T = 2000 after 1000. */
static int
methods(void)
{
	static const struct {
		const char *name;
		method m;
		int block;   /* the tangent on cvode's tangent type (its block solver) */
	} M[] = {
		{ "rk4 h=0.001, cgs/0.5, 8 vectors, dense J v (generic)",
		  { "", NULL, NULL, 0, 0.5, 0, 1, 0, NULL, NULL }, 0 },
		{ "rk4 h=0.001, cgs/0.5, 8 vectors, structured J v (paper)",
		  { "", NULL, NULL, 0, 0.5, 0, 0, 0, NULL, NULL }, 0 },
		{ "rk4 h=0.001, cgs/0.5, 7 vectors + sum rule",
		  { "", NULL, NULL, 0, 0.5, 1, 0, 0, NULL, NULL }, 0 },
		{ "cvode dense solver, rtol 1e-8, cgs/0.5, 8 vectors (a restart each 0.5)",
		  { "", NULL, NULL, 1e-8, 0.5, 0, 0, 0, NULL, NULL }, 0 },
		{ "cvode dense solver, rtol 1e-8, cgs/10, 7 vectors + sum rule",
		  { "", NULL, NULL, 1e-8, 10, 1, 0, 0, NULL, NULL }, 0 },
		{ "cvode-block, rtol 1e-8, cgs/0.5, 8 vectors",
		  { "", NULL, NULL, 1e-8, 0.5, 0, 0, 0, NULL, NULL }, 1 },
		{ "cvode-block, rtol 1e-7, cgs/50, 7 vectors + sum rule",
		  { "", NULL, NULL, 1e-7, 50, 1, 0, 0, NULL, NULL }, 1 },
		{ "cvode-block, rtol 1e-6, cgs/10, 7 vectors + sum rule",
		  { "", NULL, NULL, 1e-6, 10, 1, 0, 0, NULL, NULL }, 1 },
		{ "cvode-block, rtol 1e-6, cgs/50, 7 vectors + sum rule",
		  { "", NULL, NULL, 1e-6, 50, 1, 0, 0, NULL, NULL }, 1 },
		{ "cvode-block, rtol 1e-8, cgs/10, 7 vectors + sum rule (fast until issue 16)",
		  { "", NULL, NULL, 1e-8, 10, 1, 0, 0, NULL, NULL }, 1 },
		{ "dopri5-exp-tangent, rtol 1e-8, cgs/10, 7 vectors + sum rule",
		  { "", NULL, NULL, 1e-8, 10, 1, 0, 0, "dopri5-exp", "dopri5-exp-tangent" }, 0 },
		{ "expo5-tangent, rtol 1e-8, cgs/10, 7 vectors + sum rule",
		  { "", NULL, NULL, 1e-8, 10, 1, 0, 0, "expo5", "expo5-tangent" }, 0 },
	};
	printf("Cost of the spectrum at V0 = 0.002, T = 2000 after a transient of 1000\n\n");
	printf("  %-72s %9s %9s %9s %8s\n", "method", "cpu", "ms/tau", "steps", "lambda_1");
	for (size_t i = 0; i < sizeof M / sizeof M[0]; i++) {
		method m = M[i].m;
		m.name = M[i].name;
		if (m.rtol > 0) {
			m.base = ss_stepper_cvode;
			m.ext = M[i].block ? ss_stepper_type_tangent(ss_stepper_cvode) : ss_stepper_cvode;
		}
		double cpu, T = 2000;
		ss_lyap_result *r = run_average(&m, 0.002, T, 1000, &cpu);
		if (!r)
			return 1;
		printf("  %-72s %8.2fs %9.3f %9ld %+8.4f\n", m.name, cpu, 1e3 * cpu / (T + 1000),
		       r->stats.steps + r->transient_stats.steps, r->exponents[0]);
		ss_lyap_result_free(r);
	}
	return 0;
}

int
main(int argc, char **argv)
{
	int a = 1, chaotic = 0, alone = 0;
	double frac = 1.0;
	if (argc > 1 && strcmp(argv[1], "--methods") == 0)
		return methods();
	for (; a < argc; a++) {
		if (strcmp(argv[a], "--chaotic") == 0) {
			chaotic = 1;
		} else if (strcmp(argv[a], "--fast-only") == 0) {
			alone = 1;
		} else if (strcmp(argv[a], "--order") == 0 && a + 1 < argc) {
			a++;
			if (strcmp(argv[a], "table") == 0)
				table_order = 1;
			else if (strcmp(argv[a], "longest") == 0)
				table_order = 0;
			else
				break;
		} else if (strcmp(argv[a], "--fast") == 0 && a + 1 < argc) {
			a++;
			if (strcmp(argv[a], "cvode") == 0)
				fast = &FAST;
			else if (strcmp(argv[a], "dopri5-exp") == 0)
				fast = &NEW;
			else
				break;
		} else if (strcmp(argv[a], "--subset") == 0 && a + 1 < argc) {
			frac = atof(argv[++a]);
			if (!(frac > 0 && frac <= 1)) {
				fprintf(stderr, "bench_lyapunov: --subset: expected a fraction in (0, 1], "
					"got '%s'\n", argv[a]);
				return 2;
			}
		} else {
			break;
		}
	}
	if (a < argc) {
		fprintf(stderr, "Usage: bench_lyapunov [--chaotic] [--fast cvode|dopri5-exp] "
			"[--order longest|table] [--subset F | --fast-only] | --methods\n");
		return 2;
	}
	return alone ? fast_only(chaotic) : table(frac, chaotic);
}
