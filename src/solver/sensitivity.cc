#include "solver/sensitivity.h"

#include <cmath>
#include <sstream>

#include <Eigen/LU>

#include "base/errors.h"
#include "linearization/gaussian_bouc_wen.h"
#include "response/step_response_tangent.h"

namespace halfcar {

namespace {

namespace o = output;

// One direction of differentiation: a change of the design's fields and of the coefficients.
struct Direction {
  Design ddesign = ZeroDesignTangent();
  Eigen::Vector4d dtheta = Eigen::Vector4d::Zero();
};

// d(sigma_v, sigma_z, rho) from dP: sigma = sqrt(P_ii), rho = P_vz / (sigma_v sigma_z).
Eigen::Vector3d StatisticsTangent(const GaussianStrokeStatistics& s, const Eigen::MatrixXd& dP,
                                  int v, int z) {
  const double sv = s.velocity_std, sz = s.z_std;
  const double dsv = sv > 0 ? dP(v, v) / (2 * sv) : 0.0;
  const double dsz = sz > 0 ? dP(z, z) / (2 * sz) : 0.0;
  const double drho = sv > 0 && sz > 0
                          ? dP(v, z) / (sv * sz) - s.correlation * (dsv / sv + dsz / sz)
                          : 0.0;
  return {dsv, dsz, drho};
}

Eigen::Vector4d LawTangent(const BoucWenParameters& d) { return {d.A, d.beta, d.gamma, d.n}; }

// The forward pass along a set of directions at one point of the fixed-point map (its
// model, controller and closed-loop modes): the map's change dG per direction, and what the
// outputs' changes are made of.
class MapDifferentiation {
 public:
  MapDifferentiation(const Design& d, const LinearHalfCar& model, const PreviewLqrGains& gains,
                     const ModalDecomposition& closed_loop, const Eigen::Matrix4d& stroke_cov,
                     std::vector<Direction> directions, bool state_only)
      : d_(d), directions_(std::move(directions)),
        q_(2.0 * M_PI * d.road.roughness * d.road.speed) {
    std::vector<RoadStepHit> hits = HalfCarRoadHits(model, gains);
    // At P_d = 0 the front hit is not previewed; its one-sided derivative along a growing
    // preview distance is that of a previewed hit at a vanishing time.
    if (gains.active && hits[0].time == 0.0) hits[0].previewed = true;
    HalfCarOutputMatrices(d.vehicle, gains, Ox_, Or_);
    const std::size_t K = directions_.size();
    std::vector<ClosedLoopTangent> loop(K);
    dOx_.resize(K);
    dOr_.resize(K);
    for (std::size_t k = 0; k < K; ++k) {
      const Design& dd = directions_[k].ddesign;
      const Eigen::Vector4d& dt = directions_[k].dtheta;
      const LinearHalfCarTangent dmodel =
          BuildLinearHalfCarTangent(d.vehicle, dd.vehicle, {dt[0], dt[1]}, {dt[2], dt[3]});
      const PreviewLqrTangent dgains =
          DifferentiatePreviewLqr(model, dmodel, d.vehicle, dd.vehicle, d.control, dd.control,
                                  d.road.speed, dd.road.speed, gains, closed_loop);
      loop[k] = {dgains.dAc, dgains.dN, dgains.dS, {dgains.dfront_horizon, dgains.drear_horizon}};
      if (!state_only) HalfCarOutputMatricesTangent(d.vehicle, dd.vehicle, gains, dgains, dOx_[k], dOr_[k]);
    }
    tangent_ = std::make_unique<StepResponseTangent>(PreviewClosedLoop{gains.Ac, gains.N, gains.S},
                                                     closed_loop, hits, loop, state_only);
    // The stroke statistics come from the rows (v_f, z_f, v_r, z_r), outputs of the state.
    Eigen::MatrixXd Os(4, state::kSize);
    for (int i = 0; i < 4; ++i) Os.row(i) = Ox_.row(kStrokeOutputs[i]);
    const Eigen::MatrixXd Ws = Os * tangent_->value().Pxx * Os.transpose();
    const GaussianStrokeStatistics sf = StrokeStatistics(stroke_cov, 0, 1);
    const GaussianStrokeStatistics sr = StrokeStatistics(stroke_cov, 2, 3);
    const LinearizationJacobian jf = LinearizeBoucWenJacobian(d.vehicle.front.bouc_wen, sf);
    const LinearizationJacobian jr = LinearizeBoucWenJacobian(d.vehicle.rear.bouc_wen, sr);
    dG_.resize(4, static_cast<Eigen::Index>(K));
    for (std::size_t k = 0; k < K; ++k) {
      const Eigen::MatrixXd dstroke =
          dq(k) * Ws + q_ * tangent_->StateOutputTangent(static_cast<int>(k), Os);
      const VehicleParameters& dv = directions_[k].ddesign.vehicle;
      const Eigen::Vector2d front = jf.statistics * StatisticsTangent(sf, dstroke, 0, 1) +
                                    jf.law * LawTangent(dv.front.bouc_wen);
      const Eigen::Vector2d rear = jr.statistics * StatisticsTangent(sr, dstroke, 2, 3) +
                                   jr.law * LawTangent(dv.rear.bouc_wen);
      dG_.col(static_cast<Eigen::Index>(k)) << front, rear;
    }
  }

  // The map's change along each direction (4 x directions).
  const Eigen::MatrixXd& dG() const { return dG_; }

  // d E[o o'] along the combination sum_k w_k direction_k.
  Eigen::MatrixXd CovarianceTangent(const Eigen::VectorXd& w) const {
    Eigen::MatrixXd dOx = Eigen::MatrixXd::Zero(Ox_.rows(), Ox_.cols());
    Eigen::MatrixXd dOr = Eigen::MatrixXd::Zero(Or_.rows(), Or_.cols());
    double dq_total = 0;
    for (std::size_t k = 0; k < directions_.size(); ++k) {
      const double c = w[static_cast<Eigen::Index>(k)];
      if (c == 0.0) continue;
      dOx += c * dOx_[k];
      dOr += c * dOr_[k];
      dq_total += c * dq(k);
    }
    const StepResponseGramians& g = tangent_->value();
    return dq_total * OutputGramian(g, Ox_, Or_) +
           q_ * OutputGramianTangent(g, tangent_->Combined(w), Ox_, Or_, dOx, dOr);
  }

 private:
  // d(2 pi c V) along direction k.
  double dq(std::size_t k) const {
    const RoadParameters& dr = directions_[k].ddesign.road;
    return 2.0 * M_PI * (dr.roughness * d_.road.speed + d_.road.roughness * dr.speed);
  }

  const Design& d_;
  std::vector<Direction> directions_;
  double q_;
  Eigen::MatrixXd Ox_, Or_;
  std::vector<Eigen::MatrixXd> dOx_, dOr_;
  std::unique_ptr<StepResponseTangent> tangent_;
  Eigen::MatrixXd dG_;
};

std::vector<Direction> CoefficientDirections() {
  std::vector<Direction> directions(4);
  for (int i = 0; i < 4; ++i) directions[static_cast<std::size_t>(i)].dtheta[i] = 1.0;
  return directions;
}

Eigen::Matrix4d StrokeCovariance(const Eigen::MatrixXd& covariance) {
  Eigen::Matrix4d P;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) P(i, j) = covariance(kStrokeOutputs[i], kStrokeOutputs[j]);
  }
  return P;
}

}  // namespace

Eigen::Matrix4d FixedPointJacobian(const Design& design, const LinearHalfCar& model,
                                   const PreviewLqrGains& gains,
                                   const ModalDecomposition& closed_loop,
                                   const Eigen::Matrix4d& stroke_covariance) {
  const MapDifferentiation m(design, model, gains, closed_loop, stroke_covariance,
                             CoefficientDirections(), true);
  return m.dG();
}

DesignSensitivity ComputeDesignSensitivity(const Design& d, const EquivalentLinearSolution& sol,
                                           const std::vector<DesignParameter>& parameters) {
  const std::size_t P = parameters.size();
  std::vector<Direction> directions = CoefficientDirections();
  for (const DesignParameter& p : parameters) directions.push_back({UnitDesignTangent(p), Eigen::Vector4d::Zero()});
  const Eigen::MatrixXd& cov = sol.response.covariance;
  const MapDifferentiation m(d, sol.model, sol.gains, sol.closed_loop, StrokeCovariance(cov),
                             directions, false);

  DesignSensitivity s;
  s.parameters = parameters;
  s.fixed_point_jacobian = m.dG().leftCols<4>();
  const Eigen::Matrix4d I_minus = Eigen::Matrix4d::Identity() - s.fixed_point_jacobian;
  const Eigen::PartialPivLU<Eigen::Matrix4d> lu(I_minus);
  if (!(lu.rcond() > 1e-12)) {
    std::ostringstream message;
    message << "sensitivities: I - dG/dtheta of the fixed point is singular (reciprocal "
               "condition "
            << lu.rcond() << "): the equivalent-linear solution is not locally unique";
    throw SolverError(message.str());
  }
  s.coefficients = lu.solve(m.dG().rightCols(static_cast<Eigen::Index>(P)));

  s.covariance.resize(P);
  s.rms = Eigen::MatrixXd::Zero(o::kCount, static_cast<Eigen::Index>(P));
  s.performance_index = Eigen::RowVectorXd::Zero(static_cast<Eigen::Index>(P));
  for (std::size_t j = 0; j < P; ++j) {
    const Eigen::Index col = static_cast<Eigen::Index>(j);
    // The total change along parameter j: its own direction plus the coefficients' response.
    Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(directions.size()));
    w.head<4>() = s.coefficients.col(col);
    w[static_cast<Eigen::Index>(4 + j)] = 1.0;
    Eigen::MatrixXd total = m.CovarianceTangent(w);
    for (int r = 0; r < o::kCount; ++r) {
      const double rms = std::sqrt(std::max(cov(r, r), 0.0));
      s.rms(r, col) = rms > 0 ? total(r, r) / (2 * rms) : 0.0;
    }
    if (sol.gains.active) {
      // E[x'Qx + u'Ru] = sum of weight * mean square over the weighted outputs.
      const ControlParameters& c = d.control;
      const ControlParameters& dc = directions[4 + j].ddesign.control;
      const std::pair<int, std::pair<double, double>> terms[] = {
          {o::kFrontTyreDeflection, {c.front.tyre_deflection, dc.front.tyre_deflection}},
          {o::kFrontStroke, {c.front.suspension_stroke, dc.front.suspension_stroke}},
          {o::kRearTyreDeflection, {c.rear.tyre_deflection, dc.rear.tyre_deflection}},
          {o::kRearStroke, {c.rear.suspension_stroke, dc.rear.suspension_stroke}},
          {o::kFrontControlForce, {c.front.control_force, dc.front.control_force}},
          {o::kRearControlForce, {c.rear.control_force, dc.rear.control_force}}};
      double dJ = 0;
      for (const auto& [row, weight] : terms) {
        dJ += weight.second * cov(row, row) + weight.first * total(row, row);
      }
      s.performance_index[col] = dJ;
    }
    s.covariance[j] = std::move(total);
  }
  return s;
}

}  // namespace halfcar
