#include "control/slicot.h"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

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

// Optimized LAPACK and BLAS kernels (ATLAS's, which Debian's Ceres pulls in) choose how they
// peel and block their loops by the address of the data, so the same input at another
// address can round differently: after a
// Newton–Kleinman solve one design's stroke Gramian differed by about 2e-13 relative from one
// solve to the next, by where the heap had put its matrices. Every array therefore goes to SLICOT through 64-byte-aligned
// staging, copied in before the call and back after it.
class AlignedStaging {
 public:
  // Reserves room for `count` doubles at `data`; call for every array before Stage.
  void Add(double* data, std::size_t count) {
    arrays_.push_back({data, count, total_});
    total_ += (count + kDoublesPerLine - 1) / kDoublesPerLine * kDoublesPerLine;
  }
  // Copies the arrays in; returns their staged addresses, in the order added.
  std::vector<double*> Stage() {
    storage_.reset(static_cast<double*>(
        std::aligned_alloc(kLineBytes, std::max(total_, kDoublesPerLine) * sizeof(double))));
    if (!storage_) throw std::bad_alloc();
    std::vector<double*> staged;
    for (const Array& a : arrays_) {
      std::copy(a.data, a.data + a.count, storage_.get() + a.offset);
      staged.push_back(storage_.get() + a.offset);
    }
    return staged;
  }
  ~AlignedStaging() {
    if (!storage_) return;
    for (const Array& a : arrays_) {
      std::copy(storage_.get() + a.offset, storage_.get() + a.offset + a.count, a.data);
    }
  }

 private:
  static constexpr std::size_t kLineBytes = 64;
  static constexpr std::size_t kDoublesPerLine = kLineBytes / sizeof(double);
  struct Array {
    double* data;
    std::size_t count, offset;
  };
  struct Free {
    void operator()(double* p) const { std::free(p); }
  };
  std::vector<Array> arrays_;
  std::size_t total_ = 0;
  std::unique_ptr<double, Free> storage_;
};

std::size_t Count(int leading, int columns) {
  return static_cast<std::size_t>(std::max(leading, 0)) *
         static_cast<std::size_t>(std::max(columns, 0));
}

}  // namespace

void RequirePlugin() { Loaded(); }

void sb02md(const char* dico, const char* hinv, const char* uplo, const char* scal,
            const char* sort, const int* n, double* a, const int* lda, double* g,
            const int* ldg, double* q, const int* ldq, double* rcond, double* wr, double* wi,
            double* s, const int* lds, double* u, const int* ldu, int* iwork, double* dwork,
            const int* ldwork, int* bwork, int* info, std::size_t l1, std::size_t l2,
            std::size_t l3, std::size_t l4, std::size_t l5) {
  const Routines& routines = Loaded();
  const int n2 = 2 * *n;
  AlignedStaging staging;
  staging.Add(a, Count(*lda, *n));
  staging.Add(g, Count(*ldg, *n));
  staging.Add(q, Count(*ldq, *n));
  staging.Add(wr, Count(n2, 1));
  staging.Add(wi, Count(n2, 1));
  staging.Add(s, Count(*lds, n2));
  staging.Add(u, Count(*ldu, n2));
  staging.Add(dwork, Count(*ldwork, 1));
  const std::vector<double*> x = staging.Stage();
  routines.sb02md(dico, hinv, uplo, scal, sort, n, x[0], lda, x[1], ldg, x[2], ldq, rcond, x[3],
                  x[4], x[5], lds, x[6], ldu, iwork, x[7], ldwork, bwork, info, l1, l2, l3, l4,
                  l5);
}

void sb03md(const char* dico, const char* job, const char* fact, const char* trana,
            const int* n, double* a, const int* lda, double* u, const int* ldu, double* c,
            const int* ldc, double* scale, double* sep, double* ferr, double* wr, double* wi,
            int* iwork, double* dwork, const int* ldwork, int* info, std::size_t l1,
            std::size_t l2, std::size_t l3, std::size_t l4) {
  const Routines& routines = Loaded();
  AlignedStaging staging;
  staging.Add(a, Count(*lda, *n));
  staging.Add(u, Count(*ldu, *n));
  staging.Add(c, Count(*ldc, *n));
  staging.Add(wr, Count(*n, 1));
  staging.Add(wi, Count(*n, 1));
  staging.Add(dwork, Count(*ldwork, 1));
  const std::vector<double*> x = staging.Stage();
  routines.sb03md(dico, job, fact, trana, n, x[0], lda, x[1], ldu, x[2], ldc, scale, sep, ferr,
                  x[3], x[4], iwork, x[5], ldwork, info, l1, l2, l3, l4);
}

}  // namespace halfcar::slicot
