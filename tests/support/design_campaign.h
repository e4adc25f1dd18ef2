#pragma once
// The reliability campaign's designs (docs/method.md §11): random vehicles, roads and
// controllers drawn with a fixed seed over physical ranges, each design a pure function of
// (seed, index) so that any subset can be re-drawn alone.
//
// Ranges (log: log-uniform; otherwise uniform):
//   sprung mass 200-3000 kg; pitch radius of gyration 0.8-1.6 m (I = M r^2);
//   cg-to-axle distances 0.8-2.0 m; unsprung mass 20-150 kg (each axle);
//   tyre stiffness 100-500 kN/m (log); spring stiffness 10-80 kN/m; damping 0.3-5 kN s/m;
//   alpha 0-1; Bouc-Wen A 0.5-2, beta and gamma 0.1-1000 m^-n (log, independently), n 1-4;
//   road: half the designs roughness 1e-7 to 1e-3 m (log), half an ISO 8608 class A-H;
//   speed 1-60 m/s;
//   control: half passive, half preview LQR with preview 0-20 m, wheelbase preview on or off,
//   weights q_tyre and q_stroke 1e-1 to 1e4 (log), rho 1e-11 to 1e-6 1/N^2 (log).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "model/design.h"
#include "model/iso8608_road_class.h"

namespace halfcar::testing {

// splitmix64: a counter-based stream, so design i does not depend on the draws of design i-1
// and the sequence is the same on every platform (std::*_distribution is not).
class CampaignRandom {
 public:
  explicit CampaignRandom(std::uint64_t key) : state_(key) {}
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double Uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(Next() >> 11) * 0x1.0p-53;
  }
  double LogUniform(double lo, double hi) {
    return std::exp(Uniform(std::log(lo), std::log(hi)));
  }
  bool Coin() { return (Next() >> 63) != 0; }

 private:
  std::uint64_t state_;
};

inline constexpr std::uint64_t kCampaignSeed = 20261216;

// An axle's geometry, masses, stiffnesses and damper (its spring's hysteresis is drawn apart).
inline void DrawCampaignAxle(CampaignRandom& r, AxleParameters& a) {
  a.cg_distance = r.Uniform(0.8, 2.0);
  a.unsprung_mass = r.Uniform(20, 150);
  a.tyre_stiffness = r.LogUniform(100e3, 500e3);
  a.stiffness = r.Uniform(10e3, 80e3);
  a.damping = r.Uniform(300, 5000);
}

// Half the designs preview LQR (the other half keep their law): preview distance, whether the
// rear uses the wheelbase preview, and the axles' weights.
inline void DrawCampaignControl(CampaignRandom& r, Design& d) {
  if (!r.Coin()) return;
  d.control.law = ControlLaw::kPreviewLqr;
  d.control.preview_distance = r.Uniform(0, 20);
  d.control.wheelbase_preview = r.Coin();
  for (AxleWeights* w : {&d.control.front, &d.control.rear}) {
    w->tyre_deflection = r.LogUniform(1e-1, 1e4);
    w->suspension_stroke = r.LogUniform(1e-1, 1e4);
    w->control_force = r.LogUniform(1e-11, 1e-6);
  }
}

inline Design CampaignDesign(std::uint64_t seed, int index) {
  CampaignRandom r(seed * 0x100000001b3ULL + static_cast<std::uint64_t>(index));
  Design d;
  VehicleParameters& v = d.vehicle;
  v.sprung_mass = r.Uniform(200, 3000);
  const double radius = r.Uniform(0.8, 1.6);
  v.pitch_inertia = v.sprung_mass * radius * radius;
  for (AxleParameters* a : {&v.front, &v.rear}) {
    DrawCampaignAxle(r, *a);
    a->alpha = r.Uniform(0, 1);
    a->bouc_wen.A = r.Uniform(0.5, 2.0);
    a->bouc_wen.beta = r.LogUniform(0.1, 1000);
    a->bouc_wen.gamma = r.LogUniform(0.1, 1000);
    a->bouc_wen.n = r.Uniform(1, 4);
  }
  if (r.Coin()) {
    d.road.roughness = r.LogUniform(1e-7, 1e-3);
  } else {
    const char cls[2] = {static_cast<char>('A' + (r.Next() >> 61)), 0};
    d.road.iso8608_class = cls;
    d.road.roughness = *Iso8608Roughness(d.road.iso8608_class);
  }
  d.road.speed = r.Uniform(1, 60);
  DrawCampaignControl(r, d);
  return d;
}

inline std::vector<Design> CampaignDesigns(int count, std::uint64_t seed = kCampaignSeed) {
  std::vector<Design> designs;
  designs.reserve(count);
  for (int i = 0; i < count; ++i) designs.push_back(CampaignDesign(seed, i));
  return designs;
}

}  // namespace halfcar::testing
