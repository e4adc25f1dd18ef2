#include "report/simulation_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "base/atomic_file.h"
#include "base/version.h"
#include "report/evaluation_report.h"
#include "road/psd_estimate.h"
#include "simulation/simulated_outputs.h"
#include "solver/plausibility.h"
#include "spec/json_pointer.h"

namespace halfcar {

namespace {
// Leafwise [lo, hi] of two trees of the same shape.
nlohmann::json ZipIntervals(const nlohmann::json& lo, const nlohmann::json& hi) {
  if (!lo.is_object()) return nlohmann::json::array({lo, hi});
  nlohmann::json out = nlohmann::json::object();
  for (auto it = lo.begin(); it != lo.end(); ++it) out[it.key()] = ZipIntervals(*it, hi[it.key()]);
  return out;
}

bool IsResponse(const OutputLayout::Entry& e) {
  return e.declaration().group == OutputGroup::kResponse && (e.declaration().commands & kEvaluate);
}

bool InRmsTree(const OutputLayout::Entry& e) { return e.pointer.rfind("/rms/", 0) == 0; }

// The response outputs of the band-limited linear reference, in layout order.
std::vector<double> BandLimitedValues(const Design& design, const DesignSimulation& s) {
  const OutputLayout& layout = *s.linear.layout;
  std::vector<double> values(static_cast<size_t>(layout.value_count()),
                             std::numeric_limits<double>::quiet_NaN());
  FillResponseOutputs(layout, design,
                      GaussianResponseStatistics(design, s.band_limited.covariance,
                                                 s.band_limited_weighted,
                                                 s.band_limited.performance_index),
                      kEvaluate, values);
  return values;
}

}  // namespace

nlohmann::json BandLimitedToJson(const Design& design, const DesignSimulation& s) {
  nlohmann::json band = nlohmann::json::object();
  WriteOutputs(*s.linear.layout, BandLimitedValues(design, s), band, IsResponse);
  return band;
}

namespace {

void NullUndefined(nlohmann::json& j) {
  if (j.is_structured()) {
    for (auto& v : j) NullUndefined(v);
  } else if (j.is_number_float() && !std::isfinite(j.get<double>())) {
    j = nullptr;
  }
}

}  // namespace

SimulationDeviation DeviationOf(const Design& design, const DesignSimulation& s) {
  const SimulatedOutputs simulated = SimulatedOutputValues(design, s.monte_carlo);
  const OutputLayout& layout = *simulated.layout;
  const std::vector<double> band = BandLimitedValues(design, s);
  const size_t n = static_cast<size_t>(layout.value_count());
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> relative(n, kNaN), errors(n, kNaN);
  const auto compared = [](const OutputLayout::Entry& e) {
    return SimulatedOutputs::Simulated(e) && IsResponse(e) && e.declaration().kind == OutputKind::kNumber;
  };
  SimulationDeviation out;
  std::vector<std::string> beyond_text;
  std::string largest;
  double largest_relative = -1;
  int count = 0;
  nlohmann::json beyond = nlohmann::json::array();
  const auto percent = [](double r) {
    char text[64];
    std::snprintf(text, sizeof text, "%+.3g %%", 100.0 * r);
    return std::string(text);
  };
  const auto se_text = [](double z) {
    char text[64];
    std::snprintf(text, sizeof text, "%.3g s.e.", z);
    return std::string(text);
  };
  for (const OutputLayout::Entry& e : layout.entries()) {
    if (!compared(e)) continue;
    const size_t i = static_cast<size_t>(e.offset);
    const double mc = simulated.value[i], se = simulated.standard_error[i], ref = band[i];
    ++count;
    if (ref != 0 && std::isfinite(ref) && std::isfinite(mc)) relative[i] = mc / ref - 1;
    if (se > 0 && std::isfinite(se) && std::isfinite(ref)) errors[i] = (mc - ref) / se;
    if (!std::isfinite(relative[i]) || !std::isfinite(errors[i])) continue;
    const std::string text = e.pointer + " " + percent(relative[i]) + " (" + se_text(errors[i]) + ")";
    if (std::abs(relative[i]) > kDeviationRelative && std::abs(errors[i]) > kDeviationStandardErrors) {
      beyond.push_back(e.pointer);
      beyond_text.push_back(text);
    } else if (std::abs(relative[i]) > largest_relative) {
      largest_relative = std::abs(relative[i]);
      largest = text;
    }
  }
  char thresholds[96];
  std::snprintf(thresholds, sizeof thresholds, "%g standard errors and %g %%", kDeviationStandardErrors,
                100 * kDeviationRelative);
  if (!beyond_text.empty()) {
    out.beyond = true;
    out.summary = "Monte Carlo differs from the band-limited linear reference by more than " +
                  std::string(thresholds) + " in " + std::to_string(beyond_text.size()) + " of " +
                  std::to_string(count) + " outputs: ";
    for (size_t k = 0; k < beyond_text.size(); ++k) out.summary += (k ? ", " : "") + beyond_text[k];
    out.summary += "; the equivalent linearization does not describe the nonlinear car there";
  } else {
    out.summary = "Monte Carlo agrees with the band-limited linear reference in all " +
                  std::to_string(count) + " outputs compared (none beyond both " +
                  std::string(thresholds) + (largest.empty() ? "" : "; largest: " + largest) + ")";
  }
  nlohmann::json rel = nlohmann::json::object(), se = nlohmann::json::object();
  WriteOutputs(layout, relative, rel, compared);
  WriteOutputs(layout, errors, se, compared);
  out.block = {{"relative", rel}, {"standard_errors", se}, {"beyond", beyond}, {"summary", out.summary}};
  return out;
}

nlohmann::json SimulationToJson(const Design& design, const MonteCarloOptions& options,
                                const DesignSimulation& simulation, const nlohmann::json& spec) {
  const MonteCarloResult& result = simulation.monte_carlo;
  const SimulatedOutputs simulated = SimulatedOutputValues(design, result);
  const OutputLayout& layout = *simulated.layout;
  const EntryFilter keep = SimulatedOutputs::Simulated;
  nlohmann::json out = nlohmann::json::object();
  WriteOutputs(layout, simulated.value, out, keep);
  WriteOutputs(layout, simulated.standard_error, out, keep, "_stderr");
  nlohmann::json lower = nlohmann::json::object(), upper = nlohmann::json::object();
  WriteOutputs(layout, simulated.lower, lower, keep);
  WriteOutputs(layout, simulated.upper, upper, keep);
  for (const auto& [tree, lo] : lower.items()) out[tree + "_ci95"] = ZipIntervals(lo, upper[tree]);
  const SimulationDeviation deviation = DeviationOf(design, simulation);
  nlohmann::json units = UnitsOf(layout, keep);
  units.update(UnitsOf(layout, keep, "_stderr"));
  units.update(UnitsOf(layout, keep, "_ci95"));
  // The deviations are ratios: "-" for each output they compare.
  for (const char* tree : {"relative", "standard_errors"}) {
    for (const std::string& leaf : NumericLeaves(deviation.block[tree])) {
      units["/deviation/" + std::string(tree) + leaf] = "-";
    }
  }
  out["units"] = units;
  out["equivalent_linear"] = EvaluationToJson(simulation.linear, spec);
  nlohmann::json band = BandLimitedToJson(design, simulation);
  band["cutoff_frequency"] = options.road.cutoff_frequency;
  out["band_limited_linear"] = band;
  // An undefined entry (NaN) as null, as JSON has no NaN: the same document in a file and in
  // Python.
  nlohmann::json block = deviation.block;
  NullUndefined(block);
  out["deviation"] = block;
  std::vector<std::string> warnings = PlausibilityWarnings(design, simulation.linear);
  if (deviation.beyond) warnings.push_back(deviation.summary);
  out["warnings"] = warnings;
  out["monte_carlo"] = {
      {"duration", options.duration},
      {"time_step", options.time_step},
      {"transient", options.transient},
      {"frequencies", options.road.frequencies},
      {"cutoff_frequency", options.road.cutoff_frequency},
      {"jitter", options.road.jitter},
      {"actuator", ToString(options.actuator)},
      {"threads", result.threads},
      {"road_sampling", ToString(result.sampling)},
      {"wall_time", result.wall_time},
      {"simulated_seconds_per_wall_second",
       result.wall_time > 0 ? result.simulated_time / result.wall_time : 0.0}};
  out["realizations"] = result.statistics.realizations;
  out["seed"] = options.seed;
  out["spec"] = spec;
  out["version"] = kVersion;
  return out;
}

nlohmann::json MonteCarloPointToJson(const Design& design, const DesignSimulation& s) {
  const SimulatedOutputs simulated = SimulatedOutputValues(design, s.monte_carlo);
  const OutputLayout& layout = *simulated.layout;
  const auto simulated_rms = [](const OutputLayout::Entry& e) {
    return SimulatedOutputs::Simulated(e) && InRmsTree(e);
  };
  const auto linear_rms = [](const OutputLayout::Entry& e) { return IsResponse(e) && InRmsTree(e); };
  nlohmann::json value = nlohmann::json::object(), error = nlohmann::json::object();
  nlohmann::json linear = nlohmann::json::object(), band = nlohmann::json::object();
  WriteOutputs(layout, simulated.value, value, simulated_rms);
  WriteOutputs(layout, simulated.standard_error, error, simulated_rms);
  WriteOutputs(layout, s.linear.values, linear, linear_rms);
  WriteOutputs(layout, BandLimitedValues(design, s), band, linear_rms);
  return {{"rms", value["rms"]},
          {"rms_stderr", error["rms"]},
          {"equivalent_linear", linear["rms"]},
          {"band_limited_linear", band["rms"]},
          {"realizations", s.monte_carlo.statistics.realizations},
          {"wall_time", s.monte_carlo.wall_time}};
}

nlohmann::json VerificationPointToJson(const Design& design, const DesignSimulation& s) {
  const SimulatedOutputs simulated = SimulatedOutputValues(design, s.monte_carlo);
  const OutputLayout& layout = *simulated.layout;
  const auto compared = [](const OutputLayout::Entry& e) {
    return SimulatedOutputs::Simulated(e) && IsResponse(e);
  };
  nlohmann::json out = nlohmann::json::object();
  const std::pair<const char*, const std::vector<double>*> trees[] = {
      {"monte_carlo", &simulated.value},
      {"monte_carlo_stderr", &simulated.standard_error},
      {"equivalent_linear", &s.linear.values}};
  for (const auto& [name, values] : trees) {
    nlohmann::json tree = nlohmann::json::object();
    WriteOutputs(layout, *values, tree, compared);
    NullUndefined(tree);
    out[name] = tree;
  }
  nlohmann::json band = nlohmann::json::object();
  WriteOutputs(layout, BandLimitedValues(design, s), band, compared);
  NullUndefined(band);
  out["band_limited_linear"] = band;
  out["realizations"] = s.monte_carlo.statistics.realizations;
  out["wall_time"] = s.monte_carlo.wall_time;
  return out;
}

NumberTable FirstRealizationTable(const FirstRealization& first) {
  namespace o = output;
  const TimeHistory& h = first.history;
  NumberTable t;
  t.columns = {"time_s", "road_front_m", "road_rear_m", "road_velocity_front_m_per_s",
               "road_velocity_rear_m_per_s", "feedforward_front_N", "feedforward_rear_N",
               "demanded_force_front_N", "demanded_force_rear_N",
               "front_tyre_deflection_m", "rear_tyre_deflection_m", "front_suspension_stroke_m",
               "rear_suspension_stroke_m", "front_hysteretic_displacement_m",
               "rear_hysteretic_displacement_m", "front_stroke_velocity_m_per_s",
               "rear_stroke_velocity_m_per_s", "front_control_force_N", "rear_control_force_N",
               "heave_acceleration_m_per_s2", "pitch_acceleration_rad_per_s2"};
  const Eigen::Index rows = h.time.size();
  t.values.resize(rows, static_cast<Eigen::Index>(t.columns.size()));
  for (Eigen::Index n = 0; n < rows; ++n) {
    Eigen::Index c = 0;
    t.values(n, c++) = h.time(n);
    t.values(n, c++) = first.road_front(n);
    t.values(n, c++) = first.road_rear(n);
    for (int i = 0; i < input::kCount; ++i) t.values(n, c++) = first.inputs(2 * n, i);
    t.values(n, c++) = h.demanded_force(n, 0);
    t.values(n, c++) = h.demanded_force(n, 1);
    for (int i = 0; i < o::kCount; ++i) t.values(n, c++) = h.outputs(n, i);
  }
  return t;
}

NumberTable RoadPsdTable(const Design& design, const MonteCarloOptions& options,
                         const FirstRealization& first, int* segment_used) {
  // Segments: the largest power of two giving at least 8 half-overlapping segments.
  const Eigen::Index samples = first.road_front.size();
  int segment = 8;
  while (2 * segment * 4.5 <= samples) segment *= 2;
  if (segment_used) *segment_used = segment;
  const double dt = options.time_step;
  const PsdEstimate disp = WelchPsd(first.road_front, dt, segment);
  Eigen::VectorXd velocity(samples);
  for (Eigen::Index n = 0; n < samples; ++n) velocity(n) = first.inputs(2 * n, input::kFrontRoadVelocity);
  const PsdEstimate vel = WelchPsd(velocity, dt, segment);
  const double cv = design.road.roughness * design.road.speed;
  const double wc = 2.0 * M_PI * options.road.cutoff_frequency;
  NumberTable t;
  t.columns = {"frequency_hz", "frequency_rad_per_s", "displacement_psd_m2_per_rad_per_s",
               "displacement_target_m2_per_rad_per_s", "velocity_psd_m2_per_s2_per_rad_per_s",
               "velocity_target_m2_per_s2_per_rad_per_s"};
  // Bin 0 (the mean) is left out.
  const Eigen::Index rows = std::max<Eigen::Index>(disp.frequency.size() - 1, 0);
  t.values.resize(rows, static_cast<Eigen::Index>(t.columns.size()));
  for (Eigen::Index r = 0; r < rows; ++r) {
    const Eigen::Index b = r + 1;
    const double w = disp.frequency(b);
    const bool in_band = w <= wc;
    t.values.row(r) << w / (2.0 * M_PI), w, disp.psd(b), (in_band ? 2.0 * cv / (w * w) : 0.0),
        vel.psd(b), (in_band ? 2.0 * cv : 0.0);
  }
  return t;
}

namespace {
void WriteNumberTableCsv(const std::string& file, const NumberTable& t) {
  std::ostringstream csv;
  csv.precision(9);
  for (size_t c = 0; c < t.columns.size(); ++c) csv << (c ? "," : "") << t.columns[c];
  csv << '\n';
  for (Eigen::Index n = 0; n < t.values.rows(); ++n) {
    for (Eigen::Index c = 0; c < t.values.cols(); ++c) csv << (c ? "," : "") << t.values(n, c);
    csv << '\n';
  }
  WriteFileAtomically(file, csv.str());
}
}  // namespace

void WriteFirstRealizationCsv(const std::string& file, const FirstRealization& first) {
  WriteNumberTableCsv(file, FirstRealizationTable(first));
}

int WriteRoadPsdCsv(const std::string& file, const Design& design,
                    const MonteCarloOptions& options, const FirstRealization& first) {
  int segment = 0;
  WriteNumberTableCsv(file, RoadPsdTable(design, options, first, &segment));
  return segment;
}

int WriteHistories(const std::string& dir, const Design& design, const MonteCarloOptions& options,
                   const FirstRealization& first) {
  namespace fs = std::filesystem;
  WriteFirstRealizationCsv((fs::path(dir) / "first_realization.csv").string(), first);
  return WriteRoadPsdCsv((fs::path(dir) / "road_psd.csv").string(), design, options, first);
}

}  // namespace halfcar
