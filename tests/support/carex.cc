#include "support/carex.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

extern "C" {
// SLICOT's CAREX generator and CARE condition estimator (Fortran 77; gfortran passes the
// lengths of CHARACTER arguments last, LOGICAL as a 4-byte integer).
void bb01ad_(const char* def, const int* nr, double* dpar, int* ipar, const int* bpar,
             char* chpar, int* vec, int* n, int* m, int* p, double* a, const int* lda,
             double* b, const int* ldb, double* c, const int* ldc, double* g, const int* ldg,
             double* q, const int* ldq, double* x, const int* ldx, double* dwork,
             const int* ldwork, int* info, std::size_t def_length, std::size_t chpar_length);
void sb02qd_(const char* job, const char* fact, const char* trana, const char* uplo,
             const char* lyapun, const int* n, const double* a, const int* lda, double* t,
             const int* ldt, double* u, const int* ldu, const double* g, const int* ldg,
             const double* q, const int* ldq, const double* x, const int* ldx, double* sep,
             double* rcond, double* ferr, int* iwork, double* dwork, const int* ldwork,
             int* info, std::size_t, std::size_t, std::size_t, std::size_t, std::size_t);
}

namespace halfcar::testing {
namespace {

// Every example fits: the largest, 4.2, has n = 100.
constexpr int kLeading = 128;

bool IsHurwitz(const Eigen::MatrixXd& M) { return M.eigenvalues().real().maxCoeff() < 0; }

// A power of ten as "1e-8", "1e6" (1 as "1"), anything else as %g does.
std::string ShortNumber(double value) {
  const double exponent = std::log10(std::abs(value));
  if (value > 0 && exponent != 0 && std::abs(exponent - std::round(exponent)) < 1e-12) {
    return "1e" + std::to_string(static_cast<int>(std::round(exponent)));
  }
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

CarexExample Generate(int group, int number, const double* parameter) {
  const int nr[2] = {group, number};
  double dpar[7] = {};
  int ipar[4] = {};
  if (parameter != nullptr) dpar[0] = *parameter;
  // B and R rather than G = B R^-1 B', R and Q unpacked, Q itself rather than C and W.
  const int bpar[6] = {0, 1, 0, 1, 1, 0};
  char chpar[255];
  int vec[9] = {};
  int n = 0, m = 0, p = 0, info = 0;
  std::vector<double> a(kLeading * kLeading), b(kLeading * kLeading), c(kLeading * kLeading),
      g(kLeading * kLeading), q(kLeading * kLeading), x(kLeading * kLeading),
      dwork(kLeading * kLeading);
  const int ld = kLeading, ldwork = kLeading * kLeading;
  bb01ad_(parameter != nullptr ? "N" : "D", nr, dpar, ipar, bpar, chpar, vec, &n, &m, &p,
          a.data(), &ld, b.data(), &ld, c.data(), &ld, g.data(), &ld, q.data(), &ld, x.data(),
          &ld, dwork.data(), &ldwork, &info, 1, sizeof chpar);
  const std::string id = std::to_string(group) + "." + std::to_string(number);
  if (info != 0) {
    throw std::runtime_error("CAREX example " + id + ": BB01AD returned info " +
                             std::to_string(info));
  }
  CarexExample e;
  e.group = group;
  e.number = number;
  e.default_parameter = parameter == nullptr;
  e.parameter = dpar[0];
  e.name = e.default_parameter ? id : id + " eps=" + ShortNumber(e.parameter);
  e.note = std::string(chpar, sizeof chpar);
  e.note.erase(e.note.find_last_not_of(' ') + 1);
  using Map = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
  const Eigen::OuterStride<> stride(kLeading);
  e.A = Map(a.data(), n, n, stride);
  e.B = Map(b.data(), n, m, stride);
  e.Q = Map(q.data(), n, n, stride);
  e.R = Map(g.data(), m, m, stride);
  if (vec[8] != 0) e.X = Eigen::MatrixXd(Map(x.data(), n, n, stride));
  return e;
}

}  // namespace

CarexExample GenerateCarex(int group, int number) { return Generate(group, number, nullptr); }

CarexExample GenerateCarex(int group, int number, double parameter) {
  if (group != 2) throw std::invalid_argument("CAREX: only group 2 takes a parameter here");
  return Generate(group, number, &parameter);
}

std::vector<CarexExample> CarexDefaults() {
  std::vector<CarexExample> all;
  const int examples[][2] = {{1, 1}, {1, 2}, {2, 1}, {2, 2}, {2, 3}, {2, 4}, {2, 5}, {2, 6},
                             {2, 7}, {2, 8}, {3, 1}, {3, 2}, {4, 1}, {4, 2}, {4, 3}};
  for (const auto& [group, number] : examples) all.push_back(GenerateCarex(group, number));
  return all;
}

Eigen::MatrixXd CarexControlGramian(const CarexExample& e) {
  return e.B * e.R.llt().solve(e.B.transpose());
}

namespace {

using LongMatrix = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LongComplexMatrix =
    Eigen::Matrix<std::complex<long double>, Eigen::Dynamic, Eigen::Dynamic>;

// N = B R^-1 B' in long double by a Cholesky factor of R of its own; nullopt unless R > 0.
std::optional<LongMatrix> LongControlGramian(const CarexExample& e) {
  const Eigen::Index m = e.R.rows();
  LongMatrix L = LongMatrix::Zero(m, m);
  for (Eigen::Index j = 0; j < m; ++j) {
    long double d = e.R(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0)) return std::nullopt;
    L(j, j) = std::sqrt(d);
    for (Eigen::Index i = j + 1; i < m; ++i) {
      long double v = e.R(i, j);
      for (Eigen::Index k = 0; k < j; ++k) v -= L(i, k) * L(j, k);
      L(i, j) = v / L(j, j);
    }
  }
  // W = L^-1 B' by forward substitution; N = W' W.
  LongMatrix W = e.B.transpose().cast<long double>();
  for (Eigen::Index i = 0; i < m; ++i) {
    for (Eigen::Index k = 0; k < i; ++k) W.row(i) -= L(i, k) * W.row(k);
    W.row(i) /= L(i, i);
  }
  return LongMatrix(W.transpose() * W);
}

long double LongResidual(const LongMatrix& A, const LongMatrix& N, const LongMatrix& Q,
                         const LongMatrix& X) {
  const LongMatrix XA = X * A, XNX = X * N * X;
  return (XA.transpose() + XA - XNX + Q).norm() / (2 * XA.norm() + XNX.norm() + Q.norm());
}

// Solves Ac' X + X Ac = C for symmetric C; nullopt unless Ac is Hurwitz. With Ac = U T U^H
// (complex Schur, T upper triangular): T^H Y + Y T = U^H C U, X = U Y U^H.
std::optional<LongMatrix> LongLyapunov(const LongMatrix& Ac, const LongMatrix& C) {
  const Eigen::Index n = Ac.rows();
  const Eigen::ComplexSchur<LongMatrix> schur(Ac);
  if (schur.info() != Eigen::Success) return std::nullopt;
  const LongComplexMatrix& T = schur.matrixT();
  const LongComplexMatrix& U = schur.matrixU();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(T(i, i).real() < 0)) return std::nullopt;
  }
  const LongComplexMatrix F = U.adjoint() * C.cast<std::complex<long double>>() * U;
  LongComplexMatrix Y(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < n; ++i) {
      std::complex<long double> sum = F(i, j);
      for (Eigen::Index k = 0; k < i; ++k) sum -= std::conj(T(k, i)) * Y(k, j);
      for (Eigen::Index k = 0; k < j; ++k) sum -= Y(i, k) * T(k, j);
      Y(i, j) = sum / (std::conj(T(i, i)) + T(j, j));
    }
  }
  const LongMatrix X = (U * Y * U.adjoint()).real();
  return LongMatrix(0.5L * (X + X.transpose()));
}

}  // namespace

double CarexLongDoubleResidual(const CarexExample& e, const Eigen::MatrixXd& X) {
  const std::optional<LongMatrix> N = LongControlGramian(e);
  if (!N) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(
      LongResidual(e.A.cast<long double>(), *N, e.Q.cast<long double>(), X.cast<long double>()));
}

std::optional<Eigen::MatrixXd> CarexLongDoubleSolution(const CarexExample& e,
                                                       const Eigen::MatrixXd& X0,
                                                       double* change) {
  const std::optional<LongMatrix> N = LongControlGramian(e);
  if (!N) return std::nullopt;
  const LongMatrix A = e.A.cast<long double>(), Q = e.Q.cast<long double>();
  LongMatrix X = X0.cast<long double>();
  // Quadratic convergence from a good start, linear where sep(Ac) is small; then the changes
  // settle at the round-off of the Lyapunov solves: three steps that do not halve the
  // smallest change so far end it.
  std::vector<long double> changes;
  long double smallest = std::numeric_limits<long double>::infinity();
  int stalled = 0;
  for (int step = 0; step < 60 && stalled < 3; ++step) {
    const std::optional<LongMatrix> next = LongLyapunov(A - *N * X, -(Q + X * *N * X));
    if (!next) return std::nullopt;
    changes.push_back((*next - X).norm() / next->norm());
    X = *next;
    if (changes.back() <= 1e-18L) break;
    stalled = changes.back() > 0.5L * smallest ? stalled + 1 : 0;
    smallest = std::min(smallest, changes.back());
  }
  // Converged: the last change bounds the error; stalled: the changes of the last steps.
  const auto last = changes.back() <= 1e-18L
                        ? changes.end() - 1
                        : changes.end() - std::min<std::ptrdiff_t>(3, changes.size());
  *change = static_cast<double>(*std::max_element(last, changes.end()));
  return Eigen::MatrixXd(X.cast<double>());
}

CarexConditioning EstimateCarexConditioning(const CarexExample& e, const Eigen::MatrixXd& X) {
  const int n = static_cast<int>(e.A.rows());
  const Eigen::MatrixXd N = CarexControlGramian(e);
  Eigen::MatrixXd a = e.A, g = N, q = e.Q, x = X, t(n, n), u(n, n);
  const int ldwork = 4 * n * n + 5 * n + 64 * n;
  std::vector<double> dwork(ldwork);
  std::vector<int> iwork(n * n);
  double sep = 0, rcond = 0, ferr = 0;
  int info = 0;
  sb02qd_("C", "N", "N", "U", "O", &n, a.data(), &n, t.data(), &n, u.data(), &n, g.data(), &n,
          q.data(), &n, x.data(), &n, &sep, &rcond, &ferr, iwork.data(), dwork.data(), &ldwork,
          &info, 1, 1, 1, 1, 1);
  CarexConditioning c;
  const Eigen::JacobiSVD<Eigen::MatrixXd> r(e.R);
  c.control_weight_condition = r.singularValues()(0) / r.singularValues()(e.R.rows() - 1);
  const double XA = (X * e.A).norm(), XNX = (X * N * X).norm(), Qn = e.Q.norm();
  c.normwise_scaling = (2 * e.A.norm() * X.norm() + N.norm() * X.squaredNorm() + Qn) /
                       (2 * XA + XNX + Qn);
  const Eigen::MatrixXd absX = X.cwiseAbs();
  c.scaling = (2 * (absX * e.A.cwiseAbs()).norm() + (absX * N.cwiseAbs() * absX).norm() + Qn) /
              (2 * XA + XNX + Qn);
  // info = n + 1: the closed loop and its mirror have (nearly) common eigenvalues; the
  // estimate was made with perturbed ones and stands. Otherwise info != 0 is a failure.
  if ((info != 0 && info != n + 1) || !(rcond > 0) || !(sep > 0) || !IsHurwitz(e.A - N * X)) {
    c.condition = c.residual_condition = std::numeric_limits<double>::infinity();
    return c;
  }
  c.condition = 1.0 / rcond;
  c.sep = sep;
  c.residual_condition = (2 * XA + XNX + Qn) / (sep * X.norm());
  return c;
}

double CarexResidualBound(const CarexConditioning& c, bool orthogonal) {
  constexpr double u = std::numeric_limits<double>::epsilon() / 2;
  const double bound = 1e-12 + 10 * u * (c.scaling + c.control_weight_condition);
  return orthogonal ? std::max(bound, std::min(1e-8, 10 * u * c.normwise_scaling)) : bound;
}

double CarexErrorBound(const CarexConditioning& c, double residual) {
  constexpr double u = std::numeric_limits<double>::epsilon() / 2;
  if (std::isinf(c.condition)) return 10 * std::sqrt(residual + u);
  return 10 * (c.condition * u * c.control_weight_condition +
               c.residual_condition * (residual + u));
}

}  // namespace halfcar::testing
