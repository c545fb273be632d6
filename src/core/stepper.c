/* stepper.c -- the generic stepper handle: argument checks, the failure
 * contract and the error message with time and state, over any type. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/ss_stepper.h"
#include "stepper_impl.h"

#define ERR_LEN 1024

struct ss_stepper {
	const ss_stepper_type *type;
	void *state;
	ss_system sys;
	double t;          /* time of the last successful reset/advance */
	int ready;         /* reset has been called */
	char err[ERR_LEN];
};

/* The registry (stepper_types.def): pointers to the exported pointers,
 * constants, so that each type's instance stays static in its file. */
#define SS_STEPPER_TYPE(P) extern const ss_stepper_type *const P;
#include "stepper_types.def"
#undef SS_STEPPER_TYPE
static const ss_stepper_type *const *const all_types[] = {
#define SS_STEPPER_TYPE(P) &P,
#include "stepper_types.def"
#undef SS_STEPPER_TYPE
};
#define N_TYPES (sizeof all_types / sizeof all_types[0])

void
ss_msg(char *msg, size_t len, const char *fmt, ...)
{
	va_list ap;
	if (!msg || len == 0)
		return;
	va_start(ap, fmt);
	vsnprintf(msg, len, fmt, ap);
	va_end(ap);
}

int
ss_check_adaptive(const char *name, const ss_stepper_config *cfg, char *msg, size_t len)
{
	if (!(cfg->rtol > 0) || !isfinite(cfg->rtol) || cfg->rtol >= 1) {
		ss_msg(msg, len, "%s: rtol = %g must lie in (0, 1)", name, cfg->rtol);
		return SS_EINVAL;
	}
	if (!(cfg->atol > 0) || !isfinite(cfg->atol)) {
		ss_msg(msg, len, "%s: atol = %g must be a finite number > 0", name, cfg->atol);
		return SS_EINVAL;
	}
	if (!(cfg->h > 0) || !isfinite(cfg->h)) {
		ss_msg(msg, len, "%s: h = %g (the first step) must be a finite number > 0", name,
		       cfg->h);
		return SS_EINVAL;
	}
	if (cfg->max_steps < 1) {
		ss_msg(msg, len, "%s: max_steps = %ld must be >= 1", name, cfg->max_steps);
		return SS_EINVAL;
	}
	if (!(cfg->h_max >= 0) || !isfinite(cfg->h_max)) {
		ss_msg(msg, len, "%s: h_max = %g must be >= 0 (0: unlimited)", name, cfg->h_max);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

int
ss_check_jac(const char *name, const ss_stepper_config *cfg, char *msg, size_t len)
{
	if (cfg->jac != SS_JAC_ANALYTIC && cfg->jac != SS_JAC_FD) {
		ss_msg(msg, len, "%s: jac = %d must be SS_JAC_ANALYTIC (0) or SS_JAC_FD (1)", name,
		       cfg->jac);
		return SS_EINVAL;
	}
	return SS_SUCCESS;
}

/* A double is not finite exactly when its exponent bits are all ones.  The
 * test on the bits, or-ed over four components at a time, has no branch a
 * component: it runs on every right-hand side of GSL's steppers (rhs_wrap)
 * and on every step, and the branch a component was ~8 % of a periodic
 * orbit's Floquet run on the 72-dimensional tangent system (perf, V0 =
 * 0.03). */
#define EXP_BITS UINT64_C(0x7ff0000000000000)

static inline uint64_t
not_finite(double x)
{
	uint64_t b;
	memcpy(&b, &x, sizeof b);
	return (b & EXP_BITS) == EXP_BITS;
}

int
ss_all_finite(const double y[], size_t n)
{
	size_t i = 0;
	for (; i + 4 <= n; i += 4)
		if (not_finite(y[i]) | not_finite(y[i + 1]) | not_finite(y[i + 2])
		    | not_finite(y[i + 3]))
			return 0;
	for (; i < n; i++)
		if (not_finite(y[i]))
			return 0;
	return 1;
}

/* SS_STEPPER_CONFIG_INIT (ss_stepper.h) holds the values, written once:
 * h = 1e-3 the paper's RK4 step; atol = 1e-10 because the states are
 * O(1e-3..1e-1), far above it. */
void
ss_stepper_config_default(ss_stepper_config *cfg)
{
	*cfg = (ss_stepper_config)SS_STEPPER_CONFIG_INIT;
}

size_t
ss_stepper_type_count(void)
{
	return N_TYPES;
}

const ss_stepper_type *
ss_stepper_type_at(size_t i)
{
	return i < N_TYPES ? *all_types[i] : NULL;
}

const ss_stepper_type *
ss_stepper_type_by_name(const char *name)
{
	for (size_t i = 0; name && i < N_TYPES; i++)
		if (strcmp((*all_types[i])->name, name) == 0)
			return *all_types[i];
	return NULL;
}

const char *
ss_stepper_type_name(const ss_stepper_type *type)
{
	return type->name;
}

const char *
ss_stepper_type_summary(const ss_stepper_type *type)
{
	return type->summary;
}

const char *
ss_stepper_type_cost(const ss_stepper_type *type)
{
	return type->cost;
}

unsigned
ss_stepper_type_flags(const ss_stepper_type *type)
{
	return type->flags;
}

int
ss_stepper_type_has(const ss_stepper_type *type, unsigned flags)
{
	return (type->flags & flags) == flags;
}

int
ss_stepper_type_order(const ss_stepper_type *type)
{
	return type->order;
}

const ss_stepper_type *
ss_stepper_type_tangent(const ss_stepper_type *type)
{
	return type->tangent ? *type->tangent : type;
}

int
ss_stepper_type_check(const ss_stepper_type *type, const ss_stepper_config *cfg, char *msg,
		      size_t len)
{
	if (!type || !cfg) {
		ss_msg(msg, len, "stepper: no type or no configuration");
		return SS_EINVAL;
	}
	return type->check(type, cfg, msg, len);
}

ss_stepper *
ss_stepper_alloc(const ss_stepper_type *type, const ss_system *sys,
		 const ss_stepper_config *cfg, char *msg, size_t len)
{
	ss_stepper_config def;
	if (!type || !sys || !sys->rhs || sys->dim == 0) {
		ss_msg(msg, len, "stepper: no type or an empty system");
		return NULL;
	}
	if (!cfg) {
		ss_stepper_config_default(&def);
		cfg = &def;
	}
	if (type->check(type, cfg, msg, len) != SS_SUCCESS)
		return NULL;
	ss_stepper *s = calloc(1, sizeof *s);
	if (!s) {
		ss_msg(msg, len, "stepper: out of memory");
		return NULL;
	}
	s->type = type;
	s->sys = *sys;
	s->state = type->alloc(type, &s->sys, cfg, msg, len);
	if (!s->state) {
		free(s);
		return NULL;
	}
	return s;
}

void
ss_stepper_free(ss_stepper *s)
{
	if (!s)
		return;
	s->type->free(s->state);
	free(s);
}

int
ss_stepper_reset(ss_stepper *s, double t0, const double y0[])
{
	s->err[0] = '\0';
	if (!isfinite(t0) || !ss_all_finite(y0, s->sys.dim)) {
		ss_msg(s->err, sizeof s->err, "reset: initial time or state is not finite");
		return SS_EINVAL;
	}
	int status = s->type->reset(s->state, t0, y0);
	if (status == SS_SUCCESS) {
		s->t = t0;
		s->ready = 1;
	} else {
		ss_msg(s->err, sizeof s->err, "reset failed: %s", ss_status_name(status));
	}
	return status;
}

/* "at t = T, y = [..]: reason" with 17 significant digits, so that the
 * failing point can be fed back with --y0 and reproduced. */
static void
format_failure(ss_stepper *s, double t, const double y[], const char *reason)
{
	size_t off = 0;
	off += (size_t)snprintf(s->err, sizeof s->err, "%s failed at t = %.17g, y = [",
				s->type->name, t);
	for (size_t i = 0; i < s->sys.dim && off < sizeof s->err; i++)
		off += (size_t)snprintf(s->err + off, sizeof s->err - off, "%s%.17g",
					i ? ", " : "", y[i]);
	if (off < sizeof s->err)
		snprintf(s->err + off, sizeof s->err - off, "]: %s", reason);
}

int
ss_stepper_advance(ss_stepper *s, double t_out, double *t, double y[])
{
	char reason[512] = "";
	s->err[0] = '\0';
	if (!s->ready) {
		ss_msg(s->err, sizeof s->err, "advance before reset");
		return SS_EINVAL;
	}
	if (!isfinite(t_out) || t_out < s->t) {
		ss_msg(s->err, sizeof s->err,
		       "advance: t_out = %.17g must be finite and >= the current time %.17g",
		       t_out, s->t);
		return SS_EINVAL;
	}
	int status = s->type->advance(s->state, t_out, t, y, reason, sizeof reason);
	if (status < 0) {
		format_failure(s, *t, y, reason[0] ? reason : ss_status_name(status));
	} else {
		s->t = *t;
		if (status == SS_STOPPED)
			ss_msg(s->err, sizeof s->err, "%s", reason);
	}
	return status;
}

int
ss_stepper_set_event(ss_stepper *s, ss_event_fn g, int direction, void *data)
{
	if (direction < -1 || direction > 1) {
		ss_msg(s->err, sizeof s->err,
		       "set_event: direction = %d must be -1 (falling), 0 (either) or 1 (rising)",
		       direction);
		return SS_EINVAL;
	}
	if (!s->type->set_event) {
		if (!g)
			return SS_SUCCESS;
		ss_msg(s->err, sizeof s->err, "set_event: %s has no events", s->type->name);
		return SS_EINVAL;
	}
	s->ready = 0;   /* an event changes the problem: reset before advancing */
	return s->type->set_event(s->state, g, direction, data);
}

void
ss_stepper_get_stats(const ss_stepper *s, ss_stepper_stats *st)
{
	memset(st, 0, sizeof *st);
	s->type->stats(s->state, st);
}

const char *
ss_stepper_name(const ss_stepper *s)
{
	return s->type->name;
}

const ss_stepper_type *
ss_stepper_get_type(const ss_stepper *s)
{
	return s->type;
}

void *
ss_stepper_impl(const ss_stepper *s, const ss_stepper_type *T)
{
	return s && s->type == T ? s->state : NULL;
}

const ss_system *
ss_stepper_system(const ss_stepper *s)
{
	return &s->sys;
}

const char *
ss_stepper_error(const ss_stepper *s)
{
	return s->err;
}

