#include "solver/statistical_linearization.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

#include "base/errors.h"
#include "base/number_rule.h"
#include "linearization/gaussian_bouc_wen.h"
#include "numerics/anderson.h"
#include "solver/sensitivity.h"

namespace halfcar {

namespace {

using Coefficients = Eigen::Vector4d;  // (C_f, K_f, C_r, K_r)

struct MapValue {
  Coefficients next;
  Eigen::Matrix4d stroke_covariance;  // of (v_f, z_f, v_r, z_r), for Newton's Jacobian
  LinearHalfCar model;
  PreviewLqrGains gains;
  std::unique_ptr<SpectralStepResponse> response;  // modal decomposition of the closed loop
};

// K_eq kept at least kRateFloor |C| sigma_v / sigma_z away from zero. With n > 1 and weak
// excitation K ~ sigma_z^(n-1) can fall to 1e-9 of the hysteretic rate scale: the mode
// z - C s is then uncontrollable with an eigenvalue within round-off of zero, and the
// Riccati equation's stable/unstable split is undecidable. Below the floor K z changes dz/dt
// by less than kRateFloor of C v, which bounds the floor's effect on the responses.
constexpr double kRateFloor = 1e-6;

double FlooredK(const LinearizedHysteresis& h, const GaussianStrokeStatistics& s) {
  if (!(s.z_std > 0.0)) return h.K;
  const double floor = kRateFloor * std::abs(h.C) * s.velocity_std / s.z_std;
  return std::isfinite(floor) ? std::min(h.K, -floor) : h.K;
}

// One application of the fixed-point map. The Riccati equation is solved to round-off on
// every iterate: a looser (inexact Newton) tolerance was measured to cost Anderson more
// iterations than it saves in Newton steps.
// `warm_S` and `warm_modes` are the previous iterate's Riccati solution and closed-loop
// decomposition (CareByChord refines the former in the basis of the latter).
MapValue EvaluateMap(const Design& d, const Coefficients& x, const Eigen::MatrixXd* warm_S,
                     const ModalDecomposition* warm_modes) {
  MapValue v;
  const LinearizedHysteresis front{x[0], x[1]}, rear{x[2], x[3]};
  v.model = BuildLinearHalfCar(d.vehicle, front, rear);
  CareOptions care;
  care.compute_closed_loop_poles = false;  // SpectralStepResponse checks stability
  v.gains =
      DesignPreviewLqr(v.model, d.vehicle, d.control, d.road.speed, warm_S, care, warm_modes);
  const PreviewClosedLoop loop{v.gains.Ac, v.gains.N, v.gains.S};
  // A closed-loop basis near Ac, carried to Ac by perturbation steps, saves a fresh
  // eigen-decomposition where it is close enough: the Riccati route's own (a few polish
  // steps away), else the previous iterate's (close once the iteration settles).
  std::optional<ModalDecomposition> modes;
  if (ModalDecomposition& basis = v.gains.care.closed_loop_basis; basis.T.rows() > 0) {
    modes = RefineDiagonalization(basis, v.gains.Ac);
    basis = {};
  } else if (warm_modes && warm_modes->T.rows() > 0) {
    modes = RefineDiagonalization(*warm_modes, v.gains.Ac);
  }
  v.response = modes ? std::make_unique<SpectralStepResponse>(
                           loop, HalfCarRoadHits(v.model, v.gains), std::move(*modes))
                     : std::make_unique<SpectralStepResponse>(loop, HalfCarRoadHits(v.model, v.gains));
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(d.vehicle, v.gains, Ox, Or);
  Eigen::MatrixXd Ox4(4, state::kSize), Or4(4, state::kSize);
  for (int i = 0; i < 4; ++i) {
    Ox4.row(i) = Ox.row(kStrokeOutputs[i]);
    Or4.row(i) = Or.row(kStrokeOutputs[i]);
  }
  GaussianStrokeStatistics sf, sr;
  const Eigen::Matrix4d gram = v.response->Gramian(Ox4, Or4);
  StrokeStatisticsFromGramian(gram, d.road, sf, sr);
  v.stroke_covariance = 2.0 * M_PI * d.road.roughness * d.road.speed * gram;
  const LinearizedHysteresis f = LinearizeBoucWen(d.vehicle.front.bouc_wen, sf);
  const LinearizedHysteresis r = LinearizeBoucWen(d.vehicle.rear.bouc_wen, sr);
  v.next << f.C, FlooredK(f, sf), r.C, FlooredK(r, sr);
  return v;
}

// sigma_v, sigma_z and the rate |C| sigma_v + |K| sigma_z of one axle (0 front, 1 rear);
// `usable` is false where the statistics vanish.
struct RateScale {
  double sv, sz, rate;
  bool usable;
};
RateScale AxleRateScale(const Coefficients& x, const Eigen::Matrix4d& stroke_covariance,
                        int axle) {
  const int c = 2 * axle, k = c + 1;
  const double sv = std::sqrt(std::max(stroke_covariance(c, c), 0.0));
  const double sz = std::sqrt(std::max(stroke_covariance(k, k), 0.0));
  const double rate = std::abs(x[c]) * sv + std::abs(x[k]) * sz;
  return {sv, sz, rate, rate > 0.0 && std::isfinite(rate)};
}

// The change f of (C_f, K_f, C_r, K_r) on the scale of what the coefficients do: per axle,
// dz/dt = C v + K z changes by at most |dC| sigma_v + |dK| sigma_z against a rate of size
// |C| sigma_v + |K| sigma_z. A relative test on K alone never passes when the hysteretic
// mode is nearly linear (K -> 0 like sigma_z^(n-1) at low excitation) although K z is then
// negligible; where the statistics vanish, the plain relative change.
double PhysicalChange(const Coefficients& x, const Coefficients& f,
                      const Eigen::Matrix4d& stroke_covariance) {
  double change = 0.0;
  for (int axle = 0; axle < 2; ++axle) {
    const int c = 2 * axle, k = c + 1;
    const RateScale r = AxleRateScale(x, stroke_covariance, axle);
    if (r.usable) {
      change = std::max(change, std::max(std::abs(f[c]) * r.sv, std::abs(f[k]) * r.sz) / r.rate);
    } else {
      for (int i : {c, k}) {
        change = std::max(change, std::abs(f[i]) / std::max(std::abs(x[i]), 1e-12));
      }
    }
  }
  return change;
}

// K must stay negative (K >= 0 leaves the hysteretic mode marginal or unstable) and C
// positive (docs/method.md §5: C = E[dg/dv] >= 0 for the true process).
bool Admissible(const Coefficients& x) {
  return x.allFinite() && x[1] < 0.0 && x[3] < 0.0 && x[0] > 0.0 && x[2] > 0.0;
}

// Starting point: C = A (no hysteresis yet) and a small negative K (-0.1 A per second), so
// that the first controller design sees a stable hysteretic mode (K = 0 leaves a mode at
// zero and the Riccati equation without a stabilizing solution).
Coefficients InitialGuess(const Design& d) {
  auto guess = [](const BoucWenParameters& p) {
    const double k = -std::max(0.1 * p.A, 1e-3);
    return LinearizedHysteresis{p.A, k};
  };
  const LinearizedHysteresis f = guess(d.vehicle.front.bouc_wen);
  const LinearizedHysteresis r = guess(d.vehicle.rear.bouc_wen);
  return {f.C, f.K, r.C, r.K};
}

}  // namespace

bool LinearizationOptions::IsValid(std::string* why) const {
  return CheckSetting("tolerance", tolerance, {1e-15, 1e-2, false, false}, why) &&
         CheckSetting("max_iterations", max_iterations, NumberRule::Count(1, 100000), why) &&
         CheckSetting("damping", damping, {0.0, 1.0, true, false}, why) &&
         CheckSetting("anderson_mixing", anderson_mixing, {0.0, 1.0, true, false}, why) &&
         CheckSetting("anderson_depth", anderson_depth, NumberRule::Count(1, 10), why);
}

const char* ToString(LinearizationOptions::Method method) {
  switch (method) {
    case LinearizationOptions::Method::kAnderson: return "anderson";
    case LinearizationOptions::Method::kNewton: return "newton";
    case LinearizationOptions::Method::kDamped: return "damped";
  }
  return "?";
}

const char* ToString(FixedPointStage stage) {
  switch (stage) {
    case FixedPointStage::kDirect: return "direct";
    case FixedPointStage::kNewton: return "newton";
    case FixedPointStage::kContinuation: return "continuation";
  }
  return "?";
}

namespace {

// One evaluated iterate: x, the map's value there and the change f = G(x) - x on the
// physical scale.
struct Iterate {
  Coefficients x;
  Coefficients f;
  double change = 0;
  std::shared_ptr<MapValue> value;  // shared: the best iterate is kept by copy
};

// The fixed-point map of one design, with the evaluation budget and the solution's counters.
// Each evaluation warm-starts from the last successful one, or from the iterate named by
// WarmStartFrom (the continuation's accepted point, the line search's current iterate).
class FixedPointMap {
 public:
  FixedPointMap(const Design& design, const LinearizationOptions& options,
                EquivalentLinearSolution& sol)
      : design_(design), options_(options), sol_(sol) {}

  const Design& design() const { return design_; }
  bool exhausted() const { return sol_.iterations >= options_.max_iterations; }
  // For the continuation: the same design on a smoother road.
  void SetRoughness(double roughness) { design_.road.roughness = roughness; }

  // G at x. False when the controller or the response does not exist there (the reason is
  // kept in last_error()) or when the budget is spent.
  bool Evaluate(const Coefficients& x, Iterate& out) {
    if (exhausted()) return false;
    ++sol_.iterations;
    try {
      out.value = std::make_shared<MapValue>(
          warm_ ? EvaluateMap(design_, x, &warm_->gains.S, &warm_->response->modes())
                : EvaluateMap(design_, x, nullptr, nullptr));
    } catch (const SolverError& e) {
      last_error_ = e.what();
      last_reason_ = e.reason();
      return false;
    }
    const PreviewLqrGains& g = out.value->gains;
    if (g.active) {
      switch (g.care.method) {
        case CareMethod::kEigenvectors: ++sol_.riccati_eigenvector_solves; break;
        case CareMethod::kSchur: ++sol_.riccati_schur_solves; break;
        case CareMethod::kChord: ++sol_.riccati_chord_solves; break;
        case CareMethod::kNewtonKleinman: ++sol_.riccati_newton_solves; break;
      }
      warm_ = out.value;
    }
    out.x = x;
    out.f = out.value->next - x;
    out.change = PhysicalChange(x, out.f, out.value->stroke_covariance);
    sol_.residual = out.change;
    return std::isfinite(out.change);
  }

  // dG/dx at an evaluated iterate (solver/sensitivity.h); false if it cannot be formed.
  bool Jacobian(const Iterate& p, Eigen::Matrix4d& J) {
    try {
      J = FixedPointJacobian(design_, p.value->model, p.value->gains, p.value->response->modes(),
                             p.value->stroke_covariance);
    } catch (const SolverError& e) {
      last_error_ = e.what();
      last_reason_ = e.reason();
      return false;
    }
    ++sol_.jacobian_evaluations;
    return J.allFinite();
  }

  // Warm-starts the next evaluation from an evaluated iterate's controller and closed loop
  // instead of the last evaluation's (which may be a rejected trial far from it).
  void WarmStartFrom(const Iterate& p) {
    if (!p.value || !p.value->gains.active) return;
    warm_ = p.value;
  }
  // Done: lets the caller move out of the iterate the warm start shares.
  void Release() { warm_.reset(); }

  const std::string& last_error() const { return last_error_; }
  SolverFailure last_reason() const { return last_reason_; }

 private:
  Design design_;
  const LinearizationOptions& options_;
  EquivalentLinearSolution& sol_;
  // The evaluation the next one warm-starts from (its Riccati solution and closed-loop
  // modes), shared with the iterate that holds it rather than copied.
  std::shared_ptr<const MapValue> warm_;
  std::string last_error_;
  SolverFailure last_reason_ = SolverFailure::kNumerical;
};

// Per axle sigma_z / z_u, z_u = (A / (beta + gamma))^(1/n) the bound of the
// true hysteretic displacement, at an evaluated iterate.
Eigen::Vector2d SaturationRatios(const Design& d, const Iterate& p) {
  const Eigen::Matrix4d& cov = p.value->stroke_covariance;
  return {std::sqrt(std::max(cov(1, 1), 0.0)) /
              BoucWenUltimateDisplacement(d.vehicle.front.bouc_wen),
          std::sqrt(std::max(cov(3, 3), 0.0)) /
              BoucWenUltimateDisplacement(d.vehicle.rear.bouc_wen)};
}

// Weights that put G(x) - x on the physical scale of PhysicalChange, for Newton's merit
// function: per axle sigma_v / rate on C and sigma_z / rate on K.
Coefficients PhysicalWeights(const Iterate& p) {
  Coefficients w;
  for (int axle = 0; axle < 2; ++axle) {
    const int c = 2 * axle, k = c + 1;
    const RateScale r = AxleRateScale(p.x, p.value->stroke_covariance, axle);
    w[c] = r.usable ? r.sv / r.rate : 1.0 / std::max(std::abs(p.x[c]), 1e-12);
    w[k] = r.usable ? r.sz / r.rate : 1.0 / std::max(std::abs(p.x[k]), 1e-12);
  }
  return w;
}

// Newton on F(x) = G(x) - x from an evaluated iterate, globalized by backtracking on
// ||W F||^2 (W from PhysicalWeights at the current iterate; the Newton step is a descent
// direction for it). Stops at `tolerance`, after `max_steps` steps, or when no step of the
// line search decreases the merit; returns whether `tolerance` was reached, with `p` the last
// accepted iterate.
// A Jacobian costs about three map evaluations, so after the first step I - dG/dx is carried
// by Broyden's update along the accepted steps; a fresh one is formed when the updated matrix
// gives a step the line search does not take whole with a fourfold decrease of the merit.
// The step is then taken again from p.
bool GlobalizedNewton(FixedPointMap& map, Iterate& p, double tolerance, int max_steps) {
  int slow_steps = 0;  // consecutive fresh-Jacobian steps that cut the merit by less than 16x
  Eigen::Matrix4d B;   // I - dG/dx at p: fresh, or updated along the steps since
  bool have_B = false, fresh = false;
  for (int step = 0; step < max_steps;) {  // a retry with a fresh Jacobian is not a step
    if (p.change <= tolerance) return true;
    if (!have_B) {
      Eigen::Matrix4d J;
      if (!map.Jacobian(p, J)) return false;
      B = Eigen::Matrix4d::Identity() - J;
      have_B = fresh = true;
    }
    const Eigen::PartialPivLU<Eigen::Matrix4d> lu(B);
    if (!(lu.rcond() > 1e-14)) {
      if (fresh) return false;
      have_B = false;
      continue;
    }
    Coefficients d = lu.solve(p.f);
    if (!d.allFinite()) return false;
    // Only a step beyond 1e300 times the coefficients is cut (to half of them): the line
    // search and Admissible keep C > 0 and K < 0. Cutting every step to move no component by
    // more than half of itself was measured to cost designs (700 of the 716 continuation
    // designs of docs/method.md §11 converged with it, all 716 without).
    const double stretch = d.cwiseQuotient(p.x).cwiseAbs().maxCoeff() / 0.5;
    if (stretch > 1e300) d /= stretch;
    const Coefficients w = PhysicalWeights(p);
    const double merit = p.f.cwiseProduct(w).squaredNorm();
    bool accepted = false;
    for (double t = 1.0; t >= 1.0 / 256; t *= 0.5) {
      const Coefficients x = p.x + t * d;
      if (!Admissible(x)) {
        if (!fresh) break;
        continue;
      }
      Iterate trial;
      map.WarmStartFrom(p);  // not from a rejected longer trial
      if (!map.Evaluate(x, trial)) {
        if (map.exhausted() || !fresh) break;
        continue;
      }
      const double trial_merit = trial.f.cwiseProduct(w).squaredNorm();
      // An updated matrix must earn its keep at the full step.
      if (!fresh && !(trial_merit <= merit / 4.0)) break;
      if (trial_merit <= (1.0 - 1e-4 * t) * merit) {
        // Newton near a regular root gains far more than 4x per step; creeping progress
        // means a basin that leads elsewhere (K -> 0 with rho -> 0, where the map is
        // degenerate), so give up early and let the caller shorten its step.
        if (fresh) slow_steps = trial_merit > merit / 16.0 ? slow_steps + 1 : 0;
        if (slow_steps >= 3) return false;
        // Broyden's update of I - dG/dx = -dF/dx along the step, in the coefficients'
        // relative scale (C and K differ by orders of magnitude).
        const Coefficients scale = p.x.cwiseAbs();
        const Coefficients step_x = trial.x - p.x, step_f = trial.f - p.f;
        const Coefficients u = step_x.cwiseQuotient(scale);
        const double uu = u.squaredNorm();
        if (uu > 0.0) {
          B -= (step_f + B * step_x) * u.cwiseQuotient(scale).transpose() / uu;
        }
        fresh = false;
        p = std::move(trial);
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      if (fresh || map.exhausted()) return false;
      have_B = false;  // the same step again with a fresh Jacobian
      continue;
    }
    ++step;
  }
  return p.change <= tolerance;
}

// The direct iteration (Anderson, damped or plain Newton), from `p` evaluated at the initial
// guess. Returns true at `tolerance`; otherwise `best` is the admissible iterate with the
// least change, and the iteration stopped when it had not improved on it for `patience`
// evaluations (or the budget ran out).
bool DirectIteration(FixedPointMap& map, const LinearizationOptions& opt, Iterate p,
                     Iterate& best, int patience) {
  const Coefficients scale = p.x.cwiseAbs().cwiseMax(1e-12);  // Anderson works at O(1)
  AndersonMixer mixer(opt.anderson_depth, opt.anderson_mixing);
  best = p;
  // Patience counts evaluations since the change last halved (a slow creep of the best
  // change, as in a limit cycle of the mixing, does not count as progress).
  int since_progress = 0;
  double progress_mark = p.change;
  while (true) {
    if (p.change <= opt.tolerance) {
      best = std::move(p);
      return true;
    }
    Coefficients proposal;
    if (opt.method == LinearizationOptions::Method::kAnderson) {
      const Eigen::VectorXd y = mixer.Next(p.x.cwiseQuotient(scale), p.f.cwiseQuotient(scale));
      proposal = Coefficients(y).cwiseProduct(scale);
    } else if (opt.method == LinearizationOptions::Method::kNewton) {
      Eigen::Matrix4d J;
      if (map.Jacobian(p, J)) {
        const Eigen::PartialPivLU<Eigen::Matrix4d> lu(Eigen::Matrix4d::Identity() - J);
        proposal = lu.rcond() > 1e-12 ? Coefficients(p.x + lu.solve(p.f))
                                      : Coefficients(p.x + opt.damping * p.f);
      } else {
        proposal = p.x + opt.damping * p.f;
      }
    } else {
      proposal = p.x + opt.damping * p.f;
    }
    if (!Admissible(proposal)) {
      mixer.Reset();
      proposal = p.x + opt.damping * p.f;
      // The map itself left the physical region (C <= 0 or K >= 0: the Gaussian closure past
      // the hysteretic bound): the direct iteration has failed here (the caller globalizes).
      if (!Admissible(proposal)) return false;
    }
    Iterate next;
    double relaxation = 0.5 * opt.damping;
    while (!map.Evaluate(proposal, next)) {
      // An extrapolated step left the region where the controller exists: step back to a
      // relaxed update from the last good iterate and restart the history; after four
      // halvings the iteration has stalled (the caller globalizes).
      if (map.exhausted() || relaxation < opt.damping / 16) return false;
      mixer.Reset();
      proposal = p.x + relaxation * p.f;
      relaxation *= 0.5;
    }
    p = std::move(next);
    if (p.change < best.change) best = p;
    if (p.change < 0.5 * progress_mark) {
      progress_mark = p.change;
      since_progress = 0;
    } else if (++since_progress >= patience) {
      return false;
    }
  }
}

// Continuation in the road roughness: the fixed point of the same design on a road s times
// smoother, where the hysteresis is barely excited and the direct iteration converges, is
// followed up to s = 1 by globalized Newton steps in log s, with a secant predictor and the
// step halved on failure. `out` is the solution at s = 1 when it returns true; otherwise the
// last point reached, at the roughness scale *reached.
bool RoughnessContinuation(FixedPointMap& map, const LinearizationOptions& opt,
                           double initial_saturation, Iterate& out, double* reached, int* steps) {
  const double roughness = map.design().road.roughness;
  Iterate p;
  double s = 0;
  *reached = 0;
  // The responses scale with sqrt(roughness) at fixed coefficients: start where the initial
  // guess's sigma_z is at most 0.3 of the hysteretic bound, then 100 and 10^4 times lower.
  const double first_start =
      initial_saturation > 0.0 ? std::min(1e-2, std::pow(0.3 / initial_saturation, 2)) : 1e-2;
  for (double start : {first_start, first_start * 1e-2, first_start * 1e-4}) {
    map.SetRoughness(roughness * start);
    Iterate first;
    if (!map.Evaluate(InitialGuess(map.design()), first)) {
      if (map.exhausted()) break;
      continue;
    }
    LinearizationOptions loose = opt;
    loose.tolerance = std::max(opt.tolerance, 1e-8);
    if (DirectIteration(map, loose, std::move(first), p, 25)) {
      s = start;
      break;
    }
  }
  if (s == 0) {
    map.SetRoughness(roughness);
    return false;
  }
  *reached = s;
  Iterate previous;
  double previous_log_s = 0;
  bool have_previous = false;
  double h = 0.5;  // step in log10 s
  while (s < 1.0 && !map.exhausted()) {
    const double next_s = std::min(1.0, s * std::pow(10.0, h));
    map.SetRoughness(next_s == 1.0 ? roughness : roughness * next_s);
    Coefficients guess = p.x;
    if (have_previous) {
      const double ratio = (std::log(next_s) - std::log(s)) / (std::log(s) - previous_log_s);
      const Coefficients secant = p.x + ratio * (p.x - previous.x);
      if (Admissible(secant)) guess = secant;
    }
    // From the accepted point's controller: a rejected step's trials may have left the warm
    // start far away, where the chord and Newton–Kleinman need not converge.
    map.WarmStartFrom(p);
    Iterate q;
    bool ok = map.Evaluate(guess, q);
    if (!ok && guess != p.x) ok = map.Evaluate(p.x, q);
    if (ok) {
      ok = GlobalizedNewton(map, q, next_s == 1.0 ? opt.tolerance : std::max(opt.tolerance, 1e-8),
                            next_s == 1.0 ? 30 : 8);
    }
    if (ok) {
      previous = std::move(p);
      previous_log_s = std::log(s);
      have_previous = true;
      p = std::move(q);
      s = next_s;
      *reached = s;
      ++*steps;
      h = std::min(2.0 * h, 2.0);
    } else {
      h *= 0.5;
      if (h < 1e-3) break;
    }
  }
  map.SetRoughness(roughness);
  out = std::move(p);
  return s == 1.0;
}

}  // namespace

EquivalentLinearSolution SolveEquivalentLinearization(const Design& d,
                                                      const LinearizationOptions& opt) {
  if (std::string why; !opt.IsValid(&why)) {
    throw std::invalid_argument("SolveEquivalentLinearization: " + why);
  }
  EquivalentLinearSolution sol;
  FixedPointMap map(d, opt, sol);
  Iterate p;
  if (!map.Evaluate(InitialGuess(d), p)) {
    std::ostringstream s;
    s << "statistical linearization, iteration 1: " << map.last_error();
    throw SolverError(s.str(), map.last_reason());
  }
  const Eigen::Vector2d initial_ratio = SaturationRatios(d, p);
  sol.initial_saturation = initial_ratio.maxCoeff();
  Iterate best;
  bool done = DirectIteration(map, opt, std::move(p), best, /*patience=*/10);
  if (!done && !map.exhausted()) {
    sol.stage = FixedPointStage::kNewton;
    done = GlobalizedNewton(map, best, opt.tolerance, 30);
  }
  Iterate end;
  double reached = 0;
  if (!done && !map.exhausted()) {
    sol.stage = FixedPointStage::kContinuation;
    done = RoughnessContinuation(map, opt, sol.initial_saturation, end, &reached,
                                 &sol.continuation_steps);
    if (done) best = std::move(end);
  }
  if (!done) {
    std::ostringstream s;
    s.precision(3);
    if (sol.initial_saturation > 1.0) {
      // The Gaussian closure cannot hold sigma_z far beyond the bound the true z obeys.
      const bool front = initial_ratio[0] >= initial_ratio[1];
      const double bound = BoucWenUltimateDisplacement(front ? d.vehicle.front.bouc_wen
                                                             : d.vehicle.rear.bouc_wen);
      s << "no equivalent-linear fixed point found: the hysteretic displacement saturates "
           "(sigma_z " << initial_ratio[front ? 0 : 1] * bound << " m of the "
        << (front ? "front" : "rear") << " spring at the linear start against its bound "
        << "(A/(beta+gamma))^(1/n) = " << bound << " m; continuation in road roughness "
        << "reached " << 100.0 * reached << " % of it in " << sol.iterations
        << " iterations); use `simulate` for this design";
      throw SolverError(s.str(), SolverFailure::kSaturated);
    }
    s << "statistical linearization did not converge: " << sol.iterations
      << " iterations, last relative change " << sol.residual << " (tolerance " << opt.tolerance
      << "); C_f " << best.x[0] << ", K_f " << best.x[1] << ", C_r " << best.x[2] << ", K_r "
      << best.x[3];
    throw SolverError(s.str(), SolverFailure::kNotConverged);
  }
  const Eigen::Vector2d ratio = SaturationRatios(d, best);
  sol.front_saturation = ratio[0];
  sol.rear_saturation = ratio[1];
  sol.residual = best.change;
  sol.front = {best.x[0], best.x[1]};
  sol.rear = {best.x[2], best.x[3]};
  map.Release();
  MapValue& v = *best.value;
  sol.model = std::move(v.model);
  sol.gains = std::move(v.gains);
  Eigen::MatrixXd Ox, Or;
  HalfCarOutputMatrices(d.vehicle, sol.gains, Ox, Or);
  sol.response = HalfCarResponseFromGramian(v.response->Gramian(Ox, Or), d.control, d.road,
                                            sol.gains.active);
  sol.closed_loop = v.response->modes();
  return sol;
}

}  // namespace halfcar
