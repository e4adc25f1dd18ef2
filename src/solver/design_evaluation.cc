#include "solver/design_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "numerics/dual.h"
#include "response/iso2631_weighting.h"
#include "response/ride_metrics.h"

namespace halfcar {

namespace {

// The output:: row of an rms output of the table.
int RmsRow(OutputId id, int axle) {
  namespace o = output;
  switch (id) {
    case OutputId::kTyreDeflection: return o::kFrontTyreDeflection + axle;
    case OutputId::kSuspensionStroke: return o::kFrontStroke + axle;
    case OutputId::kControlForce: return o::kFrontControlForce + axle;
    case OutputId::kHystereticDisplacement: return o::kFrontHysteretic + axle;
    case OutputId::kStrokeVelocity: return o::kFrontStrokeVelocity + axle;
    case OutputId::kHeaveAcceleration: return o::kHeaveAcceleration;
    case OutputId::kPitchAcceleration: return o::kPitchAcceleration;
    default: return -1;
  }
}

double SpectralAbscissa(const Eigen::MatrixXd& Ac) {
  double slowest = -std::numeric_limits<double>::infinity();
  const Eigen::VectorXcd poles = Ac.eigenvalues();
  for (Eigen::Index i = 0; i < poles.size(); ++i) slowest = std::max(slowest, poles[i].real());
  return slowest;
}

// sqrt(max(x, 0)); for a Dual its derivative, 0 where the value is 0 (an rms that stays 0,
// the control force of a passive design, has none to give).
double RootOfVariance(double x) { return std::sqrt(std::max(x, 0.0)); }
Dual RootOfVariance(const Dual& x) { return x.v > 0.0 ? sqrt(x) : Dual(0.0); }

// The static tyre load of an axle [N] and, on a Dual, its derivative along `change` (the
// lever rule of FrontStaticLoad and RearStaticLoad, in their order of operations).
template <typename T>
T StaticLoadOf(const VehicleParameters& v, const VehicleParameters* change, int axle) {
  if constexpr (std::is_same_v<T, double>) {
    return axle == 0 ? FrontStaticLoad(v) : RearStaticLoad(v);
  } else {
    const auto at = [&](double VehicleParameters::*f) { return T(v.*f, change ? change->*f : 0.0); };
    const auto axle_at = [&](int k, double AxleParameters::*f) {
      const AxleParameters& own = k == 0 ? v.front : v.rear;
      return T(own.*f, change ? (k == 0 ? change->front : change->rear).*f : 0.0);
    };
    const T wheelbase = axle_at(0, &AxleParameters::cg_distance) + axle_at(1, &AxleParameters::cg_distance);
    return (at(&VehicleParameters::sprung_mass) * axle_at(1 - axle, &AxleParameters::cg_distance) /
                wheelbase +
            axle_at(axle, &AxleParameters::unsprung_mass)) *
           kStandardGravity;
  }
}

// `value` and, on a Dual, its derivative `change`.
template <typename T>
T WithChange(double value, double change) {
  if constexpr (std::is_same_v<T, double>) {
    return value;
  } else {
    return T(value, change);
  }
}

// The statistics of the Gaussian response with output covariance P(i, j), weighted body
// covariance W(i, j) and performance index: on doubles, those of the evaluate document; on
// Duals of the covariances' derivatives along a direction (`change` that direction's change
// of the design, for the numbers the rows take from it), their derivatives.
template <typename T, typename CovarianceAt, typename WeightedAt>
ResponseStatistics<T> GaussianStatistics(const Design& design, const Design* change,
                                         CovarianceAt P, WeightedAt W, T performance_index) {
  namespace o = output;
  namespace w = weighted;
  using std::hypot;
  const VehicleParameters& v = design.vehicle;
  const VehicleParameters* dv = change ? &change->vehicle : nullptr;
  ResponseStatistics<T> s;
  for (int i = 0; i < o::kCount; ++i) s.rms[static_cast<size_t>(i)] = RootOfVariance(P(i, i));
  s.heave_weighted_rms = RootOfVariance(W(w::kHeaveWk, w::kHeaveWk));
  s.pitch_weighted_rms = RootOfVariance(W(w::kPitchWe, w::kPitchWe));
  // ISO 2631-1 at a point x forward of the centre of gravity (the cg first, x = 0).
  const T pitch = kIso2631PitchFactor * RootOfVariance(W(w::kPitchWe, w::kPitchWe));
  const auto place = [&](double x) {
    const T var = P(o::kHeaveAcceleration, o::kHeaveAcceleration) +
                  2.0 * x * P(o::kHeaveAcceleration, o::kPitchAcceleration) +
                  x * x * P(o::kPitchAcceleration, o::kPitchAcceleration);
    const T var_w = W(w::kHeaveWk, w::kHeaveWk) + 2.0 * x * W(w::kHeaveWk, w::kPitchWk) +
                    x * x * W(w::kPitchWk, w::kPitchWk);
    PlaceStatistics<T> c;
    c.vertical_rms = RootOfVariance(var);
    c.weighted_rms = RootOfVariance(var_w);
    c.total_value = hypot(c.weighted_rms, pitch);
    const T a2 = c.weighted_rms * c.weighted_rms;
    c.weighted_fourth_moment = 3.0 * a2 * a2;
    return c;
  };
  s.places.push_back(place(0.0));
  for (const BodyPoint& p : v.points) s.places.push_back(place(p.x));
  for (int a = 0; a < 2; ++a) {
    const size_t k = static_cast<size_t>(a);
    const AxleParameters& axle = a == 0 ? v.front : v.rear;
    s.static_load[k] = StaticLoadOf<T>(v, dv, a);
    s.tyre_stiffness[k] =
        WithChange<T>(axle.tyre_stiffness, dv ? (a == 0 ? dv->front : dv->rear).tyre_stiffness : 0.0);
    s.lift_off_probability[k] = GaussianLowerTail(
        s.static_load[k], s.tyre_stiffness[k] * s.rms[static_cast<size_t>(o::kFrontTyreDeflection + a)]);
    if (!axle.rattle_space) continue;
    const T space(*axle.rattle_space);
    const T stroke = s.rms[static_cast<size_t>(o::kFrontStroke + a)];
    const T speed = WithChange<T>(design.road.speed, change ? change->road.speed : 0.0);
    s.exceedance_probability[k] = 2.0 * GaussianLowerTail(space, stroke);
    s.bump_stop_hits_per_km[k] =
        2.0 * RiceCrossingRate(space, stroke, s.rms[static_cast<size_t>(o::kFrontStrokeVelocity + a)]) /
        speed * 1000.0;
  }
  s.performance_index = performance_index;
  return s;
}

// The derivatives of the differentiable outputs from the design sensitivity: the rms rows,
// the performance index and the coefficients as it gives them, every other response row by
// its formula on Duals of the covariances' derivatives and the design's own change.
Eigen::MatrixXd GradientRows(const Design& design, const EquivalentLinearSolution& solution,
                             const Eigen::Matrix3d& weighted, const OutputLayout& layout,
                             const DesignSensitivity& s) {
  const Eigen::Index P = static_cast<Eigen::Index>(s.parameters.size());
  const size_t n = layout.differentiable().size();
  Eigen::MatrixXd g(static_cast<Eigen::Index>(n), P);
  std::vector<Dual> tangent(static_cast<size_t>(layout.value_count()));
  for (Eigen::Index j = 0; j < P; ++j) {
    const size_t jj = static_cast<size_t>(j);
    const Design change = UnitDesignTangent(s.parameters[jj]);
    const Eigen::MatrixXd& dP = s.covariance[jj];
    const Eigen::Matrix3d& dW = s.weighted_covariance[jj];
    const Eigen::MatrixXd& C = solution.response.covariance;
    FillResponseOutputs(layout, design,
                        GaussianStatistics<Dual>(
                            design, &change, [&](int a, int b) { return Dual(C(a, b), dP(a, b)); },
                            [&](int a, int b) { return Dual(weighted(a, b), dW(a, b)); },
                            Dual(solution.response.performance_index, s.performance_index[j])),
                        kEvaluate, tangent);
    for (size_t r = 0; r < n; ++r) {
      const OutputLayout::Entry& e = layout.entries()[static_cast<size_t>(layout.differentiable()[r])];
      const Eigen::Index row = static_cast<Eigen::Index>(r);
      const DesignParameter& p = s.parameters[jj];
      if (const int rms = RmsRow(e.id, e.instance); rms >= 0) {
        g(row, j) = s.rms(rms, j);
      } else if (e.id == OutputId::kPerformanceIndex) {
        g(row, j) = s.performance_index[j];
      } else if (e.id == OutputId::kEquivalentDamping) {
        g(row, j) = s.coefficients(2 * e.instance, j);
      } else if (e.id == OutputId::kEquivalentStiffness) {
        g(row, j) = s.coefficients(2 * e.instance + 1, j);
      } else if (e.id == OutputId::kRoughness) {
        g(row, j) = p.field == DesignField::kRoughness ? 1.0 : 0.0;
      } else if (e.id == OutputId::kSpeed) {
        g(row, j) = p.field == DesignField::kSpeed ? 1.0 : 0.0;
      } else if (e.declaration().group == OutputGroup::kResponse) {
        g(row, j) = tangent[static_cast<size_t>(e.offset)].d;
      } else {
        throw std::logic_error("EvaluateDesign: no derivative for " + e.pointer);
      }
    }
  }
  return g;
}

// The same rows for the outputs `wanted` (indices into layout.differentiable(), ascending)
// alone, by ComputeReducedSensitivity with each output's seed: its partial derivatives with
// respect to the entries of P and W it reads, from one Dual pass per entry read (every
// output at once), and its explicit change along each parameter from one pass per
// parameter. The other rows are NaN. The seeds' passes cost microseconds; the reduced
// route's adjoint pays a backward pass per output instead of a forward pass per parameter.
Eigen::MatrixXd ReducedGradientRows(const Design& design, const EquivalentLinearSolution& solution,
                                    const Eigen::Matrix3d& weighted, const OutputLayout& layout,
                                    const std::vector<DesignParameter>& parameters,
                                    const std::vector<int>& wanted) {
  const Eigen::Index P = static_cast<Eigen::Index>(parameters.size());
  const Eigen::MatrixXd& C = solution.response.covariance;
  const double pi = solution.response.performance_index;
  std::vector<const OutputLayout::Entry*> entries;
  for (int r : wanted) {
    entries.push_back(&layout.entries()[static_cast<size_t>(layout.differentiable()[static_cast<size_t>(r)])]);
  }
  // The rows the statistics' formulas give (not an rms, which is its own seed, nor the
  // performance index, which the reduced route differentiates itself).
  const auto by_formula = [](const OutputLayout::Entry& e) {
    return RmsRow(e.id, e.instance) < 0 && e.id != OutputId::kPerformanceIndex &&
           e.declaration().group == OutputGroup::kResponse;
  };

  // A seed per output that reads P or W (seed_of[k], -1 for none).
  std::vector<CovarianceSeed> seeds;
  std::vector<int> seed_of(wanted.size(), -1);
  bool performance_index = false, formulas = false;
  for (size_t k = 0; k < wanted.size(); ++k) {
    const OutputLayout::Entry& e = *entries[k];
    performance_index = performance_index || e.id == OutputId::kPerformanceIndex;
    const int rms = RmsRow(e.id, e.instance);
    if (rms < 0 && !by_formula(e)) continue;
    seed_of[k] = static_cast<int>(seeds.size());
    seeds.emplace_back();
    if (rms >= 0) {
      const double value = std::sqrt(std::max(C(rms, rms), 0.0));
      seeds.back().covariance(rms, rms) = value > 0 ? 1.0 / (2 * value) : 0.0;
    }
    formulas = formulas || by_formula(e);
  }

  Eigen::MatrixXd explicit_change = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(wanted.size()), P);
  if (formulas) {
    // Which entries of P and W the statistics read (upper triangles).
    std::vector<std::pair<int, int>> p_read, w_read;
    const auto note = [](std::vector<std::pair<int, int>>& read, int a, int b) {
      const std::pair<int, int> e(std::min(a, b), std::max(a, b));
      if (std::find(read.begin(), read.end(), e) == read.end()) read.push_back(e);
    };
    GaussianStatistics<double>(
        design, nullptr, [&](int a, int b) { note(p_read, a, b); return C(a, b); },
        [&](int a, int b) { note(w_read, a, b); return weighted(a, b); }, pi);
    // Every output's change along one unit change of an entry of P or W (both (a, b) and
    // (b, a), -1: none), or of the design (`change`).
    std::vector<Dual> tangent(static_cast<size_t>(layout.value_count()));
    const auto pass = [&](const Design* change, std::pair<int, int> p_unit, std::pair<int, int> w_unit) {
      const auto unit = [](std::pair<int, int> u, int a, int b) {
        return (u.first == a && u.second == b) || (u.first == b && u.second == a) ? 1.0 : 0.0;
      };
      FillResponseOutputs(
          layout, design,
          GaussianStatistics<Dual>(
              design, change, [&](int a, int b) { return Dual(C(a, b), unit(p_unit, a, b)); },
              [&](int a, int b) { return Dual(weighted(a, b), unit(w_unit, a, b)); }, Dual(pi, 0.0)),
          kEvaluate, tangent);
    };
    // The symmetric unit change moves y by d: the seed halves it over (a, b) and (b, a).
    const auto add = [](auto& seed, int a, int b, double d) {
      seed(a, b) += a == b ? d : d / 2;
      if (a != b) seed(b, a) += d / 2;
    };
    constexpr std::pair<int, int> kNone(-1, -1);
    for (const auto& [a, b] : p_read) {
      pass(nullptr, {a, b}, kNone);
      for (size_t k = 0; k < wanted.size(); ++k) {
        if (by_formula(*entries[k])) {
          add(seeds[static_cast<size_t>(seed_of[k])].covariance, a, b, tangent[static_cast<size_t>(entries[k]->offset)].d);
        }
      }
    }
    for (const auto& [a, b] : w_read) {
      pass(nullptr, kNone, {a, b});
      for (size_t k = 0; k < wanted.size(); ++k) {
        if (by_formula(*entries[k])) {
          add(seeds[static_cast<size_t>(seed_of[k])].weighted_covariance, a, b,
              tangent[static_cast<size_t>(entries[k]->offset)].d);
        }
      }
    }
    for (Eigen::Index j = 0; j < P; ++j) {
      const Design change = UnitDesignTangent(parameters[static_cast<size_t>(j)]);
      pass(&change, kNone, kNone);
      for (size_t k = 0; k < wanted.size(); ++k) {
        if (by_formula(*entries[k])) {
          explicit_change(static_cast<Eigen::Index>(k), j) = tangent[static_cast<size_t>(entries[k]->offset)].d;
        }
      }
    }
  }

  ReducedSensitivityOptions ro;
  ro.performance_index = performance_index;
  const ReducedSensitivity r = ComputeReducedSensitivity(design, solution, parameters, seeds, ro);
  Eigen::MatrixXd g = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(layout.differentiable().size()), P,
                                                std::numeric_limits<double>::quiet_NaN());
  for (size_t k = 0; k < wanted.size(); ++k) {
    const OutputLayout::Entry& e = *entries[k];
    for (Eigen::Index j = 0; j < P; ++j) {
      const DesignParameter& p = parameters[static_cast<size_t>(j)];
      double value = 0;
      if (seed_of[k] >= 0) {
        value = r.gradient(seed_of[k], j) + explicit_change(static_cast<Eigen::Index>(k), j);
      } else if (e.id == OutputId::kPerformanceIndex) {
        value = r.performance_index[j];
      } else if (e.id == OutputId::kEquivalentDamping) {
        value = r.coefficients(2 * e.instance, j);
      } else if (e.id == OutputId::kEquivalentStiffness) {
        value = r.coefficients(2 * e.instance + 1, j);
      } else if (e.id == OutputId::kRoughness) {
        value = p.field == DesignField::kRoughness ? 1.0 : 0.0;
      } else if (e.id == OutputId::kSpeed) {
        value = p.field == DesignField::kSpeed ? 1.0 : 0.0;
      } else {
        throw std::logic_error("EvaluateDesign: no derivative for " + e.pointer);
      }
      g(wanted[k], j) = value;
    }
  }
  return g;
}

}  // namespace

ResponseStatistics<double> GaussianResponseStatistics(const Design& design,
                                                      const Eigen::MatrixXd& covariance,
                                                      const Eigen::Matrix3d& weighted,
                                                      double performance_index) {
  return GaussianStatistics<double>(
      design, nullptr, [&](int i, int j) { return covariance(i, j); },
      [&](int i, int j) { return weighted(i, j); }, performance_index);
}

DesignEvaluation EvaluateDesign(const Design& design, const LinearizationOptions& options,
                                const std::vector<DesignParameter>& gradient,
                                const std::vector<std::string>& gradient_outputs) {
  DesignEvaluation ev;
  ev.solution = SolveEquivalentLinearization(design, options);
  const EquivalentLinearSolution& e = ev.solution;
  ev.weighted_covariance =
      WeightedBodyCovariance(design.vehicle, e.model, e.gains, design.road, &e.closed_loop);
  ev.layout = LayoutOf(ShapeOf(design));
  ev.values.assign(static_cast<size_t>(ev.layout->value_count()),
                   std::numeric_limits<double>::quiet_NaN());
  FillResponseOutputs(*ev.layout, design,
                      GaussianResponseStatistics(design, e.response.covariance,
                                                 ev.weighted_covariance,
                                                 e.response.performance_index),
                      kEvaluate, ev.values);
  FillSolutionOutputs(*ev.layout, design, {&e, options.method, SpectralAbscissa(e.gains.Ac)},
                      ev.values);
  if (!gradient.empty() && !gradient_outputs.empty()) {
    ev.parameters = gradient;
    std::vector<int> wanted;
    const std::vector<int>& rows = ev.layout->differentiable();
    for (size_t r = 0; r < rows.size(); ++r) {
      const std::string& pointer = ev.layout->entries()[static_cast<size_t>(rows[r])].pointer;
      if (std::find(gradient_outputs.begin(), gradient_outputs.end(), pointer) != gradient_outputs.end()) {
        wanted.push_back(static_cast<int>(r));
      }
    }
    ev.gradient = ReducedGradientRows(design, e, ev.weighted_covariance, *ev.layout, gradient, wanted);
  } else if (!gradient.empty()) {
    ev.parameters = gradient;
    SensitivityOptions so;
    so.weighted_covariance = true;
    ev.gradient = GradientRows(design, e, ev.weighted_covariance, *ev.layout,
                               ComputeDesignSensitivity(design, e, gradient, so));
  }
  return ev;
}

}  // namespace halfcar
