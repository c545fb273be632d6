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

/* The type instances, one per stepper file. */
extern const ss_stepper_type ss_rk4_type;
extern const ss_stepper_type ss_cvode_type;

#endif
