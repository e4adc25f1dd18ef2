#include "simulation/band_limited_response.h"

#include <cmath>
#include <complex>

#include <Eigen/LU>
#include <boost/math/quadrature/gauss.hpp>

#include "response/iso2631_weighting.h"
#include "response/ride_metrics.h"
#include "simulation/preview_feedforward.h"

namespace halfcar {

HalfCarResponse BandLimitedHalfCarResponse(const VehicleParameters& vehicle,
                                           const LinearHalfCar& model,
                                           const PreviewLqrGains& gains,
                                           const ControlParameters& control,
                                           const RoadParameters& road, double cutoff,
                                           Eigen::Matrix3d* weighted) {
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
  Eigen::Matrix3d weighted_integral = Eigen::Matrix3d::Zero();
  double w0 = 0;
  while (w0 < cutoff) {
    const double width = std::min({std::max(0.25, 0.02 * w0), period / 4.0, cutoff - w0});
    const double mid = w0 + 0.5 * width, half = 0.5 * width;
    const auto& x = Gauss::abscissa();
    const auto& wts = Gauss::weights();
    for (size_t k = 0; k < x.size(); ++k) {
      for (int sgn = 0; sgn < (x[k] == 0.0 ? 1 : 2); ++sgn) {
        const double w = mid + half * (sgn ? -x[k] : x[k]);
        const Eigen::VectorXcd o = response(w);
        integral += wts[k] * half * (o * o.adjoint()).real();
        if (weighted) {
          const double f = w / (2.0 * M_PI);
          const cd wk = Iso2631Response(Iso2631Weighting::kWk, f);
          const cd we = Iso2631Response(Iso2631Weighting::kWe, f);
          const Eigen::Vector3cd g(wk * o(output::kHeaveAcceleration),
                                   wk * o(output::kPitchAcceleration),
                                   we * o(output::kPitchAcceleration));
          weighted_integral += wts[k] * half * (g * g.adjoint()).real();
        }
      }
    }
    w0 += width;
  }
  const Eigen::MatrixXd covariance = 2.0 * road.roughness * road.speed * integral;
  if (weighted) {
    *weighted = 2.0 * road.roughness * road.speed * weighted_integral;
    *weighted = 0.5 * (*weighted + weighted->transpose()).eval();
  }
  return HalfCarResponseFromCovariance(0.5 * (covariance + covariance.transpose()), control,
                                       gains.active);
}

}  // namespace halfcar
