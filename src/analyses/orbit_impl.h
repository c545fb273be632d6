/* orbit_impl.h -- what the parts of the orbit analysis share (ss_orbit.h):
 *   orbit.c           the result, the spec, the shared helpers
 *   orbit_map.c       the return map P^k and its derivative (monodromy,
 *                     the pieces for the periodic QR)
 *   orbit_floquet.c   Floquet multipliers and exponents, stability
 *   orbit_newton.c    Newton's method on P^k(x) = x, ss_orbit_solve
 *   orbit_shoot.c     the same by multiple shooting (spec->segments > 1)
 *   orbit_search.c    the search for a cycle along a trajectory, ss_orbit_find
 *   orbit_spectrum.c  the exponents with error bars from a looser rerun,
 *                     ss_orbit_spectrum
 * Internal to the library (hidden symbols). */
#ifndef SS_ORBIT_IMPL_H
#define SS_ORBIT_IMPL_H

#include "stickslip/ss_fixedpoint.h"
#include "stickslip/ss_orbit.h"
#include "stickslip/ss_section.h"
#include "stepper_impl.h"

/* The trivial multiplier (the flow direction) is 1 up to the integration
 * error of M, ~1e3 rtol at the tolerances used (1e-9 .. 1e-12); one that
 * misses 1 by more than this says the "orbit" is not a closed one. */
#define TRIVIAL_SLACK 1e-4

/* Candidates are compared with the state at the same phase 4 periods
 * later: long enough for a contraction of |mu_2|^4 to show above the
 * integration error, short next to t_search. */
#define LATER_PERIODS 4

/* A map whose k crossings do not come within this factor of the time the
 * first took has left the cycle (a fixed point, an escape). */
#define MAP_TIME_FACTOR 100.0

/* The search calls spec->progress every this many time units: ~40
 * oscillations of eq. (7), a few hundredths of a second of CPU. */
#define PROGRESS_CHUNK 1000.0

/* Each return is cut into this many pieces of equal length for the
 * periodic QR: a direction that contracts by more than the resolution
 * within one piece cannot be resolved from maps started at I (its column
 * is below the integration's error), so the pieces should be short next
 * to 1 / |lambda_i| ln(1 / resolution); 16 a return is ~1.4 time units on
 * the sliding model (returns ~22). */
#define PIECES 16

/* A result for dimension n, zeroed, its arrays allocated; NULL when out of memory. */
ss_orbit_result *ss_orbit_result_alloc(size_t n);
/* max_i |a_i - b_i| relative to max_i |b_i| (absolute when b = 0). */
double ss_orbit_dist(const double *a, const double *b, size_t n);
/* The spec for dimension n: SS_SUCCESS or SS_EINVAL with the reason. */
int ss_orbit_spec_check(const ss_orbit_spec *sp, size_t n, char *msg, size_t len);
/* The counters s gained since *before added to acc. */
void ss_orbit_add_stats(ss_stepper_stats *acc, const ss_stepper *s, ss_stepper_stats *before);
/* "orbit: STEPPER: why" into msg; returns st. */
int ss_orbit_stepper_fail(ss_stepper *s, int st, char *msg, size_t len);
/* P^k(x): the k-th return to the section (orbit_map.c). */
int ss_orbit_return_map(ss_stepper *base, const ss_orbit_spec *sp, const double *x, long k,
		double t_first, double *T, double *p, double *times, ss_orbit_result *r, char *msg,
		size_t len);
/* The monodromy matrix over [0, T] by the tangent system (orbit_map.c). */
int ss_orbit_monodromy(ss_stepper *ext, const double *x, double T, double *z, double *M,
		double *trint, ss_orbit_result *r, char *msg, size_t len);
/* The derivative of the return map on the section x[ix] = 0: DP = (I - f
 * e_ix^T / f[ix]) M (M the flow's derivative over the return, f the field
 * at the return, f[ix] != 0) with row and column ix left out, into D: row
 * ii of the (n - 1) x (n - 1) block at D[ii * ld] (orbit_map.c).  Every
 * Newton step and continuation on a section builds its matrix from it. */
void ss_orbit_section_dp(size_t n, size_t ix, const double *M, const double *f, double *D,
		size_t ld);
/* The pieces of the returns for the periodic QR (orbit_map.c). */
int ss_orbit_segments(ss_stepper *ext, const double *x, const double *times, long k,
		double *z, double *phis, double *M, double *trint, ss_orbit_result *r, char *msg,
		size_t len);
/* The exponents by the periodic QR algorithm (orbit_floquet.c). */
int ss_orbit_periodic_qr(ss_orbit_result *r, const double *phis, long k, double T,
		double trint, double resolution, char *msg, size_t len);
/* Multipliers and exponents from the monodromy matrix (orbit_floquet.c). */
int ss_orbit_floquet(ss_orbit_result *r, const double *M, double T, double trint,
		double resolution, char *msg, size_t len);
/* Every multiplier but the trivial one inside the unit circle (orbit_floquet.c). */
int ss_orbit_stable(const ss_orbit_result *r);
/* ss_orbit_solve for the search: `used` evaluations of the budget
 * spec->map_evals are spent already; the result's map_evals is the total
 * after it, gave_up 2 when the budget stopped Newton (orbit_newton.c). */
int ss_orbit_solve_from(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
			const ss_orbit_spec *spec, const double x0[], long k, long used,
			ss_orbit_result **out, char *msg, size_t len);
/* ext drives the tangent system of base with all n vectors (orbit_newton.c). */
int ss_orbit_tangent_check(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
		char *msg, size_t len);
/* ss_orbit_solve_from, and with xs_out not NULL the segments' points
 * (*S_out of them, n each, malloc'd: transfer full; NULL when single
 * shooting solved it) of the final Newton (orbit_newton.c). */
int ss_orbit_solve_xs(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
		      const ss_orbit_spec *spec, const double x0[], long k, long used,
		      ss_orbit_result **out, double **xs_out, long *S_out, char *msg, size_t len);

/* ---- multiple shooting (orbit_shoot.c) ---- */
#include <gsl/gsl_matrix.h>
/* The segments used: 1 (single shooting) for segments <= 1 or k = 1, else
 * min(segments, k). */
long ss_orbit_shoot_count(int segments, long k);
/* Crossings of segment i (0-based) of k split into S: k / S, the first
 * k % S one more. */
long ss_orbit_shoot_len(long k, long S, long i);
/* GSL's QR_rcond of A (square N), a copy in work[nw >= N^2 + 4 N]; 0 on
 * failure. */
double ss_orbit_shoot_rcond(const gsl_matrix *A, double *work, size_t nw);
/* The guess xs[S n]: x_1 = x0 on the section, x_(i+1) the map of x_i
 * over segment i; *t_first the first crossing's time (the maps' bound as
 * orbit_newton.c's).  The event must be installed on base. */
int ss_orbit_shoot_start(ss_stepper *base, const ss_orbit_spec *sp, const double *x0, long k,
			 long S, double *xs, double *t_first, ss_orbit_result *r, char *msg,
			 size_t len);
/* Newton on the S segments from xs (in/out), then the multipliers and
 * exponents into r (r->x = x_1). */
int ss_orbit_shoot_newton(ss_stepper *base, ss_stepper *ext, const ss_orbit_spec *sp, double *xs,
			  long k, long S, double t_first, ss_orbit_result *r, char *msg,
			  size_t len);
/* start + newton from x (out: x_1), S = ss_orbit_shoot_count(sp->segments,
 * k); with xs_out the points (transfer full) and *S_out. */
int ss_orbit_shoot_solve(ss_stepper *base, ss_stepper *ext, const ss_orbit_spec *sp, double *x,
			 long k, ss_orbit_result *r, double **xs_out, long *S_out, char *msg,
			 size_t len);

#endif
