#pragma once
// Stationary random response of the equivalent-linear half car under its controller:
// covariances of the reported outputs from the step-response Gramian (step_response.h).
#include <array>
#include <string>

#include <Eigen/Core>

#include "control/preview_lqr.h"
#include "linearization/gaussian_bouc_wen.h"
#include "model/half_car_model.h"
#include "model/road_parameters.h"
#include "response/step_response.h"

namespace halfcar {

// Rows of the output vector whose covariance is computed.
namespace output {
inline constexpr int kFrontTyreDeflection = 0;  // [m]
inline constexpr int kRearTyreDeflection = 1;
inline constexpr int kFrontStroke = 2;          // [m]
inline constexpr int kRearStroke = 3;
inline constexpr int kFrontHysteretic = 4;      // [m]
inline constexpr int kRearHysteretic = 5;
inline constexpr int kFrontStrokeVelocity = 6;  // [m/s]
inline constexpr int kRearStrokeVelocity = 7;
inline constexpr int kFrontControlForce = 8;    // [N]
inline constexpr int kRearControlForce = 9;
inline constexpr int kHeaveAcceleration = 10;   // [m/s^2] at the centre of gravity
inline constexpr int kPitchAcceleration = 11;   // [rad/s^2]
inline constexpr int kCount = 12;
}  // namespace output

// The outputs linear in the state alone (tyre deflections, strokes, hysteretic displacements,
// stroke velocities) as terms output += coefficient * x[state]; the control forces and body
// accelerations depend on the controller and on the state's rates. The linear output map and
// the simulation's outputs both read this table.
struct StateOutputTerm {
  int output;
  int state;
  double coefficient;
};
inline constexpr StateOutputTerm kStateOutputTerms[] = {
    {output::kFrontTyreDeflection, state::kFrontTyreDeflection, 1},
    {output::kRearTyreDeflection, state::kRearTyreDeflection, 1},
    {output::kFrontStroke, state::kFrontStroke, 1},
    {output::kRearStroke, state::kRearStroke, 1},
    {output::kFrontHysteretic, state::kFrontHysteretic, 1},
    {output::kRearHysteretic, state::kRearHysteretic, 1},
    {output::kFrontStrokeVelocity, state::kFrontBodyVelocity, 1},
    {output::kFrontStrokeVelocity, state::kFrontWheelVelocity, -1},
    {output::kRearStrokeVelocity, state::kRearBodyVelocity, 1},
    {output::kRearStrokeVelocity, state::kRearWheelVelocity, -1},
};

struct AxleRms {
  double tyre_deflection = 0;          // [m]
  double suspension_stroke = 0;        // [m]
  double control_force = 0;            // [N]
  double hysteretic_displacement = 0;  // [m]
  double stroke_velocity = 0;          // [m/s]
};

struct HalfCarResponse {
  AxleRms front, rear;
  double heave_acceleration = 0;  // [m/s^2] rms at the centre of gravity
  double pitch_acceleration = 0;  // [rad/s^2] rms
  double performance_index = 0;   // E[x'Qx + 2x'Mu + u'Ru] (zero for passive)
  GaussianStrokeStatistics front_stroke, rear_stroke;  // (v, z) statistics for linearization
  Eigen::MatrixXd covariance;     // kCount x kCount, E[o o']
};

// Output map o = Ox x + Or r for the half car under `gains` (kCount x 10 each).
void HalfCarOutputMatrices(const VehicleParameters& vehicle, const PreviewLqrGains& gains,
                           Eigen::MatrixXd& Ox, Eigen::MatrixXd& Or);

// The change of (Ox, Or) along a change of the controller (dgains) and of the cg distances.
void HalfCarOutputMatricesTangent(const VehicleParameters& vehicle,
                                  const VehicleParameters& dvehicle, const PreviewLqrGains& gains,
                                  const PreviewLqrTangent& dgains, Eigen::MatrixXd& dOx,
                                  Eigen::MatrixXd& dOr);

// Road-step hits of the front and rear wheel for `gains` (times, jumps, preview flags).
std::vector<RoadStepHit> HalfCarRoadHits(const LinearHalfCar& model, const PreviewLqrGains& gains);

// Which algorithm computes the Gramian.
enum class GramianMethod { kSpectral, kVanLoan, kFrequencyDomain };

// Stationary response from the covariance E[o o'] of the kCount outputs.
HalfCarResponse HalfCarResponseFromCovariance(Eigen::MatrixXd covariance,
                                              const ControlParameters& control, bool controlled);

// Stationary response from the step-response Gramian of the kCount outputs.
HalfCarResponse HalfCarResponseFromGramian(const Eigen::MatrixXd& gramian,
                                           const ControlParameters& control,
                                           const RoadParameters& road, bool controlled);

// Output rows of the stroke statistics (v_f, z_f, v_r, z_r), for the fixed-point iterations.
inline constexpr int kStrokeOutputs[4] = {output::kFrontStrokeVelocity, output::kFrontHysteretic,
                                          output::kRearStrokeVelocity, output::kRearHysteretic};
// (sigma_v, sigma_z, rho) of one axle from a 4 x 4 covariance (or Gramian) of the stroke
// outputs: rows v (velocity) and z (hysteretic displacement).
GaussianStrokeStatistics StrokeStatistics(const Eigen::Matrix4d& P, int v, int z);
// (v, z) statistics of both axles from the 4 x 4 Gramian of kStrokeOutputs.
void StrokeStatisticsFromGramian(const Eigen::Matrix4d& gramian, const RoadParameters& road,
                                 GaussianStrokeStatistics& front, GaussianStrokeStatistics& rear);

HalfCarResponse ComputeHalfCarResponse(const VehicleParameters& vehicle,
                                       const LinearHalfCar& model, const PreviewLqrGains& gains,
                                       const ControlParameters& control,
                                       const RoadParameters& road,
                                       GramianMethod method = GramianMethod::kSpectral);

}  // namespace halfcar
