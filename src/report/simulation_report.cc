#include "report/simulation_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "base/atomic_file.h"
#include "road/psd_estimate.h"
#include "report/evaluation_report.h"
#include "base/version.h"

namespace halfcar {

namespace {
// Leafwise [lo, hi] of two trees of the same shape.
nlohmann::json ZipIntervals(const nlohmann::json& lo, const nlohmann::json& hi) {
  if (!lo.is_object()) return nlohmann::json::array({lo, hi});
  nlohmann::json out = nlohmann::json::object();
  for (auto it = lo.begin(); it != lo.end(); ++it) out[it.key()] = ZipIntervals(*it, hi[it.key()]);
  return out;
}

// The simulated ride measures in the evaluate document's shape (`rms` entries, `comfort`,
// `road_holding`, `working_space`), from the pooled values or their standard errors.
// Tyre loads are k_t times the rms tyre deflection; simulated probabilities are fractions of
// time, crossings are counted.
void AddSimulatedRide(const Design& design, const RideStatistics& ride,
                      const Eigen::VectorXd& ride_values, const Eigen::VectorXd& output_values,
                      nlohmann::json& out) {
  const RideColumns& c = ride.columns;
  const VehicleParameters& v = design.vehicle;
  nlohmann::json& rms = out["rms"];
  rms["body"]["heave_acceleration_weighted"] = ride_values(RideColumns::kHeaveWeighted);
  rms["body"]["pitch_acceleration_weighted"] = ride_values(RideColumns::kPitchWeighted);
  out["comfort"]["cg"] = {{"total_value", ride_values(RideColumns::kCgTotal)}};
  for (int i = 0; i < c.points; ++i) {
    const std::string& name = v.points[static_cast<size_t>(i)].name;
    rms["points"][name] = {{"vertical_acceleration", ride_values(c.PointVertical(i))},
                           {"vertical_acceleration_weighted", ride_values(c.PointWeighted(i))}};
    out["comfort"][name] = {{"total_value", ride_values(c.PointTotal(i))}};
  }
  const AxleParameters* axles[2] = {&v.front, &v.rear};
  const double loads[2] = {FrontStaticLoad(v), RearStaticLoad(v)};
  const int tyre[2] = {output::kFrontTyreDeflection, output::kRearTyreDeflection};
  const char* names[2] = {"front", "rear"};
  for (int a = 0; a < 2; ++a) {
    const double load = axles[a]->tyre_stiffness * output_values(tyre[a]);
    out["road_holding"][names[a]] = {{"dynamic_load", load},
                                     {"dynamic_load_coefficient", load / loads[a]},
                                     {"lift_off_fraction", ride_values(c.LiftOff(a))}};
    if (axles[a]->rattle_space) {
      out["working_space"][names[a]] = {
          {"time_beyond_rattle_space", ride_values(c.BeyondRattleSpace(a))},
          {"bump_stop_hits_per_km", ride_values(c.BumpStopHitsPerKm(a))}};
    }
  }
}

}  // namespace

nlohmann::json SimulationToJson(const Design& design, const LinearizationOptions& linearization,
                                const MonteCarloOptions& options,
                                const DesignSimulation& simulation, const nlohmann::json& spec) {
  const EquivalentLinearSolution& linear = simulation.linear;
  const HalfCarResponse& band_limited = simulation.band_limited;
  const MonteCarloResult& result = simulation.monte_carlo;
  const RmsStatistics& s = result.statistics;
  nlohmann::json out;
  out["rms"] = OutputTreeToJson(s.rms);
  out["rms_stderr"] = OutputTreeToJson(s.standard_error);
  out["rms_ci95"] = ZipIntervals(OutputTreeToJson(s.lower), OutputTreeToJson(s.upper));
  {
    nlohmann::json value, error;
    AddSimulatedRide(design, result.ride, result.ride.value, s.rms, value);
    AddSimulatedRide(design, result.ride, result.ride.standard_error, s.standard_error, error);
    out["rms"].update(value["rms"], true);
    out["rms_stderr"].update(error["rms"], true);
    for (const char* tree : {"comfort", "road_holding", "working_space"}) {
      if (!value.contains(tree)) continue;
      out[tree] = value[tree];
      out[std::string(tree) + "_stderr"] = error[tree];
    }
  }
  out["equivalent_linear"] = EvaluationToJson(design, linearization, linear, spec);
  nlohmann::json band = {{"cutoff_frequency", options.road.cutoff_frequency},
                         {"rms", RmsToJson(band_limited)}};
  AddRideMetrics(RideMetricsFromCovariance(design.vehicle, design.road.speed,
                                           band_limited.covariance, simulation.band_limited_weighted),
                 band);
  if (linear.gains.active) band["performance_index"] = band_limited.performance_index;
  out["band_limited_linear"] = band;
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
  out["realizations"] = s.realizations;
  out["seed"] = options.seed;
  out["spec"] = spec;
  out["version"] = kVersion;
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
