// The validity campaign of the equivalent linearization (docs/method.md §12): N random
// physical designs with hysteretic springs, each evaluated (the equivalent-linear fixed point)
// and simulated (Monte Carlo of the nonlinear model, SimulateDesign), one CSV row per design:
// the design's parameters, the candidate predictors of a bad linearization and, for each
// compared output, the relative deviation of the Monte Carlo from the band-limited linear
// value of the same closed loop and that deviation in standard errors (the `deviation` block
// of `halfcar simulate`). bench/validity_campaign_analysis.py reads the CSV.
//
//   validity_campaign [--designs N] [--seed S] [--realizations R] [--duration T]
//                     [--transient T0] [--time-step DT] [--kurtosis-realizations K]
//                     [--threads J] [--first I] [--output FILE]
//
// Designs are a pure function of (seed, index), drawn with the reliability campaign's stream
// (tests/support/design_campaign.h) over its vehicle ranges, but with springs chosen to be
// hysteretic: alpha log-uniform in [0.05, 1], Bouc-Wen n uniform in [1, 3], A in [0.5, 2],
// the share beta / (beta + gamma) uniform in [0.05, 0.95], and beta + gamma set so that the
// spring's yield displacement z_u = (A / (beta + gamma))^(1/n) is the stroke rms of the same
// design with linear springs (alpha = 1) divided by a ratio log-uniform in [0.01, 10], drawn per
// axle. The road is a roughness log-uniform in 1e-7..1e-4 m at 5..40 m/s; half the designs are
// passive, half preview LQR with the campaign's ranges.
//
// Predictors: per axle the equivalent-linear stroke rms over z_u and sigma_z / z_u (both known
// after `evaluate`), n and alpha; from the simulation, the counted kurtosis of z and of the
// stroke (over the kept steps of the first K realizations, all by default: realization 0's
// histories come with the Monte Carlo, the others are simulated again alone for theirs, the
// same realizations: most of the run time), the rms of each realization's mean stroke
// and z over their rms (an offset the car settles at), and the counted vibration dose value
// against the Gaussian one of the simulated weighted rms,
// VDV / (3^(1/4) a_w T^(1/4)) = (E[a_w^4] / (3 E[a_w^2]^2))^(1/4).
// Also recorded, for the designs whose integration diverges: the closed loop's fastest pole and
// n A sigma_v dt / z_u, the stiffness of the Bouc-Wen law at saturation for the RK4 step.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/errors.h"
#include "model/bouc_wen.h"
#include "report/simulation_report.h"
#include "simulation/design_simulation.h"
#include "simulation/simulated_outputs.h"
#include "solver/design_evaluation.h"
#include "solver/statistical_linearization.h"
#include "support/design_campaign.h"

namespace {

using namespace halfcar;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Settings {
  int designs = 120;
  int first = 0;
  std::uint64_t seed = 20261217;
  int realizations = 16;
  double duration = 60;
  double transient = 10;
  double time_step = 1e-3;
  int kurtosis_realizations = 1 << 30;  // all of them (clamped to realizations)
  int threads = 0;
  std::string output = "validity_campaign.csv";
};

[[noreturn]] void Usage(const char* why) {
  std::fprintf(stderr,
               "validity_campaign: %s\nusage: validity_campaign [--designs N] [--seed S] "
               "[--realizations R] [--duration T] [--transient T0] [--time-step DT] "
               "[--kurtosis-realizations K] "
               "[--threads J] [--first I] [--output FILE]\n",
               why);
  std::exit(2);
}

Settings ParseArguments(int argc, char** argv) {
  Settings s;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "--help" || key == "-h") Usage("the options");
    if (i + 1 >= argc) Usage(("missing value of " + key).c_str());
    const std::string value = argv[++i];
    char* end = nullptr;
    const auto integer = [&](long lo) {
      const long v = std::strtol(value.c_str(), &end, 10);
      if (*end != 0 || v < lo)
        Usage((key + ": " + value + " is not an integer >= " + std::to_string(lo)).c_str());
      return static_cast<int>(v);
    };
    const auto number = [&] {
      const double v = std::strtod(value.c_str(), &end);
      if (*end != 0 || !(v > 0)) Usage((key + ": " + value + " is not a positive number").c_str());
      return v;
    };
    if (key == "--designs") {
      s.designs = integer(1);
    } else if (key == "--first") {
      s.first = integer(0);
    } else if (key == "--seed") {
      s.seed = std::strtoull(value.c_str(), &end, 10);
      if (*end != 0) Usage((key + ": " + value + " is not an integer").c_str());
    } else if (key == "--realizations") {
      s.realizations = integer(2);
    } else if (key == "--duration") {
      s.duration = number();
    } else if (key == "--transient") {
      s.transient = std::strtod(value.c_str(), &end);
      if (*end != 0 || !(s.transient >= 0))
        Usage((key + ": " + value + " is not a number >= 0").c_str());
    } else if (key == "--time-step") {
      s.time_step = number();
    } else if (key == "--kurtosis-realizations") {
      s.kurtosis_realizations = integer(1);
    } else if (key == "--threads") {
      s.threads = integer(0);
    } else if (key == "--output" || key == "-o") {
      s.output = value;
    } else {
      Usage(("unknown option " + key).c_str());
    }
  }
  s.kurtosis_realizations = std::min(s.kurtosis_realizations, s.realizations);
  return s;
}

// The design before its springs' hysteresis is set, and the ratios that set it.
struct Draw {
  Design design;
  double stroke_ratio[2] = {1, 1};  // linear-spring stroke rms over z_u, per axle
  double beta_share[2] = {0.5, 0.5};
};

Draw DrawDesign(std::uint64_t seed, int index) {
  testing::CampaignRandom r(seed * 0x100000001b3ULL + static_cast<std::uint64_t>(index));
  Draw out;
  Design& d = out.design;
  VehicleParameters& v = d.vehicle;
  v.sprung_mass = r.Uniform(200, 3000);
  const double radius = r.Uniform(0.8, 1.6);
  v.pitch_inertia = v.sprung_mass * radius * radius;
  int axle = 0;
  for (AxleParameters* a : {&v.front, &v.rear}) {
    DrawCampaignAxle(r, *a);
    a->alpha = r.LogUniform(0.05, 1.0);
    a->bouc_wen.A = r.Uniform(0.5, 2.0);
    a->bouc_wen.n = r.Uniform(1, 3);
    out.beta_share[axle] = r.Uniform(0.05, 0.95);
    out.stroke_ratio[axle] = r.LogUniform(0.01, 10);
    ++axle;
  }
  d.road.roughness = r.LogUniform(1e-7, 1e-4);
  d.road.speed = r.Uniform(5, 40);
  DrawCampaignControl(r, d);
  return out;
}

// Sets beta + gamma of each axle so that z_u is the linear-spring stroke rms over the drawn
// ratio. The linear-spring design (alpha = 1) is solved for that stroke; it throws as the solver
// does.
Design HystereticDesign(const Draw& draw, const LinearizationOptions& options) {
  Design linear = draw.design;
  linear.vehicle.front.alpha = 1;
  linear.vehicle.rear.alpha = 1;
  const EquivalentLinearSolution pilot = SolveEquivalentLinearization(linear, options);
  Design d = draw.design;
  const double stroke[2] = {pilot.response.front.suspension_stroke,
                            pilot.response.rear.suspension_stroke};
  AxleParameters* axles[2] = {&d.vehicle.front, &d.vehicle.rear};
  for (int a = 0; a < 2; ++a) {
    BoucWenParameters& law = axles[a]->bouc_wen;
    const double z_u = stroke[a] / draw.stroke_ratio[a];
    const double sum = law.A / std::pow(z_u, law.n);
    law.beta = draw.beta_share[a] * sum;
    law.gamma = (1 - draw.beta_share[a]) * sum;
  }
  return d;
}

// The compared outputs: CSV name and pointer.
struct Compared {
  const char* name;
  const char* pointer;
};
constexpr Compared kCompared[] = {
    {"front_stroke", "/rms/front/suspension_stroke"},
    {"rear_stroke", "/rms/rear/suspension_stroke"},
    {"front_tyre", "/rms/front/tyre_deflection"},
    {"rear_tyre", "/rms/rear/tyre_deflection"},
    {"front_z", "/rms/front/hysteretic_displacement"},
    {"rear_z", "/rms/rear/hysteretic_displacement"},
    {"heave_acc", "/rms/body/heave_acceleration"},
    {"pitch_acc", "/rms/body/pitch_acceleration"},
    {"front_force", "/rms/front/control_force"},
    {"rear_force", "/rms/rear/control_force"},
};

double Number(const nlohmann::json& tree, const std::string& pointer) {
  const nlohmann::json::json_pointer p(pointer);
  if (!tree.contains(p)) return kNaN;
  const nlohmann::json& v = tree.at(p);
  return v.is_number() ? v.get<double>() : kNaN;
}

// Over the kept steps of the recorded realizations, per axle, of z and of the stroke: the sums
// of x^2 and x^4 (kurtosis about zero, the mean of both being zero in the linear theory) and
// the squared mean of each realization (the share of the rms that is an offset the nonlinear
// car settles at: a hysteretic spring has no unique rest position).
struct Moments {
  static constexpr int kColumns[4] = {output::kFrontHysteretic, output::kRearHysteretic,
                                      output::kFrontStroke, output::kRearStroke};
  double m2[4] = {}, m4[4] = {}, mean_squares[4] = {};
  long samples = 0;
  int records = 0;
  void Add(const TimeHistory& h, int transient_steps) {
    double sum[4] = {};
    long kept = 0;
    for (Eigen::Index row = transient_steps; row < h.outputs.rows(); ++row) {
      for (int c = 0; c < 4; ++c) {
        const double x = h.outputs(row, kColumns[c]), x2 = x * x;
        sum[c] += x;
        m2[c] += x2;
        m4[c] += x2 * x2;
      }
      ++kept;
    }
    if (kept == 0) return;
    for (int c = 0; c < 4; ++c) mean_squares[c] += (sum[c] / kept) * (sum[c] / kept);
    samples += kept;
    ++records;
  }
  double Kurtosis(int c) const {
    return samples > 0 && m2[c] > 0 ? m4[c] * samples / (m2[c] * m2[c]) : kNaN;
  }
  // rms over the realizations of each one's mean, over the rms.
  double Offset(int c) const {
    return records > 0 && m2[c] > 0 ? std::sqrt(mean_squares[c] / records / (m2[c] / samples))
                                    : kNaN;
  }
};

std::string Format(double x) {
  if (!std::isfinite(x)) return "";
  std::ostringstream o;
  o << std::setprecision(9) << x;
  return o.str();
}

std::string Quoted(std::string text) {
  std::replace(text.begin(), text.end(), '"', '\'');
  std::replace(text.begin(), text.end(), '\n', ' ');
  return "\"" + text + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  const Settings settings = ParseArguments(argc, argv);
  LinearizationOptions linearization;
  MonteCarloOptions mc;
  mc.realizations = settings.realizations;
  mc.duration = settings.duration;
  mc.transient = settings.transient;
  mc.time_step = settings.time_step;
  mc.threads = settings.threads;
  std::string why;
  if (!mc.IsValid(&why)) Usage(why.c_str());

  std::ofstream csv(settings.output);
  if (!csv) Usage(("cannot write " + settings.output).c_str());
  std::vector<std::string> header = {"index", "status", "law"};
  for (const char* axle : {"front", "rear"}) {
    for (const char* field :
         {"cg_distance", "unsprung_mass", "tyre_stiffness", "stiffness", "damping", "alpha", "A",
          "beta", "gamma", "n", "z_u", "drawn_stroke_ratio"}) {
      header.push_back(std::string(axle) + "_" + field);
    }
  }
  for (const char* field :
       {"sprung_mass", "pitch_inertia", "roughness", "speed", "preview_distance",
        "wheelbase_preview", "stage", "iterations", "fastest_pole"}) {
    header.push_back(field);
  }
  for (const char* axle : {"front", "rear"}) {
    for (const char* field : {"stroke_ratio", "saturation", "z_rate_step", "z_kurtosis",
                              "stroke_kurtosis", "z_offset", "stroke_offset"}) {
      header.push_back(std::string(axle) + "_" + field);
    }
  }
  for (const char* field : {"vdv_mc", "evdv_mc", "vdv_band_limited", "vdv_gaussian_ratio"}) {
    header.push_back(field);
  }
  for (const Compared& c : kCompared) {
    for (const char* field : {"mc", "band_limited", "relative", "standard_errors"}) {
      header.push_back(std::string(c.name) + "_" + field);
    }
  }
  header.push_back("seconds");
  header.push_back("message");
  for (size_t k = 0; k < header.size(); ++k) csv << (k ? "," : "") << header[k];
  csv << "\n";

  std::fprintf(stderr,
               "validity campaign: designs %d..%d of seed %llu, %d x %g s (transient %g s, step %g "
               "s), z kurtosis over %d realizations -> %s\n",
               settings.first, settings.first + settings.designs - 1,
               static_cast<unsigned long long>(settings.seed), mc.realizations, mc.duration,
               mc.transient, mc.time_step, settings.kurtosis_realizations, settings.output.c_str());
  const auto start = std::chrono::steady_clock::now();
  int ok = 0, failed = 0, beyond = 0;
  for (int i = settings.first; i < settings.first + settings.designs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const Draw draw = DrawDesign(settings.seed, i);
    Design design = draw.design;
    std::string status = "ok", message;
    std::vector<std::string> row;
    const auto add = [&row](double x) { row.push_back(Format(x)); };
    DesignEvaluation evaluation;
    DesignSimulation sim;
    Moments moments;
    try {
      status = "pilot_failed";
      design = HystereticDesign(draw, linearization);
      status = "linearization_failed";
      evaluation = EvaluateDesign(design, linearization);
      status = "simulation_failed";
      FirstRealization first;
      sim = SimulateDesign(design, linearization, mc, nullptr, &first);
      moments.Add(first.history, mc.transient_steps());
      for (int k = 1; k < settings.kurtosis_realizations; ++k) {
        FirstRealization other;
        RunRealization(design, sim.linear.solution, mc, k, &other);
        moments.Add(other.history, mc.transient_steps());
      }
      status = "ok";
    } catch (const SolverError& e) {
      message = std::string(ToString(e.reason())) + ": " + e.what();
    } catch (const std::exception& e) {
      message = e.what();
    }
    // The design.
    row.push_back(std::to_string(i));
    row.push_back(status);
    row.push_back(ToString(design.control.law));
    const AxleParameters* axles[2] = {&design.vehicle.front, &design.vehicle.rear};
    for (int a = 0; a < 2; ++a) {
      const AxleParameters& p = *axles[a];
      for (double x : {p.cg_distance, p.unsprung_mass, p.tyre_stiffness, p.stiffness, p.damping,
                       p.alpha, p.bouc_wen.A, p.bouc_wen.beta, p.bouc_wen.gamma, p.bouc_wen.n,
                       BoucWenUltimateDisplacement(p.bouc_wen), draw.stroke_ratio[a]}) {
        add(x);
      }
    }
    const bool controlled = design.control.law == ControlLaw::kPreviewLqr;
    for (double x :
         {design.vehicle.sprung_mass, design.vehicle.pitch_inertia, design.road.roughness,
          design.road.speed, controlled ? design.control.preview_distance : kNaN,
          controlled ? (design.control.wheelbase_preview ? 1.0 : 0.0) : kNaN}) {
      add(x);
    }
    const bool solved = evaluation.layout != nullptr;
    const EquivalentLinearSolution& solution = evaluation.solution;
    const bool simulated = status == "ok";
    row.push_back(solved ? ToString(solution.stage) : "");
    row.push_back(solved ? std::to_string(solution.iterations) : "");
    // [1/s] the equivalent-linear closed loop's largest |eigenvalue| (RK4 at dt is stable on the
    // negative real axis up to |lambda| dt = 2.79).
    add(solved && solution.closed_loop.lambda.size() > 0
            ? solution.closed_loop.lambda.cwiseAbs().maxCoeff()
            : kNaN);
    // Predictors.
    for (int a = 0; a < 2; ++a) {
      const AxleRms* rms = a == 0 ? &solution.response.front : &solution.response.rear;
      const double z_u = BoucWenUltimateDisplacement(axles[a]->bouc_wen);
      add(solved ? rms->suspension_stroke / z_u : kNaN);
      add(solved ? (a == 0 ? solution.front_saturation : solution.rear_saturation) : kNaN);
      // |dg/dz| at |z| = z_u and |v| = its equivalent-linear rms, n A sigma_v / z_u, times the
      // time step: how stiff the Bouc-Wen law is for RK4 (stable up to 2.79 on the real axis).
      add(solved ? axles[a]->bouc_wen.n * axles[a]->bouc_wen.A * rms->stroke_velocity / z_u *
                       mc.time_step
                 : kNaN);
      add(simulated ? moments.Kurtosis(a) : kNaN);
      add(simulated ? moments.Kurtosis(2 + a) : kNaN);
      add(simulated ? moments.Offset(a) : kNaN);
      add(simulated ? moments.Offset(2 + a) : kNaN);
    }
    nlohmann::json relative, errors, band;
    std::vector<double> mc_value;
    std::shared_ptr<const OutputLayout> layout;
    if (simulated) {
      const SimulationDeviation deviation = DeviationOf(design, sim);
      relative = deviation.block["relative"];
      errors = deviation.block["standard_errors"];
      band = BandLimitedToJson(design, sim);
      const SimulatedOutputs values = SimulatedOutputValues(design, sim.monte_carlo);
      layout = values.layout;
      mc_value = values.value;
      if (deviation.beyond) ++beyond;
    }
    const auto mc_at = [&](const std::string& pointer) {
      if (!layout) return kNaN;
      const std::optional<int> e = layout->Find(pointer);
      return e ? mc_value[static_cast<size_t>(layout->entries()[static_cast<size_t>(*e)].offset)]
               : kNaN;
    };
    const double vdv = mc_at("/health/cg/vibration_dose_value");
    const double evdv = mc_at("/health/cg/estimated_vibration_dose_value");
    add(vdv);
    add(evdv);
    add(simulated ? Number(band, "/health/cg/vibration_dose_value") : kNaN);
    add(vdv / evdv * 1.4 / std::pow(3.0, 0.25));  // eVDV = 1.4 a_w T^(1/4)
    for (const Compared& c : kCompared) {
      add(mc_at(c.pointer));
      add(simulated ? Number(band, c.pointer) : kNaN);
      add(simulated ? Number(relative, c.pointer) : kNaN);
      add(simulated ? Number(errors, c.pointer) : kNaN);
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    add(seconds);
    row.push_back(Quoted(message));
    for (size_t k = 0; k < row.size(); ++k) csv << (k ? "," : "") << row[k];
    csv << "\n" << std::flush;
    if (simulated) {
      ++ok;
    } else {
      ++failed;
    }
    double worst = 0;
    const char* worst_name = "";
    for (const Compared& c : kCompared) {
      const double r = simulated ? Number(relative, c.pointer) : kNaN;
      if (std::isfinite(r) && std::abs(r) > worst) {
        worst = std::abs(r);
        worst_name = c.name;
      }
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int done = i - settings.first + 1;
    std::fprintf(stderr,
                 "%d/%d design %d: %s, %.2f s; largest |deviation| %.3g %% (%s); %.0f s elapsed, "
                 "ETA %.0f s\n",
                 done, settings.designs, i, status.c_str(), seconds, 100 * worst, worst_name,
                 elapsed, elapsed / done * (settings.designs - done));
  }
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr,
               "validity campaign: %d simulated, %d failed, %d with outputs beyond 3 s.e. and 5 "
               "%%; %.1f s\n",
               ok, failed, beyond, total);
  return 0;
}
