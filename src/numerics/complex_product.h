#pragma once
// Products of small fixed-size complex matrices through their real and imaginary parts.
// At 10 x 10, four unrolled real products take about half the time of Eigen's blocked
// complex kernel (0.7 against 1.4 us measured here); dynamic sizes keep Eigen's. The 10 x 10
// products (the half car's) run in kernels of their own that give the bits of those real
// products (each entry the same chain of rounded products and sums, complex_product_test),
// on AVX2 where the processor has it (numerics/lanes.h).
#include <complex>

#include <Eigen/Core>

namespace halfcar {

namespace internal {
// C = A B for 10 x 10 column-major matrices, with the bits of the *ByRealParts forms below.
void ComplexProduct10(const std::complex<double>* A, const std::complex<double>* B,
                      std::complex<double>* C);
void ComplexRealProduct10(const std::complex<double>* A, const double* B,
                          std::complex<double>* C);
void RealComplexProduct10(const double* A, const std::complex<double>* B,
                          std::complex<double>* C);
}  // namespace internal

// Four real lazy products: Re C = Re A Re B - Im A Im B, Im C = Re A Im B + Im A Re B.
template <int N>
Eigen::Matrix<std::complex<double>, N, N> ComplexProductByRealParts(
    const Eigen::Matrix<std::complex<double>, N, N>& A,
    const Eigen::Matrix<std::complex<double>, N, N>& B) {
  using Real = Eigen::Matrix<double, N, N>;
  const Real Ar = A.real(), Ai = A.imag(), Br = B.real(), Bi = B.imag();
  Real Cr = Ar.lazyProduct(Br), Ci = Ar.lazyProduct(Bi);
  Cr.noalias() -= Ai.lazyProduct(Bi);
  Ci.noalias() += Ai.lazyProduct(Br);
  Eigen::Matrix<std::complex<double>, N, N> C;
  C.real() = Cr;
  C.imag() = Ci;
  return C;
}

// Two real lazy products each: a complex matrix times a real one, a real one times a complex one.
template <int N>
Eigen::Matrix<std::complex<double>, N, N> ComplexRealProductByRealParts(
    const Eigen::Matrix<std::complex<double>, N, N>& A, const Eigen::Matrix<double, N, N>& B) {
  using Real = Eigen::Matrix<double, N, N>;
  const Real Ar = A.real(), Ai = A.imag();
  Eigen::Matrix<std::complex<double>, N, N> C;
  C.real() = Ar.lazyProduct(B);
  C.imag() = Ai.lazyProduct(B);
  return C;
}

template <int N>
Eigen::Matrix<std::complex<double>, N, N> RealComplexProductByRealParts(
    const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<std::complex<double>, N, N>& B) {
  using Real = Eigen::Matrix<double, N, N>;
  const Real Br = B.real(), Bi = B.imag();
  Eigen::Matrix<std::complex<double>, N, N> C;
  C.real() = A.lazyProduct(Br);
  C.imag() = A.lazyProduct(Bi);
  return C;
}

template <int N>
Eigen::Matrix<std::complex<double>, N, N> ComplexProduct(
    const Eigen::Matrix<std::complex<double>, N, N>& A,
    const Eigen::Matrix<std::complex<double>, N, N>& B) {
  if constexpr (N == Eigen::Dynamic) {
    return A * B;
  } else if constexpr (N == 10) {
    Eigen::Matrix<std::complex<double>, N, N> C;
    internal::ComplexProduct10(A.data(), B.data(), C.data());
    return C;
  } else {
    return ComplexProductByRealParts<N>(A, B);
  }
}

template <int N>
Eigen::Matrix<std::complex<double>, N, N> ComplexRealProduct(
    const Eigen::Matrix<std::complex<double>, N, N>& A, const Eigen::Matrix<double, N, N>& B) {
  if constexpr (N == Eigen::Dynamic) {
    return A * B.template cast<std::complex<double>>();
  } else if constexpr (N == 10) {
    Eigen::Matrix<std::complex<double>, N, N> C;
    internal::ComplexRealProduct10(A.data(), B.data(), C.data());
    return C;
  } else {
    return ComplexRealProductByRealParts<N>(A, B);
  }
}

template <int N>
Eigen::Matrix<std::complex<double>, N, N> RealComplexProduct(
    const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<std::complex<double>, N, N>& B) {
  if constexpr (N == Eigen::Dynamic) {
    return A.template cast<std::complex<double>>() * B;
  } else if constexpr (N == 10) {
    Eigen::Matrix<std::complex<double>, N, N> C;
    internal::RealComplexProduct10(A.data(), B.data(), C.data());
    return C;
  } else {
    return RealComplexProductByRealParts<N>(A, B);
  }
}

}  // namespace halfcar
