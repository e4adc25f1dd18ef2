#include "solver/statistical_linearization.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

#include "base/errors.h"
#include "base/number_rule.h"
#include "linearization/gaussian_bouc_wen.h"
#include "numerics/anderson.h"
#include "solver/sensitivity.h"

namespace halfcar {

namespace {

using Coefficients = Eigen::Vector4d;  // (C_f, K_f, C_r, K_r)

struct MapValue {
  Coefficients next;
  Eigen::Matrix4d stroke_covariance;  // of (v_f, z_f, v_r, z_r), for Newton's Jacobian
  LinearHalfCar model;
  PreviewLqrGains gains;
  std::unique_ptr<SpectralStepResponse> response;  // modal decomposition of the closed loop
};

// One application of the fixed-point map. The Riccati equation is solved to round-off on
// every iterate: a looser (inexact Newton) tolerance was measured to cost Anderson more
// iterations than it saves in Newton steps.
// `warm_S` and `warm_modes` are the previous iterate's Riccati solution and closed-loop
// decomposition (CareByChord refines the former in the basis of the latter).
MapValue EvaluateMap(const Design& d, const Coefficients& x, const Eigen::MatrixXd* warm_S,
                     const ModalDecomposition* warm_modes) {
  MapValue v;
  const LinearizedHysteresis front{x[0], x[1]}, rear{x[2], x[3]};
  v.model = BuildLinearHalfCar(d.vehicle, front, rear);
  CareOptions care;
  care.compute_closed_loop_poles = false;  // SpectralStepResponse checks stability
  v.gains =
      DesignPreviewLqr(v.model, d.vehicle, d.control, d.road.speed, warm_S, care, warm_modes);
  v.response = std::make_unique<SpectralStepResponse>(
      PreviewClosedLoop{v.gains.Ac, v.gains.N, v.gains.S}, HalfCarRoadHits(v.model, v.gains));
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(d.vehicle, v.gains, Ox, Or);
  Eigen::MatrixXd Ox4(4, state::kSize), Or4(4, state::kSize);
  for (int i = 0; i < 4; ++i) {
    Ox4.row(i) = Ox.row(kStrokeOutputs[i]);
    Or4.row(i) = Or.row(kStrokeOutputs[i]);
  }
  GaussianStrokeStatistics sf, sr;
  const Eigen::Matrix4d gram = v.response->Gramian(Ox4, Or4);
  StrokeStatisticsFromGramian(gram, d.road, sf, sr);
  v.stroke_covariance = 2.0 * M_PI * d.road.roughness * d.road.speed * gram;
  const LinearizedHysteresis f = LinearizeBoucWen(d.vehicle.front.bouc_wen, sf);
  const LinearizedHysteresis r = LinearizeBoucWen(d.vehicle.rear.bouc_wen, sr);
  v.next << f.C, f.K, r.C, r.K;
  return v;
}

// K must stay negative: K >= 0 leaves the hysteretic mode marginal or unstable.
bool Admissible(const Coefficients& x) {
  return x.allFinite() && x[1] < 0.0 && x[3] < 0.0;
}

// Starting point: C = A (no hysteresis yet) and a small negative K (-0.1 A per second), so
// that the first controller design sees a stable hysteretic mode (K = 0 leaves a mode at
// zero and the Riccati equation without a stabilizing solution).
Coefficients InitialGuess(const Design& d) {
  auto guess = [](const BoucWenParameters& p) {
    const double k = -std::max(0.1 * p.A, 1e-3);
    return LinearizedHysteresis{p.A, k};
  };
  const LinearizedHysteresis f = guess(d.vehicle.front.bouc_wen);
  const LinearizedHysteresis r = guess(d.vehicle.rear.bouc_wen);
  return {f.C, f.K, r.C, r.K};
}

}  // namespace

bool LinearizationOptions::IsValid(std::string* why) const {
  return CheckSetting("tolerance", tolerance, {1e-15, 1e-2, false, false}, why) &&
         CheckSetting("max_iterations", max_iterations, NumberRule::Count(1, 100000), why) &&
         CheckSetting("damping", damping, {0.0, 1.0, true, false}, why) &&
         CheckSetting("anderson_mixing", anderson_mixing, {0.0, 1.0, true, false}, why) &&
         CheckSetting("anderson_depth", anderson_depth, NumberRule::Count(1, 10), why);
}

const char* ToString(LinearizationOptions::Method method) {
  switch (method) {
    case LinearizationOptions::Method::kAnderson: return "anderson";
    case LinearizationOptions::Method::kNewton: return "newton";
    case LinearizationOptions::Method::kDamped: return "damped";
  }
  return "?";
}

EquivalentLinearSolution SolveEquivalentLinearization(const Design& d,
                                                      const LinearizationOptions& opt) {
  if (std::string why; !opt.IsValid(&why)) {
    throw std::invalid_argument("SolveEquivalentLinearization: " + why);
  }
  EquivalentLinearSolution sol;
  Coefficients x = InitialGuess(d);
  // Anderson works on coefficients scaled to O(1).
  const Coefficients scale = x.cwiseAbs().cwiseMax(1e-12);
  AndersonMixer mixer(opt.anderson_depth, opt.anderson_mixing);
  Eigen::MatrixXd warm_S;
  ModalDecomposition warm_modes;
  bool have_warm = false;
  Coefficients last_good_x = x, last_good_f = Coefficients::Zero();
  bool have_good = false;

  for (int it = 1; it <= opt.max_iterations; ++it) {
    MapValue v;
    try {
      v = have_warm ? EvaluateMap(d, x, &warm_S, &warm_modes) : EvaluateMap(d, x, nullptr, nullptr);
    } catch (const SolverError& e) {
      if (!have_good) {
        std::ostringstream s;
        s << "statistical linearization, iteration " << it << ": " << e.what();
        throw SolverError(s.str());
      }
      // An extrapolated step left the region where the controller exists: step back to a
      // relaxed update from the last good iterate and restart the history.
      mixer.Reset();
      x = last_good_x + 0.5 * opt.damping * last_good_f;
      sol.iterations = it;
      continue;
    }
    sol.iterations = it;
    if (v.gains.active) {
      switch (v.gains.care.method) {
        case CareMethod::kEigenvectors: ++sol.riccati_eigenvector_solves; break;
        case CareMethod::kSchur: ++sol.riccati_schur_solves; break;
        case CareMethod::kChord: ++sol.riccati_chord_solves; break;
        case CareMethod::kNewtonKleinman: ++sol.riccati_newton_solves; break;
      }
    }
    if (v.gains.active) {
      warm_S = v.gains.S;
      warm_modes = v.response->modes();
      have_warm = true;
    }
    const Coefficients f = v.next - x;
    double residual = 0.0;
    for (int i = 0; i < 4; ++i) {
      residual = std::max(residual, std::abs(f[i]) / std::max(std::abs(x[i]), 1e-12));
    }
    sol.residual = residual;
    sol.residual_history.push_back(residual);
    if (!std::isfinite(residual)) break;
    if (residual <= opt.tolerance) {
      sol.converged = true;
      sol.front = {x[0], x[1]};
      sol.rear = {x[2], x[3]};
      sol.model = std::move(v.model);
      sol.gains = std::move(v.gains);
      Eigen::MatrixXd Ox, Or;
      HalfCarOutputMatrices(d.vehicle, sol.gains, Ox, Or);
      sol.response = HalfCarResponseFromGramian(v.response->Gramian(Ox, Or), d.control, d.road,
                                                sol.gains.active);
      sol.closed_loop = v.response->modes();
      return sol;
    }
    last_good_x = x;
    last_good_f = f;
    have_good = true;
    Coefficients proposal;
    if (opt.method == LinearizationOptions::Method::kAnderson) {
      const Eigen::VectorXd y = mixer.Next(x.cwiseQuotient(scale), f.cwiseQuotient(scale));
      proposal = Coefficients(y).cwiseProduct(scale);
    } else if (opt.method == LinearizationOptions::Method::kNewton) {
      // Newton on F(x) = G(x) - x: (I - dG/dx) step = f, with the exact Jacobian.
      const Eigen::Matrix4d J =
          FixedPointJacobian(d, v.model, v.gains, v.response->modes(), v.stroke_covariance);
      const Eigen::PartialPivLU<Eigen::Matrix4d> lu(Eigen::Matrix4d::Identity() - J);
      proposal = lu.rcond() > 1e-12 ? Coefficients(x + lu.solve(f)) : Coefficients(x + opt.damping * f);
    } else {
      proposal = x + opt.damping * f;
    }
    if (!Admissible(proposal)) {
      mixer.Reset();
      proposal = x + opt.damping * f;
      if (!Admissible(proposal)) proposal = v.next;
    }
    x = proposal;
  }
  std::ostringstream s;
  s << "statistical linearization did not converge: " << sol.iterations
    << " iterations, last relative change " << sol.residual << " (tolerance " << opt.tolerance
    << "); C_f " << x[0] << ", K_f " << x[1] << ", C_r " << x[2] << ", K_r " << x[3];
  throw SolverError(s.str());
}

}  // namespace halfcar
