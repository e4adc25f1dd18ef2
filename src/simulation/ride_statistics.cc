#include "simulation/ride_statistics.h"

#include <cmath>
#include <stdexcept>

#include "response/iso2631_weighting.h"
#include "simulation/rms_statistics.h"

namespace halfcar {

RideFilters::RideFilters(const VehicleParameters& vehicle, double time_step)
    : time_step(time_step) {
  columns.points = static_cast<int>(vehicle.points.size());
  for (const BodyPoint& p : vehicle.points) point_x.push_back(p.x);
  const DiscreteFilter wk = DiscretizeFirstOrderHold(Iso2631Filter(Iso2631Weighting::kWk), time_step);
  const DiscreteFilter we = DiscretizeFirstOrderHold(Iso2631Filter(Iso2631Weighting::kWe), time_step);
  if (wk.Phi.rows() != 8 || we.Phi.rows() != 6 || wk.D != 0.0 || we.D != 0.0) {
    throw std::logic_error("RideFilters: unexpected ISO 2631-1 filter realization");
  }
  for (int i = 0; i < 8; ++i) {
    for (int k = 0; k < 8; ++k) wk_phi[i][k] = wk.Phi(i, k);
    wk_g0[i] = wk.Gamma0(i);
    wk_g1[i] = wk.Gamma1(i);
    wk_c[i] = wk.C(i);
  }
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 6; ++k) we_phi[i][k] = we.Phi(i, k);
    we_g0[i] = we.Gamma0(i);
    we_g1[i] = we.Gamma1(i);
    we_c[i] = we.C(i);
  }
  // The entries Add skips are zero in exact arithmetic (the exponential of a block lower
  // triangular matrix); the matrix exponential's solve may leave rounding there, which is set
  // to zero. Anything larger means the realization is not the cascade Add assumes.
  const double wk_scale = wk.Phi.cwiseAbs().maxCoeff(), we_scale = we.Phi.cwiseAbs().maxCoeff();
  bool structured = true;
  auto settle = [&structured](double& entry, double scale) {
    if (std::abs(entry) > 1e-12 * scale) structured = false;
    entry = 0.0;
  };
  for (int i = 0; i < 8; ++i) {
    for (int k = RowEnd(i); k < 8; ++k) settle(wk_phi[i][k], wk_scale);
    if (i < 4) settle(wk_c[i], wk.C.cwiseAbs().maxCoeff());
  }
  for (int i = 0; i < 6; ++i) {
    for (int k = RowEnd(i); k < 6; ++k) settle(we_phi[i][k], we_scale);
    if (i < 4) settle(we_c[i], we.C.cwiseAbs().maxCoeff());
  }
  if (!structured) throw std::logic_error("RideFilters: ISO 2631-1 filter not in cascade form");
  const AxleParameters* axles[2] = {&vehicle.front, &vehicle.rear};
  const double loads[2] = {FrontStaticLoad(vehicle), RearStaticLoad(vehicle)};
  for (int a = 0; a < 2; ++a) {
    has_rattle[a] = axles[a]->rattle_space.has_value();
    rattle[a] = axles[a]->rattle_space.value_or(0.0);
    // The tyre load is static - k_t (tyre deflection): it vanishes at deflection static / k_t.
    lift_off_deflection[a] = loads[a] / axles[a]->tyre_stiffness;
  }
}

namespace {
double LaneOf(double v, int) { return v; }
double LaneOf(const Lanes& v, int lane) { return v[lane]; }
}  // namespace

template <typename T>
Eigen::VectorXd BasicRideAccumulator<T>::Values(double speed, int lane) const {
  const RideColumns& c = f_.columns;
  Eigen::VectorXd v(c.count());
  const double kept = static_cast<double>(std::max(kept_, 1L));
  for (int i = 0; i < c.count(); ++i) v(i) = LaneOf(sums_[static_cast<size_t>(i)], lane) / kept;
  // Crossings per kept distance: count / (kept time V) per m, times 1000.
  const double km = static_cast<double>(std::max(kept_ - 1, 1L)) * f_.time_step * speed / 1000.0;
  for (int a = 0; a < 2; ++a) {
    v(c.BumpStopHitsPerKm(a)) = LaneOf(sums_[static_cast<size_t>(c.BumpStopHitsPerKm(a))], lane) / km;
  }
  return v;
}

template class BasicRideAccumulator<double>;
template class BasicRideAccumulator<Lanes>;

RideStatistics PoolRide(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RideColumns& columns) {
  const Eigen::Index R = samples.rows();
  if (R < 2 || samples.cols() != columns.count()) {
    throw std::invalid_argument("PoolRide: need R >= 2 rows of RideColumns::count() values");
  }
  RideStatistics s;
  s.columns = columns;
  s.value.resize(columns.count());
  s.standard_error.resize(columns.count());
  s.lower.resize(columns.count());
  s.upper.resize(columns.count());
  const int m = columns.mean_squares();
  const RmsStatistics rms = PoolRms(samples.leftCols(m));
  s.value.head(m) = rms.rms;
  s.standard_error.head(m) = rms.standard_error;
  s.lower.head(m) = rms.lower;
  s.upper.head(m) = rms.upper;
  const double t = StudentTQuantile(rms.level, static_cast<int>(R - 1));
  for (int c = m; c < columns.count(); ++c) {
    const double mean = samples.col(c).mean();
    const double var = (samples.col(c).array() - mean).square().sum() / static_cast<double>(R - 1);
    s.value(c) = mean;
    s.standard_error(c) = std::sqrt(var / static_cast<double>(R));
    // Means of fractions, rates and fourth powers are >= 0.
    s.lower(c) = std::max(0.0, mean - t * s.standard_error(c));
    s.upper(c) = mean + t * s.standard_error(c);
  }
  return s;
}

}  // namespace halfcar
