/* ss_system.h -- a first-order ODE system dy/dt = f(t, y) as one plain struct.
 *
 * Shaped after gsl_odeiv2_system: the steppers and analyses see only this,
 * so the sliding model, the Lorenz test system or an analytic linear system
 * plug in without touching them.
 */
#ifndef STICKSLIP_SS_SYSTEM_H
#define STICKSLIP_SS_SYSTEM_H

#include <stddef.h>
#include "ss_common.h"

#ifdef __cplusplus
extern "C" {
#endif

/* f(t, y) into dydt[dim]; returns SS_SUCCESS or a negative status. */
typedef int (*ss_rhs_fn)(double t, const double y[], double dydt[], void *params);

/* Jacobian df/dy into dfdy, row-major: dfdy[i * dim + j] = d f_i / d y_j.
 * dfdt may be NULL (the autonomous systems here have df/dt = 0). */
typedef int (*ss_jac_fn)(double t, const double y[], double *dfdy, double dfdt[],
			 void *params);

/* The longest step a one-step method should take from (t, y): where f
 * changes on a time scale shorter than the step, between the nodes of a
 * Runge-Kutta pair, the pair's error estimate can miss the error (the
 * model's contact band, ss_model_h_limit).  INFINITY for no limit. */
typedef double (*ss_h_limit_fn)(double t, const double y[], void *params);

typedef struct {
	ss_rhs_fn rhs;   /* required */
	ss_jac_fn jac;   /* may be NULL: implicit steppers then difference f */
	size_t dim;      /* number of first-order equations, >= 1 */
	void *params;    /* passed through untouched; owned by the caller */
	ss_h_limit_fn h_limit;   /* may be NULL (no limit); each trial step of the
				    hand-written adaptive types (dopri5,
				    rodas4, expo4, expo5, dopri5-exp) is
				    capped by it, GSL's, CVODE's and ARKODE's
				    are not */
} ss_system;

#ifdef __cplusplus
}
#endif
#endif
