/* tangent_impl.h -- what the tangent-aware steppers need to know about an
 * extended system (tangent.c). */
#ifndef SS_TANGENT_IMPL_H
#define SS_TANGENT_IMPL_H

#include "stickslip/ss_lyapunov.h"

/* The ss_tangent that made sys, or NULL when sys is not a tangent system
 * (recognised by its right-hand side and params). */
const ss_tangent *ss_tangent_of_system(const ss_system *sys);

#endif
