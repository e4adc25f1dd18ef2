#pragma once
// The C interface between halfcar and its SLICOT plugin (src/plugins/slicot): the two SLICOT
// routines halfcar calls, under the plugin's names, with SLICOT's own argument lists
// (control/slicot.h). SLICOT, LAPACK, BLAS and the Fortran runtime were a fifth of every
// process's start-up, for solves that run only when the fast routes fail.
#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

// Bumped whenever a function below changes; the host refuses a plugin whose
// halfcar_slicot_abi() differs from its own.
#define HALFCAR_SLICOT_ABI "halfcar-slicot-abi-1"

typedef const char* (*HalfcarSlicotAbiFunction)(void);

typedef void (*HalfcarSb02mdFunction)(const char*, const char*, const char*, const char*,
                                      const char*, const int*, double*, const int*, double*,
                                      const int*, double*, const int*, double*, double*, double*,
                                      double*, const int*, double*, const int*, int*, double*,
                                      const int*, int*, int*, size_t, size_t, size_t, size_t,
                                      size_t);

typedef void (*HalfcarSb03mdFunction)(const char*, const char*, const char*, const char*,
                                      const int*, double*, const int*, double*, const int*,
                                      double*, const int*, double*, double*, double*, double*,
                                      double*, int*, double*, const int*, int*, size_t, size_t,
                                      size_t, size_t);

#ifdef __cplusplus
}
#endif
