/* ss_continue.h -- continuation: a branch of equilibria or of periodic
 * orbits followed through a parameter, its stability at every point, and
 * the points where that changes.
 *
 * Pseudo-arclength continuation (Keller 1977; Allgower & Georg,
 * "Introduction to Numerical Continuation Methods", ch. 2; the scheme of
 * AUTO and MatCont).  The unknowns are u = (x, p) in R^(m+1): x the state
 * (an equilibrium: m = n; a periodic orbit: its point on the section
 * without the section's own coordinate, m = n - 1) and p the parameter.
 * The branch is the curve F(u) = 0, F = f(x; p) for equilibria and
 * F = P^k(x; p) - x on the section for periodic orbits.  From a point u_j
 * with unit tangent t_j (the null vector of DF = [F_x F_p], oriented as
 * t_(j-1)) the predictor is u_j + ds t_j; Newton's method on
 *     F(u) = 0,  t_j . (u - u_j) = ds
 * (the bordered matrix [DF; t_j^T], regular at folds) corrects it.  A step
 * that does not converge within max_newton iterations, whose iterate moves
 * farther than ds from the predictor (where a branch would have turned by
 * more than 90 degrees: Newton has left it), or whose tangent
 * turns by more than 30 degrees (another branch came near), is retried at
 * half the step; below ds_min, or when the step has been halved more
 * than max_halvings times since a step last converged at the length it
 * was first tried at, the branch ends with a failure that says where and
 * why.  A step that converged in at most 3 iterations makes the next 1.5
 * times longer, up to ds_max.  The metric is Euclidean in (x, p):
 * give ds in the units of the state and the parameter together.
 *
 * Stability: the eigenvalues of f_x (equilibria; stable when every real
 * part is < 0) or the Floquet multipliers, the eigenvalues of DP, the
 * derivative of the k-th return map restricted to the section (periodic
 * orbits: the trivial multiplier 1 of the flow direction is not among
 * them; stable when every |mu| < 1).  Special points are detected as a
 * change of the number of unstable eigenvalues between two points and
 * located on the arc between them (the corrector at arclength s from u_j,
 * the test function min_i |Re lambda_i| (equilibria) or min_i ||mu_i| - 1|
 * (orbits), signed by whether the unstable count is still that of u_j,
 * driven to 0 by the Illinois secant method, one bisection every third
 * iteration) until the bracket in s is shorter than locate_tol; the
 * crossing eigenvalue (one that changed side between the bracket's ends,
 * not merely the one nearest the boundary: a multiplier near -1 that does
 * not cross must not name a fold) classifies it:
 *   fold            a real eigenvalue through 0 (a multiplier through +1)
 *                   with a turning point of p (the tangent's p component
 *                   changes sign on the arc); without one: a branch point
 *   Hopf            a complex pair through the imaginary axis (equilibria)
 *   period doubling a real multiplier through -1
 *   Neimark-Sacker  a complex pair of multipliers through the unit circle.
 * Error of a located parameter: the true crossing lies in the final
 * bracket, so |p - p*| <= locate_tol |t_p| + the corrector's error
 * (newton_tol), plus the error of the eigenvalues themselves (for orbits
 * the integration's, ~ 1e3 rtol of the maps, divided by |dmu/dp|).
 * A step whose unstable count changes by more than 2 is retried at half
 * length (two events in one step would be located as one), down to
 * 10 locate_tol: crossings closer than that are one point, whose
 * `changes` counts them (the sliding model's equilibria lose stability
 * by all four pairs at once, where fk'(V0) = 0 removes the only damping).
 *
 * The parameter is set through cfg->set_param on the system's params
 * (ss_cont_model_param for the sliding model's ss_params by name); the
 * continuation restores p0 before it returns.
 */
#ifndef STICKSLIP_SS_CONTINUE_H
#define STICKSLIP_SS_CONTINUE_H

#include "ss_fixedpoint.h"
#include "ss_orbit.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The kinds of branch. */
enum { SS_CONT_EQUILIBRIA = 1, SS_CONT_PERIODIC = 2 };

/* Special points. */
enum {
	SS_CONT_FOLD = 1,
	SS_CONT_HOPF = 2,
	SS_CONT_PERIOD_DOUBLING = 3,
	SS_CONT_NEIMARK_SACKER = 4,
	SS_CONT_BRANCH_POINT = 5
};
/* "fold", "Hopf", "period doubling", "Neimark-Sacker", "branch point";
 * "unknown" otherwise.  Static; transfer none. */
SS_API const char *ss_cont_point_name(int type);

/* Why a branch ended. */
enum {
	SS_CONT_END_BOUND = 1,       /* the parameter reached p_min or p_max */
	SS_CONT_END_MAX_POINTS = 2,  /* max_points computed */
	SS_CONT_END_FAILURE = 3,     /* the corrector failed below ds_min (msg says
					where and why; end_status the status) */
	SS_CONT_END_STOPPED = 4,     /* the progress hook returned non-zero */
	SS_CONT_END_MAX_PERIOD = 5,  /* a periodic orbit's period passed max_period */
	SS_CONT_END_UNSTABLE = 6,    /* stop_at_instability: the branch lost its
					stability (see ss_cont_config) */
	SS_CONT_END_LEFT_MODE = 7    /* the limit's equilibria: the next point would
					lie outside the mode whose field it is a root of
					(ss_nonsmooth_continue_equilibria; msg says where) */
};
/* "parameter bound", "max points", "failure", "stopped", "max period",
 * "lost stability", "left its mode". */
SS_API const char *ss_cont_end_name(int end);

/* Sets the continued parameter to value in the system's params (params:
 * the ss_system's, data: cfg->set_data).  Returns SS_SUCCESS or
 * SS_EINVAL. */
typedef int (*ss_cont_param_fn)(void *params, double value, void *data);

/* The sliding model's setter: params an ss_params *, data the parameter's
 * name (a const char *, as ss_params_name gives). */
SS_API int ss_cont_model_param(void *params, double value, void *data);

typedef struct {
	ss_cont_param_fn set_param;   /* required */
	void *set_data;
	double p0;          /* the parameter's value at the start, finite */
	double p_min, p_max;   /* the branch ends at either, p_min < p0 < p_max
				  (p0 may equal one of them) */
	int direction;      /* +1: start towards larger p, -1: smaller */
	double ds;          /* first step, in (ds_min, ds_max] */
	double ds_min, ds_max;   /* > 0 */
	long max_points;    /* points of the branch, >= 2 */
	double newton_tol;  /* the corrector's max-norm step accepted, in (0, 1) */
	int max_newton;     /* corrector iterations a step, >= 1 */
	double locate_tol;  /* arclength bracket of a located point, in (0, 1) */
	double fd_step;     /* F_p by central differences with the step
			       fd_step (1 + |p|), in (0, 1) */
	double max_period;  /* periodic: the branch ends when T exceeds it (0: never) */
	/* called after each point with its index and parameter; a non-zero
	 * return stops the continuation, which returns it.  May be NULL. */
	int (*progress)(long point, double p, void *data);
	void *progress_data;
	/* 1: the branch ends (SS_CONT_END_UNSTABLE) at its first loss of
	 * stability, the first step from a stable point (no unstable
	 * eigenvalue) to an unstable one: the special point between them is
	 * located and the unstable point is the branch's last.  A branch that
	 * starts unstable runs on until it has gained stability and lost it
	 * again.  0 (default): the count of unstable eigenvalues never ends a
	 * branch. */
	int stop_at_instability;
	/* the branch ends in a failure (SS_CONT_END_FAILURE, msg saying so)
	 * at the failed try that halves the step for the (max_halvings + 1)-th
	 * time since a step last converged at the length it was first tried
	 * at: a step that converges only after halving does not reset the
	 * count, so a branch that creeps up to a jump of F in ever shorter
	 * steps ends too.  0..1000; 0: no cap (ds_min alone).  The halvings
	 * that separate several crossings in one step are not failures and do
	 * not count. */
	int max_halvings;
	/* periodic orbits: shooting segments.  0 or 1: single shooting,
	 * F = P^k(x) - x (the default); S > 1: multiple shooting on
	 * S' = min(S, k) segments (ss_orbit.h, "Multiple shooting"), the
	 * unknowns the S' points on the section and p, F the S' (n - 1)
	 * equations P^(k_i)(x_i) - x_(i+1), DF block-cyclic with the column
	 * dP^(k_i)/dp of each segment by central differences; the
	 * multipliers are the eigenvalues of DP_S' ... DP_1; the first orbit
	 * by ss_orbit_solve with spec->segments = S.  The arclength metric is
	 * Euclidean in all S' points and p, so a step ds moves p about
	 * 1 / sqrt(S') as far as single shooting's.  1..1000. */
	int segments;
} ss_cont_config;

/* The defaults but set_param, p0 and the bounds (which the caller gives):
 * direction -1, ds 1e-3, ds_min 1e-9, ds_max 1e-2, max_points 1000,
 * newton_tol 1e-9, max_newton 8, locate_tol 1e-7, fd_step 1e-6 (central
 * differences: error ~ fd_step^2 f''' against the roundings' eps / fd_step),
 * max_period 0, stop_at_instability 0, max_halvings 4 (a step 16 times
 * shorter than the last clean one: a corrector that fails at all of them
 * meets a branch it cannot follow, a grazing or a jump of the map, and
 * each further try costs up to max_newton maps; bench/continuation.py),
 * segments 1 (single shooting). */
#define SS_CONT_CONFIG_INIT { .set_param = NULL, .set_data = NULL, .p0 = 0, .p_min = 0, \
	.p_max = 0, .direction = -1, .ds = 1e-3, .ds_min = 1e-9, .ds_max = 1e-2, \
	.max_points = 1000, .newton_tol = 1e-9, .max_newton = 8, .locate_tol = 1e-7, \
	.fd_step = 1e-6, .max_period = 0, .progress = NULL, .progress_data = NULL, \
	.stop_at_instability = 0, .max_halvings = 4, .segments = 1 }
SS_API void ss_cont_config_default(ss_cont_config *cfg);
/* SS_SUCCESS, or SS_EINVAL with "continuation: FIELD = V must ..." in msg. */
SS_API int ss_cont_config_check(const ss_cont_config *cfg, char *msg, size_t len);

typedef struct {
	int type;           /* SS_CONT_* above */
	size_t after;       /* it lies between branch points after and after + 1 */
	double p;           /* the parameter there */
	double *x;          /* [n] the state there (on the section for orbits) */
	double period;      /* periodic: T there; 0 for equilibria */
	double ev_re, ev_im;   /* the crossing eigenvalue or multiplier there */
	double bracket;     /* the final bracket's arclength */
	int changes;        /* eigenvalues that changed side there: 1 (real), 2 (a
			       pair), more at a degenerate point where several
			       cross within 10 locate_tol of arclength */
} ss_cont_point;

typedef struct {
	int kind;           /* SS_CONT_EQUILIBRIA or SS_CONT_PERIODIC */
	size_t n;           /* state dimension */
	size_t m;           /* eigenvalues a point: n (equilibria), n - 1 (orbits) */
	long crossings;     /* periodic: k; 0 for equilibria */
	size_t count;       /* points */
	double *p;          /* [count] the parameter */
	double *x;          /* [count * n] the state (equilibria) or the point on
			       the section, the section's coordinate 0 (orbits) */
	double *period;     /* [count] T (0 for equilibria) */
	double *ev_re, *ev_im;   /* [count * m] eigenvalues sorted by Re decreasing
				    (equilibria) or multipliers by |mu| decreasing */
	int *n_unstable;    /* [count] eigenvalues with Re > 0 / |mu| > 1 */
	int *iterations;    /* [count] corrector iterations */
	double *ds;         /* [count] the step that reached the point (0 at the first) */
	size_t n_points;
	ss_cont_point *points;   /* [n_points] the special points in branch order */
	int end;            /* SS_CONT_END_* */
	int end_status;     /* the failure's status (SS_CONT_END_FAILURE), else 0 */
	ss_stepper_stats stats;   /* periodic: the steppers', summed */
	long segments;      /* periodic: the shooting segments used (1: single) */
	void *priv_;        /* the arrays' capacity; internal */
} ss_cont_branch;

SS_API void ss_cont_branch_free(ss_cont_branch *b);   /* accepts NULL */
/* 1 when point i is stable (n_unstable[i] == 0). */
SS_API int ss_cont_stable(const ss_cont_branch *b, size_t i);

/* Equilibria of sys (rhs and Jacobian required) from the guess y0 at
 * p = cfg->p0: the first point by ss_fixed_point_solve (fc, NULL:
 * defaults), then the branch.  *out (transfer full): the branch, also when
 * it ended in a failure after its first point (SS_SUCCESS then, with end
 * SS_CONT_END_FAILURE and msg saying where and why).  Returns SS_SUCCESS,
 * SS_EINVAL (bad config or system, msg says which), the first point's
 * failure (*out NULL), SS_ENOMEM, or the progress hook's non-zero value
 * (*out then holds the branch so far). */
SS_API int ss_continue_equilibria(const ss_system *sys, const ss_cont_config *cfg,
				  const ss_fp_config *fc, const double y0[],
				  ss_cont_branch **out, char *msg, size_t len);

/* Periodic orbits of k crossings of the section spec->index = 0 (in
 * spec->direction) from x0 (on the section, or near it: x0[index] is set
 * to 0) at p = cfg->p0: the first orbit by ss_orbit_solve (base, ext, tg
 * and spec as there; its newton_tol and max_newton for that Newton; k may
 * come out as a divisor when the orbit closes sooner), then the branch.
 * The map's bound on the time of k crossings is MAP_TIME_FACTOR (100)
 * times the first orbit's period.  Each point stores the point on the
 * section (x[index] = 0), the period and the n - 1 multipliers; the
 * branch ends also when the period exceeds cfg->max_period (> 0).
 * Returns as ss_continue_equilibria; the first orbit's failure says so
 * (with ss_orbit_solve's message). */
SS_API int ss_continue_orbits(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
			      const ss_orbit_spec *spec, const ss_cont_config *cfg,
			      const double x0[], long k, ss_cont_branch **out, char *msg,
			      size_t len);

/* Branch switching at a period doubling: the branch of orbits of 2k
 * crossings that bifurcates from special point `which` (a period
 * doubling, SS_CONT_PERIOD_DOUBLING) of the branch `from` of k crossings
 * (from ss_continue_orbits with the same base, ext and spec).  At the
 * point, F2 = P^2k - x vanishes on both branches (a branch point of F2):
 * the doubled branch leaves it along the critical eigenvector e of DP
 * (DP e = -e, so DP^2 e = e), with p changing to second order only.  The
 * first point is the corrector's at arclength cfg->ds from the point
 * along (e, 0) (halved on failure, within ds_min and max_halvings), its
 * tangent oriented by (e, 0) (of the two signs of e: the same orbit, each
 * starting at the other of its two points on the section); then the branch
 * as ss_continue_orbits', with cfg's settings but p0, which is the point's
 * parameter (cfg's bounds must contain it; direction is not used).  The
 * maps' time bound: MAP_TIME_FACTOR times 2 T.  *out (transfer full):
 * crossings 2k, its first point the one off the period doubling.  Returns
 * as ss_continue_orbits; SS_EINVAL when the point is no period doubling. */
SS_API int ss_continue_orbits_pd(ss_stepper *base, ss_stepper *ext, const ss_orbit_spec *spec,
				 const ss_cont_config *cfg, const ss_cont_branch *from,
				 size_t which, ss_cont_branch **out, char *msg, size_t len);

/* ---- the period-doubling cascade ------------------------------------- */

/* The bounds of a cascade (ss_continue_orbits_cascade). */
typedef struct {
	int depth;            /* levels of doubling followed, 1..16: 1 switches at
				 every period doubling of the start branch, d also
				 at those of the branches of 2^(d-1) k crossings */
	long max_crossings;   /* no switch to a branch of more than this many
				 crossings (2k > max_crossings: skipped), 2..2^20 */
	size_t max_branches;  /* doubled branches at most, 1..1024 (the switches
				 past it are skipped) */
} ss_cont_cascade_config;
/* depth 1, max_crossings 1024, max_branches 64. */
#define SS_CONT_CASCADE_INIT { .depth = 1, .max_crossings = 1024, .max_branches = 64 }
/* SS_SUCCESS, or SS_EINVAL with "cascade: FIELD = V must ..." in msg. */
SS_API int ss_cont_cascade_config_check(const ss_cont_cascade_config *cc, char *msg,
					size_t len);

/* One period doubling met on a branch of the cascade: where, and whether a
 * doubled branch started there. */
typedef struct {
	size_t parent;      /* the branch (index in ss_cont_cascade.branch) */
	size_t point;       /* its special point (index in branch->points) */
	long branch;        /* the doubled branch's index, -1: none */
	int status;         /* SS_SUCCESS, or why it could not start (msg) */
	int skipped;        /* 1: not tried, a bound (depth, max_crossings,
			       max_branches or cfg->max_period; msg says which) */
	char msg[320];      /* the switch's failure or skip, or the doubled
			       branch's end in a failure ("" otherwise) */
} ss_cont_switch;

typedef struct {
	size_t count;             /* branches, the start branch first */
	ss_cont_branch **branch;  /* [count]; branch[0] is the start branch,
				     borrowed (ss_cont_cascade_free does not
				     free it); the others in the order they
				     were computed: breadth first, so the
				     parents come first and branch[1], when
				     count > 1, is from the start branch's
				     first period doubling that started */
	long *parent;             /* [count] the branch it doubles from (-1 for 0) */
	size_t *parent_point;     /* [count] that branch's special point (0 for 0) */
	int *depth;               /* [count] 0 the start, d: 2^d k crossings */
	size_t *from_switch;      /* [count] its row in switches (0 for 0) */
	size_t n_switches;
	ss_cont_switch *switches; /* [n_switches] every period doubling of
				     every branch, in the order met (those of the
				     branches at depth cc->depth: skipped, the
				     depth bound) */
} ss_cont_cascade;

SS_API void ss_cont_cascade_free(ss_cont_cascade *c);   /* accepts NULL */

/* The period-doubling cascade from the branch `from` (of k crossings, by
 * ss_continue_orbits with the same base, ext and spec): at every period
 * doubling of it, the doubled branch by ss_continue_orbits_pd (cfg as
 * there), and, recursively, at every period doubling of each doubled
 * branch whose depth is below cc->depth, its own doubled branch.  A switch
 * is skipped (recorded, not tried) when 2k' would pass cc->max_crossings,
 * when cfg->max_period > 0 and the doubled orbit's period 2T there would
 * pass it, or when cc->max_branches branches are doubled already.  A
 * switch that cannot start, or a doubled branch that ends in a failure,
 * is recorded with its status and message; the cascade goes on with the
 * others.  *out (transfer full; ss_cont_cascade_free): the branches and
 * the switches.  Returns SS_SUCCESS; SS_EINVAL (cfg, cc or from, msg says
 * which; *out NULL); SS_ENOMEM; or the progress hook's value when it stopped a branch
 * (a positive value, as SS_STOPPED or an exit code: the cascade stops there, *out holds what was computed, the stopped branch
 * last).  cfg's p0 is restored in the system's params. */
SS_API int ss_continue_orbits_cascade(ss_stepper *base, ss_stepper *ext,
				      const ss_orbit_spec *spec, const ss_cont_config *cfg,
				      const ss_cont_cascade_config *cc,
				      const ss_cont_branch *from, ss_cont_cascade **out,
				      char *msg, size_t len);

#ifdef __cplusplus
}
#endif
#endif
