#include "simulation/band_limited_response.h"

#include <cmath>
#include <complex>

#include <Eigen/LU>
#include <boost/math/quadrature/gauss.hpp>

#include "simulation/preview_feedforward.h"

namespace halfcar {

void FillResponseFromCovariance(const ControlParameters& control, bool active,
                                HalfCarResponse& r) {
  namespace o = output;
  const Eigen::MatrixXd& P = r.covariance;
  auto rms = [&](int i) { return std::sqrt(std::max(P(i, i), 0.0)); };
  r.front = {rms(o::kFrontTyreDeflection), rms(o::kFrontStroke), rms(o::kFrontControlForce),
             rms(o::kFrontHysteretic), rms(o::kFrontStrokeVelocity)};
  r.rear = {rms(o::kRearTyreDeflection), rms(o::kRearStroke), rms(o::kRearControlForce),
            rms(o::kRearHysteretic), rms(o::kRearStrokeVelocity)};
  r.heave_acceleration = rms(o::kHeaveAcceleration);
  r.pitch_acceleration = rms(o::kPitchAcceleration);
  auto stats = [&](int v, int z) {
    GaussianStrokeStatistics s;
    s.velocity_std = rms(v);
    s.z_std = rms(z);
    const double d = s.velocity_std * s.z_std;
    s.correlation = d > 0 ? P(v, z) / d : 0.0;
    return s;
  };
  r.front_stroke = stats(o::kFrontStrokeVelocity, o::kFrontHysteretic);
  r.rear_stroke = stats(o::kRearStrokeVelocity, o::kRearHysteretic);
  r.performance_index = 0;
  if (active) {
    r.performance_index =
        control.front.tyre_deflection * P(o::kFrontTyreDeflection, o::kFrontTyreDeflection) +
        control.front.suspension_stroke * P(o::kFrontStroke, o::kFrontStroke) +
        control.rear.tyre_deflection * P(o::kRearTyreDeflection, o::kRearTyreDeflection) +
        control.rear.suspension_stroke * P(o::kRearStroke, o::kRearStroke) +
        control.front.control_force * P(o::kFrontControlForce, o::kFrontControlForce) +
        control.rear.control_force * P(o::kRearControlForce, o::kRearControlForce);
  }
}

HalfCarResponse BandLimitedHalfCarResponse(const VehicleParameters& vehicle,
                                           const LinearHalfCar& model,
                                           const PreviewLqrGains& gains,
                                           const ControlParameters& control,
                                           const RoadParameters& road, double cutoff) {
  using cd = std::complex<double>;
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(vehicle, gains, Ox, Or);
  const PreviewFeedforward preview(gains, model.D);
  const double delay = vehicle.wheelbase() / road.speed;
  const Eigen::Index n = state::kSize;
  const Eigen::MatrixXcd Ac = gains.Ac.cast<cd>(), N = gains.N.cast<cd>();
  const Eigen::MatrixXcd D = model.D.cast<cd>();
  const Eigen::MatrixXcd Oxc = Ox.cast<cd>(), Orc = Or.cast<cd>();

  auto response = [&](double w) -> Eigen::VectorXcd {
    const cd rear_phase = std::polar(1.0, -w * delay);
    const Eigen::VectorXcd r = preview.PreviewSignal(0, w) + rear_phase * preview.PreviewSignal(1, w);
    const Eigen::VectorXcd forcing = D.col(0) + rear_phase * D.col(1) - N * r;
    const Eigen::MatrixXcd shifted = cd(0.0, w) * Eigen::MatrixXcd::Identity(n, n) - Ac;
    const Eigen::VectorXcd x = shifted.partialPivLu().solve(forcing);
    return Oxc * x + Orc * r;
  };

  // Panel width: resolve the delay and preview phases (period 2 pi / T_max) and the
  // resonances (0.25 rad/s at low frequency, growing 2 % of w above).
  const double t_max = std::max({delay, preview.horizon(0), preview.horizon(1)});
  const double period = t_max > 0 ? 2.0 * M_PI / t_max : 1e9;
  using Gauss = boost::math::quadrature::gauss<double, 20>;
  Eigen::MatrixXd integral = Eigen::MatrixXd::Zero(output::kCount, output::kCount);
  double w0 = 0;
  while (w0 < cutoff) {
    const double width = std::min({std::max(0.25, 0.02 * w0), period / 4.0, cutoff - w0});
    const double mid = w0 + 0.5 * width, half = 0.5 * width;
    const auto& x = Gauss::abscissa();
    const auto& wts = Gauss::weights();
    for (size_t k = 0; k < x.size(); ++k) {
      for (int sgn = 0; sgn < (x[k] == 0.0 ? 1 : 2); ++sgn) {
        const Eigen::VectorXcd o = response(mid + half * (sgn ? -x[k] : x[k]));
        integral += wts[k] * half * (o * o.adjoint()).real();
      }
    }
    w0 += width;
  }
  HalfCarResponse r;
  r.covariance = 2.0 * road.roughness * road.speed * integral;
  r.covariance = 0.5 * (r.covariance + r.covariance.transpose()).eval();
  FillResponseFromCovariance(control, gains.active, r);
  return r;
}

}  // namespace halfcar
