// The SLICOT plugin: SLICOT's sb02md and sb03md behind control/slicot_plugin_abi.h. Built as
// a loadable module (halfcar_slicot.so) that only control/slicot.cc opens, on the first
// Schur-method Riccati or Bartels–Stewart Lyapunov solve.
#include "control/slicot_plugin_abi.h"

extern "C" {

// SLICOT's Fortran entry points (libslicot).
void sb02md_(const char*, const char*, const char*, const char*, const char*, const int*,
             double*, const int*, double*, const int*, double*, const int*, double*, double*,
             double*, double*, const int*, double*, const int*, int*, double*, const int*, int*,
             int*, size_t, size_t, size_t, size_t, size_t);
void sb03md_(const char*, const char*, const char*, const char*, const int*, double*,
             const int*, double*, const int*, double*, const int*, double*, double*, double*,
             double*, double*, int*, double*, const int*, int*, size_t, size_t, size_t, size_t);

__attribute__((visibility("default"))) const char* halfcar_slicot_abi(void) {
  return HALFCAR_SLICOT_ABI;
}

__attribute__((visibility("default"))) void halfcar_slicot_sb02md(
    const char* dico, const char* hinv, const char* uplo, const char* scal, const char* sort,
    const int* n, double* a, const int* lda, double* g, const int* ldg, double* q,
    const int* ldq, double* rcond, double* wr, double* wi, double* s, const int* lds,
    double* u, const int* ldu, int* iwork, double* dwork, const int* ldwork, int* bwork,
    int* info, size_t l1, size_t l2, size_t l3, size_t l4, size_t l5) {
  sb02md_(dico, hinv, uplo, scal, sort, n, a, lda, g, ldg, q, ldq, rcond, wr, wi, s, lds, u,
          ldu, iwork, dwork, ldwork, bwork, info, l1, l2, l3, l4, l5);
}

__attribute__((visibility("default"))) void halfcar_slicot_sb03md(
    const char* dico, const char* job, const char* fact, const char* trana, const int* n,
    double* a, const int* lda, double* u, const int* ldu, double* c, const int* ldc,
    double* scale, double* sep, double* ferr, double* wr, double* wi, int* iwork,
    double* dwork, const int* ldwork, int* info, size_t l1, size_t l2, size_t l3, size_t l4) {
  sb03md_(dico, job, fact, trana, n, a, lda, u, ldu, c, ldc, scale, sep, ferr, wr, wi, iwork,
          dwork, ldwork, info, l1, l2, l3, l4);
}

}  // extern "C"
