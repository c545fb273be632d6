/* table1_scene.c -- the Table 1 scene of `stickslip reproduce`: the
 * Lyapunov spectrum at the paper's 12 values of V0, set beside the
 * published values (data/table1.csv, as printed), with the deviation of
 * each in units of our error bar and a verdict per value and per row.
 *
 * Runs, per row, from zero initial conditions (the paper's), transient 1e4:
 *   paper scale  the paper's method: RK4 h = 0.001, classical Gram-Schmidt
 *                every 0.5, all 8 exponents from the QR, T = 1e5 (5e5 for
 *                V0 = 0.03, as the paper); lambda_8 also by the sum rule.
 *   quick scale  the fast method (bench/bench_lyapunov.c: the same exponents
 *                within error bars; `lyapunov`'s default time average,
 *                lyap_default_method): dopri5-exp (dopri5-exp-tangent), rtol
 *                1e-8, 7 vectors every 10 and lambda_8 by the sum rule, at the
 *                paper's T, 1e5, on every row (the paper ran 5e5 at V0 = 0.03,
 *                whose Floquet exponents the attractor search gives exactly;
 *                at 5e5 our zero bands there, ~1e-5, are ten times finer than
 *                the printed lambda_6's distance from them): at T = 1e4 the batch
 *                means of V0 = 0.01 are 3.5x too small an error bar (its
 *                episodes of ~1e4 in a second regime, docs/table1.md "How far
 *                the error bars go"), so its verdict at 1e4 was the luck of
 *                the window (lambda_7 "differs unexplained" by 5.3 of them on
 *                one build and agreed on another), and the fast method costs
 *                ~5 s a row at 1e5.  dt = 10 keeps the spread of the 7
 *                vectors within an interval, (lambda_1 - lambda_7) dt, at
 *                most 6 (at V0 = 0.05; ~1 on the moving rows), far from the
 *                rounding limit ~30: dt = 50 at V0 = 0.05 reaches 31 and
 *                biases lambda_7 by 0.3 %.
 * plus a single-precision check of lambda_8 (RK4, Gram-Schmidt every 0.5 in
 * float: ss_ortho_qr), T = 1e4 after 1e4 (paper) or 500 after 1000 (quick),
 * and the attractor shortcut (`lyapunov --attractor auto`: the exact
 * exponents of a stable fixed point or periodic orbit reached within the
 * same transient + T, T at least the paper's 1e5 as `lyapunov`'s default;
 * none on the chaotic rows), reported beside.
 * V0 = 0.005 gets a transient of 3e5 instead of 1e4: from zero initial
 * conditions its motion is chaotic for ~1e5 time units before it settles
 * on the periodic orbit the paper reports (README, "Lyapunov spectra").
 * Rows run on two threads (this machine has 2 cores).
 *
 * The comparison is in the table's units, log2 per unit of tau (README):
 * x = lambda / ln 2, sigma = se / ln 2, b = zero band / ln 2, p the printed
 * value with d decimals, u = 10^-d.  Value verdicts:
 *   agrees   |x - p| <= sqrt(2) b + u / 2: within the error bars of two
 *            estimates of the same quantity at the same T (the paper's is
 *            taken to be as uncertain as ours: its method and T are ours),
 *            plus the rounding of the printed value;
 *   close    within a further 5 u: beyond the error bars but within five
 *            units of the last printed digit;
 *   differs  otherwise.
 * Row verdict: "reproduces" when lambda_1..7 all agree, "reproduces to the
 * printed digits" when none differs, else "differs" naming the values;
 * lambda_8 is judged on its own (the published lambda_8 is a rounding
 * floor, not a rate: see the single-precision check).
 */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_io.h"
#include "lyap_cli.h"
#include "opts.h"
#include "run.h"

#define NROWS 12
#define NE SS_MODEL_DIM

/* Table 1 as printed (data/table1.csv holds the same text; the test
 * tests/python/test_lyapunov.py checks that they agree). */
static const struct {
	const char *v0, *claim;
	const char *val[NE];
} published[NROWS] = {
	{ "0.001", "chaotic", { "0.0174", "0.0070", "0.0020", "0.0007", "0.0000", "-0.0007", "-0.0044", "-44.79" } },
	{ "0.002", "chaotic", { "0.0214", "0.0081", "0.0028", "0.0006", "0.0000", "-0.0014", "-0.0010", "-43.97" } },
	{ "0.004", "chaotic", { "0.0161", "0.0054", "0.0014", "0.0001", "-0.0021", "-0.0086", "-0.0324", "-43.11" } },
	{ "0.005", "periodic", { "0.0000", "-0.0024", "-0.0025", "-0.0028", "-0.0031", "-0.0118", "-0.0121", "-38.59" } },
	{ "0.01", "chaotic", { "0.0060", "0.0012", "0.0000", "-0.0021", "-0.0051", "-0.0091", "-0.0193", "-36.20" } },
	{ "0.015", "periodic", { "0.0000", "-0.0012", "-0.0039", "-0.0041", "-0.0164", "-0.0168", "-0.0416", "-28.03" } },
	{ "0.02", "periodic", { "0.0000", "-0.0013", "-0.0013", "-0.0095", "-0.0102", "-0.0240", "-0.0246", "-29.77" } },
	{ "0.025", "periodic", { "0.0000", "-0.0027", "-0.0027", "-0.0033", "-0.0082", "-0.0210", "-0.1094", "-16.15" } },
	{ "0.03", "periodic", { "0.00000", "-0.00003", "-0.00238", "-0.01311", "-0.01674", "-0.03976", "-0.15922", "-13.035" } },
	{ "0.032", "periodic", { "0.0000", "-0.0010", "-0.0045", "-0.078", "-0.0250", "-0.0272", "-0.1146", "-10.07" } },
	{ "0.04", "fixed point", { "-0.0011", "-0.0011", "-0.0067", "-0.0067", "-0.0148", "-0.0149", "-0.266", "-0.266" } },
	{ "0.05", "fixed point", { "-0.0035", "-0.0035", "-0.0188", "-0.0188", "-0.0638", "-0.0638", "-0.899", "-0.899" } },
};

/* The transient: 1e4 (where Fig. 2's window starts), 3e5 for 0.005, whose
 * chaotic transient lasted 6.5e4 (RK4, h = 0.001) and 9.5e4 (CVODE, rtol
 * 1e-6) time units from the zero state in our runs.  Over 20 states 1e-13
 * apart it lasted from 8.5e3 to 2.3e5, and 3 were still chaotic at 3e5
 * (README, "What Table 1 is"): 3e5 is ~2.3 mean lifetimes, so a state
 * other than zero (or a build whose roundings differ) may still be chaotic
 * there; the half-window term of the zero band (and the row's verdict)
 * shows it when it is. */
static double
row_transient(size_t r)
{
	return strcmp(published[r].v0, "0.005") == 0 ? 3e5 : 1e4;
}

enum { V_AGREE = 0, V_CLOSE = 1, V_DIFFERS = 2 };
static const char *const verdict_names[] = { "agrees", "close", "differs" };

typedef struct {
	int paper;
	/* results, per row */
	ss_lyap_result *main[NROWS], *single[NROWS];
	ss_orbit_result *orbit[NROWS];
	double cpu[NROWS], cpu_single[NROWS], cpu_orbit[NROWS];
	int code[NROWS];
	/* the work items (ss_pool.h): i < NROWS is row i's main run, NROWS + i
	 * its single-precision check, 2 NROWS + i its attractor search */
	int stop;
	pthread_mutex_t lock;
	int quiet;
	size_t order[3 * NROWS];   /* the pool's i-th item is order[i]: make_order */
} scene_state;

static size_t
row_of(const char *v0)
{
	for (size_t r = 0; r < NROWS; r++)
		if (strcmp(published[r].v0, v0) == 0)
			return r;
	return 0;
}

/* The order the two threads take the items in: the longest first, so that
 * the last ones to start are short and both threads end together (the
 * LPT schedule; table order left the longest, V0 = 0.03's search at the
 * quick scale or its 5e5 run at the paper's, to start late and end alone).
 * Longest, as measured: the paper's scale V0 = 0.03's run (5e5 after
 * 1e4), then 0.005's (1e5 after 3e5), the other runs, the single-precision
 * checks, the searches; the quick scale V0 = 0.03's search (~8 s of CPU:
 * its 88-crossing orbit), 0.005's run, the other runs, the searches of
 * 0.032 and 0.025 (~2.6 and 1.4 s), the other searches, the checks. */
static void
make_order(scene_state *s)
{
	const size_t S = 2 * NROWS;   /* the searches' first item */
	size_t lead[2], nl = 0, n = 0;
	if (s->paper) {
		lead[nl++] = row_of("0.03");
		lead[nl++] = row_of("0.005");
	} else {
		lead[nl++] = S + row_of("0.03");
		lead[nl++] = row_of("0.005");
	}
	int taken[3 * NROWS] = { 0 };
	for (size_t i = 0; i < nl; i++) {
		s->order[n++] = lead[i];
		taken[lead[i]] = 1;
	}
	/* then the runs; at the quick scale the searches (the long ones first)
	 * before the checks, at the paper's the checks before the searches */
	size_t rest[3 * NROWS + 2], nr = 0;   /* the two long searches twice */
	for (size_t r = 0; r < NROWS; r++)
		rest[nr++] = r;
	if (s->paper) {
		for (size_t r = 0; r < NROWS; r++)
			rest[nr++] = NROWS + r;
	}
	if (!s->paper) {
		rest[nr++] = S + row_of("0.032");
		rest[nr++] = S + row_of("0.025");
	}
	for (size_t r = 0; r < NROWS; r++)
		rest[nr++] = S + r;
	if (!s->paper) {
		for (size_t r = 0; r < NROWS; r++)
			rest[nr++] = NROWS + r;
	}
	for (size_t i = 0; i < nr; i++)
		if (!taken[rest[i]]) {
			s->order[n++] = rest[i];
			taken[rest[i]] = 1;
		}
	if (n != 3 * NROWS)   /* every item once, or the table's own order */
		for (size_t i = 0; i < 3 * NROWS; i++)
			s->order[i] = i;
}

static void
make_job(const scene_state *s, size_t r, int single, lyap_job *job)
{
	memset(job, 0, sizeof *job);
	ss_params_default(&job->params);
	job->params.v0 = atof(published[r].v0);
	ss_stepper_config_default(&job->cfg);
	ss_lyap_spec_default(&job->spec, NE);
	job->spec.t_transient = row_transient(r);
	int is03 = strcmp(published[r].v0, "0.03") == 0;
	if (single) {
		lyap_method_parse("rk4", &job->method);
		job->spec.single_precision = 1;
		/* lambda_8's floor needs only the statistics of sticking: short
		 * at the quick scale (0.005's is then that of its transient) */
		job->spec.t_total = s->paper ? 1e4 : 500;
		if (!s->paper)
			job->spec.t_transient = 1000;
	} else if (s->paper) {
		lyap_method_parse("rk4", &job->method);
		job->spec.t_total = is03 ? 5e5 : 1e5;
	} else {
		lyap_default_method(job, &job->cfg);
		job->attractor = 0;   /* the search runs on its own (item 2 NROWS + r) */
		job->spec.t_total = 1e5;
	}
	job->label = published[r].v0;
}

/* Work item i (ss_pool_compute_fn): each writes only its own slots of the
 * state; a failure is kept in code[r] and stops the hand-out through the
 * pool's stop hook (scene_stopped), so the rows under way finish. */
static int
compute_item(size_t i, double *rec, char *msg, ss_pool_poll_fn poll, void *poll_data,
	     void *data)
{
	scene_state *s = data;
	(void)msg; (void)poll; (void)poll_data;
	i = s->order[i];
	rec[0] = (double)i;
	{
		size_t r = i % NROWS;
		int single = i >= NROWS && i < 2 * NROWS;
		lyap_job job;
		make_job(s, r, single, &job);
		ss_lyap_result *res = NULL;
		double cpu = 0;
		if (i >= 2 * NROWS) {
			/* the attractor shortcut, as `lyapunov` with its defaults
			 * (--attractor auto), over the transient + at least the
			 * paper's T = 1e5 (lyapunov's default) at either scale: the
			 * search stops when it finds the attractor or after
			 * quiet_time without a near-return (the chaotic rows: ~0.7 s
			 * each), so the window costs only where an orbit is reached
			 * late -- V0 = 0.02's cycle, approached with a multiplier
			 * 0.995 a return, is found at tau = 4.97e4, beyond the quick
			 * time average's 2e4 */
			if (job.spec.t_total < 1e5)
				job.spec.t_total = 1e5;
			lyap_attractor_defaults(&job);   /* lyapunov's: 1e-11, 400, 5000, 5e7 */
			job.attractor = 1;
			ss_orbit_result *o = NULL;
			int code = lyap_orbit_run(&job, &o, &cpu);
			pthread_mutex_lock(&s->lock);
			s->orbit[r] = o;
			s->cpu_orbit[r] = cpu;
			if (code != EXIT_OK) {
				s->code[r] = code;
				s->stop = 1;
			} else if (!s->quiet) {
				fprintf(stderr, "  table1: V0 = %s attractor search done in %.1f s cpu: %s\n",
					published[r].v0, cpu, ss_orbit_kind_name(o->kind));
			}
			pthread_mutex_unlock(&s->lock);
			return 0;
		}
		int code = lyap_job_run(&job, &res, &cpu);
		pthread_mutex_lock(&s->lock);
		if (single) {
			s->single[r] = res;
			s->cpu_single[r] = cpu;
		} else {
			s->main[r] = res;
			s->cpu[r] = cpu;
		}
		if (code != EXIT_OK) {
			s->code[r] = code;
			s->stop = 1;
		} else if (!s->quiet) {
			fprintf(stderr, "  table1: V0 = %s %s done in %.1f s cpu: lambda_1 = %+.5f, "
				"lambda_8 = %+.4g (log2 units: %+.5f, %+.4g)\n", published[r].v0,
				single ? "single-precision check" : job.method.name, cpu,
				res->exponents[0], res->exponents[NE - 1], res->exponents[0] / M_LN2,
				res->exponents[NE - 1] / M_LN2);
		}
		pthread_mutex_unlock(&s->lock);
	}
	return 0;
}

static int
scene_stopped(void *data)
{
	scene_state *s = data;
	pthread_mutex_lock(&s->lock);
	int stop = s->stop;
	pthread_mutex_unlock(&s->lock);
	return stop;
}

/* A finished item: nothing to store (compute_item did); a failure ends the
 * hand-out at once. */
static int
item_done(const double *rec, const char *msg, void *data)
{
	(void)rec; (void)msg;
	return scene_stopped(data) ? SS_POOL_STOPPED : 0;
}

static int
decimals(const char *text)
{
	const char *dot = strchr(text, '.');
	return dot ? (int)strlen(dot + 1) : 0;
}

static int
value_verdict(double x, double band, double p, int d)
{
	double u = pow(10, -d), tol = sqrt(2) * band + u / 2, dev = fabs(x - p);
	return dev <= tol ? V_AGREE : dev <= tol + 5 * u ? V_CLOSE : V_DIFFERS;
}

static const char *
class_of(int kind)
{
	switch (kind) {
	case SS_LYAP_CHAOTIC:
	case SS_LYAP_HYPERCHAOTIC: return "chaotic";
	case SS_LYAP_PERIODIC: return "periodic";
	case SS_LYAP_QUASI_PERIODIC: return "quasi-periodic";
	default: return "fixed point";
	}
}

/* V0's unit, the model's (ss_params_units). */
static const char *
v0_units(void)
{
	for (size_t i = 0; i < ss_params_count(); i++)
		if (strcmp(ss_params_name(i), "v0") == 0)
			return ss_params_units(i);
	return "1/tau";   /* not reached: the model has v0 */
}

static int
write_file(const scene_state *s, const char *path, const char *command_line)
{
	char err[1024];
	ss_h5out *h = ss_h5out_create(path, err, sizeof err);
	if (!h) {
		opts_error("%s: %s", path, err);
		return EXIT_OUTPUT;
	}
	double v0[NROWS], pub[NROWS * NE], dec[NROWS * NE], ex[NROWS * NE], se[NROWS * NE];
	double band[NROWS * NE], dev[NROWS * NE], verd[NROWS * NE], div[NROWS], l8s[NROWS];
	double l8s_se[NROWS], l8qr[NROWS], l8s_verd[NROWS], tt[NROWS], ttr[NROWS], cpu[NROWS];
	double npos[NROWS], ky[NROWS], fpre[NROWS * NE], fpim[NROWS * NE];
	double akind[NROWS], aex[NROWS * NE], aerr[NROWS * NE], aper[NROWS], across[NROWS];
	double afound[NROWS], acpu[NROWS];
	char rowv[NROWS][256], cls[NROWS][96];
	const char *rowv_p[NROWS], *cls_p[NROWS], *claim_p[NROWS];
	for (size_t r = 0; r < NROWS; r++) {
		const ss_lyap_result *m = s->main[r], *g = s->single[r];
		v0[r] = atof(published[r].v0);
		div[r] = m->mean_div;
		tt[r] = m->t_end - m->t_start;
		ttr[r] = row_transient(r);
		cpu[r] = s->cpu[r];
		npos[r] = m->n_positive;
		ky[r] = m->ky_dim;
		/* lambda_8 by the QR when the run has all 8 vectors (paper) */
		l8qr[r] = s->paper ? m->exponents[NE - 1] : NAN;
		l8s[r] = g->exponents[NE - 1];
		l8s_se[r] = g->se[NE - 1];
		int nd = 0, nc = 0;
		char bad[200] = "";
		for (size_t i = 0; i < NE; i++) {
			size_t k = r * NE + i;
			double p = atof(published[r].val[i]);
			int d = decimals(published[r].val[i]);
			/* lambda_8: the sum-rule value, the rate (with 8 vectors the
			 * QR value is stored too, l8qr) */
			double x = i == NE - 1 ? m->last_from_trace : m->exponents[i];
			double sx = i == NE - 1 ? m->last_from_trace_se : m->se[i];
			pub[k] = p;
			dec[k] = d;
			ex[k] = x;
			se[k] = sx;
			band[k] = m->tolerance[i];
			dev[k] = (x / M_LN2 - p) / (sx / M_LN2);
			int v = value_verdict(x / M_LN2, m->tolerance[i] / M_LN2, p, d);
			verd[k] = v;
			if (i < NE - 1 && v == V_DIFFERS) {
				nd++;
				snprintf(bad + strlen(bad), sizeof bad - strlen(bad), "%slambda_%zu",
					 nd > 1 ? ", " : "", i + 1);
			} else if (i < NE - 1 && v == V_CLOSE) {
				nc++;
			}
		}
		double p8 = atof(published[r].val[NE - 1]);
		l8s_verd[r] = value_verdict(l8s[r] / M_LN2, s->single[r]->tolerance[NE - 1] / M_LN2,
					    p8, decimals(published[r].val[NE - 1]));
		const char *mine = class_of(m->kind);
		int same = strcmp(mine, published[r].claim) == 0;
		if (nd)
			snprintf(rowv[r], sizeof rowv[r], "differs (%s)", bad);
		else if (nc)
			snprintf(rowv[r], sizeof rowv[r], "reproduces to the printed digits (%d of "
				 "lambda_1..7 beyond our error bars)", nc);
		else
			snprintf(rowv[r], sizeof rowv[r], "reproduces (lambda_1..7 within error bars)");
		snprintf(cls[r], sizeof cls[r], "%s (%d positive, %d zero); paper: %s%s",
			 ss_lyap_kind_name(m->kind), m->n_positive, m->n_zero, published[r].claim,
			 same ? "" : " -- differs");
		rowv_p[r] = rowv[r];
		cls_p[r] = cls[r];
		const ss_orbit_result *o = s->orbit[r];
		akind[r] = o->kind;
		aper[r] = o->kind == SS_ORBIT_NONE ? NAN : o->period;
		across[r] = o->kind == SS_ORBIT_NONE ? NAN : (double)o->crossings;
		afound[r] = o->kind == SS_ORBIT_NONE ? NAN : o->t_found;
		acpu[r] = s->cpu_orbit[r];
		for (size_t i = 0; i < NE; i++) {
			aex[r * NE + i] = o->kind == SS_ORBIT_NONE ? NAN : o->exponents[i];
			aerr[r * NE + i] = o->kind == SS_ORBIT_NONE ? NAN : o->error[i];
		}
		claim_p[r] = published[r].claim;
		/* the equilibrium and its eigenvalues: at a stable one (0.04,
		 * 0.05) the exponents are their real parts; NaN if none is found
		 * from the zero guess */
		ss_params p;
		ss_params_default(&p);
		p.v0 = v0[r];
		ss_system sys = ss_model_system(&p);
		double y[NE] = { 0 };
		char msg[512];
		if (ss_fixed_point_solve(&sys, 0, y, NULL, NULL, NULL, msg, sizeof msg) != SS_SUCCESS
		    || ss_jacobian_eigenvalues(&sys, 0, y, fpre + r * NE, fpim + r * NE, msg,
					       sizeof msg) != SS_SUCCESS)
			for (size_t i = 0; i < NE; i++)
				fpre[r * NE + i] = fpim[r * NE + i] = NAN;
	}
	size_t d2[2] = { NROWS, NE };
	int e = 0;
	e |= ss_h5out_attr_string(h, "/", "kind", "table1");
	e |= ss_io_write_versions(h);
	e |= ss_h5out_attr_string(h, "/", "command_line", command_line);
	/* each dataset with its unit (docs/hdf5-layout.md); published: as
	 * printed, log2 per unit of tau */
#define D1(name, v, u) (e |= ss_h5out_dataset(h, "/table1/" name, v, NROWS), \
			e |= ss_h5out_units(h, "/table1/" name, u))
#define D2(name, v, u) (e |= ss_h5out_dataset_nd(h, "/table1/" name, 2, d2, v), \
			e |= ss_h5out_units(h, "/table1/" name, u))
	D1("v0", v0, v0_units());
	e |= ss_h5out_attr_strings(h, "/table1/v0", "verdict", rowv_p, NROWS);
	e |= ss_h5out_attr_strings(h, "/table1/v0", "classification", cls_p, NROWS);
	e |= ss_h5out_attr_strings(h, "/table1/v0", "paper_claim", claim_p, NROWS);
	D2("published", pub, "1/tau (log2)");
	D2("published_decimals", dec, "1");
	D2("exponents", ex, "1/tau");
	D2("stderr", se, "1/tau");
	D2("zero_band", band, "1/tau");
	D2("deviation_sigma", dev, "1");   /* in units of the error bar */
	D2("verdict", verd, "1");
	D1("mean_divergence", div, "1/tau");
	D2("fixed_point_eig_re", fpre, "1/tau");
	D2("fixed_point_eig_im", fpim, "1/tau");
	D1("lambda8_qr", l8qr, "1/tau");
	D1("lambda8_single", l8s, "1/tau");
	D1("lambda8_single_stderr", l8s_se, "1/tau");
	D1("lambda8_single_verdict", l8s_verd, "1");
	D1("n_positive", npos, "1");
	D1("kaplan_yorke_dimension", ky, "1");
	D1("t_total", tt, "tau");
	D1("t_transient", ttr, "tau");
	D1("cpu_seconds", cpu, "s");
	e |= ss_h5out_attr_strings(h, "/table1/verdict", "names", verdict_names, 3);
	D1("attractor_kind", akind, "1");
	static const char *const kind_meaning[] = {
		"0: none found (time average only), 1: stable fixed point, 2: stable periodic "
		"orbit (ss_orbit.h; `lyapunov --attractor auto`)"
	};
	e |= ss_h5out_attr_strings(h, "/table1/attractor_kind", "meaning", kind_meaning, 1);
	D2("attractor_exponents", aex, "1/tau");
	D2("attractor_error", aerr, "1/tau");
	D1("attractor_period", aper, "tau");
	D1("attractor_crossings", across, "1");
	D1("attractor_t_found", afound, "tau");
	D1("attractor_cpu_seconds", acpu, "s");
#undef D1
#undef D2
	lyap_job j0, j1;
	make_job(s, 0, 0, &j0);
	make_job(s, 0, 1, &j1);
	char settings[256];
	if (s->paper)
		snprintf(settings, sizeof settings, "rk4 h = %g, cgs every %g, 8 vectors, T = 1e5 "
			 "(5e5 at V0 = 0.03)", j0.cfg.h, j0.spec.dt_ortho);
	else
		snprintf(settings, sizeof settings, "%s (on the tangent system %s) rtol = %g atol = "
			 "%g, cgs every %g, 7 vectors + sum rule, T = 1e5",
			 j0.method.name, ss_stepper_type_name(j0.method.ext), j0.cfg.rtol, j0.cfg.atol,
			 j0.spec.dt_ortho);
	e |= ss_h5out_attr_string(h, "/table1", "settings", settings);
	e |= ss_h5out_attr_string(h, "/table1", "scale", s->paper ? "paper" : "quick");
	e |= ss_h5out_attr_string(h, "/table1", "units", "exponents, stderr, zero_band, "
			       "mean_divergence, lambda8_*: natural log per unit of tau; published: "
			       "as printed (log2 per unit of tau, see README)");
	e |= ss_h5out_attr_double(h, "/table1", "single_t_total", j1.spec.t_total);
	e |= ss_h5out_attr_double(h, "/table1", "single_t_transient", j1.spec.t_transient);
	e |= ss_h5out_attr_double(h, "/table1", "z", j0.spec.z);
	e |= ss_h5out_attr_double(h, "/table1", "close_units", 5);
	return run_commit(h, e, NULL, path);
}

int
table1_scene(const char *dir, int paper, int quiet, const char *command_line)
{
	scene_state s;
	memset(&s, 0, sizeof s);
	s.paper = paper;
	s.quiet = quiet;
	make_order(&s);
	pthread_mutex_init(&s.lock, NULL);
	if (!quiet)
		fprintf(stderr, "[Table 1] 12 rows and a single-precision check of lambda_8, "
			"on 2 threads: %s\n", paper ? "rk4 h = 0.001, cgs every 0.5, T = 1e5 (the "
			"paper's method; ~8 min on 2 cores)" : "dopri5-exp rtol 1e-8, T = 1e5 (~40 s)");
	ss_pool_spec f = {
		.n = 3 * NROWS, .rec_len = 1, .threads = 2, .compute = compute_item, .ctx = &s,
		.done = item_done, .data = &s, .stop = scene_stopped,
	};
	char msg[SS_POOL_MSG];
	int pr = ss_pool_run(&f, msg, sizeof msg);
	pthread_mutex_destroy(&s.lock);
	int code = EXIT_OK;
	if (pr < 0) {   /* no thread could start */
		opts_error("Table 1: %s", msg);
		code = EXIT_SOLVER;
	}
	for (size_t r = 0; r < NROWS && code == EXIT_OK; r++)
		if (s.code[r] != EXIT_OK)
			code = s.code[r];
	if (code == EXIT_OK) {
		char path[4096];
		snprintf(path, sizeof path, "%s/table1.h5", dir);
		code = write_file(&s, path, command_line);
	}
	for (size_t r = 0; r < NROWS; r++) {
		ss_lyap_result_free(s.main[r]);
		ss_lyap_result_free(s.single[r]);
		ss_orbit_result_free(s.orbit[r]);
	}
	return code;
}

void
table1_manifest_entry(FILE *f, const char *table_csv)
{
	fprintf(f, "    {\"kind\": \"table1\", \"id\": \"table1\", \"figure\": \"Table 1\", "
		"\"file\": \"table1.h5\", \"published\": \"%s\", \"paper_text\": \"The Lyapunov "
		"exponents for chosen V0 parameters have been computed using period Delta T of the "
		"Gram-Schmidt reorthonormalization equal to 0.5, along the trajectory of length "
		"10^5 (for V0 = 0.03 exceptionally 5 10^5) and after ignoring the initial motion, "
		"starting from the zero initial conditions.\"}", table_csv);
}
