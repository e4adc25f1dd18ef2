// Build-time check (src/plugins/ceres_fit/CMakeLists.txt): Eigen allocates in this build as in
// Debian's libceres.a, which the fit plugin links statically.
//
// libceres.a's objects and ours each carry out-of-line copies of Eigen's inline functions, and
// the linker keeps one copy of each for both. Eigen's matrix storage takes its memory from
// aligned_malloc and returns it to aligned_free; which route these take depends on how the
// translation unit was compiled: plain malloc/free where malloc already aligns to Eigen's
// alignment (glibc, 64 bits, 16 bytes: EIGEN_MALLOC_ALREADY_ALIGNED), otherwise 16 bytes more
// and an offset pointer (EIGEN_MAX_ALIGN_BYTES 32 with -mavx, or any build with
// AddressSanitizer, where Eigen does not trust malloc). Compiled one way here and the other in
// libceres.a, memory that one side allocates is freed by the other: the fit's covariance
// crashed so inside ceres::internal::CovarianceImpl (ASan: "attempting free on address which
// was not malloc()-ed"; glibc: "double free or corruption").
//
// This program makes libceres do exactly that: the linker finds our copy of MatrixXd's resize
// first, and Ceres's covariance of a parameter block with a constant entry resizes a MatrixXd
// with it (to lift the tangent-space covariance to the block) and frees that matrix with its
// own inlined code. Agreeing settings print the covariance and exit 0; disagreeing ones abort.
#include <cstdio>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

// Our copy of the member libceres calls, emitted here so that the linker keeps it.
template void Eigen::PlainObjectBase<Eigen::MatrixXd>::resize(Eigen::Index, Eigen::Index);

namespace {

struct Parabola {
  double x, y;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(y) - (p[0] + p[1] * T(x) + p[2] * T(x * x));
    return true;
  }
};

}  // namespace

int main() {
  std::printf("Eigen here: EIGEN_MAX_ALIGN_BYTES %d, EIGEN_MALLOC_ALREADY_ALIGNED %d\n",
              EIGEN_MAX_ALIGN_BYTES, EIGEN_MALLOC_ALREADY_ALIGNED);
  double p[3] = {0.0, 0.0, 0.0};
  ceres::Problem problem;
  for (int i = 0; i < 10; ++i) {
    const double x = i, y = 1.0 + 2.0 * x + ((i % 3) - 1) * 0.1;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Parabola, 1, 3>(new Parabola{x, y}),
                             nullptr, p);
  }
  problem.SetManifold(p, new ceres::SubsetManifold(3, {2}));
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance covariance(options);
  const std::vector<std::pair<const double*, const double*>> block = {{p, p}};
  double c[9];
  if (!covariance.Compute(block, &problem) || !covariance.GetCovarianceBlock(p, p, c)) {
    std::fprintf(stderr, "eigen_agreement_check: the covariance could not be computed\n");
    return 1;
  }
  std::printf("libceres freed what this build's Eigen allocated: they agree (variance %g)\n", c[0]);
  return 0;
}
