#include "report/evaluation_report.h"

#include <Eigen/Eigenvalues>

#include "base/version.h"
#include "spec/design_pointer.h"

namespace halfcar {

namespace {

// Where each output of the rms tree sits: one table for the values (evaluate, simulate) and
// their gradients.
struct RmsEntry {
  const char* pointer;  // below /rms
  int output;
};
constexpr RmsEntry kRmsEntries[] = {
    {"/front/tyre_deflection", output::kFrontTyreDeflection},
    {"/front/suspension_stroke", output::kFrontStroke},
    {"/front/control_force", output::kFrontControlForce},
    {"/front/hysteretic_displacement", output::kFrontHysteretic},
    {"/front/stroke_velocity", output::kFrontStrokeVelocity},
    {"/rear/tyre_deflection", output::kRearTyreDeflection},
    {"/rear/suspension_stroke", output::kRearStroke},
    {"/rear/control_force", output::kRearControlForce},
    {"/rear/hysteretic_displacement", output::kRearHysteretic},
    {"/rear/stroke_velocity", output::kRearStrokeVelocity},
    {"/body/heave_acceleration", output::kHeaveAcceleration},
    {"/body/pitch_acceleration", output::kPitchAcceleration},
};

constexpr const char* kCoefficientPointers[] = {"/linearization/front/C_eq", "/linearization/front/K_eq",
                                                "/linearization/rear/C_eq", "/linearization/rear/K_eq"};

}  // namespace

nlohmann::json OutputTreeToJson(const Eigen::Ref<const Eigen::VectorXd>& values) {
  nlohmann::json out = nlohmann::json::object();
  for (const RmsEntry& e : kRmsEntries) out[nlohmann::json::json_pointer(e.pointer)] = values[e.output];
  return out;
}

nlohmann::json RmsToJson(const HalfCarResponse& r) {
  return OutputTreeToJson(r.covariance.diagonal().cwiseMax(0.0).cwiseSqrt());
}

std::vector<std::string> DifferentiableOutputs(bool controlled) {
  std::vector<std::string> out;
  for (const RmsEntry& e : kRmsEntries) out.push_back(std::string("/rms") + e.pointer);
  if (controlled) out.push_back("/performance_index");
  for (const char* p : kCoefficientPointers) out.push_back(p);
  return out;
}

nlohmann::json GradientToJson(const DesignSensitivity& s, bool controlled) {
  nlohmann::json out = nlohmann::json::object();
  std::vector<std::string> parameters;
  for (const DesignParameter& p : s.parameters) parameters.push_back(PointerOf(p));
  auto row = [&](const std::string& pointer, auto value_of) {
    nlohmann::json& r = out[pointer] = nlohmann::json::object();
    for (std::size_t j = 0; j < parameters.size(); ++j) r[parameters[j]] = value_of(static_cast<Eigen::Index>(j));
  };
  for (const RmsEntry& e : kRmsEntries) {
    row(std::string("/rms") + e.pointer, [&](Eigen::Index j) { return s.rms(e.output, j); });
  }
  if (controlled) row("/performance_index", [&](Eigen::Index j) { return s.performance_index[j]; });
  for (int i = 0; i < 4; ++i) {
    row(kCoefficientPointers[i], [&](Eigen::Index j) { return s.coefficients(i, j); });
  }
  return out;
}

nlohmann::json EvaluationToJson(const Design& design, const LinearizationOptions& options,
                                const EquivalentLinearSolution& e, const nlohmann::json& spec,
                                const DesignSensitivity* gradient) {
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
  if (gradient) out["gradient"] = GradientToJson(*gradient, e.gains.active);
  out["spec"] = spec;
  out["version"] = kVersion;
  return out;
}

}  // namespace halfcar
