#include "fitting/synthetic_loops.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace halfcar {

namespace {

// Standard normal deviates from mt19937_64 by Box–Muller: the same numbers on every
// standard library (std::normal_distribution is implementation-defined).
class NormalStream {
 public:
  explicit NormalStream(uint64_t seed) : engine_(seed) {}
  double Next() {
    if (has_spare_) { has_spare_ = false; return spare_; }
    double u1 = 0.0;
    do { u1 = Uniform(); } while (u1 <= 0.0);
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace

LoopData SimulateLoop(const SharedVector& p, const SyntheticLoopSpec& spec) {
  const BoucWenParameters law = BoucWenOf(p);
  const double omega = 2.0 * std::numbers::pi * spec.frequency;
  const double X = spec.amplitude;
  const double duration = spec.cycles / spec.frequency;
  const int m = spec.samples;
  const double dt = duration / (m - 1);
  auto position = [&](double t) { return X * std::sin(omega * t); };
  auto velocity = [&](double t) { return X * omega * std::cos(omega * t); };

  LoopData loop;
  loop.source = "synthetic";
  loop.time.resize(m);
  loop.displacement.resize(m);
  loop.force.resize(m);
  double z = 0.0;
  const int steps = std::max(1, spec.steps_per_sample);
  const double h = dt / steps;
  for (int i = 0; i < m; ++i) {
    const double t = i * dt;
    if (i > 0) {
      double ts = (i - 1) * dt;
      for (int s = 0; s < steps; ++s, ts += h) {
        const double k1 = BoucWenRate(law, z, velocity(ts));
        const double k2 = BoucWenRate(law, z + 0.5 * h * k1, velocity(ts + 0.5 * h));
        const double k3 = BoucWenRate(law, z + 0.5 * h * k2, velocity(ts + 0.5 * h));
        const double k4 = BoucWenRate(law, z + h * k3, velocity(ts + h));
        z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    }
    const double x = position(t);
    loop.time[i] = t;
    loop.displacement[i] = x;
    loop.force[i] = p[fit_parameter::kDamping] * velocity(t) + p[fit_parameter::kAlpha] * p[fit_parameter::kStiffness] * x +
                    (1.0 - p[fit_parameter::kAlpha]) * p[fit_parameter::kStiffness] * z + p[fit_parameter::kForceOffset];
  }
  NormalStream noise(spec.seed);
  const auto [lo, hi] = std::minmax_element(loop.force.begin(), loop.force.end());
  const double force_sigma = spec.force_noise * (*hi - *lo);
  for (int i = 0; i < m; ++i) {
    loop.force[i] += force_sigma * noise.Next();
    loop.displacement[i] += spec.displacement_noise * noise.Next();
  }
  return loop;
}

}  // namespace halfcar
