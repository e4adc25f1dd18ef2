#include "report/evaluation_report.h"

#include <algorithm>
#include <string>
#include <utility>

#include <Eigen/Eigenvalues>

#include "base/number_text.h"
#include "base/version.h"
#include "model/iso8608_road_class.h"
#include "spec/design_pointer.h"

namespace halfcar {

namespace {

// Where each output of the rms tree sits, and what a plot calls it: one table for the values
// (evaluate, simulate), their gradients and the axis labels.
struct RmsEntry {
  const char* pointer;  // below /rms
  int output;
  const char* quantity;
  const char* unit;
};
constexpr RmsEntry kRmsEntries[] = {
    {"/front/tyre_deflection", output::kFrontTyreDeflection, "rms front tyre deflection", "m"},
    {"/front/suspension_stroke", output::kFrontStroke, "rms front suspension stroke", "m"},
    {"/front/control_force", output::kFrontControlForce, "rms front control force", "N"},
    {"/front/hysteretic_displacement", output::kFrontHysteretic, "rms front hysteretic displacement z", "m"},
    {"/front/stroke_velocity", output::kFrontStrokeVelocity, "rms front stroke velocity", "m/s"},
    {"/rear/tyre_deflection", output::kRearTyreDeflection, "rms rear tyre deflection", "m"},
    {"/rear/suspension_stroke", output::kRearStroke, "rms rear suspension stroke", "m"},
    {"/rear/control_force", output::kRearControlForce, "rms rear control force", "N"},
    {"/rear/hysteretic_displacement", output::kRearHysteretic, "rms rear hysteretic displacement z", "m"},
    {"/rear/stroke_velocity", output::kRearStrokeVelocity, "rms rear stroke velocity", "m/s"},
    {"/body/heave_acceleration", output::kHeaveAcceleration, "rms heave acceleration at the centre of gravity", "m/s²"},
    {"/body/pitch_acceleration", output::kPitchAcceleration, "rms pitch acceleration", "rad/s²"},
};

// The other metrics of the evaluate output; "*" stands for an axle or a point name.
struct MetricEntry {
  const char* pointer;
  const char* quantity;  // "*" is replaced by the axle or point name
  const char* unit;
};
constexpr MetricEntry kMetricEntries[] = {
    {"/rms/body/heave_acceleration_weighted", "ISO 2631-1 Wk-weighted rms heave acceleration at the centre of gravity", "m/s²"},
    {"/rms/body/pitch_acceleration_weighted", "ISO 2631-1 We-weighted rms pitch acceleration", "rad/s²"},
    {"/rms/points/*/vertical_acceleration", "rms vertical acceleration at *", "m/s²"},
    {"/rms/points/*/vertical_acceleration_weighted", "ISO 2631-1 Wk-weighted rms vertical acceleration at *", "m/s²"},
    {"/comfort/cg/total_value", "ISO 2631-1 total value at the centre of gravity", "m/s²"},
    {"/comfort/*/total_value", "ISO 2631-1 total value at *", "m/s²"},
    {"/road_holding/*/static_load", "* static tyre load", "N"},
    {"/road_holding/*/dynamic_load", "rms * dynamic tyre load", "N"},
    {"/road_holding/*/dynamic_load_coefficient", "* dynamic load coefficient", "-"},
    {"/road_holding/*/lift_off_probability", "* tyre lift-off probability", "-"},
    {"/working_space/*/rattle_space", "* rattle space", "m"},
    {"/working_space/*/exceedance_probability", "* bump-stop exceedance probability", "-"},
    {"/working_space/*/bump_stop_hits_per_km", "* bump-stop hits per km", "1/km"},
    {"/performance_index", "LQR performance index E[x'Qx + u'Ru]", "-"},
    {"/linearization/*/C_eq", "* equivalent Bouc-Wen coefficient C_eq", "-"},
    {"/linearization/*/K_eq", "* equivalent Bouc-Wen coefficient K_eq", "1/s"},
};

// `pointer` against `pattern` with one "*" matching a single token; *token receives it.
bool MatchPattern(const std::string& pattern, const std::string& pointer, std::string* token) {
  const size_t star = pattern.find('*');
  if (star == std::string::npos) return pattern == pointer;
  const std::string head = pattern.substr(0, star), tail = pattern.substr(star + 1);
  if (pointer.size() <= head.size() + tail.size() || pointer.compare(0, head.size(), head) != 0 ||
      pointer.compare(pointer.size() - tail.size(), tail.size(), tail) != 0) {
    return false;
  }
  *token = pointer.substr(head.size(), pointer.size() - head.size() - tail.size());
  return token->find('/') == std::string::npos;
}

constexpr const char* kCoefficientPointers[] = {"/linearization/front/C_eq", "/linearization/front/K_eq",
                                                "/linearization/rear/C_eq", "/linearization/rear/K_eq"};

}  // namespace

std::string MetricLabel(const std::string& pointer) {
  for (const RmsEntry& e : kRmsEntries) {
    if (pointer == std::string("/rms") + e.pointer) return std::string(e.quantity) + " [" + e.unit + "]";
  }
  for (const MetricEntry& e : kMetricEntries) {
    std::string token;
    if (!MatchPattern(e.pointer, pointer, &token)) continue;
    std::string quantity = e.quantity;
    if (const size_t star = quantity.find('*'); star != std::string::npos) quantity.replace(star, 1, token);
    return quantity + " [" + e.unit + "]";
  }
  return pointer;
}

std::string MetricLabel(const std::string& pointer, double scale) {
  const std::string label = MetricLabel(pointer);
  if (scale == 1.0) return label;
  const size_t open = label.rfind(" [");
  if (label == pointer || open == std::string::npos || label.back() != ']') {
    return FormatNumber(scale) + " x " + pointer;
  }
  const std::string quantity = label.substr(0, open);
  const std::string unit = label.substr(open + 2, label.size() - open - 3);
  // A prefix goes on the unit's first symbol when that is m, N or rad with no exponent of its
  // own: mm/s² is 1e-3 m/s², but mm² would be 1e-6 m².
  const size_t symbol_end = std::min(unit.find(' '), unit.find('/'));
  const std::string first = unit.substr(0, symbol_end);
  const bool prefixable = first == "m" || first == "N" || first == "rad";
  constexpr std::pair<double, const char*> kPrefixes[] = {
      {1e3, "m"}, {1e6, "µ"}, {1e9, "n"}, {1e-3, "k"}};
  if (prefixable) {
    for (const auto& [factor, prefix] : kPrefixes) {
      if (scale == factor) return quantity + " [" + prefix + unit + "]";
    }
  }
  // Otherwise the factor: in the unit where it reads as a plain number ("[0.01 m]"), else on
  // the value ("... [m] x 3" for a scale of 3).
  const std::string reciprocal = FormatNumber(1.0 / scale);
  if (reciprocal.size() <= 6 && std::stod(reciprocal) * scale == 1.0) {
    return quantity + " [" + reciprocal + " " + unit + "]";
  }
  return quantity + " [" + unit + "] x " + FormatNumber(scale);
}

std::string VariableLabel(const std::string& path) {
  const std::optional<DesignParameter> p = DesignParameterAt(path);
  if (!p) return path;
  return Describe(*p) + " [" + UnitOf(p->field) + "]";
}

nlohmann::json OutputTreeToJson(const Eigen::Ref<const Eigen::VectorXd>& values) {
  nlohmann::json out = nlohmann::json::object();
  for (const RmsEntry& e : kRmsEntries) out[nlohmann::json::json_pointer(e.pointer)] = values[e.output];
  return out;
}

void AddRideMetrics(const RideMetrics& ride, nlohmann::json& out) {
  nlohmann::json& rms = out["rms"];
  rms["body"]["heave_acceleration_weighted"] = ride.heave_acceleration_weighted;
  rms["body"]["pitch_acceleration_weighted"] = ride.pitch_acceleration_weighted;
  auto comfort = [](const PointComfort& c) {
    return nlohmann::json{{"total_value", c.total_value}, {"reaction", c.reaction}};
  };
  out["comfort"]["cg"] = comfort(ride.cg);
  for (const PointComfort& p : ride.points) {
    rms["points"][p.name] = {{"vertical_acceleration", p.vertical_acceleration},
                             {"vertical_acceleration_weighted", p.vertical_acceleration_weighted}};
    out["comfort"][p.name] = comfort(p);
  }
  auto holding = [](const AxleRoadHolding& h) {
    return nlohmann::json{{"static_load", h.static_load},
                          {"dynamic_load", h.dynamic_load},
                          {"dynamic_load_coefficient", h.dynamic_load_coefficient},
                          {"lift_off_probability", h.lift_off_probability}};
  };
  out["road_holding"] = {{"front", holding(ride.front_road_holding)},
                         {"rear", holding(ride.rear_road_holding)}};
  auto space = [](const AxleWorkingSpace& w) {
    return nlohmann::json{{"rattle_space", w.rattle_space},
                          {"exceedance_probability", w.exceedance_probability},
                          {"bump_stop_hits_per_km", w.bump_stop_hits_per_km}};
  };
  if (ride.front_working_space) out["working_space"]["front"] = space(*ride.front_working_space);
  if (ride.rear_working_space) out["working_space"]["rear"] = space(*ride.rear_working_space);
}

nlohmann::json RoadToJson(const RoadParameters& road) {
  return {{"roughness", road.roughness},
          {"iso8608_class",
           road.iso8608_class.empty() ? Iso8608ClassOf(road.roughness) : road.iso8608_class},
          {"speed", road.speed}};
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
  AddRideMetrics(ComputeRideMetrics(design.vehicle, design.road, e.model, e.gains, e.response,
                                    &e.closed_loop),
                 out);
  out["road"] = RoadToJson(design.road);
  auto coeffs = [](const LinearizedHysteresis& h, double saturation) {
    return nlohmann::json{{"C_eq", h.C}, {"K_eq", h.K}, {"saturation", saturation}};
  };
  out["linearization"] = {
      {"converged", e.converged},
      {"iterations", e.iterations},
      {"residual", e.residual},
      {"method", ToString(options.method)},
      {"stage", ToString(e.stage)},
      {"continuation_steps", e.continuation_steps},
      {"front", coeffs(e.front, e.front_saturation)},
      {"rear", coeffs(e.rear, e.rear_saturation)}};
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
