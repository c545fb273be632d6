/* nvector_fast.h -- optimised kernels for a serial N_Vector (nvector_fast.c). */
#ifndef SS_NVECTOR_FAST_H
#define SS_NVECTOR_FAST_H

#include <sundials/sundials_nvector.h>

/* Point the hot entries of v's ops table at compiled loops; clones of v
 * inherit them.  v must be a serial vector (N_VNew_Serial). */
void ss_nvector_fast(N_Vector v);

#endif
