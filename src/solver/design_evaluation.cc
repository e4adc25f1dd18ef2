#include "solver/design_evaluation.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>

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

// The derivatives of the differentiable outputs from the design sensitivity.
Eigen::MatrixXd GradientRows(const OutputLayout& layout, const DesignSensitivity& s) {
  const Eigen::Index P = static_cast<Eigen::Index>(s.parameters.size());
  Eigen::MatrixXd g(static_cast<Eigen::Index>(layout.differentiable().size()), P);
  for (size_t r = 0; r < layout.differentiable().size(); ++r) {
    const OutputLayout::Entry& e = layout.entries()[static_cast<size_t>(layout.differentiable()[r])];
    const Eigen::Index row = static_cast<Eigen::Index>(r);
    if (const int rms = RmsRow(e.id, e.instance); rms >= 0) {
      g.row(row) = s.rms.row(rms);
    } else if (e.id == OutputId::kPerformanceIndex) {
      g.row(row) = s.performance_index;
    } else if (e.id == OutputId::kEquivalentDamping) {
      g.row(row) = s.coefficients.row(2 * e.instance);
    } else if (e.id == OutputId::kEquivalentStiffness) {
      g.row(row) = s.coefficients.row(2 * e.instance + 1);
    } else {
      throw std::logic_error("EvaluateDesign: no derivative for " + e.pointer);
    }
  }
  return g;
}

}  // namespace

ResponseStatistics<double> GaussianResponseStatistics(const Design& design,
                                                      const Eigen::MatrixXd& covariance,
                                                      const Eigen::Matrix3d& weighted,
                                                      double performance_index) {
  const RideMetrics m =
      RideMetricsFromCovariance(design.vehicle, design.road.speed, covariance, weighted);
  ResponseStatistics<double> s;
  for (int i = 0; i < output::kCount; ++i) s.rms[static_cast<size_t>(i)] = std::sqrt(std::max(covariance(i, i), 0.0));
  s.heave_weighted_rms = m.heave_acceleration_weighted;
  s.pitch_weighted_rms = m.pitch_acceleration_weighted;
  const auto place = [](const PointComfort& c) {
    const double a2 = c.vertical_acceleration_weighted * c.vertical_acceleration_weighted;
    return PlaceStatistics<double>{c.vertical_acceleration, c.vertical_acceleration_weighted,
                                   c.total_value, 3.0 * a2 * a2};
  };
  s.places.push_back(place(m.cg));
  for (const PointComfort& p : m.points) s.places.push_back(place(p));
  s.lift_off_probability = {m.front_road_holding.lift_off_probability,
                            m.rear_road_holding.lift_off_probability};
  const std::optional<AxleWorkingSpace>* spaces[2] = {&m.front_working_space, &m.rear_working_space};
  for (int a = 0; a < 2; ++a) {
    if (!*spaces[a]) continue;
    s.exceedance_probability[static_cast<size_t>(a)] = (*spaces[a])->exceedance_probability;
    s.bump_stop_hits_per_km[static_cast<size_t>(a)] = (*spaces[a])->bump_stop_hits_per_km;
  }
  s.performance_index = performance_index;
  return s;
}

DesignEvaluation EvaluateDesign(const Design& design, const LinearizationOptions& options,
                                const std::vector<DesignParameter>& gradient) {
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
  if (!gradient.empty()) {
    ev.parameters = gradient;
    ev.gradient = GradientRows(*ev.layout, ComputeDesignSensitivity(design, e, gradient));
  }
  return ev;
}

}  // namespace halfcar
