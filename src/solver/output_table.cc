#include "solver/output_table.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "model/iso8608_road_class.h"
#include "numerics/dual.h"
#include "response/iso2631_weighting.h"

namespace halfcar {

namespace {

using std::sqrt;

constexpr double kSecondsPerHour = 3600.0;
constexpr double kActionValue = 0.5;  // [m/s^2] A(8), EU Directive 2002/44/EC art. 3
constexpr double kLimitValue = 1.15;  // [m/s^2] A(8)

template <typename T>
T DailyExposureOf(const T& a_w, double hours) {
  return a_w * std::sqrt(hours / 8.0);
}
template <typename T>
T VibrationDoseOf(const T& fourth_moment, double hours) {
  return sqrt(sqrt(fourth_moment * (hours * kSecondsPerHour)));
}
template <typename T>
T EstimatedVibrationDoseOf(const T& a_w, double hours) {
  return 1.4 * a_w * std::sqrt(std::sqrt(hours * kSecondsPerHour));
}

// The label values of the label rows.
constexpr std::string_view kReactions[] = {
    "not uncomfortable", "a little uncomfortable", "fairly uncomfortable", "uncomfortable",
    "very uncomfortable", "extremely uncomfortable"};
constexpr std::string_view kZones[] = {"below action value", "above action value",
                                       "above limit value"};
constexpr std::string_view kClasses[] = {"A", "B", "C", "D", "E", "F", "G", "H"};
constexpr std::string_view kMethods[] = {"anderson", "newton", "damped"};
constexpr std::string_view kStages[] = {"direct", "newton", "continuation"};
constexpr std::string_view kLaws[] = {"passive", "preview_lqr"};

int IndexOf(std::span<const std::string_view> labels, std::string_view label) {
  const auto it = std::find(labels.begin(), labels.end(), label);
  if (it == labels.end()) throw std::logic_error("output table: no label " + std::string(label));
  return static_cast<int>(it - labels.begin());
}

// How a row's values are computed: a response row from the statistics (for double and for
// Dual), a solution row from the solution (element: the index into a matrix row's values).
template <typename T>
using ResponseValue = T (*)(const Design&, const ResponseStatistics<T>&, int instance);
using SolutionValue = double (*)(const Design&, const SolutionSummary&, int instance, int element);

struct Row {
  OutputDeclaration declaration;
  ResponseValue<double> value = nullptr;
  ResponseValue<Dual> tangent = nullptr;
  SolutionValue solution = nullptr;
};

// A response row's formula, written once for every T.
template <auto F>
Row Response(OutputDeclaration d) {
  d.group = OutputGroup::kResponse;
  return {d,
          +[](const Design& design, const ResponseStatistics<double>& s, int i) -> double {
            return F(design, s, i);
          },
          +[](const Design& design, const ResponseStatistics<Dual>& s, int i) -> Dual {
            return F(design, s, i);
          },
          nullptr};
}
Row Solution(OutputDeclaration d, SolutionValue value) {
  d.group = OutputGroup::kSolution;
  return {d, nullptr, nullptr, value};
}

// The output:: row of an axle output.
constexpr int AxleRow(int front_row, int axle) { return front_row + axle; }

const AxleParameters& Axle(const Design& d, int axle) {
  return axle == 0 ? d.vehicle.front : d.vehicle.rear;
}

constexpr unsigned kBoth = kEvaluate | kSimulate;
using S = OutputScope;
using K = OutputKind;
using Id = OutputId;

std::vector<Row> MakeRows() {
  namespace o = output;
  const auto decl = [](Id id, std::string_view pointer, std::string_view unit,
                       std::string_view label, std::string_view description, S scope,
                       unsigned commands, bool differentiable, K kind = K::kNumber) {
    OutputDeclaration d{};
    d.id = id;
    d.pointer = pointer;
    d.unit = unit;
    d.label = label;
    d.description = description;
    d.scope = scope;
    d.kind = kind;
    d.commands = commands;
    d.differentiable = differentiable;
    return d;
  };
  const auto labelled = [](OutputDeclaration d, std::span<const std::string_view> labels) {
    d.kind = K::kLabel;
    d.labels = labels;
    return d;
  };
  const auto controlled = [](OutputDeclaration d) {
    d.controlled_only = true;
    return d;
  };
  std::vector<Row> rows = {
      Response<[](const Design&, const auto& s, int a) { return s.rms[AxleRow(o::kFrontTyreDeflection, a)]; }>(
          decl(Id::kTyreDeflection, "/rms/<axle>/tyre_deflection", "m", "rms <axle> tyre deflection",
               "rms tyre deflection (wheel above the road)", S::kAxle, kBoth, true)),
      Response<[](const Design&, const auto& s, int a) { return s.rms[AxleRow(o::kFrontStroke, a)]; }>(
          decl(Id::kSuspensionStroke, "/rms/<axle>/suspension_stroke", "m", "rms <axle> suspension stroke",
               "rms suspension stroke s = body - wheel at the axle", S::kAxle, kBoth, true)),
      Response<[](const Design&, const auto& s, int a) { return s.rms[AxleRow(o::kFrontControlForce, a)]; }>(
          decl(Id::kControlForce, "/rms/<axle>/control_force", "N", "rms <axle> control force",
               "rms actuator force (0 for a passive design)", S::kAxle, kBoth, true)),
      Response<[](const Design&, const auto& s, int a) { return s.rms[AxleRow(o::kFrontHysteretic, a)]; }>(
          decl(Id::kHystereticDisplacement, "/rms/<axle>/hysteretic_displacement", "m",
               "rms <axle> hysteretic displacement z", "rms Bouc-Wen hysteretic displacement z",
               S::kAxle, kBoth, true)),
      Response<[](const Design&, const auto& s, int a) { return s.rms[AxleRow(o::kFrontStrokeVelocity, a)]; }>(
          decl(Id::kStrokeVelocity, "/rms/<axle>/stroke_velocity", "m/s", "rms <axle> stroke velocity",
               "rms suspension stroke velocity ds/dt", S::kAxle, kBoth, true)),
      Response<[](const Design&, const auto& s, int) { return s.rms[o::kHeaveAcceleration]; }>(
          decl(Id::kHeaveAcceleration, "/rms/body/heave_acceleration", "m/s²",
               "rms heave acceleration at the centre of gravity",
               "rms vertical acceleration of the body at its centre of gravity", S::kOne, kBoth, true)),
      Response<[](const Design&, const auto& s, int) { return s.rms[o::kPitchAcceleration]; }>(
          decl(Id::kPitchAcceleration, "/rms/body/pitch_acceleration", "rad/s²", "rms pitch acceleration",
               "rms pitch acceleration of the body", S::kOne, kBoth, true)),
      Response<[](const Design&, const auto& s, int) { return s.heave_weighted_rms; }>(
          decl(Id::kHeaveAccelerationWeighted, "/rms/body/heave_acceleration_weighted", "m/s²",
               "ISO 2631-1 Wk-weighted rms heave acceleration at the centre of gravity",
               "ISO 2631-1 Wk-weighted rms vertical acceleration at the centre of gravity",
               S::kOne, kBoth, true)),
      Response<[](const Design&, const auto& s, int) { return s.pitch_weighted_rms; }>(
          decl(Id::kPitchAccelerationWeighted, "/rms/body/pitch_acceleration_weighted", "rad/s²",
               "ISO 2631-1 We-weighted rms pitch acceleration",
               "ISO 2631-1 We-weighted rms pitch acceleration", S::kOne, kBoth, true)),
      Response<[](const Design&, const auto& s, int p) { return s.places[static_cast<size_t>(p + 1)].vertical_rms; }>(
          decl(Id::kPointVerticalAcceleration, "/rms/points/<point>/vertical_acceleration", "m/s²",
               "rms vertical acceleration at <point>",
               "rms vertical acceleration at the point: heave + x pitch", S::kPoint, kBoth, true)),
      Response<[](const Design&, const auto& s, int p) { return s.places[static_cast<size_t>(p + 1)].weighted_rms; }>(
          decl(Id::kPointVerticalAccelerationWeighted, "/rms/points/<point>/vertical_acceleration_weighted",
               "m/s²", "ISO 2631-1 Wk-weighted rms vertical acceleration at <point>",
               "ISO 2631-1 Wk-weighted rms vertical acceleration at the point", S::kPoint, kBoth, true)),
      Response<[](const Design&, const auto& s, int p) { return s.places[static_cast<size_t>(p)].total_value; }>(
          decl(Id::kTotalValue, "/comfort/<place>/total_value", "m/s²", "ISO 2631-1 total value at <place>",
               "ISO 2631-1 total value a_v = sqrt(a_wz^2 + (0.40 m/rad a_w,pitch)^2)", S::kPlace, kBoth,
               true)),
      Response<[](const Design&, const auto& s, int p) {
        using T = std::decay_t<decltype(s.performance_index)>;
        return T(IndexOf(kReactions, ComfortReaction(ValueOf(s.places[static_cast<size_t>(p)].total_value))));
      }>(labelled(decl(Id::kComfortReaction, "/comfort/<place>/reaction", "", "ISO 2631-1 comfort reaction at <place>",
                       "ISO 2631-1 Annex C reaction to the total value", S::kPlace, kEvaluate, false),
                  kReactions)),
      Response<[](const Design&, const auto& s, int a) { return s.static_load[static_cast<size_t>(a)]; }>(
          decl(Id::kStaticLoad, "/road_holding/<axle>/static_load", "N", "<axle> static tyre load",
              "static tyre load (M b/L or M a/L + m) g, g = 9.80665 m/s^2", S::kAxle, kEvaluate, true)),
      Response<[](const Design&, const auto& s, int a) {
        return s.tyre_stiffness[static_cast<size_t>(a)] * s.rms[AxleRow(o::kFrontTyreDeflection, a)];
      }>(decl(Id::kDynamicLoad, "/road_holding/<axle>/dynamic_load", "N", "rms <axle> dynamic tyre load",
              "rms dynamic tyre load, k_t times the rms tyre deflection", S::kAxle, kBoth, true)),
      Response<[](const Design&, const auto& s, int a) {
        const size_t k = static_cast<size_t>(a);
        return s.tyre_stiffness[k] * s.rms[AxleRow(o::kFrontTyreDeflection, a)] / s.static_load[k];
      }>(decl(Id::kDynamicLoadCoefficient, "/road_holding/<axle>/dynamic_load_coefficient", "-",
              "<axle> dynamic load coefficient", "rms dynamic tyre load over the static load",
              S::kAxle, kBoth, true)),
      Response<[](const Design&, const auto& s, int a) { return s.lift_off_probability[static_cast<size_t>(a)]; }>(
          decl(Id::kLiftOffProbability, "/road_holding/<axle>/lift_off_probability", "-",
               "<axle> tyre lift-off probability",
               "probability that the tyre leaves the road (dynamic load below minus the static load): "
               "Gaussian in evaluate, the fraction of time in simulate",
               S::kAxle, kBoth, true)),
      Response<[](const Design& d, const auto& s, int a) {
        using T = std::decay_t<decltype(s.performance_index)>;
        return T(*Axle(d, a).rattle_space);
      }>(decl(Id::kRattleSpace, "/working_space/<axle>/rattle_space", "m", "<axle> rattle space",
              "travel from static to the bump stop (the spec's rattle_space)", S::kRattleAxle, kEvaluate,
              true)),
      Response<[](const Design&, const auto& s, int a) { return s.exceedance_probability[static_cast<size_t>(a)]; }>(
          decl(Id::kExceedanceProbability, "/working_space/<axle>/exceedance_probability", "-",
               "<axle> bump-stop exceedance probability",
               "probability that |stroke| exceeds the rattle space: Gaussian in evaluate, the fraction "
               "of time in simulate",
               S::kRattleAxle, kBoth, true)),
      Response<[](const Design&, const auto& s, int a) { return s.bump_stop_hits_per_km[static_cast<size_t>(a)]; }>(
          decl(Id::kBumpStopHitsPerKm, "/working_space/<axle>/bump_stop_hits_per_km", "1/km",
               "<axle> bump-stop hits per km",
               "up-crossings of +rattle space and down-crossings of -rattle space per km: Rice's "
               "formula in evaluate, counted in simulate",
               S::kRattleAxle, kBoth, true)),
      Response<[](const Design& d, const auto& s, int p) {
        return DailyExposureOf(s.places[static_cast<size_t>(p)].weighted_rms, d.health.exposure_hours);
      }>(decl(Id::kDailyExposure, "/health/<place>/daily_exposure", "m/s²",
              "ISO 2631-1 daily exposure A(8) at <place>",
              "A(8) = a_w sqrt(T / 8 h), a_w the Wk-weighted vertical rms, T = health.exposure_hours",
              S::kPlace, kBoth, true)),
      Response<[](const Design& d, const auto& s, int p) {
        return VibrationDoseOf(s.places[static_cast<size_t>(p)].weighted_fourth_moment, d.health.exposure_hours);
      }>(decl(Id::kVibrationDoseValue, "/health/<place>/vibration_dose_value", "m/s^1.75",
              "vibration dose value at <place>",
              "VDV = (E[a_w^4] T)^(1/4): the Gaussian (3 a_w^4 T)^(1/4) in evaluate, counted from the "
              "simulated a_w in simulate",
              S::kPlace, kBoth, true)),
      Response<[](const Design& d, const auto& s, int p) {
        return EstimatedVibrationDoseOf(s.places[static_cast<size_t>(p)].weighted_rms, d.health.exposure_hours);
      }>(decl(Id::kEstimatedVibrationDoseValue, "/health/<place>/estimated_vibration_dose_value", "m/s^1.75",
              "ISO 2631-1 estimated vibration dose value at <place>", "ISO 2631-1's eVDV = 1.4 a_w T^(1/4)",
              S::kPlace, kBoth, true)),
      Response<[](const Design& d, const auto& s, int p) {
        using T = std::decay_t<decltype(s.performance_index)>;
        return T(HealthZone(DailyExposureOf(ValueOf(s.places[static_cast<size_t>(p)].weighted_rms),
                                            d.health.exposure_hours)));
      }>(labelled(decl(Id::kHealthZone, "/health/<place>/zone", "", "EU 2002/44/EC exposure zone at <place>",
                       "A(8) against the exposure action value 0.5 m/s^2 and limit value 1.15 m/s^2 of EU "
                       "Directive 2002/44/EC",
                       S::kPlace, kEvaluate, false),
                  kZones)),
      Response<[](const Design&, const auto& s, int) { return s.performance_index; }>(controlled(
          decl(Id::kPerformanceIndex, "/performance_index", "-", "LQR performance index J",
               "the LQR cost rate E[x'Qx + 2x'Mu + u'Ru] of the controller's own weights, the body "
               "accelerations' q a^2 included", S::kOne, kEvaluate,
               true))),

      Solution(decl(Id::kRoughness, "/road/roughness", "m", "road roughness c",
                    "c in the road displacement PSD c V / omega^2, as resolved", S::kOne, kEvaluate, true),
               [](const Design& d, const SolutionSummary&, int, int) { return d.road.roughness; }),
      Solution(labelled(decl(Id::kIso8608Class, "/road/iso8608_class", "", "ISO 8608 road class",
                             "the spec's class, or the one whose band holds the roughness", S::kOne,
                             kEvaluate, false),
                        kClasses),
               [](const Design& d, const SolutionSummary&, int, int) {
                 return static_cast<double>(IndexOf(kClasses, d.road.iso8608_class.empty()
                                                                  ? Iso8608ClassOf(d.road.roughness)
                                                                  : d.road.iso8608_class));
               }),
      Solution(decl(Id::kSpeed, "/road/speed", "m/s", "speed", "forward speed V", S::kOne, kEvaluate, true),
               [](const Design& d, const SolutionSummary&, int, int) { return d.road.speed; }),
      Solution(decl(Id::kIterations, "/linearization/iterations", "-", "fixed-point map evaluations",
                    "map evaluations of the fixed point, all stages", S::kOne, kEvaluate, false, K::kCount),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return static_cast<double>(s.solution->iterations);
               }),
      Solution(decl(Id::kResidual, "/linearization/residual", "-", "fixed-point residual",
                    "final change of (C_f, K_f, C_r, K_r) on the physical scale", S::kOne, kEvaluate, false),
               [](const Design&, const SolutionSummary& s, int, int) { return s.solution->residual; }),
      Solution(labelled(decl(Id::kMethod, "/linearization/method", "", "fixed-point method",
                             "the linearization block's method", S::kOne, kEvaluate, false),
                        kMethods),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return static_cast<double>(IndexOf(kMethods, ToString(s.method)));
               }),
      Solution(labelled(decl(Id::kStage, "/linearization/stage", "", "fixed-point stage",
                             "which stage solved it: the direct iteration, globalized Newton or "
                             "continuation in the roughness",
                             S::kOne, kEvaluate, false),
                        kStages),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return static_cast<double>(IndexOf(kStages, ToString(s.solution->stage)));
               }),
      Solution(decl(Id::kContinuationSteps, "/linearization/continuation_steps", "-", "continuation steps",
                    "roughness steps of the continuation (0 without it)", S::kOne, kEvaluate, false,
                    K::kCount),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return static_cast<double>(s.solution->continuation_steps);
               }),
      Solution(decl(Id::kEquivalentDamping, "/linearization/<axle>/C_eq", "-",
                    "<axle> equivalent Bouc-Wen coefficient C_eq",
                    "C in dz/dt = C v + K z of the equivalent-linear law", S::kAxle, kEvaluate, true),
               [](const Design&, const SolutionSummary& s, int a, int) {
                 return (a == 0 ? s.solution->front : s.solution->rear).C;
               }),
      Solution(decl(Id::kEquivalentStiffness, "/linearization/<axle>/K_eq", "1/s",
                    "<axle> equivalent Bouc-Wen coefficient K_eq",
                    "K in dz/dt = C v + K z of the equivalent-linear law", S::kAxle, kEvaluate, true),
               [](const Design&, const SolutionSummary& s, int a, int) {
                 return (a == 0 ? s.solution->front : s.solution->rear).K;
               }),
      Solution(decl(Id::kSaturation, "/linearization/<axle>/saturation", "-", "<axle> saturation",
                    "sigma_z / z_u: the rms hysteretic displacement as a share of the largest "
                    "the spring can have, z_u = (A/(beta+gamma))^(1/n); near 0 the hysteresis "
                    "is barely used, above 0.5 the spring rides on its bound much of the time "
                    "(a warning); the Gaussian closure keeps it below about 0.63",
                    S::kAxle, kEvaluate, false),
               [](const Design&, const SolutionSummary& s, int a, int) {
                 return a == 0 ? s.solution->front_saturation : s.solution->rear_saturation;
               }),
      Solution(labelled(decl(Id::kLaw, "/controller/law", "", "control law", "the control block's law",
                             S::kOne, kEvaluate, false),
                        kLaws),
               [](const Design& d, const SolutionSummary&, int, int) {
                 return static_cast<double>(IndexOf(kLaws, ToString(d.control.law)));
               }),
      Solution(controlled(decl(Id::kFrontPreviewTime, "/controller/front_preview_time", "s",
                               "front preview time", "P_d / V", S::kOne, kEvaluate, false)),
               [](const Design&, const SolutionSummary& s, int, int) { return s.solution->gains.front_horizon; }),
      Solution(controlled(decl(Id::kRearPreviewTime, "/controller/rear_preview_time", "s", "rear preview time",
                               "(P_d + a + b) / V with wheelbase preview, else 0", S::kOne, kEvaluate, false)),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return s.solution->gains.rear_previewed ? s.solution->gains.rear_horizon : 0.0;
               }),
      Solution(controlled(decl(Id::kRiccatiResidual, "/controller/riccati_relative_residual", "-",
                               "Riccati relative residual", "relative residual of the final CARE solution",
                               S::kOne, kEvaluate, false)),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return s.solution->gains.care.relative_residual;
               }),
      Solution(controlled(decl(Id::kEigenvectorSolves, "/controller/riccati_solves/eigenvectors", "-",
                               "Riccati solves by eigenvectors", "fixed-point iterations whose CARE the eigenvector method solved",
                               S::kOne, kEvaluate, false, K::kCount)),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return static_cast<double>(s.solution->riccati_eigenvector_solves);
               }),
      Solution(controlled(decl(Id::kSchurSolves, "/controller/riccati_solves/schur", "-", "Riccati solves by Schur",
                               "fixed-point iterations whose CARE SLICOT's Schur method solved", S::kOne,
                               kEvaluate, false, K::kCount)),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return static_cast<double>(s.solution->riccati_schur_solves);
               }),
      Solution(controlled(decl(Id::kChordSolves, "/controller/riccati_solves/chord", "-", "Riccati solves by chord steps",
                               "fixed-point iterations whose CARE chord steps in the previous modes solved",
                               S::kOne, kEvaluate, false, K::kCount)),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return static_cast<double>(s.solution->riccati_chord_solves);
               }),
      Solution(controlled(decl(Id::kNewtonKleinmanSolves, "/controller/riccati_solves/newton_kleinman", "-",
                               "Riccati solves by Newton-Kleinman",
                               "fixed-point iterations whose CARE Newton-Kleinman solved", S::kOne, kEvaluate,
                               false, K::kCount)),
               [](const Design&, const SolutionSummary& s, int, int) {
                 return static_cast<double>(s.solution->riccati_newton_solves);
               }),
      Solution(controlled(decl(Id::kFeedbackGain, "/controller/feedback_gain", "N per state unit",
                               "state feedback gain K",
                               "K of u = -K x - R^-1 G' r, 2 x 10 (state order in docs/method.md)", S::kOne,
                               kEvaluate, false, K::kMatrix)),
               [](const Design&, const SolutionSummary& s, int, int e) {
                 return s.solution->gains.feedback(e / state::kSize, e % state::kSize);
               }),
      Solution(decl(Id::kSpectralAbscissa, "/controller/spectral_abscissa", "1/s", "spectral abscissa",
                    "largest real part of the closed loop's eigenvalues (negative: stable)", S::kOne,
                    kEvaluate, false),
               [](const Design&, const SolutionSummary& s, int, int) { return s.spectral_abscissa; }),
  };
  rows[static_cast<size_t>(Id::kFeedbackGain)].declaration.rows = 2;
  rows[static_cast<size_t>(Id::kFeedbackGain)].declaration.columns = state::kSize;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (static_cast<size_t>(rows[i].declaration.id) != i) {
      throw std::logic_error("output table: row " + std::to_string(i) + " is out of OutputId order");
    }
  }
  if (rows.size() != static_cast<size_t>(Id::kCount)) {
    throw std::logic_error("output table: a row is missing");
  }
  return rows;
}

const std::vector<Row>& Rows() {
  static const std::vector<Row> rows = MakeRows();
  return rows;
}

const std::vector<OutputDeclaration>& Declarations() {
  static const std::vector<OutputDeclaration> declarations = [] {
    std::vector<OutputDeclaration> out;
    for (const Row& r : Rows()) out.push_back(r.declaration);
    return out;
  }();
  return declarations;
}

std::uint64_t Mix(std::uint64_t h, std::string_view text) {
  for (const unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
  return (h ^ 0xff) * 0x100000001b3ULL;  // a separator, so that "ab","c" differs from "a","bc"
}

constexpr std::string_view Placeholder(OutputScope scope) {
  switch (scope) {
    case OutputScope::kOne: return "";
    case OutputScope::kAxle:
    case OutputScope::kRattleAxle: return "<axle>";
    case OutputScope::kPlace: return "<place>";
    case OutputScope::kPoint: return "<point>";
  }
  return "";
}

std::string Fill(std::string_view pattern, std::string_view placeholder, std::string_view name) {
  std::string out(pattern);
  if (placeholder.empty()) return out;
  const size_t at = out.find(placeholder);
  if (at != std::string::npos) out.replace(at, placeholder.size(), name);
  return out;
}

}  // namespace

std::span<const OutputDeclaration> OutputTable() { return Declarations(); }

const OutputDeclaration& DeclarationOf(OutputId id) {
  return Declarations()[static_cast<size_t>(id)];
}

std::uint64_t OutputTableVersion() {
  static const std::uint64_t version = [] {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (const OutputDeclaration& d : OutputTable()) {
      h = Mix(Mix(h, d.pointer), d.unit);
      const unsigned char codes[] = {static_cast<unsigned char>(d.scope),
                                     static_cast<unsigned char>(d.kind),
                                     static_cast<unsigned char>(d.commands),
                                     static_cast<unsigned char>(d.rows),
                                     static_cast<unsigned char>(d.columns),
                                     static_cast<unsigned char>(d.differentiable)};
      h = Mix(h, std::string_view(reinterpret_cast<const char*>(codes), sizeof codes));
      for (std::string_view label : d.labels) h = Mix(h, label);
    }
    return h;
  }();
  return version;
}

OutputShape ShapeOf(const Design& design) {
  OutputShape shape;
  for (const BodyPoint& p : design.vehicle.points) shape.points.push_back(p.name);
  shape.rattle[0] = design.vehicle.front.rattle_space.has_value();
  shape.rattle[1] = design.vehicle.rear.rattle_space.has_value();
  shape.controlled = design.control.law != ControlLaw::kPassive;
  return shape;
}

std::string OutputLayout::InstanceName(OutputScope scope, int instance) const {
  switch (scope) {
    case OutputScope::kOne: return "";
    case OutputScope::kAxle:
    case OutputScope::kRattleAxle: return instance == 0 ? "front" : "rear";
    case OutputScope::kPlace:
      return instance == 0 ? "cg" : shape_.points[static_cast<size_t>(instance - 1)];
    case OutputScope::kPoint: return shape_.points[static_cast<size_t>(instance)];
  }
  return "";
}

OutputLayout::OutputLayout(OutputShape shape) : shape_(std::move(shape)) {
  std::uint64_t h = Mix(0xcbf29ce484222325ULL, std::to_string(OutputTableVersion()));
  for (const std::string& p : shape_.points) h = Mix(h, p);
  h = Mix(h, std::string{shape_.rattle[0] ? '1' : '0', shape_.rattle[1] ? '1' : '0',
                         shape_.controlled ? '1' : '0'});
  id_ = h;
  for (const OutputDeclaration& d : OutputTable()) {
    if (d.controlled_only && !shape_.controlled) continue;
    std::vector<int> instances;
    switch (d.scope) {
      case OutputScope::kOne: instances = {0}; break;
      case OutputScope::kAxle: instances = {0, 1}; break;
      case OutputScope::kRattleAxle:
        for (int a = 0; a < 2; ++a) {
          if (shape_.rattle[a]) instances.push_back(a);
        }
        break;
      case OutputScope::kPlace:
        for (int i = 0; i <= static_cast<int>(shape_.points.size()); ++i) instances.push_back(i);
        break;
      case OutputScope::kPoint:
        for (int i = 0; i < static_cast<int>(shape_.points.size()); ++i) instances.push_back(i);
        break;
    }
    for (int i : instances) {
      const int size = d.kind == OutputKind::kMatrix ? d.rows * d.columns : 1;
      if (d.differentiable) differentiable_.push_back(static_cast<int>(entries_.size()));
      entries_.push_back({d.id, i, values_, size, Fill(d.pointer, Placeholder(d.scope), InstanceName(d.scope, i))});
      values_ += size;
    }
  }
}

std::optional<int> OutputLayout::Find(std::string_view pointer) const {
  for (size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].pointer == pointer) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::optional<int> OutputLayout::Find(OutputId id, int instance) const {
  for (size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].id == id && entries_[i].instance == instance) return static_cast<int>(i);
  }
  return std::nullopt;
}

std::shared_ptr<const OutputLayout> LayoutOf(const OutputShape& shape) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const OutputLayout>> layouts;
  std::lock_guard lock(mutex);
  for (const auto& layout : layouts) {
    if (layout->shape() == shape) return layout;
  }
  layouts.push_back(std::make_shared<const OutputLayout>(shape));
  return layouts.back();
}

std::optional<OutputMatch> MatchOutput(std::string_view pointer) {
  for (const OutputDeclaration& d : OutputTable()) {
    const std::string_view placeholder = Placeholder(d.scope);
    if (placeholder.empty()) {
      if (pointer == d.pointer) return OutputMatch{&d, ""};
      continue;
    }
    const size_t at = d.pointer.find(placeholder);
    const std::string_view head = d.pointer.substr(0, at);
    const std::string_view tail = d.pointer.substr(at + placeholder.size());
    if (pointer.size() <= head.size() + tail.size() || !pointer.starts_with(head) ||
        !pointer.ends_with(tail)) {
      continue;
    }
    const std::string_view token = pointer.substr(head.size(), pointer.size() - head.size() - tail.size());
    if (token.find('/') != std::string_view::npos) continue;
    const bool axle = d.scope == OutputScope::kAxle || d.scope == OutputScope::kRattleAxle;
    if (axle && token != "front" && token != "rear") continue;
    if (d.scope == OutputScope::kPoint && token == "cg") continue;
    return OutputMatch{&d, std::string(token)};
  }
  return std::nullopt;
}

std::string OutputLabel(const OutputDeclaration& declaration, std::string_view instance) {
  const std::string_view name = instance == "cg" ? "the centre of gravity" : instance;
  return Fill(declaration.label, Placeholder(declaration.scope), name);
}

template <typename T>
void FillResponseOutputs(const OutputLayout& layout, const Design& design,
                         const ResponseStatistics<T>& statistics, unsigned command,
                         std::vector<T>& values) {
  const std::vector<Row>& rows = Rows();
  for (const OutputLayout::Entry& e : layout.entries()) {
    const Row& row = rows[static_cast<size_t>(e.id)];
    if (row.declaration.group != OutputGroup::kResponse || !(row.declaration.commands & command)) continue;
    if constexpr (std::is_same_v<T, double>) {
      values[static_cast<size_t>(e.offset)] = row.value(design, statistics, e.instance);
    } else {
      values[static_cast<size_t>(e.offset)] = row.tangent(design, statistics, e.instance);
    }
  }
}
template void FillResponseOutputs<double>(const OutputLayout&, const Design&,
                                          const ResponseStatistics<double>&, unsigned,
                                          std::vector<double>&);
template void FillResponseOutputs<Dual>(const OutputLayout&, const Design&,
                                        const ResponseStatistics<Dual>&, unsigned,
                                        std::vector<Dual>&);

void FillSolutionOutputs(const OutputLayout& layout, const Design& design,
                         const SolutionSummary& summary, std::vector<double>& values) {
  const std::vector<Row>& rows = Rows();
  for (const OutputLayout::Entry& e : layout.entries()) {
    const Row& row = rows[static_cast<size_t>(e.id)];
    if (row.declaration.group != OutputGroup::kSolution) continue;
    for (int k = 0; k < e.size; ++k) {
      values[static_cast<size_t>(e.offset + k)] = row.solution(design, summary, e.instance, k);
    }
  }
}

double DailyExposure(double weighted_rms, double hours) { return DailyExposureOf(weighted_rms, hours); }
double VibrationDoseValue(double weighted_fourth_moment, double hours) {
  return VibrationDoseOf(weighted_fourth_moment, hours);
}
double EstimatedVibrationDoseValue(double weighted_rms, double hours) {
  return EstimatedVibrationDoseOf(weighted_rms, hours);
}
int HealthZone(double daily_exposure) {
  if (daily_exposure < kActionValue) return 0;
  if (daily_exposure < kLimitValue) return 1;
  return 2;
}

}  // namespace halfcar
