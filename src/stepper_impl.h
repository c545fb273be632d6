/* stepper_impl.h -- internal helpers shared by the stepper types. */
#ifndef SS_STEPPER_IMPL_H
#define SS_STEPPER_IMPL_H

#include <stdarg.h>
#include <stddef.h>
#include "stickslip/ss_stepper.h"

/* snprintf into msg[len], ignoring truncation (messages are diagnostics). */
void ss_msg(char *msg, size_t len, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

/* 1 if all of y[n] are finite. */
int ss_all_finite(const double y[], size_t n);

/* Event location for one-step methods (event.c). */

/* The method's own solution at tn + tau, tau in (0, h], into out[dim]. */
typedef int (*ss_partial_fn)(void *ctx, double tau, double *out);

/* Does g cross zero in direction dir between values gl and gr? */
int ss_event_crossed(int dir, double gl, double gr);

/* After a step from (tn, .) to tn + tau with g = gl at its start and gr at
 * its end (state y_tau): when g crosses in direction dir, locate the
 * crossing; if it lies after t_cur + slack, store its time in *t and
 * *t_cur_out, its state in y[dim], and return SS_EVENT.  Otherwise
 * SS_SUCCESS (no new event) or a negative error.  scratch[dim]: work. */
int ss_event_check(ss_partial_fn partial, void *ctx, size_t dim, double tn, double tau,
		   double gl, double gr, const double *y_tau, ss_event_fn g, int dir,
		   void *gdata, double *scratch, double t_cur, double slack,
		   double *t_cur_out, double *t, double y[]);

/* The type instances, one per stepper file. */
extern const ss_stepper_type ss_rk4_type;
extern const ss_stepper_type ss_cvode_type;
extern const ss_stepper_type ss_rkck_type;
extern const ss_stepper_type ss_rk8pd_type;
extern const ss_stepper_type ss_rkf45_type;
extern const ss_stepper_type ss_dopri5_type;
extern const ss_stepper_type ss_rodas4_type;
extern const ss_stepper_type ss_arkode_erk_type, ss_arkode_esdirk_type;

#endif
