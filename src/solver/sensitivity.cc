#include "solver/sensitivity.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

#include "base/errors.h"
#include "linearization/gaussian_bouc_wen.h"
#include "response/filtered_response.h"
#include "response/ride_metrics.h"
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

// One direction's change of the closed loop (its matrices and hit times), of the output maps
// (empty for state_only) and of the road factor 2 pi c V.
struct StageTangent {
  ClosedLoopTangent loop;
  Eigen::MatrixXd dOx, dOr;
  double dq = 0;
};

// The forward pass along a set of directions at one point of the fixed-point map (its
// model, controller and closed-loop modes): the map's change dG per direction, and what the
// outputs' changes are made of. Without `forward` only the stages' tangents are formed (the
// adjoint route's directions).
class MapDifferentiation {
 public:
  MapDifferentiation(const Design& d, const LinearHalfCar& model, const PreviewLqrGains& gains,
                     const ModalDecomposition& closed_loop, const Eigen::Matrix4d& stroke_cov,
                     std::vector<Direction> directions, bool state_only, bool forward = true)
      : d_(d), directions_(std::move(directions)),
        q_(2.0 * M_PI * d.road.roughness * d.road.speed),
        loop_{gains.Ac, gains.N, gains.S} {
    hits_ = HalfCarRoadHits(model, gains);
    // At P_d = 0 the front hit is not previewed; its one-sided derivative along a growing
    // preview distance is that of a previewed hit at a vanishing time.
    if (gains.active && hits_[0].time == 0.0) hits_[0].previewed = true;
    HalfCarOutputMatrices(d.vehicle, gains, Ox_, Or_);
    const std::size_t K = directions_.size();
    stages_.resize(K);
    std::vector<ClosedLoopTangent> loop(K);
    for (std::size_t k = 0; k < K; ++k) {
      const Design& dd = directions_[k].ddesign;
      const Eigen::Vector4d& dt = directions_[k].dtheta;
      const LinearHalfCarTangent dmodel =
          BuildLinearHalfCarTangent(d.vehicle, dd.vehicle, {dt[0], dt[1]}, {dt[2], dt[3]});
      const PreviewLqrTangent dgains =
          DifferentiatePreviewLqr(model, dmodel, d.vehicle, dd.vehicle, d.control, dd.control,
                                  d.road.speed, dd.road.speed, gains, closed_loop);
      StageTangent& s = stages_[k];
      s.loop = {dgains.dAc, dgains.dN, dgains.dS, {dgains.dfront_horizon, dgains.drear_horizon}};
      s.dq = dq(k);
      if (!state_only) HalfCarOutputMatricesTangent(d.vehicle, dd.vehicle, gains, dgains, s.dOx, s.dOr);
      loop[k] = s.loop;
    }
    sf_ = StrokeStatistics(stroke_cov, 0, 1);
    sr_ = StrokeStatistics(stroke_cov, 2, 3);
    jf_ = LinearizeBoucWenJacobian(d.vehicle.front.bouc_wen, sf_);
    jr_ = LinearizeBoucWenJacobian(d.vehicle.rear.bouc_wen, sr_);
    if (!forward) return;
    tangent_ = std::make_unique<StepResponseTangent>(loop_, closed_loop, hits_, loop, state_only);
    // The stroke statistics come from the rows (v_f, z_f, v_r, z_r), outputs of the state.
    Eigen::MatrixXd Os(4, state::kSize);
    for (int i = 0; i < 4; ++i) Os.row(i) = Ox_.row(kStrokeOutputs[i]);
    const Eigen::MatrixXd Ws = Os * tangent_->value().Pxx * Os.transpose();
    dG_.resize(4, static_cast<Eigen::Index>(K));
    for (std::size_t k = 0; k < K; ++k) {
      const Eigen::MatrixXd dstroke =
          dq(k) * Ws + q_ * tangent_->StateOutputTangent(static_cast<int>(k), Os);
      dG_.col(static_cast<Eigen::Index>(k)) = MapChange(k, dstroke);
    }
  }

  // The map's change along each direction (4 x directions).
  const Eigen::MatrixXd& dG() const { return dG_; }

  // The map's change along direction k given the stroke covariance's (4 x 4, kStrokeOutputs).
  Eigen::Vector4d MapChange(std::size_t k, const Eigen::MatrixXd& dstroke) const {
    const VehicleParameters& dv = directions_[k].ddesign.vehicle;
    const Eigen::Vector2d front = jf_.statistics * StatisticsTangent(sf_, dstroke, 0, 1) +
                                  jf_.law * LawTangent(dv.front.bouc_wen);
    const Eigen::Vector2d rear = jr_.statistics * StatisticsTangent(sr_, dstroke, 2, 3) +
                                 jr_.law * LawTangent(dv.rear.bouc_wen);
    Eigen::Vector4d g;
    g << front, rear;
    return g;
  }

  // The map's dependence on the stroke covariance as seeds: row i of dG is
  // <seed_i, d stroke covariance> + the Bouc-Wen law's term (StatisticsTangent transposed).
  std::vector<Eigen::Matrix4d> MapSeeds() const {
    std::vector<Eigen::Matrix4d> seeds(4, Eigen::Matrix4d::Zero());
    const GaussianStrokeStatistics* stats[2] = {&sf_, &sr_};
    const LinearizationJacobian* jac[2] = {&jf_, &jr_};
    for (int axle = 0; axle < 2; ++axle) {
      const GaussianStrokeStatistics& s = *stats[axle];
      const int v = 2 * axle, z = 2 * axle + 1;
      const double sv = s.velocity_std, sz = s.z_std;
      // d sigma_v, d sigma_z, d rho as seeds on the stroke covariance.
      Eigen::Matrix4d e[3] = {Eigen::Matrix4d::Zero(), Eigen::Matrix4d::Zero(), Eigen::Matrix4d::Zero()};
      if (sv > 0) e[0](v, v) = 1.0 / (2 * sv);
      if (sz > 0) e[1](z, z) = 1.0 / (2 * sz);
      if (sv > 0 && sz > 0) {
        e[2](v, z) = e[2](z, v) = 0.5 / (sv * sz);
        e[2](v, v) = -s.correlation / (2 * sv * sv);
        e[2](z, z) = -s.correlation / (2 * sz * sz);
      }
      for (int row = 0; row < 2; ++row) {
        for (int c = 0; c < 3; ++c) seeds[static_cast<std::size_t>(2 * axle + row)] += jac[axle]->statistics(row, c) * e[c];
      }
    }
    return seeds;
  }
  // The Bouc-Wen law's own term of dG along direction k.
  Eigen::Vector4d LawChange(std::size_t k) const {
    const VehicleParameters& dv = directions_[k].ddesign.vehicle;
    Eigen::Vector4d g;
    g << jf_.law * LawTangent(dv.front.bouc_wen), jr_.law * LawTangent(dv.rear.bouc_wen);
    return g;
  }

  // d E[o o'] along the combination sum_k w_k direction_k.
  Eigen::MatrixXd CovarianceTangent(const Eigen::VectorXd& w) const {
    Eigen::MatrixXd dOx = Eigen::MatrixXd::Zero(Ox_.rows(), Ox_.cols());
    Eigen::MatrixXd dOr = Eigen::MatrixXd::Zero(Or_.rows(), Or_.cols());
    double dq_total = 0;
    for (std::size_t k = 0; k < directions_.size(); ++k) {
      const double c = w[static_cast<Eigen::Index>(k)];
      if (c == 0.0) continue;
      dOx += c * stages_[k].dOx;
      dOr += c * stages_[k].dOr;
      dq_total += c * dq(k);
    }
    const StepResponseGramians& g = tangent_->value();
    return dq_total * OutputGramian(g, Ox_, Or_) +
           q_ * OutputGramianTangent(g, tangent_->Combined(w), Ox_, Or_, dOx, dOr);
  }

  std::size_t directions() const { return directions_.size(); }
  const Direction& direction(std::size_t k) const { return directions_[k]; }
  const StageTangent& stage(std::size_t k) const { return stages_[k]; }
  const PreviewClosedLoop& loop() const { return loop_; }
  const std::vector<RoadStepHit>& hits() const { return hits_; }
  const Eigen::MatrixXd& Ox() const { return Ox_; }
  const Eigen::MatrixXd& Or() const { return Or_; }
  double q() const { return q_; }

 private:
  // d(2 pi c V) along direction k.
  double dq(std::size_t k) const {
    const RoadParameters& dr = directions_[k].ddesign.road;
    return 2.0 * M_PI * (dr.roughness * d_.road.speed + d_.road.roughness * dr.speed);
  }

  const Design& d_;
  std::vector<Direction> directions_;
  double q_;
  PreviewClosedLoop loop_;
  std::vector<RoadStepHit> hits_;
  Eigen::MatrixXd Ox_, Or_;
  std::vector<StageTangent> stages_;
  GaussianStrokeStatistics sf_, sr_;
  LinearizationJacobian jf_, jr_;
  std::unique_ptr<StepResponseTangent> tangent_;
  Eigen::MatrixXd dG_;
};

std::vector<Direction> CoefficientDirections() {
  std::vector<Direction> directions(4);
  for (int i = 0; i < 4; ++i) directions[static_cast<std::size_t>(i)].dtheta[i] = 1.0;
  return directions;
}

std::vector<Direction> AllDirections(const std::vector<DesignParameter>& parameters) {
  std::vector<Direction> directions = CoefficientDirections();
  for (const DesignParameter& p : parameters) directions.push_back({UnitDesignTangent(p), Eigen::Vector4d::Zero()});
  return directions;
}

Eigen::Matrix4d StrokeCovariance(const Eigen::MatrixXd& covariance) {
  Eigen::Matrix4d P;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) P(i, j) = covariance(kStrokeOutputs[i], kStrokeOutputs[j]);
  }
  return P;
}

// (I - dG/dtheta)^-1 as an LU, or SolverError where the fixed point is not locally unique.
Eigen::PartialPivLU<Eigen::Matrix4d> FixedPointLu(const Eigen::Matrix4d& jacobian) {
  const Eigen::Matrix4d I_minus = Eigen::Matrix4d::Identity() - jacobian;
  Eigen::PartialPivLU<Eigen::Matrix4d> lu(I_minus);
  if (!(lu.rcond() > 1e-12)) {
    std::ostringstream message;
    message << "sensitivities: I - dG/dtheta of the fixed point is singular (reciprocal "
               "condition "
            << lu.rcond() << "): the equivalent-linear solution is not locally unique";
    throw SolverError(message.str());
  }
  return lu;
}

// The weighted rows' inputs (weighted:: order) of output maps (output:: rows).
Eigen::MatrixXd WeightedRows(const Eigen::MatrixXd& O) {
  Eigen::MatrixXd R(weighted::kCount, O.cols());
  for (int i = 0; i < weighted::kCount; ++i) R.row(i) = O.row(weighted::kOutputRows[i]);
  return R;
}

// The six seeds reading W's distinct entries: W_aa, and (W_ab + W_ba) / 2 for a < b.
std::vector<Eigen::Matrix3d> WeightedEntrySeeds() {
  std::vector<Eigen::Matrix3d> seeds;
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
      s(a, b) += 0.5;
      s(b, a) += 0.5;
      seeds.push_back(s);
    }
  }
  return seeds;
}

// <Wbar_k, dW> along every direction of `m` (K x directions) by the adjoint of the weighted
// route; `value` receives W. A backward pass per seed: the zero seeds get none, and more
// than six are contracted from the six entries' (the result is linear in the seed).
Eigen::MatrixXd WeightedContractions(const MapDifferentiation& m,
                                     const ModalDecomposition& closed_loop,
                                     const std::vector<Eigen::Matrix3d>& all_seeds,
                                     Eigen::Matrix3d* value) {
  std::vector<Eigen::Matrix3d> seeds;
  std::vector<Eigen::Index> seed_of;  // all_seeds[k] is seeds[seed_of[k]], -1: zero
  for (const Eigen::Matrix3d& s : all_seeds) {
    const bool zero = s.cwiseAbs().maxCoeff() == 0.0;
    seed_of.push_back(zero ? -1 : static_cast<Eigen::Index>(seeds.size()));
    if (!zero) seeds.push_back(s);
  }
  if (seeds.size() > 6) {
    const std::vector<Eigen::Matrix3d> entries = WeightedEntrySeeds();
    const Eigen::MatrixXd E = WeightedContractions(m, closed_loop, entries, value);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(all_seeds.size()), E.cols());
    for (size_t k = 0; k < all_seeds.size(); ++k) {
      const Eigen::Matrix3d& s = all_seeds[k];
      int e = 0;
      for (int a = 0; a < 3; ++a) {
        for (int b = a; b < 3; ++b, ++e) {
          // <S, dW> = sum_a S_aa dW_aa + sum_{a<b} (S_ab + S_ba) dW_ab; entry e reads dW_ab.
          C.row(static_cast<Eigen::Index>(k)) += (a == b ? s(a, a) : s(a, b) + s(b, a)) * E.row(e);
        }
      }
    }
    return C;
  }
  const Eigen::Index D = static_cast<Eigen::Index>(m.directions());
  const FilteredGramianAdjoint adjoint(m.loop(), m.hits(), WeightedRows(m.Ox()), WeightedRows(m.Or()),
                                       WeightedBodyFilters(), closed_loop, WeightedBodyFilterModes());
  // W = 2 pi c V G, as WeightedBodyCovariance forms it.
  const Eigen::Matrix3d G = adjoint.value();
  if (value) *value = m.q() * G;
  std::vector<Eigen::MatrixXd> gseeds;
  for (const Eigen::Matrix3d& s : seeds) gseeds.push_back(m.q() * s);
  const std::vector<ClosedLoopGradient> gradients = adjoint.Gradients(gseeds);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(all_seeds.size()), D);
  for (Eigen::Index k = 0; k < D; ++k) {
    const StageTangent& s = m.stage(static_cast<std::size_t>(k));
    const Eigen::MatrixXd dOx = WeightedRows(s.dOx), dOr = WeightedRows(s.dOr);
    for (size_t i = 0; i < all_seeds.size(); ++i) {
      const Eigen::Index j = seed_of[i];
      if (j < 0) continue;
      C(static_cast<Eigen::Index>(i), k) = s.dq * seeds[static_cast<std::size_t>(j)].cwiseProduct(G).sum() +
                                           Contract(gradients[static_cast<std::size_t>(j)], s.loop, dOx, dOr);
    }
  }
  return C;
}

// The rows and columns a set of seeds touches.
std::vector<int> SeedSupport(const std::vector<Eigen::MatrixXd>& seeds) {
  std::vector<int> rows;
  for (int r = 0; r < o::kCount; ++r) {
    for (const Eigen::MatrixXd& s : seeds) {
      if (s.row(r).cwiseAbs().maxCoeff() > 0.0 || s.col(r).cwiseAbs().maxCoeff() > 0.0) {
        rows.push_back(r);
        break;
      }
    }
  }
  return rows;
}

// <Pbar_k, dP> along every direction of `m` (K x directions) by the adjoint of the output
// covariance's spectral route, on the output rows the seeds touch.
Eigen::MatrixXd CovarianceContractions(const MapDifferentiation& m,
                                       const ModalDecomposition& closed_loop,
                                       const std::vector<Eigen::MatrixXd>& seeds) {
  const Eigen::Index K = static_cast<Eigen::Index>(seeds.size());
  const Eigen::Index D = static_cast<Eigen::Index>(m.directions());
  const std::vector<int> rows = SeedSupport(seeds);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(K, D);
  if (rows.empty()) return C;
  const Eigen::MatrixXd Ox = m.Ox()(rows, Eigen::all), Or = m.Or()(rows, Eigen::all);
  const SpectralGramianAdjoint adjoint(m.loop(), closed_loop, m.hits(), Ox, Or);
  const Eigen::MatrixXd& G = adjoint.value();
  std::vector<Eigen::MatrixXd> gseeds;
  for (const Eigen::MatrixXd& s : seeds) gseeds.push_back(m.q() * s(rows, rows));
  const std::vector<ClosedLoopGradient> gradients = adjoint.Gradients(gseeds);
  for (Eigen::Index k = 0; k < D; ++k) {
    const StageTangent& s = m.stage(static_cast<std::size_t>(k));
    const Eigen::MatrixXd dOx = s.dOx(rows, Eigen::all), dOr = s.dOr(rows, Eigen::all);
    for (Eigen::Index j = 0; j < K; ++j) {
      const std::size_t js = static_cast<std::size_t>(j);
      C(j, k) = s.dq * seeds[js](rows, rows).cwiseProduct(G).sum() + Contract(gradients[js], s.loop, dOx, dOr);
    }
  }
  return C;
}

// The performance index E[x'Qx + 2x'Mu + u'Ru] as a seed on P (weights on the weighted outputs'
// variances) and its weights' change along a design direction.
Eigen::MatrixXd PerformanceSeed(const ControlParameters& c) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(o::kCount, o::kCount);
  s(o::kFrontTyreDeflection, o::kFrontTyreDeflection) = c.front.tyre_deflection;
  s(o::kFrontStroke, o::kFrontStroke) = c.front.suspension_stroke;
  s(o::kRearTyreDeflection, o::kRearTyreDeflection) = c.rear.tyre_deflection;
  s(o::kRearStroke, o::kRearStroke) = c.rear.suspension_stroke;
  s(o::kFrontControlForce, o::kFrontControlForce) = c.front.control_force;
  s(o::kRearControlForce, o::kRearControlForce) = c.rear.control_force;
  s(o::kHeaveAcceleration, o::kHeaveAcceleration) = c.body.heave_acceleration;
  s(o::kPitchAcceleration, o::kPitchAcceleration) = c.body.pitch_acceleration;
  return s;
}

void CheckSeeds(const std::vector<CovarianceSeed>& seeds) {
  for (const CovarianceSeed& s : seeds) {
    if (s.covariance.rows() != o::kCount || s.covariance.cols() != o::kCount) {
      throw std::invalid_argument("ComputeReducedSensitivity: a covariance seed is not output::kCount square");
    }
  }
}

}  // namespace

const char* ToString(SensitivityRoute route) {
  switch (route) {
    case SensitivityRoute::kAutomatic: return "automatic";
    case SensitivityRoute::kForward: return "forward";
    case SensitivityRoute::kAdjoint: return "adjoint";
  }
  return "?";
}

Eigen::Matrix4d FixedPointJacobian(const Design& design, const LinearHalfCar& model,
                                   const PreviewLqrGains& gains,
                                   const ModalDecomposition& closed_loop,
                                   const Eigen::Matrix4d& stroke_covariance) {
  const MapDifferentiation m(design, model, gains, closed_loop, stroke_covariance,
                             CoefficientDirections(), true);
  return m.dG();
}

DesignSensitivity ComputeDesignSensitivity(const Design& d, const EquivalentLinearSolution& sol,
                                           const std::vector<DesignParameter>& parameters,
                                           const SensitivityOptions& options) {
  const std::size_t P = parameters.size();
  const std::vector<Direction> directions = AllDirections(parameters);
  const Eigen::MatrixXd& cov = sol.response.covariance;
  const MapDifferentiation m(d, sol.model, sol.gains, sol.closed_loop, StrokeCovariance(cov),
                             directions, false);

  DesignSensitivity s;
  s.parameters = parameters;
  s.fixed_point_jacobian = m.dG().leftCols<4>();
  const Eigen::PartialPivLU<Eigen::Matrix4d> lu = FixedPointLu(s.fixed_point_jacobian);
  s.coefficients = lu.solve(m.dG().rightCols(static_cast<Eigen::Index>(P)));

  // The weighted covariance's change along every direction, entry by entry.
  Eigen::MatrixXd weighted;
  if (options.weighted_covariance) {
    weighted = WeightedContractions(m, sol.closed_loop, WeightedEntrySeeds(),
                                    &s.weighted_covariance_value);
    s.weighted_covariance.resize(P);
  }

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
      // E[x'Qx + 2x'Mu + u'Ru] = sum of weight * mean square over the weighted outputs.
      const ControlParameters& c = d.control;
      const ControlParameters& dc = directions[4 + j].ddesign.control;
      const std::pair<int, std::pair<double, double>> terms[] = {
          {o::kFrontTyreDeflection, {c.front.tyre_deflection, dc.front.tyre_deflection}},
          {o::kFrontStroke, {c.front.suspension_stroke, dc.front.suspension_stroke}},
          {o::kRearTyreDeflection, {c.rear.tyre_deflection, dc.rear.tyre_deflection}},
          {o::kRearStroke, {c.rear.suspension_stroke, dc.rear.suspension_stroke}},
          {o::kFrontControlForce, {c.front.control_force, dc.front.control_force}},
          {o::kRearControlForce, {c.rear.control_force, dc.rear.control_force}},
          {o::kHeaveAcceleration, {c.body.heave_acceleration, dc.body.heave_acceleration}},
          {o::kPitchAcceleration, {c.body.pitch_acceleration, dc.body.pitch_acceleration}}};
      double dJ = 0;
      for (const auto& [row, weight] : terms) {
        dJ += weight.second * cov(row, row) + weight.first * total(row, row);
      }
      s.performance_index[col] = dJ;
    }
    s.covariance[j] = std::move(total);
    if (options.weighted_covariance) {
      const Eigen::VectorXd entries = weighted * w;
      Eigen::Matrix3d& dW = s.weighted_covariance[j];
      int e = 0;
      for (int a = 0; a < 3; ++a) {
        for (int b = a; b < 3; ++b, ++e) dW(a, b) = dW(b, a) = entries[e];
      }
    }
  }
  return s;
}

namespace {

// The forward route: the full forward pass, then the seeds; W's seeds by its adjoint.
ReducedSensitivity ReducedByForwardMode(const Design& d, const EquivalentLinearSolution& sol,
                                        const std::vector<DesignParameter>& parameters,
                                        const std::vector<CovarianceSeed>& seeds,
                                        bool performance_index) {
  const std::size_t P = parameters.size(), K = seeds.size();
  const std::vector<Direction> directions = AllDirections(parameters);
  const Eigen::MatrixXd& cov = sol.response.covariance;
  const MapDifferentiation m(d, sol.model, sol.gains, sol.closed_loop, StrokeCovariance(cov),
                             directions, false);
  ReducedSensitivity r;
  r.parameters = parameters;
  r.route = SensitivityRoute::kForward;
  r.fixed_point_jacobian = m.dG().leftCols<4>();
  const Eigen::PartialPivLU<Eigen::Matrix4d> lu = FixedPointLu(r.fixed_point_jacobian);
  r.coefficients = lu.solve(m.dG().rightCols(static_cast<Eigen::Index>(P)));
  std::vector<Eigen::Matrix3d> wseeds;
  bool weighted = false;
  for (const CovarianceSeed& s : seeds) {
    wseeds.push_back(s.weighted_covariance);
    weighted = weighted || s.weighted_covariance.cwiseAbs().maxCoeff() > 0.0;
  }
  const Eigen::MatrixXd W = weighted ? WeightedContractions(m, sol.closed_loop, wseeds, nullptr)
                                     : Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(K), 4 + static_cast<Eigen::Index>(P));
  r.gradient.resize(static_cast<Eigen::Index>(K), static_cast<Eigen::Index>(P));
  if (performance_index) r.performance_index = Eigen::RowVectorXd::Zero(static_cast<Eigen::Index>(P));
  const Eigen::MatrixXd pi_seed = PerformanceSeed(d.control);
  for (std::size_t j = 0; j < P; ++j) {
    const Eigen::Index col = static_cast<Eigen::Index>(j);
    Eigen::VectorXd w = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(directions.size()));
    w.head<4>() = r.coefficients.col(col);
    w[static_cast<Eigen::Index>(4 + j)] = 1.0;
    const Eigen::MatrixXd dP = m.CovarianceTangent(w);
    const Eigen::VectorXd dW = W * w;
    for (std::size_t k = 0; k < K; ++k) {
      r.gradient(static_cast<Eigen::Index>(k), col) =
          seeds[k].covariance.cwiseProduct(dP).sum() + dW[static_cast<Eigen::Index>(k)];
    }
    if (performance_index && sol.gains.active) {
      const Eigen::MatrixXd dweights = PerformanceSeed(directions[4 + j].ddesign.control);
      r.performance_index[col] = dweights.cwiseProduct(cov).sum() + pi_seed.cwiseProduct(dP).sum();
    }
  }
  return r;
}

// The adjoint route: the stages' tangents per direction, one backward pass for the fixed
// point's four coefficients and the seeds (and the performance index), contracted.
ReducedSensitivity ReducedByAdjoint(const Design& d, const EquivalentLinearSolution& sol,
                                    const std::vector<DesignParameter>& parameters,
                                    const std::vector<CovarianceSeed>& seeds,
                                    bool performance_index) {
  const Eigen::Index P = static_cast<Eigen::Index>(parameters.size());
  const Eigen::Index K = static_cast<Eigen::Index>(seeds.size());
  const std::vector<Direction> directions = AllDirections(parameters);
  const Eigen::MatrixXd& cov = sol.response.covariance;
  const MapDifferentiation m(d, sol.model, sol.gains, sol.closed_loop, StrokeCovariance(cov),
                             directions, false, /*forward=*/false);
  const bool pi = performance_index && sol.gains.active;
  // Seeds on P: the map's four (its dependence on the stroke covariance), the outputs', the
  // performance index's.
  std::vector<Eigen::MatrixXd> pseeds;
  for (const Eigen::Matrix4d& s : m.MapSeeds()) {
    Eigen::MatrixXd full = Eigen::MatrixXd::Zero(o::kCount, o::kCount);
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) full(kStrokeOutputs[a], kStrokeOutputs[b]) = s(a, b);
    }
    pseeds.push_back(full);
  }
  for (const CovarianceSeed& s : seeds) pseeds.push_back(s.covariance);
  if (pi) pseeds.push_back(PerformanceSeed(d.control));
  const Eigen::MatrixXd C = CovarianceContractions(m, sol.closed_loop, pseeds);
  std::vector<Eigen::Matrix3d> wseeds;
  bool weighted = false;
  for (const CovarianceSeed& s : seeds) {
    wseeds.push_back(s.weighted_covariance);
    weighted = weighted || s.weighted_covariance.cwiseAbs().maxCoeff() > 0.0;
  }
  const Eigen::Index D = 4 + P;
  const Eigen::MatrixXd W = weighted ? WeightedContractions(m, sol.closed_loop, wseeds, nullptr)
                                     : Eigen::MatrixXd::Zero(K, D);
  Eigen::MatrixXd dG(4, D);
  for (Eigen::Index k = 0; k < D; ++k) dG.col(k) = C.col(k).head<4>() + m.LawChange(static_cast<std::size_t>(k));

  ReducedSensitivity r;
  r.parameters = parameters;
  r.route = SensitivityRoute::kAdjoint;
  r.fixed_point_jacobian = dG.leftCols<4>();
  const Eigen::PartialPivLU<Eigen::Matrix4d> lu = FixedPointLu(r.fixed_point_jacobian);
  r.coefficients = lu.solve(dG.rightCols(P));
  // dy/dp = dy/dp|theta + dy/dtheta dtheta/dp, over the directions' partials.
  const Eigen::MatrixXd Y = C.middleRows(4, K) + W;
  r.gradient = Y.rightCols(P) + Y.leftCols<4>() * r.coefficients;
  if (performance_index) {
    r.performance_index = Eigen::RowVectorXd::Zero(P);
    if (pi) {
      const Eigen::RowVectorXd y = C.row(4 + K);
      r.performance_index = y.tail(P) + y.head<4>() * r.coefficients;
      for (Eigen::Index j = 0; j < P; ++j) {
        r.performance_index[j] += PerformanceSeed(directions[static_cast<std::size_t>(4 + j)].ddesign.control)
                                      .cwiseProduct(cov)
                                      .sum();
      }
    }
  }
  return r;
}

}  // namespace

SensitivityRoute CheaperRoute(int seeds, int parameters) {
  // Measured on the seed vehicle (bench/evaluate_bench, BM_ReducedSensitivity): see
  // docs/method.md §9. The forward mode costs about kForwardPerDirection per direction
  // (4 + P), the adjoint kAdjointBase plus kAdjointPerSeed per seed (the fixed point's four
  // included) and kAdjointPerDirection per direction's stage tangents.
  // The ride design along 10 fields (14 directions), seeds on P only: forward 343 us
  // whatever the seeds; adjoint 234, 274, 372, 505 us for 1, 2, 4, 8 seeds: 39 us per seed
  // (fixed point's four included) and 39 us for the 14 directions, against the forward
  // mode's 24.5 us per direction. W's seeds cost the same on both routes and do not count.
  constexpr double kForwardPerDirection = 1.0, kAdjointBase = 0.0, kAdjointPerSeed = 1.6,
                   kAdjointPerDirection = 0.11;
  const double forward = kForwardPerDirection * (4 + parameters);
  const double adjoint = kAdjointBase + kAdjointPerSeed * (4 + seeds) + kAdjointPerDirection * (4 + parameters);
  return adjoint < forward ? SensitivityRoute::kAdjoint : SensitivityRoute::kForward;
}

ReducedSensitivity ComputeReducedSensitivity(const Design& design,
                                             const EquivalentLinearSolution& solution,
                                             const std::vector<DesignParameter>& parameters,
                                             const std::vector<CovarianceSeed>& seeds,
                                             const ReducedSensitivityOptions& options) {
  CheckSeeds(seeds);
  SensitivityRoute route = options.route;
  if (route == SensitivityRoute::kAutomatic) {
    const int K = static_cast<int>(seeds.size()) + (options.performance_index ? 1 : 0);
    route = CheaperRoute(K, static_cast<int>(parameters.size()));
  }
  return route == SensitivityRoute::kAdjoint
             ? ReducedByAdjoint(design, solution, parameters, seeds, options.performance_index)
             : ReducedByForwardMode(design, solution, parameters, seeds, options.performance_index);
}

}  // namespace halfcar
