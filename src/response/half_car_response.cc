#include "response/half_car_response.h"

#include <cmath>

#include "response/step_response.h"

namespace halfcar {

void HalfCarOutputMatrices(const VehicleParameters& vehicle, const PreviewLqrGains& gains,
                           Eigen::MatrixXd& Ox, Eigen::MatrixXd& Or) {
  namespace o = output;
  using namespace state;
  Ox = Eigen::MatrixXd::Zero(o::kCount, kSize);
  Or = Eigen::MatrixXd::Zero(o::kCount, kSize);
  for (const StateOutputTerm& t : kStateOutputTerms) Ox(t.output, t.state) += t.coefficient;
  // u = -K x - R^-1 G' r.
  Ox.middleRows(o::kFrontControlForce, 2) = -gains.feedback;
  Or.middleRows(o::kFrontControlForce, 2) = -gains.preview_input;
  // Body accelerations: rows of x' = Ac x - N r (the road enters only tyre rows).
  const Eigen::RowVectorXd front_acc_x = gains.Ac.row(kFrontBodyVelocity);
  const Eigen::RowVectorXd rear_acc_x = gains.Ac.row(kRearBodyVelocity);
  const Eigen::RowVectorXd front_acc_r = -gains.N.row(kFrontBodyVelocity);
  const Eigen::RowVectorXd rear_acc_r = -gains.N.row(kRearBodyVelocity);
  Ox.row(o::kHeaveAcceleration) = HeaveFromAxles(vehicle, front_acc_x, rear_acc_x);
  Or.row(o::kHeaveAcceleration) = HeaveFromAxles(vehicle, front_acc_r, rear_acc_r);
  Ox.row(o::kPitchAcceleration) = PitchFromAxles(vehicle, front_acc_x, rear_acc_x);
  Or.row(o::kPitchAcceleration) = PitchFromAxles(vehicle, front_acc_r, rear_acc_r);
}

void HalfCarOutputMatricesTangent(const VehicleParameters& vehicle,
                                  const VehicleParameters& dvehicle, const PreviewLqrGains& gains,
                                  const PreviewLqrTangent& dgains, Eigen::MatrixXd& dOx,
                                  Eigen::MatrixXd& dOr) {
  namespace o = output;
  using namespace state;
  dOx = Eigen::MatrixXd::Zero(o::kCount, kSize);
  dOr = Eigen::MatrixXd::Zero(o::kCount, kSize);
  dOx.middleRows(o::kFrontControlForce, 2) = -dgains.dfeedback;
  dOr.middleRows(o::kFrontControlForce, 2) = -dgains.dpreview_input;
  // f, r: the body-acceleration rows above the axles.
  auto rows = [&](const Eigen::RowVectorXd& f, const Eigen::RowVectorXd& r,
                  const Eigen::RowVectorXd& df, const Eigen::RowVectorXd& dr, Eigen::MatrixXd& out) {
    out.row(o::kHeaveAcceleration) = HeaveFromAxlesTangent(vehicle, dvehicle, f, r, df, dr);
    out.row(o::kPitchAcceleration) = PitchFromAxlesTangent(vehicle, dvehicle, f, r, df, dr);
  };
  rows(gains.Ac.row(kFrontBodyVelocity), gains.Ac.row(kRearBodyVelocity),
       dgains.dAc.row(kFrontBodyVelocity), dgains.dAc.row(kRearBodyVelocity), dOx);
  rows(-gains.N.row(kFrontBodyVelocity), -gains.N.row(kRearBodyVelocity),
       -dgains.dN.row(kFrontBodyVelocity), -dgains.dN.row(kRearBodyVelocity), dOr);
}

std::vector<RoadStepHit> HalfCarRoadHits(const LinearHalfCar& model,
                                         const PreviewLqrGains& gains) {
  std::vector<RoadStepHit> hits(2);
  hits[0].time = gains.front_horizon;
  hits[0].jump = model.D.col(0);
  hits[0].previewed = gains.active && gains.front_horizon > 0.0;
  hits[1].time = gains.rear_horizon;
  hits[1].jump = model.D.col(1);
  hits[1].previewed = gains.active && gains.rear_previewed;
  return hits;
}

HalfCarResponse ComputeHalfCarResponse(const VehicleParameters& vehicle,
                                       const LinearHalfCar& model, const PreviewLqrGains& gains,
                                       const ControlParameters& control,
                                       const RoadParameters& road, GramianMethod method) {
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(vehicle, gains, Ox, Or);
  const std::vector<RoadStepHit> hits = HalfCarRoadHits(model, gains);
  const PreviewClosedLoop loop{gains.Ac, gains.N, gains.S};
  Eigen::MatrixXd gram;
  switch (method) {
    case GramianMethod::kSpectral:
      gram = SpectralStepResponseGramian(loop, hits, Ox, Or);
      break;
    case GramianMethod::kVanLoan:
      gram = VanLoanStepResponseGramian(loop, hits, Ox, Or);
      break;
    case GramianMethod::kFrequencyDomain:
      gram = FrequencyDomainStepResponseGramian(loop, hits, Ox, Or);
      break;
  }
  return HalfCarResponseFromGramian(gram, control, road, gains.active);
}

HalfCarResponse HalfCarResponseFromGramian(const Eigen::MatrixXd& gram,
                                           const ControlParameters& control,
                                           const RoadParameters& road, bool controlled) {
  return HalfCarResponseFromCovariance(2.0 * M_PI * road.roughness * road.speed * gram, control,
                                       controlled);
}

GaussianStrokeStatistics StrokeStatistics(const Eigen::Matrix4d& P, int v, int z) {
  GaussianStrokeStatistics s;
  s.velocity_std = std::sqrt(std::max(P(v, v), 0.0));
  s.z_std = std::sqrt(std::max(P(z, z), 0.0));
  const double denom = s.velocity_std * s.z_std;
  s.correlation = denom > 0 ? P(v, z) / denom : 0.0;
  return s;
}

HalfCarResponse HalfCarResponseFromCovariance(Eigen::MatrixXd covariance,
                                              const ControlParameters& control, bool controlled) {
  namespace o = output;
  HalfCarResponse r;
  r.covariance = std::move(covariance);
  const Eigen::MatrixXd& P = r.covariance;
  auto rms = [&](int i) { return std::sqrt(std::max(P(i, i), 0.0)); };
  r.front = {rms(o::kFrontTyreDeflection), rms(o::kFrontStroke), rms(o::kFrontControlForce),
             rms(o::kFrontHysteretic), rms(o::kFrontStrokeVelocity)};
  r.rear = {rms(o::kRearTyreDeflection), rms(o::kRearStroke), rms(o::kRearControlForce),
            rms(o::kRearHysteretic), rms(o::kRearStrokeVelocity)};
  r.heave_acceleration = rms(o::kHeaveAcceleration);
  r.pitch_acceleration = rms(o::kPitchAcceleration);
  Eigen::Matrix4d stroke;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) stroke(i, j) = P(kStrokeOutputs[i], kStrokeOutputs[j]);
  }
  r.front_stroke = StrokeStatistics(stroke, 0, 1);
  r.rear_stroke = StrokeStatistics(stroke, 2, 3);
  if (controlled) {
    r.performance_index =
        control.front.tyre_deflection * P(o::kFrontTyreDeflection, o::kFrontTyreDeflection) +
        control.front.suspension_stroke * P(o::kFrontStroke, o::kFrontStroke) +
        control.rear.tyre_deflection * P(o::kRearTyreDeflection, o::kRearTyreDeflection) +
        control.rear.suspension_stroke * P(o::kRearStroke, o::kRearStroke) +
        control.front.control_force * P(o::kFrontControlForce, o::kFrontControlForce) +
        control.rear.control_force * P(o::kRearControlForce, o::kRearControlForce) +
        control.body.heave_acceleration * P(o::kHeaveAcceleration, o::kHeaveAcceleration) +
        control.body.pitch_acceleration * P(o::kPitchAcceleration, o::kPitchAcceleration);
  }
  return r;
}

void StrokeStatisticsFromGramian(const Eigen::Matrix4d& gram, const RoadParameters& road,
                                 GaussianStrokeStatistics& front, GaussianStrokeStatistics& rear) {
  const Eigen::Matrix4d P = 2.0 * M_PI * road.roughness * road.speed * gram;
  front = StrokeStatistics(P, 0, 1);
  rear = StrokeStatistics(P, 2, 3);
}

}  // namespace halfcar
