#include "solver/sensitivity.h"

#include <cmath>
#include <sstream>

#include <Eigen/LU>

#include "base/errors.h"
#include "linearization/gaussian_bouc_wen.h"
#include "response/step_response_tangent.h"

namespace halfcar {

namespace {

// One direction of differentiation: a change of the design's fields and of the coefficients.
struct Direction {
  Design ddesign = ZeroDesignTangent();
  Eigen::Vector4d dtheta = Eigen::Vector4d::Zero();
};

GaussianStrokeStatistics StatisticsOf(const Eigen::Matrix4d& P, int v, int z) {
  GaussianStrokeStatistics s;
  s.velocity_std = std::sqrt(std::max(P(v, v), 0.0));
  s.z_std = std::sqrt(std::max(P(z, z), 0.0));
  const double denom = s.velocity_std * s.z_std;
  s.correlation = denom > 0 ? P(v, z) / denom : 0.0;
  return s;
}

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

}  // namespace

DesignSensitivity ComputeDesignSensitivity(const Design& d, const EquivalentLinearSolution& sol,
                                           const std::vector<DesignParameter>& parameters) {
  namespace o = output;
  const std::size_t P = parameters.size();
  std::vector<Direction> directions(4 + P);
  for (int i = 0; i < 4; ++i) directions[static_cast<std::size_t>(i)].dtheta[i] = 1.0;
  for (std::size_t j = 0; j < P; ++j) directions[4 + j].ddesign = UnitDesignTangent(parameters[j]);

  const PreviewLqrGains& gains = sol.gains;
  std::vector<RoadStepHit> hits = HalfCarRoadHits(sol.model, gains);
  // At P_d = 0 the front hit is not previewed; its one-sided derivative along a growing
  // preview distance is that of a previewed hit at a vanishing time.
  if (gains.active && hits[0].time == 0.0) hits[0].previewed = true;
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(d.vehicle, gains, Ox, Or);

  std::vector<ClosedLoopTangent> loop_tangents(directions.size());
  std::vector<Eigen::MatrixXd> dOx(directions.size()), dOr(directions.size());
  for (std::size_t k = 0; k < directions.size(); ++k) {
    const Design& dd = directions[k].ddesign;
    const Eigen::Vector4d& dt = directions[k].dtheta;
    const LinearHalfCarTangent dmodel =
        BuildLinearHalfCarTangent(d.vehicle, dd.vehicle, {dt[0], dt[1]}, {dt[2], dt[3]});
    const PreviewLqrTangent dgains =
        DifferentiatePreviewLqr(sol.model, dmodel, d.vehicle, dd.vehicle, d.control, dd.control,
                                d.road.speed, dd.road.speed, gains, sol.closed_loop);
    loop_tangents[k] = {dgains.dAc, dgains.dN, dgains.dS,
                        {dgains.dfront_horizon, dgains.drear_horizon}};
    HalfCarOutputMatricesTangent(d.vehicle, dd.vehicle, gains, dgains, dOx[k], dOr[k]);
  }
  const StepResponseTangent g({gains.Ac, gains.N, gains.S}, sol.closed_loop, hits, loop_tangents);
  const Eigen::MatrixXd W = OutputGramian(g.value(), Ox, Or);

  // E[o o'] = 2 pi c V W; the stroke statistics the fixed point uses come from its rows
  // (v_f, z_f, v_r, z_r), outputs of the state alone.
  const double q = 2.0 * M_PI * d.road.roughness * d.road.speed;
  auto dq_of = [&](const Direction& dir) {
    const RoadParameters& dr = dir.ddesign.road;
    return 2.0 * M_PI * (dr.roughness * d.road.speed + d.road.roughness * dr.speed);
  };
  const Eigen::MatrixXd& cov = sol.response.covariance;
  Eigen::MatrixXd Os(4, state::kSize);
  Eigen::Matrix4d Ws;
  for (int i = 0; i < 4; ++i) {
    Os.row(i) = Ox.row(kStrokeOutputs[i]);
    for (int j = 0; j < 4; ++j) Ws(i, j) = W(kStrokeOutputs[i], kStrokeOutputs[j]);
  }
  Eigen::Matrix4d stroke_cov;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) stroke_cov(i, j) = cov(kStrokeOutputs[i], kStrokeOutputs[j]);
  }

  // The map's next coefficients along every direction.
  const GaussianStrokeStatistics sf = StatisticsOf(stroke_cov, 0, 1);
  const GaussianStrokeStatistics sr = StatisticsOf(stroke_cov, 2, 3);
  const LinearizationJacobian jf = LinearizeBoucWenJacobian(d.vehicle.front.bouc_wen, sf);
  const LinearizationJacobian jr = LinearizeBoucWenJacobian(d.vehicle.rear.bouc_wen, sr);
  Eigen::MatrixXd dG(4, static_cast<Eigen::Index>(directions.size()));
  for (std::size_t k = 0; k < directions.size(); ++k) {
    const Eigen::MatrixXd dstroke =
        dq_of(directions[k]) * Ws + q * g.StateOutputTangent(static_cast<int>(k), Os);
    const VehicleParameters& dv = directions[k].ddesign.vehicle;
    const Eigen::Vector2d front = jf.statistics * StatisticsTangent(sf, dstroke, 0, 1) +
                                  jf.law * LawTangent(dv.front.bouc_wen);
    const Eigen::Vector2d rear = jr.statistics * StatisticsTangent(sr, dstroke, 2, 3) +
                                 jr.law * LawTangent(dv.rear.bouc_wen);
    dG.col(static_cast<Eigen::Index>(k)) << front, rear;
  }

  DesignSensitivity s;
  s.parameters = parameters;
  s.fixed_point_jacobian = dG.leftCols<4>();
  const Eigen::Matrix4d I_minus = Eigen::Matrix4d::Identity() - s.fixed_point_jacobian;
  const Eigen::PartialPivLU<Eigen::Matrix4d> lu(I_minus);
  if (!(lu.rcond() > 1e-12)) {
    std::ostringstream m;
    m << "sensitivities: I - dG/dtheta of the fixed point is singular (reciprocal condition "
      << lu.rcond() << "): the equivalent-linear solution is not locally unique";
    throw SolverError(m.str());
  }
  s.coefficients = lu.solve(dG.rightCols(static_cast<Eigen::Index>(P)));

  s.covariance.resize(P);
  s.rms = Eigen::MatrixXd::Zero(o::kCount, static_cast<Eigen::Index>(P));
  s.performance_index = Eigen::RowVectorXd::Zero(static_cast<Eigen::Index>(P));
  for (std::size_t j = 0; j < P; ++j) {
    // The total change along parameter j: its own direction plus the coefficients' response.
    Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(directions.size()));
    w.head<4>() = s.coefficients.col(static_cast<Eigen::Index>(j));
    w[static_cast<Eigen::Index>(4 + j)] = 1.0;
    Eigen::MatrixXd dOx_total = dOx[4 + j], dOr_total = dOr[4 + j];
    for (int i = 0; i < 4; ++i) {
      dOx_total += w[i] * dOx[static_cast<std::size_t>(i)];
      dOr_total += w[i] * dOr[static_cast<std::size_t>(i)];
    }
    const Eigen::MatrixXd total =
        dq_of(directions[4 + j]) * W +
        q * OutputGramianTangent(g.value(), g.Combined(w), Ox, Or, dOx_total, dOr_total);
    for (int r = 0; r < o::kCount; ++r) {
      const double rms = std::sqrt(std::max(cov(r, r), 0.0));
      s.rms(r, static_cast<Eigen::Index>(j)) = rms > 0 ? total(r, r) / (2 * rms) : 0.0;
    }
    if (gains.active) {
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
      for (const auto& [row, w] : terms) dJ += w.second * cov(row, row) + w.first * total(row, row);
      s.performance_index[static_cast<Eigen::Index>(j)] = dJ;
    }
    s.covariance[j] = std::move(total);
  }
  return s;
}

}  // namespace halfcar
