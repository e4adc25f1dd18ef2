#include "simulation/ride_statistics.h"

#include <cmath>
#include <stdexcept>

#include "response/iso2631_weighting.h"
#include "simulation/rms_statistics.h"

namespace halfcar {

RideAccumulator::RideAccumulator(const VehicleParameters& vehicle, double time_step)
    : time_step_(time_step) {
  columns_.points = static_cast<int>(vehicle.points.size());
  x_.resize(columns_.points);
  for (int i = 0; i < columns_.points; ++i) x_(i) = vehicle.points[static_cast<size_t>(i)].x;
  const DiscreteFilter wk = DiscretizeFirstOrderHold(Iso2631Filter(Iso2631Weighting::kWk), time_step);
  const DiscreteFilter we = DiscretizeFirstOrderHold(Iso2631Filter(Iso2631Weighting::kWe), time_step);
  if (wk.Phi.rows() != 8 || we.Phi.rows() != 6 || wk.D != 0.0 || we.D != 0.0) {
    throw std::logic_error("RideAccumulator: unexpected ISO 2631-1 filter realization");
  }
  wk_phi_ = wk.Phi;
  wk_g0_ = wk.Gamma0;
  wk_g1_ = wk.Gamma1;
  wk_c_ = wk.C;
  we_phi_ = we.Phi;
  we_g0_ = we.Gamma0;
  we_g1_ = we.Gamma1;
  we_c_ = we.C;
  const AxleParameters* axles[2] = {&vehicle.front, &vehicle.rear};
  const double loads[2] = {FrontStaticLoad(vehicle), RearStaticLoad(vehicle)};
  for (int a = 0; a < 2; ++a) {
    has_rattle_[a] = axles[a]->rattle_space.has_value();
    rattle_[a] = axles[a]->rattle_space.value_or(0.0);
    // The tyre load is static - k_t (tyre deflection): it vanishes at deflection static / k_t.
    lift_off_deflection_[a] = loads[a] / axles[a]->tyre_stiffness;
  }
  sums_ = Eigen::VectorXd::Zero(columns_.count());
}

void RideAccumulator::Add(const Eigen::Matrix<double, output::kCount, 1>& o, bool kept) {
  namespace out = output;
  const double heave = o(out::kHeaveAcceleration), pitch = o(out::kPitchAcceleration);
  if (started_) {
    // First-order hold from the previous sample to this one.
    const Eigen::Vector2d last(last_heave_, last_pitch_), now(heave, pitch);
    // Coefficient-wise (lazy) products, evaluated in place: hence new matrices, since the
    // states must not alias the result.
    const Eigen::Matrix<double, 8, 2> wk_next = wk_phi_.lazyProduct(wk_state_) +
                                                wk_g0_ * last.transpose() +
                                                wk_g1_ * (now - last).transpose();
    const Eigen::Matrix<double, 6, 1> we_next =
        we_phi_.lazyProduct(we_state_) + we_g0_ * last_pitch_ + we_g1_ * (pitch - last_pitch_);
    wk_state_ = wk_next;
    we_state_ = we_next;
  }
  started_ = true;
  last_heave_ = heave;
  last_pitch_ = pitch;
  const double stroke[2] = {o(out::kFrontStroke), o(out::kRearStroke)};
  if (kept) {
    const Eigen::Matrix<double, 1, 2> wk = wk_c_ * wk_state_;
    const double wz = wk(0), wp = wk(1), we = we_c_ * we_state_;
    const double pitch_term = kIso2631PitchFactor * kIso2631PitchFactor * we * we;
    sums_(RideColumns::kHeaveWeighted) += wz * wz;
    sums_(RideColumns::kPitchWeighted) += we * we;
    sums_(RideColumns::kCgTotal) += wz * wz + pitch_term;
    for (int i = 0; i < columns_.points; ++i) {
      const double v = heave + x_(i) * pitch, vw = wz + x_(i) * wp;
      sums_(columns_.PointVertical(i)) += v * v;
      sums_(columns_.PointWeighted(i)) += vw * vw;
      sums_(columns_.PointTotal(i)) += vw * vw + pitch_term;
    }
    const double tyre[2] = {o(out::kFrontTyreDeflection), o(out::kRearTyreDeflection)};
    for (int a = 0; a < 2; ++a) {
      if (tyre[a] > lift_off_deflection_[a]) sums_(columns_.LiftOff(a)) += 1.0;
      if (!has_rattle_[a]) continue;
      const bool above = stroke[a] > rattle_[a], below = stroke[a] < -rattle_[a];
      if (above || below) sums_(columns_.BeyondRattleSpace(a)) += 1.0;
      // A hit: the stroke goes beyond +s upwards or beyond -s downwards between two kept steps.
      if (last_kept_ && ((above && !above_[a]) || (below && !below_[a]))) {
        sums_(columns_.BumpStopHitsPerKm(a)) += 1.0;
      }
    }
    ++kept_;
  }
  for (int a = 0; a < 2; ++a) {
    above_[a] = stroke[a] > rattle_[a];
    below_[a] = stroke[a] < -rattle_[a];
  }
  last_kept_ = kept;
}

Eigen::VectorXd RideAccumulator::Values(double speed) const {
  Eigen::VectorXd v = sums_ / static_cast<double>(std::max(kept_, 1L));
  // Crossings per kept distance: count / (kept time V) per m, times 1000.
  const double km = static_cast<double>(std::max(kept_ - 1, 1L)) * time_step_ * speed / 1000.0;
  for (int a = 0; a < 2; ++a) v(columns_.BumpStopHitsPerKm(a)) = sums_(columns_.BumpStopHitsPerKm(a)) / km;
  return v;
}

RideStatistics PoolRide(const Eigen::Ref<const Eigen::MatrixXd>& samples, const RideColumns& columns) {
  const Eigen::Index R = samples.rows();
  if (R < 2 || samples.cols() != columns.count()) {
    throw std::invalid_argument("PoolRide: need R >= 2 rows of RideColumns::count() values");
  }
  RideStatistics s;
  s.columns = columns;
  s.value.resize(columns.count());
  s.standard_error.resize(columns.count());
  const int m = columns.mean_squares();
  const RmsStatistics rms = PoolRms(samples.leftCols(m));
  s.value.head(m) = rms.rms;
  s.standard_error.head(m) = rms.standard_error;
  for (int c = m; c < columns.count(); ++c) {
    const double mean = samples.col(c).mean();
    const double var = (samples.col(c).array() - mean).square().sum() / static_cast<double>(R - 1);
    s.value(c) = mean;
    s.standard_error(c) = std::sqrt(var / static_cast<double>(R));
  }
  return s;
}

}  // namespace halfcar
