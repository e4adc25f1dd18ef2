#pragma once
// The SLICOT (Fortran 77) routines halfcar calls, with their Fortran argument lists (gfortran
// passes the lengths of CHARACTER arguments as trailing size_t values). They are the robust
// fallbacks of the Riccati and Lyapunov solves, so SLICOT with LAPACK, BLAS and the Fortran
// runtime comes as a plugin (src/plugins/slicot, control/slicot_plugin_abi.h), loaded by the
// first call; both throw InstallationError when it cannot be loaded.
#include <cstddef>

namespace halfcar::slicot {

// Loads the plugin (once per process); throws InstallationError when it is missing or from
// another version. A study calls it before it creates any file: its designs would otherwise
// fail one by one (and be stored as failed) wherever a fast route falls back to SLICOT.
void RequirePlugin();

// Continuous/discrete algebraic Riccati equation by the Schur vector method (Laub).
void sb02md(const char* dico, const char* hinv, const char* uplo, const char* scal,
            const char* sort, const int* n, double* a, const int* lda, double* g,
            const int* ldg, double* q, const int* ldq, double* rcond, double* wr, double* wi,
            double* s, const int* lds, double* u, const int* ldu, int* iwork, double* dwork,
            const int* ldwork, int* bwork, int* info, std::size_t, std::size_t, std::size_t,
            std::size_t, std::size_t);

// Continuous/discrete Lyapunov equation by the Bartels–Stewart method.
void sb03md(const char* dico, const char* job, const char* fact, const char* trana,
            const int* n, double* a, const int* lda, double* u, const int* ldu, double* c,
            const int* ldc, double* scale, double* sep, double* ferr, double* wr, double* wi,
            int* iwork, double* dwork, const int* ldwork, int* info, std::size_t, std::size_t,
            std::size_t, std::size_t);

}  // namespace halfcar::slicot
