/* sun_compat.c -- see sun_compat.h. */
#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <sundials/sundials_config.h>

#include "sun_compat.h"

const char *
ss_sun_version(void)
{
	return SUNDIALS_VERSION;
}

#if SUNDIALS_VERSION_MAJOR >= 7

static void
handler(int line, const char *func, const char *file, const char *msg,
	SUNErrCode code, void *data, SUNContext ctx)
{
	const ss_sun_route *r = data;
	(void)line; (void)func; (void)file; (void)code; (void)ctx;
	r->fn(msg, r->data);
}

int
ss_sun_context_create(SUNContext *ctx)
{
	return SUNContext_Create(SUN_COMM_NULL, ctx);
}

int
ss_sun_route_errors(SUNContext ctx, void *cvode_mem, ss_sun_route *r)
{
	(void)cvode_mem;
	SUNContext_ClearErrHandlers(ctx);
	return SUNContext_PushErrHandler(ctx, handler, r);
}

int
ss_sun_route_arkode_errors(SUNContext ctx, void *arkode_mem, ss_sun_route *r)
{
	(void)arkode_mem;
	SUNContext_ClearErrHandlers(ctx);
	return SUNContext_PushErrHandler(ctx, handler, r);
}

#else /* SUNDIALS 6.x */

static void
handler(int code, const char *module, const char *function, char *msg, void *data)
{
	const ss_sun_route *r = data;
	(void)code; (void)module; (void)function;
	r->fn(msg, r->data);
}

int
ss_sun_context_create(SUNContext *ctx)
{
	return SUNContext_Create(NULL, ctx);
}

int
ss_sun_route_errors(SUNContext ctx, void *cvode_mem, ss_sun_route *r)
{
	(void)ctx;
	return CVodeSetErrHandlerFn(cvode_mem, handler, r);
}

int
ss_sun_route_arkode_errors(SUNContext ctx, void *arkode_mem, ss_sun_route *r)
{
	(void)ctx;
	return ARKStepSetErrHandlerFn(arkode_mem, handler, r);
}

#endif
