#include "numerics/complex_product.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "numerics/lanes.h"

namespace halfcar {
namespace {

using CMat = Eigen::Matrix<std::complex<double>, 10, 10>;
using RMat = Eigen::Matrix<double, 10, 10>;

bool SameBits(const CMat& a, const CMat& b) {
  return std::memcmp(a.data(), b.data(), sizeof(CMat)) == 0;
}

// Entries of every scale and sign, exact zeros of both signs and a structurally zero row and
// column (as the modal matrices have), so that signed zeros and cancellations are exercised.
template <class M>
M Sample(std::mt19937& rng, int zeros) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> exponent(-30, 30);
  M m;
  double* x = reinterpret_cast<double*>(m.data());
  const int count = static_cast<int>(sizeof(M) / sizeof(double));
  for (int i = 0; i < count; ++i) {
    x[i] = normal(rng) * std::pow(10.0, exponent(rng));
    if (zeros && i % zeros == 0) x[i] = i % 2 ? 0.0 : -0.0;
  }
  if (zeros) {
    m.row(3).setZero();
    m.col(7).setZero();
  }
  return m;
}

void ExpectKernelsGiveTheBitsOfTheRealProducts() {
  std::mt19937 rng(20261220);
  for (int trial = 0; trial < 300; ++trial) {
    const int zeros = trial % 3 == 0 ? 0 : 3 + trial % 5;
    const CMat A = Sample<CMat>(rng, zeros), B = Sample<CMat>(rng, zeros);
    const RMat R = Sample<RMat>(rng, zeros);
    EXPECT_TRUE(SameBits(ComplexProduct<10>(A, B), ComplexProductByRealParts<10>(A, B))) << trial;
    EXPECT_TRUE(SameBits(ComplexRealProduct<10>(A, R), ComplexRealProductByRealParts<10>(A, R)))
        << trial;
    EXPECT_TRUE(SameBits(RealComplexProduct<10>(R, B), RealComplexProductByRealParts<10>(R, B)))
        << trial;
  }
  // A product that is exactly zero keeps the sign the real products give it.
  const CMat zero = CMat::Zero();
  const CMat minus = CMat::Constant(std::complex<double>(-1.0, -1.0));
  EXPECT_TRUE(SameBits(ComplexProduct<10>(zero, minus), ComplexProductByRealParts<10>(zero, minus)));
  EXPECT_TRUE(std::signbit(ComplexRealProduct<10>(zero, RMat::Constant(-1.0))(0, 0).real()));
}

TEST(ComplexProduct, HalfCarKernelsGiveTheBitsOfTheRealProducts) {
  ExpectKernelsGiveTheBitsOfTheRealProducts();
}

TEST(ComplexProduct, BaselineKernelsGiveTheSameBits) {
  ScopedBaselineVariants baseline;
  ExpectKernelsGiveTheBitsOfTheRealProducts();
}

TEST(ComplexProduct, MatchesTheComplexProductToRoundOff) {
  std::mt19937 rng(7);
  const CMat A = Sample<CMat>(rng, 0), B = Sample<CMat>(rng, 0);
  const CMat C = ComplexProduct<10>(A, B);
  const CMat reference = A * B;
  // |entries| up to 1e30 squared: compare against the sum of magnitudes.
  const RMat bound = A.cwiseAbs() * B.cwiseAbs();
  for (int i = 0; i < 10; ++i) {
    for (int j = 0; j < 10; ++j) {
      EXPECT_LE(std::abs(C(i, j) - reference(i, j)), 1e-14 * bound(i, j)) << i << " " << j;
    }
  }
}

}  // namespace
}  // namespace halfcar
