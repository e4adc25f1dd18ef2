#include "response/ride_metrics.h"

#include <cmath>

#include "response/filtered_response.h"
#include "response/iso2631_weighting.h"

namespace halfcar {

namespace {

PointComfort Comfort(std::string name, double x, const Eigen::MatrixXd& P,
                     const Eigen::Matrix3d& W) {
  namespace o = output;
  namespace w = weighted;
  PointComfort c;
  c.name = std::move(name);
  c.x = x;
  const double var = P(o::kHeaveAcceleration, o::kHeaveAcceleration) +
                     2.0 * x * P(o::kHeaveAcceleration, o::kPitchAcceleration) +
                     x * x * P(o::kPitchAcceleration, o::kPitchAcceleration);
  const double var_w = W(w::kHeaveWk, w::kHeaveWk) + 2.0 * x * W(w::kHeaveWk, w::kPitchWk) +
                       x * x * W(w::kPitchWk, w::kPitchWk);
  c.vertical_acceleration = std::sqrt(std::max(var, 0.0));
  c.vertical_acceleration_weighted = std::sqrt(std::max(var_w, 0.0));
  const double pitch = kIso2631PitchFactor * std::sqrt(std::max(W(w::kPitchWe, w::kPitchWe), 0.0));
  c.total_value = std::hypot(c.vertical_acceleration_weighted, pitch);
  c.reaction = ComfortReaction(c.total_value);
  return c;
}

AxleRoadHolding RoadHolding(double static_load, double tyre_stiffness, double tyre_rms) {
  AxleRoadHolding r;
  r.static_load = static_load;
  r.dynamic_load = tyre_stiffness * tyre_rms;
  r.dynamic_load_coefficient = r.dynamic_load / static_load;
  r.lift_off_probability = GaussianLowerTail(static_load, r.dynamic_load);
  return r;
}

std::optional<AxleWorkingSpace> WorkingSpace(const AxleParameters& axle, double stroke_rms,
                                             double stroke_velocity_rms, double speed) {
  if (!axle.rattle_space) return std::nullopt;
  AxleWorkingSpace w;
  w.rattle_space = *axle.rattle_space;
  w.exceedance_probability = 2.0 * GaussianLowerTail(w.rattle_space, stroke_rms);
  w.bump_stop_hits_per_km =
      2.0 * RiceCrossingRate(w.rattle_space, stroke_rms, stroke_velocity_rms) / speed * 1000.0;
  return w;
}

}  // namespace

const std::vector<LinearFilter>& WeightedBodyFilters() {
  static const std::vector<LinearFilter> filters = {Iso2631Filter(Iso2631Weighting::kWk),
                                                    Iso2631Filter(Iso2631Weighting::kWk),
                                                    Iso2631Filter(Iso2631Weighting::kWe)};
  return filters;
}

const ModalDecomposition& WeightedBodyFilterModes() {
  static const ModalDecomposition modes = FilterModes(WeightedBodyFilters());
  return modes;
}

Eigen::Matrix3d WeightedBodyCovariance(const VehicleParameters& vehicle,
                                       const LinearHalfCar& model, const PreviewLqrGains& gains,
                                       const RoadParameters& road,
                                       const ModalDecomposition* loop_modes) {
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(vehicle, gains, Ox, Or);
  Eigen::MatrixXd Ox3(weighted::kCount, Ox.cols()), Or3(weighted::kCount, Or.cols());
  for (int i = 0; i < weighted::kCount; ++i) {
    Ox3.row(i) = Ox.row(weighted::kOutputRows[i]);
    Or3.row(i) = Or.row(weighted::kOutputRows[i]);
  }
  const Eigen::MatrixXd gram =
      FilteredStepResponseGramian(PreviewClosedLoop{gains.Ac, gains.N, gains.S},
                                  HalfCarRoadHits(model, gains), Ox3, Or3, WeightedBodyFilters(),
                                  loop_modes, &WeightedBodyFilterModes());
  return 2.0 * M_PI * road.roughness * road.speed * gram;
}

RideMetrics ComputeRideMetrics(const VehicleParameters& vehicle, const RoadParameters& road,
                               const LinearHalfCar& model, const PreviewLqrGains& gains,
                               const HalfCarResponse& response,
                               const ModalDecomposition* loop_modes) {
  return RideMetricsFromCovariance(vehicle, road.speed, response.covariance,
                                   WeightedBodyCovariance(vehicle, model, gains, road, loop_modes));
}

RideMetrics RideMetricsFromCovariance(const VehicleParameters& vehicle, double speed,
                                      const Eigen::MatrixXd& P, const Eigen::Matrix3d& W) {
  namespace o = output;
  RideMetrics m;
  m.heave_acceleration_weighted = std::sqrt(std::max(W(weighted::kHeaveWk, weighted::kHeaveWk), 0.0));
  m.pitch_acceleration_weighted = std::sqrt(std::max(W(weighted::kPitchWe, weighted::kPitchWe), 0.0));
  m.cg = Comfort("cg", 0.0, P, W);
  for (const BodyPoint& p : vehicle.points) m.points.push_back(Comfort(p.name, p.x, P, W));
  auto rms = [&](int i) { return std::sqrt(std::max(P(i, i), 0.0)); };
  m.front_road_holding = RoadHolding(FrontStaticLoad(vehicle), vehicle.front.tyre_stiffness,
                                     rms(o::kFrontTyreDeflection));
  m.rear_road_holding = RoadHolding(RearStaticLoad(vehicle), vehicle.rear.tyre_stiffness,
                                    rms(o::kRearTyreDeflection));
  m.front_working_space = WorkingSpace(vehicle.front, rms(o::kFrontStroke),
                                       rms(o::kFrontStrokeVelocity), speed);
  m.rear_working_space = WorkingSpace(vehicle.rear, rms(o::kRearStroke),
                                      rms(o::kRearStrokeVelocity), speed);
  return m;
}

}  // namespace halfcar
