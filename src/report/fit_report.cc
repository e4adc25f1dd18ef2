#include "report/fit_report.h"

#include <cmath>
#include <string>

#include "base/version.h"
#include "model/design_parameter.h"

namespace halfcar {

namespace {

nlohmann::json NumberOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json Quality(const FitQuality& q) {
  return {{"rmse", q.rmse}, {"nrmse", q.nrmse}, {"r2", q.r2}, {"samples", q.samples}};
}

// The unit of fit parameter p: that of the design field it becomes (the sensor's force
// offset: N).
std::string ParamUnit(int p) {
  using F = DesignField;
  static_assert(fit_parameter::kForceOffset == 7 && fit_parameter::kNumShared == 8);
  constexpr F kFields[] = {F::kStiffness, F::kAlpha,       F::kDamping,       F::kBoucWenA,
                           F::kBoucWenBeta, F::kBoucWenGamma, F::kBoucWenN};
  return p < fit_parameter::kForceOffset ? UnitOf(kFields[p]) : "N";
}

// {pointer: unit} of every physical number of the fit document (not the counts, costs and
// correlations).
nlohmann::json FitUnits(const nlohmann::json& out) {
  nlohmann::json units = nlohmann::json::object();
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    for (const char* block : {"parameters", "std_errors", "fixed"}) {
      if (out[block].contains(ParamName(p))) units["/" + std::string(block) + "/" + ParamName(p)] = ParamUnit(p);
    }
  }
  if (out["fixed"].contains("initial_z")) units["/fixed/initial_z"] = "m";
  if (const int g = ParamIndex(out["gauge"]["parameter"].get<std::string>()); g >= 0) {
    units["/gauge/value"] = ParamUnit(g);
  }
  units["/conditioning/reciprocal_condition"] = "-";
  units["/conditioning/residual_sigma"] = "N";
  const auto quality = [&units](const std::string& at) {
    units[at + "/rmse"] = "N";
    units[at + "/nrmse"] = "-";
    units[at + "/r2"] = "-";
  };
  for (size_t l = 0; l < out["loops"].size(); ++l) {
    const std::string at = "/loops/" + std::to_string(l);
    quality(at);
    units[at + "/initial_z"] = "m";
    units[at + "/initial_z_std_error"] = "m";
  }
  quality("/overall");
  units["/solver/wall_time_s"] = "s";
  for (const char* name : {"A", "beta", "gamma", "n"}) {
    units["/bouc_wen/" + std::string(name)] = ParamUnit(ParamIndex(name));
  }
  for (const char* name : {"stiffness", "alpha", "damping"}) {
    units["/suspension/" + std::string(name)] = ParamUnit(ParamIndex(name));
  }
  return units;
}

}  // namespace

nlohmann::json FitReportJson(const FitSpec& spec, const nlohmann::json& spec_json,
                             const FitResult& r, const std::vector<std::string>& plots,
                             const std::vector<std::string>& warnings) {
  nlohmann::json out;
  nlohmann::json parameters = nlohmann::json::object(), std_errors = nlohmann::json::object(),
                 fixed = nlohmann::json::object();
  for (int p = 0; p < fit_parameter::kNumShared; ++p) {
    parameters[ParamName(p)] = r.parameters[p];
    std_errors[ParamName(p)] = NumberOrNull(r.std_errors[p]);
    if (r.fixed[p]) fixed[ParamName(p)] = r.parameters[p];
  }
  if (r.initial_z_fixed && !r.initial_z.empty()) fixed["initial_z"] = r.initial_z.front();
  out["parameters"] = parameters;
  out["std_errors"] = std_errors;
  out["fixed"] = fixed;
  out["gauge"] = {
      {"parameter", ParamName(r.gauge.parameter)},
      {"value", r.gauge.value},
      {"default", r.gauge.by_default},
      {"note",
       "scaling z by s leaves the force unchanged when A, beta, gamma and (1-alpha) stiffness "
       "become s A, s^(1-n) beta, s^(1-n) gamma, (1-alpha) stiffness / s; the fit holds " +
           ParamName(r.gauge.parameter) + " fixed to remove this freedom"}};
  nlohmann::json correlation = {{"parameters", r.estimated_names}};
  nlohmann::json matrix = nlohmann::json::array();
  if (r.covariance_available) {
    for (Eigen::Index i = 0; i < r.correlation.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index j = 0; j < r.correlation.cols(); ++j) row.push_back(NumberOrNull(r.correlation(i, j)));
      matrix.push_back(row);
    }
  }
  correlation["matrix"] = matrix;
  out["correlation"] = correlation;
  out["conditioning"] = {{"reciprocal_condition", r.reciprocal_condition},
                         {"residual_sigma", NumberOrNull(r.residual_sigma)}};

  nlohmann::json loops = nlohmann::json::array();
  for (size_t l = 0; l < r.loop_quality.size(); ++l) {
    nlohmann::json loop = Quality(r.loop_quality[l]);
    loop["file"] = spec.loops[l].file;
    loop["initial_z"] = r.initial_z[l];
    loop["initial_z_std_error"] = NumberOrNull(r.initial_z_std_error[l]);
    loop["plot"] = l < plots.size() && !plots[l].empty() ? nlohmann::json(plots[l]) : nlohmann::json();
    loops.push_back(loop);
  }
  out["loops"] = loops;
  out["overall"] = Quality(r.overall);

  nlohmann::json starts = nlohmann::json::array();
  for (const auto& s : r.starts) {
    starts.push_back({{"source", s.source}, {"initial_cost", s.initial_cost},
                      {"final_cost", s.final_cost}, {"iterations", s.iterations},
                      {"termination", s.termination}});
  }
  out["solver"] = {{"brief_report", r.brief_report}, {"termination", r.termination},
                   {"converged", r.converged}, {"iterations", r.iterations},
                   {"total_iterations", r.total_iterations}, {"wall_time_s", r.solve_seconds},
                   {"loss", ToString(spec.options.loss)}, {"starts", starts}};
  nlohmann::json all_warnings = r.warnings;
  for (const auto& w : warnings) all_warnings.push_back(w);
  out["warnings"] = all_warnings;
  out["bouc_wen"] = {{"A", r.parameters[fit_parameter::kA]}, {"beta", r.parameters[fit_parameter::kBeta]},
                     {"gamma", r.parameters[fit_parameter::kGamma]}, {"n", r.parameters[fit_parameter::kN]}};
  out["suspension"] = {{"stiffness", r.parameters[fit_parameter::kStiffness]}, {"alpha", r.parameters[fit_parameter::kAlpha]},
                       {"damping", r.parameters[fit_parameter::kDamping]}};
  out["units"] = FitUnits(out);
  out["spec"] = spec_json;
  out["version"] = kVersion;
  return out;
}

}  // namespace halfcar
