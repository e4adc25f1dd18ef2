#pragma once
// Four doubles computed side by side: the Monte Carlo integrates four road realizations at
// once, one per lane (one AVX register, or two SSE2 registers on the baseline instruction
// set). Only operations that round in a lane exactly as on a lone double (+, -, *, /,
// comparisons, selects, sign flips; no fused multiply-add, no approximate reciprocals), so
// that code written once for a type T computes bit for bit the same for T = double and in
// every lane of T = Lanes, on any instruction set.
//
// GCC/Clang vector extensions; every helper is always inlined: a 32-byte vector passed by value
// to a function compiled for another instruction set would be passed differently. Hence also
// GCC's -Wpsabi note on every such signature is off in files that include this one: no Lanes
// value crosses a call boundary.

#include <cmath>
#include <cstddef>
#include <new>

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace halfcar {

inline constexpr int kLanes = 4;
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double))));
// The compiler aligns Lanes to 16 bytes in code for the baseline instruction set and to 32 in
// code for AVX, and AVX code reads them with aligned loads: anything holding Lanes that baseline
// code allocates and AVX code reads is declared alignas(kLaneAlignment), or allocated by
// LaneAllocator.
inline constexpr std::size_t kLaneAlignment = 32;

template <typename T>
struct LaneAllocator {
  using value_type = T;
  LaneAllocator() = default;
  template <typename U>
  LaneAllocator(const LaneAllocator<U>&) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(kLaneAlignment)));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(kLaneAlignment)); }
  friend bool operator==(const LaneAllocator&, const LaneAllocator&) { return true; }
};
// Lane masks: all bits set where a comparison holds (the result type of a < b on Lanes).
using LaneMask = decltype(Lanes{} < Lanes{});

#define HALFCAR_LANES_INLINE inline __attribute__((always_inline))

// Kernels on Lanes come in two variants, for the baseline instruction set and for AVX2 (x86-64
// only; FMA stays off, so both round alike and give the same bits): a function with
// HALFCAR_AVX2_VARIANT compiles everything it calls, inlined, for AVX2.
#if defined(__x86_64__) && defined(__GNUC__)
#define HALFCAR_HAVE_AVX2_VARIANTS 1
#define HALFCAR_AVX2_VARIANT __attribute__((target("avx2"), flatten))
#endif
#define HALFCAR_BASELINE_VARIANT __attribute__((flatten))

// Defines `void name(Arg& a)`, running kernel(a) compiled for AVX2 where UseAvx2Variants(), else
// for the baseline instruction set.
#ifdef HALFCAR_HAVE_AVX2_VARIANTS
#define HALFCAR_LANE_KERNEL(name, Arg, kernel)                         \
  HALFCAR_BASELINE_VARIANT void name##Baseline(Arg& a) { kernel(a); } \
  HALFCAR_AVX2_VARIANT void name##Avx2(Arg& a) { kernel(a); }         \
  void name(Arg& a) {                                                  \
    if (UseAvx2Variants()) {                                           \
      name##Avx2(a);                                                   \
    } else {                                                           \
      name##Baseline(a);                                               \
    }                                                                  \
  }
#else
#define HALFCAR_LANE_KERNEL(name, Arg, kernel) \
  HALFCAR_BASELINE_VARIANT void name(Arg& a) { kernel(a); }
#endif

// Whether the AVX2 variants run: where the processor has AVX2, unless tests force the baseline
// (to check that both give the same bits).
bool UseAvx2Variants();
void ForceBaselineVariants(bool force);
// "avx2" or "baseline": what UseAvx2Variants chooses now.
const char* ActiveVariants();
// Forces the baseline variants while it lives (tests).
class ScopedBaselineVariants {
 public:
  ScopedBaselineVariants() { ForceBaselineVariants(true); }
  ~ScopedBaselineVariants() { ForceBaselineVariants(false); }
  ScopedBaselineVariants(const ScopedBaselineVariants&) = delete;
  ScopedBaselineVariants& operator=(const ScopedBaselineVariants&) = delete;
};

HALFCAR_LANES_INLINE Lanes Broadcast(double v) { return Lanes{v, v, v, v}; }

// Where `mask` holds, a, else b (per lane).
HALFCAR_LANES_INLINE Lanes Select(const LaneMask& mask, const Lanes& a, const Lanes& b) { return mask ? a : b; }
HALFCAR_LANES_INLINE double Select(bool condition, double a, double b) { return condition ? a : b; }

// |x|, written as the comparison the scalar code makes (x < 0 ? -x : x), so that -0 stays -0
// in both.
HALFCAR_LANES_INLINE double Abs(double x) { return x < 0.0 ? -x : x; }
HALFCAR_LANES_INLINE Lanes Abs(const Lanes& x) { return Select(x < 0.0, -x, x); }

// sgn(x) in {-1, 0, +1} (0 for +-0 and NaN), as the scalar (x > 0) - (x < 0).
HALFCAR_LANES_INLINE double Sign(double x) { return static_cast<double>((x > 0.0) - (x < 0.0)); }
HALFCAR_LANES_INLINE Lanes Sign(const Lanes& x) {
  return Select(x > 0.0, Broadcast(1.0), Broadcast(0.0)) -
         Select(x < 0.0, Broadcast(1.0), Broadcast(0.0));
}

// x^p by std::pow in each lane.
HALFCAR_LANES_INLINE double Pow(double x, double p) { return std::pow(x, p); }
HALFCAR_LANES_INLINE Lanes Pow(const Lanes& x, double p) {
  return Lanes{std::pow(x[0], p), std::pow(x[1], p), std::pow(x[2], p), std::pow(x[3], p)};
}

// Lanes where x is NaN or infinite (x - x is NaN exactly there).
HALFCAR_LANES_INLINE LaneMask NonFinite(const Lanes& x) { return (x - x) != (x - x); }
HALFCAR_LANES_INLINE bool NonFinite(double x) { return !std::isfinite(x); }

HALFCAR_LANES_INLINE bool Any(const LaneMask& mask) { return (mask[0] | mask[1] | mask[2] | mask[3]) != 0; }
HALFCAR_LANES_INLINE bool Any(bool condition) { return condition; }

// a or b, and a and not b, on masks and on bools.
HALFCAR_LANES_INLINE LaneMask Or(const LaneMask& a, const LaneMask& b) { return a | b; }
HALFCAR_LANES_INLINE bool Or(bool a, bool b) { return a || b; }
HALFCAR_LANES_INLINE LaneMask AndNot(const LaneMask& a, const LaneMask& b) { return a & ~b; }
HALFCAR_LANES_INLINE bool AndNot(bool a, bool b) { return a && !b; }

// terms[0] + ... + terms[N - 1] added as a balanced tree ((t0 + t1) + (t2 + t3)) + ...: a chain
// of log2 N dependent additions instead of N - 1, where the latency of one after the other
// bounds the kernels; the same rounding for T = double and in every lane.
template <int kBegin, int kEnd, typename T>
HALFCAR_LANES_INLINE T TreeSumOf(const T* terms) {
  if constexpr (kEnd - kBegin == 1) {
    return terms[kBegin];
  } else {
    constexpr int kMiddle = kBegin + (kEnd - kBegin + 1) / 2;
    return TreeSumOf<kBegin, kMiddle>(terms) + TreeSumOf<kMiddle, kEnd>(terms);
  }
}
template <int N, typename T>
HALFCAR_LANES_INLINE T TreeSum(const T (&terms)[N]) {
  return TreeSumOf<0, N>(terms);
}

// Counts 1 where `mask` holds: the counters of time fractions and crossings.
HALFCAR_LANES_INLINE Lanes OneWhere(const LaneMask& mask) {
  return Select(mask, Broadcast(1.0), Broadcast(0.0));
}
HALFCAR_LANES_INLINE double OneWhere(bool condition) { return condition ? 1.0 : 0.0; }

}  // namespace halfcar
