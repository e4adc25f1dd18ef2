#include "numerics/complex_product.h"

#include <cstring>

#include "numerics/lanes.h"

namespace halfcar {
namespace internal {

namespace {

using cd = std::complex<double>;
constexpr int kN = 10;
constexpr int kPackets = kN / 2;  // four doubles, two complex numbers, per packet of a column

// Four doubles in memory of any alignment: memcpy, which compilers turn into one unaligned
// vector load or store (an access through an under-aligned vector type is what clang's UBSan
// reports as misaligned).
HALFCAR_LANES_INLINE Lanes Load(const double* p) {
  Lanes v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
HALFCAR_LANES_INLINE void Store(double* p, const Lanes& v) { __builtin_memcpy(p, &v, sizeof v); }

// The products below form each entry as the Eigen expressions of complex_product.h do
// (checked bit for bit in complex_product_test), each product and sum rounded (no fused
// multiply-add): a lazy product into a plain matrix as the chain s = a_0 b_0, s = a_k b_k + s
// over k in order; a lazy product into the real or imaginary part of a complex matrix (a
// strided destination, so computed entry by entry) as the sum of the ten products in the
// tree ((p0 + p1) + (p2 + (p3 + p4))) + ((p5 + p6) + (p7 + (p8 + p9))) of Eigen's unrolled
// reduction. Complex entries are interleaved (re, im): one packet holds two rows' real and
// imaginary parts, and each lane carries its own sum.
struct Operands {
  const double* a;
  const double* b;
  double* c;
};

HALFCAR_LANES_INLINE Lanes TreeOfTen(const Lanes* p) {
  return ((p[0] + p[1]) + (p[2] + (p[3] + p[4]))) + ((p[5] + p[6]) + (p[7] + (p[8] + p[9])));
}

// C = A B, complex: Re C = Re A Re B - Im A Im B and Im C = Re A Im B + Im A Re B, each of
// the four real products a chain of its own, subtracted and added at the end.
HALFCAR_LANES_INLINE void ComplexComplex(Operands& o) {
  for (int j = 0; j < kN; ++j) {
    const double* b = o.b + 2 * kN * j;
    Lanes by_re[kPackets], by_im[kPackets];  // chains of A times Re B(k, j) and Im B(k, j)
    for (int r = 0; r < kPackets; ++r) {
      const Lanes a = Load(o.a + 4 * r);
      by_re[r] = a * Broadcast(b[0]);
      by_im[r] = a * Broadcast(b[1]);
    }
    for (int k = 1; k < kN; ++k) {
      const Lanes re = Broadcast(b[2 * k]), im = Broadcast(b[2 * k + 1]);
      for (int r = 0; r < kPackets; ++r) {
        const Lanes a = Load(o.a + 2 * kN * k + 4 * r);
        by_re[r] = a * re + by_re[r];
        by_im[r] = a * im + by_im[r];
      }
    }
    for (int r = 0; r < kPackets; ++r) {
      // by_re = [ReA ReB, ImA ReB, ...], by_im swapped = [ImA ImB, ReA ImB, ...].
      // __builtin_shufflevector: GCC (12 on) and clang, whose fuzz build compiles this too.
      const Lanes swapped = __builtin_shufflevector(by_im[r], by_im[r], 1, 0, 3, 2);
      const Lanes difference = by_re[r] - swapped, sum = by_re[r] + swapped;
      Store(o.c + 2 * kN * j + 4 * r, __builtin_shufflevector(difference, sum, 0, 5, 2, 7));
    }
  }
}

// C = A B, A complex, B real: Re C = Re A B and Im C = Im A B, tree sums.
HALFCAR_LANES_INLINE void ComplexReal(Operands& o) {
  for (int j = 0; j < kN; ++j) {
    const double* b = o.b + kN * j;
    for (int r = 0; r < kPackets; ++r) {
      Lanes p[kN];
      for (int k = 0; k < kN; ++k) p[k] = Load(o.a + 2 * kN * k + 4 * r) * Broadcast(b[k]);
      Store(o.c + 2 * kN * j + 4 * r, TreeOfTen(p));
    }
  }
}

// C = A B, A real, B complex: Re C = A Re B and Im C = A Im B, tree sums. A's entries are
// doubled ([a_0, a_0, a_1, a_1], ...) to meet B's interleaved pairs.
HALFCAR_LANES_INLINE void RealComplex(Operands& o) {
  alignas(kLaneAlignment) double doubled[2 * kN * kN];
  for (int i = 0; i < kN * kN; ++i) doubled[2 * i] = doubled[2 * i + 1] = o.a[i];
  for (int j = 0; j < kN; ++j) {
    const double* b = o.b + 2 * kN * j;
    for (int r = 0; r < kPackets; ++r) {
      Lanes p[kN];
      for (int k = 0; k < kN; ++k) {
        const Lanes bk = {b[2 * k], b[2 * k + 1], b[2 * k], b[2 * k + 1]};
        p[k] = Load(doubled + 2 * kN * k + 4 * r) * bk;
      }
      Store(o.c + 2 * kN * j + 4 * r, TreeOfTen(p));
    }
  }
}

HALFCAR_LANE_KERNEL(RunComplexComplex, Operands, ComplexComplex)
HALFCAR_LANE_KERNEL(RunComplexReal, Operands, ComplexReal)
HALFCAR_LANE_KERNEL(RunRealComplex, Operands, RealComplex)

}  // namespace

void ComplexProduct10(const cd* A, const cd* B, cd* C) {
  Operands o{reinterpret_cast<const double*>(A), reinterpret_cast<const double*>(B),
             reinterpret_cast<double*>(C)};
  RunComplexComplex(o);
}

void ComplexRealProduct10(const cd* A, const double* B, cd* C) {
  Operands o{reinterpret_cast<const double*>(A), B, reinterpret_cast<double*>(C)};
  RunComplexReal(o);
}

void RealComplexProduct10(const double* A, const cd* B, cd* C) {
  Operands o{A, reinterpret_cast<const double*>(B), reinterpret_cast<double*>(C)};
  RunRealComplex(o);
}

}  // namespace internal
}  // namespace halfcar
