/* cont_impl.h -- what the parts of the continuation share (ss_continue.h):
 *   continue.c        the pseudo-arclength predictor-corrector, the
 *                     detection and location of special points, the branch
 *   continue_eq.c     the problem of equilibria, ss_continue_equilibria
 *   continue_orbit.c  periodic orbits on the return map, ss_continue_orbits
 *   continue_shoot.c  the same by multiple shooting (ss_cont_config.segments)
 * A problem is F(u) = 0, u = (x, p) in R^(m+1), with its Jacobian and the
 * eigenvalues whose crossings make the special points.  Internal to the
 * library (hidden symbols). */
#ifndef SS_CONT_IMPL_H
#define SS_CONT_IMPL_H

#include "stickslip/ss_analysis.h"
#include "stickslip/ss_continue.h"
#include "stepper_impl.h"

typedef struct cont_problem cont_problem;
struct cont_problem {
	size_t m;        /* equations; the unknowns are m + 1, u[m] the parameter */
	size_t n;        /* the state a point stores */
	size_t n_ev;     /* eigenvalues a point (spectrum's count); 0: m */
	int discrete;    /* 1: multipliers (unit circle), 0: eigenvalues (imaginary axis) */
	int chord;       /* 1: keep the Jacobian through the corrector while the
			    step at least halves (an expensive one: orbits) */
	/* F(u) into F[m]; when J is not NULL also DF into J (m x (m+1),
	 * row-major).  SS_SUCCESS or a negative status with msg. */
	int (*eval)(cont_problem *pb, const double *u, double *F, double *J, char *msg,
		    size_t len);
	/* The m eigenvalues at a converged u, J = DF(u) just evaluated there,
	 * sorted (Re decreasing, or |mu| decreasing). */
	int (*spectrum)(cont_problem *pb, const double *u, const double *J, double *re,
			double *im, char *msg, size_t len);
	/* The full state x[n] of u. */
	void (*state)(cont_problem *pb, const double *u, double *x);
	/* The period at the last u evaluated (0: equilibria). */
	double (*period)(cont_problem *pb);
	/* May be NULL.  0 when the converged u is not a solution of the
	 * problem the branch stands for (the limit's equilibria: a root of the
	 * mode's field outside that mode), msg saying why: the branch ends
	 * there (SS_CONT_END_LEFT_MODE) without it. */
	int (*admissible)(cont_problem *pb, const double *u, char *msg, size_t len);
	void *data;
};

ss_cont_branch *ss_cont_branch_alloc(int kind, size_t n, size_t m);

/* From u0[m + 1] (a guess of the first point at p = u0[m] = cfg->p0) the
 * branch into b (points appended).  With t0 (a unit vector, else NULL):
 * u0 is a point where the branch crosses another (DF singular there) and
 * t0 the branch's direction at it; the first point is the corrector's at
 * arclength cfg->ds from u0 along t0 (halved on failure as a step is),
 * its tangent oriented by t0.  Returns SS_SUCCESS (b->end says how it
 * ended), the first point's failure, SS_ENOMEM or the progress hook's
 * value. */
int ss_cont_run(cont_problem *pb, const ss_cont_config *cfg, const double *u0,
		const double *t0, ss_cont_branch *b, char *msg, size_t len);

/* The real eigenvector (unit norm) of A (m x m, row-major) for its real
 * eigenvalue nearest -1 into v, *mu that eigenvalue (continue_orbit.c). */
int ss_cont_pd_vector(const double *A, size_t m, double *v, double *mu, char *msg, size_t len);

/* The job's section (V1 = 0 rising) and its search's settings: the spec
 * every job runner (continue_job.c, continue_nonsmooth.c,
 * continue_job_cascade.c) gives its orbits (continue_job.c). */
void ss_cont_job_spec(const ss_cont_job *j, ss_orbit_spec *sp);
/* The index of b's first period doubling, b->n_points when none. */
size_t ss_cont_first_pd(const ss_cont_branch *b);

/* ss_cont_job_run for job->nonsmooth (continue_nonsmooth.c): the job is
 * checked and param set to from in p already. */
int ss_cont_job_run_nonsmooth(const ss_cont_job *job, ss_params *p, const double y0[],
			      ss_cont_branch **out, ss_orbit_result **found, char *msg,
			      size_t len, ss_cont_branch **doubled, size_t *pd_point,
			      int *doubled_status, char *msg2, size_t len2);
/* ss_continue_orbits with cfg->segments > 1 (continue_shoot.c): the
 * arguments and the result as there. */
int ss_continue_orbits_shoot(ss_stepper *base, ss_stepper *ext, const ss_tangent *tg,
			     const ss_orbit_spec *spec, const ss_cont_config *cfg,
			     const double x0[], long k, ss_cont_branch **out, char *msg,
			     size_t len);

#endif
