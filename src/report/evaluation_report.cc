#include "report/evaluation_report.h"

#include <Eigen/Eigenvalues>

#include "base/version.h"

namespace halfcar {

nlohmann::json RmsToJson(const HalfCarResponse& r) {
  auto axle = [](const AxleRms& a) {
    return nlohmann::json{{"tyre_deflection", a.tyre_deflection},
                          {"suspension_stroke", a.suspension_stroke},
                          {"control_force", a.control_force},
                          {"hysteretic_displacement", a.hysteretic_displacement},
                          {"stroke_velocity", a.stroke_velocity}};
  };
  return {{"front", axle(r.front)},
          {"rear", axle(r.rear)},
          {"body",
           {{"heave_acceleration", r.heave_acceleration},
            {"pitch_acceleration", r.pitch_acceleration}}}};
}

nlohmann::json EvaluationToJson(const Design& design, const LinearizationOptions& options,
                                const EquivalentLinearSolution& e, const nlohmann::json& spec) {
  nlohmann::json out;
  out["rms"] = RmsToJson(e.response);
  if (e.gains.active) out["performance_index"] = e.response.performance_index;
  auto coeffs = [](const LinearizedHysteresis& h) {
    return nlohmann::json{{"C_eq", h.C}, {"K_eq", h.K}};
  };
  out["linearization"] = {
      {"converged", e.converged},
      {"iterations", e.iterations},
      {"residual", e.residual},
      {"method", ToString(options.method)},
      {"front", coeffs(e.front)},
      {"rear", coeffs(e.rear)}};
  nlohmann::json controller = {{"law", ToString(design.control.law)}};
  if (e.gains.active) {
    controller["front_preview_time"] = e.gains.front_horizon;
    controller["rear_preview_time"] = e.gains.rear_previewed ? e.gains.rear_horizon : 0.0;
    controller["riccati_relative_residual"] = e.gains.care.relative_residual;
    // How the fixed point solved its Riccati equations (one count per iteration).
    controller["riccati_solves"] = {{"eigenvectors", e.riccati_eigenvector_solves},
                                    {"schur", e.riccati_schur_solves},
                                    {"chord", e.riccati_chord_solves},
                                    {"newton_kleinman", e.riccati_newton_solves}};
    std::vector<std::vector<double>> K(2, std::vector<double>(state::kSize));
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < state::kSize; ++j) K[i][j] = e.gains.feedback(i, j);
    }
    controller["feedback_gain"] = K;
  }
  double slowest = -1e300;
  const Eigen::VectorXcd poles = e.gains.Ac.eigenvalues();
  for (Eigen::Index i = 0; i < poles.size(); ++i) slowest = std::max(slowest, poles[i].real());
  controller["spectral_abscissa"] = slowest;
  out["controller"] = controller;
  out["spec"] = spec;
  out["version"] = kVersion;
  return out;
}

}  // namespace halfcar
