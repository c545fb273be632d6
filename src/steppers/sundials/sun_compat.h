/* sun_compat.h -- the one place that knows SUNDIALS 6 from SUNDIALS 7.
 *
 * Debian 12 ships 6.4.1: SUNContext_Create(void *comm, ...), errors through
 * CVodeSetErrHandlerFn (ARKStepSetErrHandlerFn).  Upstream 7.x: SUNContext_Create(SUN_COMM_NULL, ...)
 * and errors through SUNContext_PushErrHandler.  Nothing else in stickslip
 * tests SUNDIALS_VERSION_MAJOR.
 */
#ifndef SS_SUN_COMPAT_H
#define SS_SUN_COMPAT_H

#include <sundials/sundials_context.h>

/* Where SUNDIALS' error messages of one integrator go.  Owned by the
 * caller; must outlive the integrator (each stepper has its own context, so
 * routes are never shared between threads). */
typedef struct {
	void (*fn)(const char *msg, void *data);
	void *data;
} ss_sun_route;

/* A new context; 0 on success. */
int ss_sun_context_create(SUNContext *ctx);

/* Send the errors of cvode_mem (created in ctx) to r instead of stderr;
 * 0 on success. */
int ss_sun_route_errors(SUNContext ctx, void *cvode_mem, ss_sun_route *r);

/* The same for an ARKStep integrator arkode_mem (arkode.c); 0 on success. */
int ss_sun_route_arkode_errors(SUNContext ctx, void *arkode_mem, ss_sun_route *r);

/* "x.y.z" of the SUNDIALS headers built against. */
const char *ss_sun_version(void);

#endif
