#include "control/slicot.h"

#include <string>

#include "base/errors.h"
#include "base/plugin_loader.h"
#include "control/slicot_plugin_abi.h"

namespace halfcar::slicot {
namespace {

// The plugin's routines, loaded once per process and kept; base/plugin_loader.h says where it
// is looked for.
struct Routines {
  HalfcarSb02mdFunction sb02md = nullptr;
  HalfcarSb03mdFunction sb03md = nullptr;
  std::string error;  // why there are none
};

const Routines& Loaded() {
  static const Routines routines = [] {
    const OpenedPlugin loaded =
        OpenPlugin("halfcar_slicot.so", "the SLICOT plugin", "halfcar_slicot_abi",
                   HALFCAR_SLICOT_ABI, {"halfcar_slicot_sb02md", "halfcar_slicot_sb03md"});
    return Routines{
        reinterpret_cast<HalfcarSb02mdFunction>(loaded.Symbol("halfcar_slicot_sb02md")),
        reinterpret_cast<HalfcarSb03mdFunction>(loaded.Symbol("halfcar_slicot_sb03md")),
        loaded.error};
  }();
  if (routines.sb02md == nullptr) throw InstallationError(routines.error);
  return routines;
}

}  // namespace

void RequirePlugin() { Loaded(); }

void sb02md(const char* dico, const char* hinv, const char* uplo, const char* scal,
            const char* sort, const int* n, double* a, const int* lda, double* g,
            const int* ldg, double* q, const int* ldq, double* rcond, double* wr, double* wi,
            double* s, const int* lds, double* u, const int* ldu, int* iwork, double* dwork,
            const int* ldwork, int* bwork, int* info, std::size_t l1, std::size_t l2,
            std::size_t l3, std::size_t l4, std::size_t l5) {
  Loaded().sb02md(dico, hinv, uplo, scal, sort, n, a, lda, g, ldg, q, ldq, rcond, wr, wi, s,
                  lds, u, ldu, iwork, dwork, ldwork, bwork, info, l1, l2, l3, l4, l5);
}

void sb03md(const char* dico, const char* job, const char* fact, const char* trana,
            const int* n, double* a, const int* lda, double* u, const int* ldu, double* c,
            const int* ldc, double* scale, double* sep, double* ferr, double* wr, double* wi,
            int* iwork, double* dwork, const int* ldwork, int* info, std::size_t l1,
            std::size_t l2, std::size_t l3, std::size_t l4) {
  Loaded().sb03md(dico, job, fact, trana, n, a, lda, u, ldu, c, ldc, scale, sep, ferr, wr, wi,
                  iwork, dwork, ldwork, info, l1, l2, l3, l4);
}

}  // namespace halfcar::slicot
