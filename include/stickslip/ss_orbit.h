/* ss_orbit.h -- the attractor found directly: a stable fixed point or a
 * stable periodic orbit, and its exact Lyapunov exponents.
 *
 * On a stable fixed point y* the Lyapunov exponents are the real parts of
 * the eigenvalues of J(y*); on a stable periodic orbit of period T they are
 * the Floquet exponents ln|mu_i| / T, mu_i the eigenvalues of the
 * monodromy matrix M = dphi_T/dy (one of them, the flow direction's, is 1).
 * Both are what a time average by re-orthonormalised tangent vectors
 * (ss_lyapunov.h) converges to, but without its statistical error and its
 * O(1/T) bias, and after a few periods of integration instead of 1e5 time
 * units: the shortcut the paper's Table 1 allows on 8 of its 12 rows.
 *
 * Search (ss_orbit_find).  From (t0, y0) the state alone is integrated
 * for at most t_search with the Poincare section g = y[index] = 0 in the
 * given direction.  At each crossing y_j the earlier crossings
 * y_{j-1} .. y_{j-max_period} are compared with it; the first k with
 * d(y_j, y_{j-k}) <= detect_tol (d: max-norm of the difference over the
 * max-norm of y_{j-k}) makes y_j a candidate:
 *   1. a fixed point is sought from y_j (ss_fixed_point_solve); it is the
 *      answer when all eigenvalues have Re < 0 and d(y_j, y*) <=
 *      basin_tol (a stable focus: the crossings go on with decaying
 *      amplitude);
 *   2. otherwise Newton's method on the k-th return map P^k restricted to
 *      the section (ss_orbit_solve) from y_j; the orbit is the answer when
 *      Newton converges, every multiplier but the trivial one has
 *      |mu| < 1, d(y_j, x*) <= basin_tol, and 4 periods later the
 *      trajectory is closer to the orbit than at y_j (it is converging on
 *      it, so the time average would converge to its exponents).
 * After the f-th failed candidate none is tried for max_period 2^(f-1)
 * crossings (a motion lingering near a saddle cycle proposes it again and
 * again).  Newton runs as the chord method (M kept while the residual at
 * least halves).  The search gives up early, when t_quiet > 0, once no
 * near-return at all has come for t_quiet after t0 + t_quiet_after (a
 * chaotic motion).  No answer: SS_ORBIT_NONE (for example a chaotic attractor, whose
 * unstable periodic orbits Newton finds and the stability test rejects).
 *
 * Newton (ss_orbit_solve).  x on the section, P^k(x) the state at the
 * k-th crossing after it, at time T(x).  With M = dphi_T/dy(x) (the
 * tangent system over [0, T]) and f = f(P^k(x)), the derivative of the
 * map on the section is DP = (I - f e^T / f_index) M (e = e_index); the
 * step solves (DP - I) dx = x - P^k(x) on the n - 1 components other than
 * index (dx_index = 0: x stays on the section).  Converged when
 * d(P^k(x), x) <= newton_tol.  When a divisor d of k already closes the
 * orbit (d(P^d(x), x) <= 1e3 newton_tol: a multiplier near -1 makes the
 * returns after two periods closer than after one), Newton runs again
 * with the smallest such d, so `crossings` is the orbit's own.
 *
 * Exponents.  The multipliers are the eigenvalues of M at the converged x
 * (gsl_eigen_nonsymm), sorted by decreasing modulus; lambda_i = ln|mu_i|/T.
 * A multiplier below resolution ||M||_F (resolution: the relative accuracy
 * of the computed M, at least 1e3 DBL_EPSILON) is noise (on the sliding
 * model the sticking direction contracts by e^-1000 per unit of time):
 * when only the last one is, lambda_n is taken from the
 * sum rule, (1/T) int_0^T tr J dt - sum_{i<n} lambda_i.  When more than
 * one is, the exponents come from the periodic QR algorithm instead:
 * M = Phi_k ... Phi_1, Phi_s the map from one crossing to the next, and
 * Benettin's re-orthonormalisation with n - 1 vectors applied to that
 * exact periodic sequence (each return cut into 16 pieces), repeated R times (R T >= 1e7, at least 64, at
 * most 2e6 QR steps), averaged over the second half of the repetitions;
 * lambda_n from the sum rule.  (A complex pair's two exponents, equal in
 * truth, come out within O(1) / (R T) of each other.)  A vector that
 * shrinks past the resolution against the largest within one piece is
 * noise too: `unresolved` counts those, and the search rejects an orbit
 * with unresolved exponents.
 * The mean divergence comes from the tangent system's trace component.
 *
 * Multiple shooting (spec->segments = S > 1).  On a long or strongly
 * unstable orbit DP spans many orders of magnitude (its largest and
 * smallest multipliers multiply over the k returns) and the single
 * Newton step on P^k loses as many digits.  The k crossings are split
 * into S' = min(S, k) segments of k_i = k / S' or k / S' + 1 crossings
 * (the longer first), the unknowns are their starting points x_1 .. x_S'
 * on the section (each without its own coordinate), the equations
 * P^(k_i)(x_i) = x_(i+1) cyclically (x_(S'+1) = x_1), and the step solves
 * the block-cyclic system (diagonal blocks DP_i, each segment's own
 * derivative on the section as above, -I beside them) by GSL's LU of the
 * dense S' (n - 1) matrix (at S' (n - 1) <= ~700 the O((S'(n-1))^3) LU
 * costs less than one segment's monodromy; a structured solver would only
 * matter far beyond).  The guess of x_(i+1) is the map of x_i from x0.
 * Converged when max_i d(P^(k_i)(x_i), x_(i+1)) <= newton_tol; the chord
 * method as above.  The result's x is x_1; the multipliers and exponents
 * come from M = M_S' ... M_1 (each segment's monodromy, from its own
 * point: no integration runs along more than one segment of an unstable
 * orbit) and its pieces, as above.
 */
#ifndef STICKSLIP_SS_ORBIT_H
#define STICKSLIP_SS_ORBIT_H

#include "ss_lyapunov.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
	SS_ORBIT_NONE = 0,
	SS_ORBIT_FIXED_POINT = 1,
	SS_ORBIT_PERIODIC = 2
};
SS_API const char *ss_orbit_kind_name(int kind);   /* "none", "fixed point", "periodic" */

typedef struct {
	size_t index;        /* the section is y[index] = 0 */
	int direction;       /* SS_EVENT_RISING, _FALLING or _EITHER */
	long max_period;     /* longest cycle sought, in crossings, 1..1000 */
	double t_search;     /* time allowed for the search, > 0 */
	double detect_tol;   /* a near-return, in (0, 1) */
	double basin_tol;    /* largest distance from the answer accepted, in (0, 1) */
	double newton_tol;   /* Newton's residual, in (0, 1) */
	int max_newton;      /* Newton iterations, >= 1 */
	double t_quiet;      /* > 0: give up when no near-return comes for t_quiet
				after t0 + t_quiet_after (0: never) */
	double t_quiet_after;   /* >= 0 */
	/* called every 1000 time units of the search with the time reached,
	 * the search's end and the candidates tried; a non-zero return
	 * stops the search: SS_STOPPED (an interrupt; ss_common.h, "Hooks").
	 * May be NULL. */
	int (*progress)(double t, double t_end, long candidates, void *data);
	void *progress_data;
	double resolution;   /* relative accuracy of the tangent maps, in (0, 1):
				multipliers below it (times ||M||_F) are noise */
	/* > 0: the candidates' maps (return maps, monodromy matrices and the
	 * pieces of the returns) may take at most this many evaluations of
	 * the right-hand side (of the base or the tangent system) in all; a
	 * Newton iteration that would go beyond it (estimated from the last
	 * one; the first from the map to the first crossing) is not begun, and
	 * the search gives up (gave_up = 2).  A motion with near-returns that
	 * are not a stable orbit (a chaotic attractor close to periodic
	 * windows) makes candidates whose maps span up to max_period
	 * crossings each for up to max_newton iterations: on the sliding model
	 * one such candidate can take minutes.  0: no bound (the default). */
	long map_evals;
	/* Newton's shooting segments (ss_orbit_solve, and the search's
	 * candidates): 0 or 1 single shooting on P^k (the default); S > 1
	 * multiple shooting, min(S, k) segments (see "Multiple shooting"
	 * above), 1..1000. */
	int segments;
} ss_orbit_spec;

/* index 0, rising, max_period 32, t_search 5000, detect_tol 1e-3,
 * basin_tol 0.05, newton_tol 1e-10, max_newton 20, t_quiet 0 (never give
 * up early), no progress, resolution 1e-9 (ss_orbit_spectrum raises it to
 * 100 times the maps' rtol), map_evals 0, segments 1.  Set index (SS_V1 for the paper's section).
 * As a designated initialiser and as a function (the same values, written
 * once in the macro; the tests check that they agree):
 *   ss_orbit_spec sp = SS_ORBIT_SPEC_INIT;
 *   sp.index = SS_V1; */
#define SS_ORBIT_SPEC_INIT                                                      \
	{ .index = 0, .direction = SS_EVENT_RISING, .max_period = 32,            \
	  .t_search = 5000, .detect_tol = 1e-3, .basin_tol = 0.05,               \
	  .newton_tol = 1e-10, .max_newton = 20, .t_quiet = 0, .t_quiet_after = 0, \
	  .progress = NULL, .progress_data = NULL, .resolution = 1e-9,          \
	  .map_evals = 0, .segments = 1 }
SS_API void ss_orbit_spec_default(ss_orbit_spec *spec);

typedef struct {
	int kind;              /* SS_ORBIT_* */
	size_t n;
	long crossings;        /* k, crossings per period (0 at a fixed point) */
	double period;         /* T (0 at a fixed point) */
	double t_found;        /* time of the candidate that was accepted */
	double distance;       /* d(y_j, answer) there */
	double distance_later; /* d 4 periods later (periodic), else NaN */
	double residual;       /* Newton's d(P^k(x), x), or the fixed point's residual */
	int iterations;        /* Newton's (or the fixed-point solver's) */
	long candidates;       /* candidates tried */
	int gave_up;           /* the search gave up: 1 by t_quiet, 2 by map_evals */
	double *x;             /* [n] the orbit's point on the section, or y* */
	double *mult_re, *mult_im;  /* [n] multipliers (periodic, by |mu| decreasing)
				       or eigenvalues (fixed point, by Re decreasing) */
	double *exponents;     /* [n] natural log per unit of time, decreasing */
	int last_from_trace;   /* exponents[n-1] is the sum rule's */
	int unresolved;        /* multipliers below resolution (see above) */
	double resolution;     /* 1e3 DBL_EPSILON ||M||_F (periodic) */
	long qr_repetitions;   /* > 0: the exponents are the periodic QR's */
	double mean_div;       /* (1/T) int tr J (periodic) or tr J(y*) */
	double t_end;          /* where the search stopped */
	double *y_end;         /* [n] the state there */
	ss_stepper_stats stats;   /* base and tangent steppers, summed */
	/* filled by ss_orbit_spectrum only (NULL / 0 otherwise): */
	double *error;         /* [n] error bar of each exponent */
	double *tolerance;     /* [n] zero band: z error + |trivial exponent| */
	int lyap_kind;         /* SS_LYAP_* by ss_lyap_classify with tolerance */
	int n_positive, n_zero, n_negative;
	double ky_dim;         /* Kaplan-Yorke dimension */
	long map_evals;        /* the maps' right-hand-side evaluations (of all
				  candidates, in the search's result) */
	long segments;         /* Newton's shooting segments (1: single shooting) */
	double condition;      /* 1 / rcond of Newton's matrix (GSL's QR_rcond: the
				  1-norm estimate of its R), at the last fresh
				  Jacobian; 0 when Newton never formed one */
} ss_orbit_result;

SS_API void ss_orbit_result_free(ss_orbit_result *r);   /* accepts NULL */

/* The search.  search: the stepper of the trajectory, base: the one of
 * the return maps (both of the base system, with event support; they may
 * be the same stepper); ext: a stepper of ss_tangent_system(tg), tg with
 * k = n vectors (for M).
 * *out: the result, also when nothing was found (kind SS_ORBIT_NONE);
 * transfer full.  Returns SS_SUCCESS (whatever was found), SS_EINVAL (bad
 * spec or tg, msg says which), a stepper's negative status (msg gives its
 * message: time and state), SS_ENOMEM, or SS_STOPPED when progress or a
 * stepper's stop hook asked to stop (*out then holds what the search had
 * reached). */
SS_API int ss_orbit_find(ss_stepper *search, ss_stepper *base, ss_stepper *ext,
			 const ss_tangent *tg,
			 const ss_orbit_spec *spec, double t0, const double y0[],
			 ss_orbit_result **out, char *msg, size_t len);

/* Newton from x0 (on the section) for the cycle of k crossings, then the
 * multipliers and exponents at the solution: *out as above with kind
 * SS_ORBIT_PERIODIC on convergence (SS_SUCCESS), SS_ORBIT_NONE with the
 * last iterate when Newton did not converge (SS_EMAXSTEPS) or the map left
 * the section (SS_ESOLVER: fewer than k crossings within 100 times the
 * time of the first); other negative statuses and SS_STOPPED as
 * ss_orbit_find. */
SS_API int ss_orbit_solve(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
			  const ss_orbit_spec *spec, const double x0[], long k,
			  ss_orbit_result **out, char *msg, size_t len);

/* ss_orbit_solve by multiple shooting from guesses of every segment's
 * starting point: xs0[S n], S = min(spec->segments, k) > 1 (SS_EINVAL
 * otherwise), segment i starting after the crossings of segments 0 .. i - 1
 * (k / S each, the first k % S one more).  For strongly unstable orbits,
 * where the guesses ss_orbit_solve makes by mapping x0 segment after
 * segment grow away from the orbit (by the expanding multiplier).  No
 * reduction of k to a divisor.  *out as ss_orbit_solve's. */
SS_API int ss_orbit_solve_shoot(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
				const ss_orbit_spec *spec, const double xs0[], long k,
				ss_orbit_result **out, char *msg, size_t len);

/* The whole procedure: the tangent system of sys (fused may be NULL), a
 * `search_type` stepper with search_cfg for the trajectory, `orbit_type`
 * steppers with orbit_cfg for the maps and the tangent system, the search
 * from (t0, y0), then the error bars and the classification.
 * Error bars.  Periodic: error_i = |lambda_i - lambda_i'|, lambda' from
 * ss_orbit_solve again from the orbit with rtol and atol 100 times looser
 * (the error of the looser run, so an upper bound of ours when the error
 * falls with the tolerance); fixed point: 1e3 DBL_EPSILON ||J(y*)||_F
 * (the backward error of the eigenvalues, times a condition number
 * assumed <= 1e3).  Zero bands tolerance_i = z error_i + |lambda_triv|,
 * lambda_triv the exponent of the multiplier nearest 1 (0 in exact
 * arithmetic: its size is a direct measure of the integration error);
 * at a fixed point z error_i.  The classification is ss_lyap_classify's
 * with these bands.  Returns as ss_orbit_find; SS_SUCCESS also when
 * nothing was found (kind SS_ORBIT_NONE, no error bars). */
SS_API int ss_orbit_spectrum(const ss_system *sys, ss_tangent_fn fused,
			     const ss_stepper_type *search_type,
			     const ss_stepper_config *search_cfg,
			     const ss_stepper_type *orbit_type,
			     const ss_stepper_config *orbit_cfg, const ss_orbit_spec *spec,
			     double z, double t0, const double y0[], ss_orbit_result **out,
			     char *msg, size_t len);

#ifdef __cplusplus
}
#endif
#endif
