#pragma once
// The outputs of an evaluation, declared once. Each row of the table gives an output's JSON
// Pointer in the result documents, its SI unit, its plot label, a one-line description,
// which commands give it and whether it has an exact derivative. The evaluate and simulate
// documents, the gradient block, the units, CSV columns, plot labels, the evaluation store's
// records, the messages between MPI ranks, Python's halfcar.outputs() and the output tables
// of docs/spec.md and docs/simulation.md all read this table; nothing else names an output.
//
// A row may stand for several outputs: "<axle>" in its pointer is "front" and "rear" (for
// the working space only the axles with a rattle space), "<place>" is "cg" and every body
// point, "<point>" every body point. Which outputs a design has is fixed by its shape
// (OutputShape: its points, its rattle spaces, whether it is controlled); an OutputLayout lists
// them in a fixed order, and an evaluation's values come in that order.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "model/design.h"
#include "response/half_car_response.h"
#include "solver/statistical_linearization.h"

namespace halfcar {

// One row of the table each.
enum class OutputId : std::uint8_t {
  kTyreDeflection, kSuspensionStroke, kControlForce, kHystereticDisplacement, kStrokeVelocity,
  kHeaveAcceleration, kPitchAcceleration, kHeaveAccelerationWeighted, kPitchAccelerationWeighted,
  kPointVerticalAcceleration, kPointVerticalAccelerationWeighted,
  kTotalValue, kComfortReaction,
  kStaticLoad, kDynamicLoad, kDynamicLoadCoefficient, kLiftOffProbability,
  kRattleSpace, kExceedanceProbability, kBumpStopHitsPerKm,
  kDailyExposure, kVibrationDoseValue, kEstimatedVibrationDoseValue, kHealthZone,
  kPerformanceIndex,
  kRoughness, kIso8608Class, kSpeed,
  kIterations, kResidual, kMethod, kStage, kContinuationSteps,
  kEquivalentDamping, kEquivalentStiffness, kSaturation,
  kLaw, kFrontPreviewTime, kRearPreviewTime, kRiccatiResidual,
  kEigenvectorSolves, kSchurSolves, kChordSolves, kNewtonKleinmanSolves,
  kFeedbackGain, kSpectralAbscissa,
  kCount
};

// The instances a row stands for.
enum class OutputScope : std::uint8_t {
  kOne,         // a single output
  kAxle,        // "<axle>": front, rear
  kRattleAxle,  // "<axle>": the axles with a rattle space
  kPlace,       // "<place>": cg, then the body points
  kPoint,       // "<point>": the body points
};

enum class OutputKind : std::uint8_t {
  kNumber,  // a double
  kCount,   // a whole number (iterations, solves), written as an integer
  kLabel,   // one of the row's labels, held as its index
  kMatrix,  // rows x columns numbers, row-major (the feedback gain), written as nested arrays
};

// What an output's value depends on: the response outputs are functions of the output
// covariances (the white-noise one, or the band-limited one of a Monte Carlo check); the
// others describe the solution (the fixed point, the controller, the road as resolved).
enum class OutputGroup : std::uint8_t { kResponse, kSolution };

// Which commands give the output. `simulate` gives the Monte Carlo value of the response
// outputs it marks, with standard error and confidence interval; its `equivalent_linear` and
// `band_limited_linear` blocks are evaluate-shaped.
inline constexpr unsigned kEvaluate = 1, kSimulate = 2;

struct OutputDeclaration {
  OutputId id;
  std::string_view pointer;      // with "<axle>", "<place>" or "<point>" where scope says
  std::string_view unit;         // SI; "-" for a ratio, "" for a label
  std::string_view label;        // the axis label's quantity, with the same placeholder
  std::string_view description;  // one line
  OutputScope scope;
  OutputKind kind;
  OutputGroup group;
  unsigned commands;             // kEvaluate | kSimulate
  bool differentiable;           // the evaluation can give its exact derivative
  bool controlled_only;          // present only for a controlled design (preview_lqr)
  std::span<const std::string_view> labels;  // kLabel: the values, by index
  int rows = 1, columns = 1;     // kMatrix: its shape
};

// The whole table, in OutputId order.
std::span<const OutputDeclaration> OutputTable();
const OutputDeclaration& DeclarationOf(OutputId id);

// A digest of the table (every row's pointer, unit, kind and scope): records made under
// another table are not read back as this one's.
std::uint64_t OutputTableVersion();

// What decides which outputs a design has.
struct OutputShape {
  std::vector<std::string> points;  // body point names, in the design's order
  bool rattle[2] = {false, false};  // front, rear have a rattle space
  bool controlled = false;

  bool operator==(const OutputShape&) const = default;
};
OutputShape ShapeOf(const Design& design);

// The outputs of one shape, in a fixed order: row by row of the table, each row's instances
// in order (front before rear; cg before the points, the points in the design's order).
class OutputLayout {
 public:
  struct Entry {
    OutputId id;
    int instance;         // axle (0 front, 1 rear) or place (0 cg, i the (i-1)th point) or point
    int offset;           // of its first value in the values vector
    int size;             // values: 1, or rows x columns for a matrix
    std::string pointer;  // the row's pointer with its placeholder filled
    const OutputDeclaration& declaration() const { return DeclarationOf(id); }
  };

  explicit OutputLayout(OutputShape shape);

  const OutputShape& shape() const { return shape_; }
  const std::vector<Entry>& entries() const { return entries_; }
  // Values of an evaluation (the sum of the entries' sizes).
  int value_count() const { return values_; }
  // The entries with an exact derivative, in layout order (their indices into entries()).
  const std::vector<int>& differentiable() const { return differentiable_; }
  // A digest of the table version and the shape.
  std::uint64_t id() const { return id_; }

  // The entry at `pointer` (exact, e.g. "/rms/front/tyre_deflection"); nullopt if none.
  std::optional<int> Find(std::string_view pointer) const;
  // The entry of `id` for `instance`; nullopt if the shape has none (a passive design's
  // performance index, an axle without rattle space).
  std::optional<int> Find(OutputId id, int instance = 0) const;

  // The name an instance takes in a pointer: "front"/"rear", "cg"/point name.
  std::string InstanceName(OutputScope scope, int instance) const;

 private:
  OutputShape shape_;
  std::vector<Entry> entries_;
  std::vector<int> differentiable_;
  int values_ = 0;
  std::uint64_t id_ = 0;
};

// The layout of `shape`, made once and shared (thread-safe).
std::shared_ptr<const OutputLayout> LayoutOf(const OutputShape& shape);

// The row a pointer names whatever the design (points and axles by any name): the row and
// the text the placeholder stands for ("" for a row without one); nullopt if none matches.
struct OutputMatch {
  const OutputDeclaration* declaration;
  std::string instance;
};
std::optional<OutputMatch> MatchOutput(std::string_view pointer);

// The row's label with its placeholder filled by `instance` ("cg" reads "the centre of
// gravity").
std::string OutputLabel(const OutputDeclaration& declaration, std::string_view instance);

// The statistics every response output is a function of: the equivalent-linear car's
// (Gaussian, from its output covariances) or those a Monte Carlo simulation counts. Each
// response output is a function of one of them (and of the design), so that a simulated
// output's standard error and interval follow from its statistic's: T is double, or Dual
// (numerics/dual.h) carrying a standard error through the row's formula.
template <typename T>
struct PlaceStatistics {
  T vertical_rms{};            // [m/s^2] unweighted vertical acceleration (cg: the heave)
  T weighted_rms{};            // [m/s^2] a_w, Wk-weighted vertical acceleration
  T total_value{};             // [m/s^2] ISO 2631-1 a_v
  T weighted_fourth_moment{};  // [m^4/s^8] E[a_w^4]; 3 a_w^4 for a Gaussian response
};
template <typename T>
struct ResponseStatistics {
  std::array<T, output::kCount> rms{};            // output:: rows
  T heave_weighted_rms{}, pitch_weighted_rms{};   // Wk at the centre of gravity, We
  std::vector<PlaceStatistics<T>> places;         // cg, then the body points
  std::array<T, 2> lift_off_probability{};        // front, rear
  std::array<T, 2> exceedance_probability{};      // front, rear (axles with a rattle space)
  std::array<T, 2> bump_stop_hits_per_km{};       // front, rear
  T performance_index{};                          // E[x'Qx + 2x'Mu + u'Ru] (controlled designs)
  // The design's own numbers the road-holding rows read, with their derivative along a
  // design direction (a Dual of exact derivatives; 0 for a standard error).
  std::array<T, 2> static_load{};                 // [N] front, rear
  std::array<T, 2> tyre_stiffness{};              // [N/m] front, rear
};

// What the solution rows read besides the design.
struct SolutionSummary {
  const EquivalentLinearSolution* solution = nullptr;
  LinearizationOptions::Method method = LinearizationOptions::Method::kAnderson;
  double spectral_abscissa = 0;  // [1/s] largest real part of the closed loop's eigenvalues
};

// Fills the values of the response rows of `layout` that `command` (kEvaluate or kSimulate)
// gives, from `statistics`; other values are left as they are. `values` has
// layout.value_count() entries.
template <typename T>
void FillResponseOutputs(const OutputLayout& layout, const Design& design,
                         const ResponseStatistics<T>& statistics, unsigned command,
                         std::vector<T>& values);
// Fills the values of the solution rows of `layout`.
void FillSolutionOutputs(const OutputLayout& layout, const Design& design,
                         const SolutionSummary& summary, std::vector<double>& values);

// The ISO 2631-1 health measures of a Wk-weighted vertical acceleration a_w [m/s^2] over a
// daily exposure of `hours`: A(8) = a_w sqrt(T / 8 h); the vibration dose value from the
// fourth moment, (E[a_w^4] T)^(1/4); ISO 2631-1's estimate 1.4 a_w T^(1/4) (T in s).
double DailyExposure(double weighted_rms, double hours);
double VibrationDoseValue(double weighted_fourth_moment, double hours);
double EstimatedVibrationDoseValue(double weighted_rms, double hours);
// EU Directive 2002/44/EC: A(8) below the exposure action value 0.5 m/s^2, at or above it, or
// at or above the exposure limit value 1.15 m/s^2 (index into the zone row's labels).
int HealthZone(double daily_exposure);

}  // namespace halfcar
