#include "model/half_car_model.h"

#include <cstring>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "model/design_parameter.h"
#include "numerics/lanes.h"
#include "support/design_campaign.h"
#include "support/richardson.h"
#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

using namespace state;

// Accelerations from Newton's laws written out in physical coordinates (paper eqs. 1-4 with
// the notes' sign convention), independent of the matrix assembly.
struct Accelerations {
  double y1, y2, y3, y4;  // wheel front, body front, wheel rear, body rear
};

Accelerations ByNewton(const VehicleParameters& v, const StateVector& x, double zf_rate_dummy,
                       double uf, double ur, double hf, double hr) {
  (void)zf_rate_dummy;
  const double y1 = x(kFrontTyreDeflection) + hf, y3 = x(kRearTyreDeflection) + hr;
  const double y2 = x(kFrontStroke) + y1, y4 = x(kRearStroke) + y3;
  const double y1d = x(kFrontWheelVelocity), y2d = x(kFrontBodyVelocity);
  const double y3d = x(kRearWheelVelocity), y4d = x(kRearBodyVelocity);
  const auto& f = v.front;
  const auto& r = v.rear;
  // Suspension force on the body, up positive.
  const double Ff = -(f.damping * (y2d - y1d) + f.alpha * f.stiffness * (y2 - y1) +
                      (1 - f.alpha) * f.stiffness * x(kFrontHysteretic)) + uf;
  const double Fr = -(r.damping * (y4d - y3d) + r.alpha * r.stiffness * (y4 - y3) +
                      (1 - r.alpha) * r.stiffness * x(kRearHysteretic)) + ur;
  const double a = f.cg_distance, b = r.cg_distance;
  const double yc_dd = (Ff + Fr) / v.sprung_mass;
  const double th_dd = (a * Ff - b * Fr) / v.pitch_inertia;
  Accelerations acc;
  acc.y2 = yc_dd + a * th_dd;
  acc.y4 = yc_dd - b * th_dd;
  acc.y1 = (-Ff + f.tyre_stiffness * (hf - y1)) / f.unsprung_mass;
  acc.y3 = (-Fr + r.tyre_stiffness * (hr - y3)) / r.unsprung_mass;
  return acc;
}

StateVector RandomState(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  StateVector x;
  for (int i = 0; i < kSize; ++i) x(i) = 0.01 * u(rng);
  return x;
}

TEST(HalfCarModel, MatricesReproduceNewtonsLawsOfMotion) {
  const VehicleParameters v = testing::SeedDesign().vehicle;
  const LinearizedHysteresis hf{1.4, -0.09}, hr{1.3, -0.07};
  const LinearHalfCar m = BuildLinearHalfCar(v, hf, hr);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const StateVector x = RandomState(rng);
    const Eigen::Vector2d u(300.0 * trial - 2000, -150.0 * trial + 900);
    const Eigen::Vector2d w(0.3, -0.2);
    const StateVector dx = m.A * x + m.G * u + m.D * w;
    const Accelerations acc = ByNewton(v, x, 0, u(0), u(1), 0.0, 0.0);
    const double tol = 1e-10 * (1 + std::abs(acc.y1));
    EXPECT_NEAR(dx(kFrontWheelVelocity), acc.y1, tol);
    EXPECT_NEAR(dx(kFrontBodyVelocity), acc.y2, 1e-10);
    EXPECT_NEAR(dx(kRearWheelVelocity), acc.y3, tol);
    EXPECT_NEAR(dx(kRearBodyVelocity), acc.y4, 1e-10);
    // Kinematic rows: tyre deflection rate = wheel velocity - road velocity.
    EXPECT_DOUBLE_EQ(dx(kFrontTyreDeflection), x(kFrontWheelVelocity) - w(0));
    EXPECT_DOUBLE_EQ(dx(kRearTyreDeflection), x(kRearWheelVelocity) - w(1));
    EXPECT_DOUBLE_EQ(dx(kFrontStroke), x(kFrontBodyVelocity) - x(kFrontWheelVelocity));
    // Equivalent linear Bouc-Wen rows: dz/dt = C s' + K z.
    EXPECT_NEAR(dx(kFrontHysteretic),
                hf.C * (x(kFrontBodyVelocity) - x(kFrontWheelVelocity)) +
                    hf.K * x(kFrontHysteretic), 1e-15);
  }
}

TEST(HalfCarModel, SuspensionAndControlForcesObeyNewtonsThirdLaw) {
  // Internal forces cancel in the total vertical momentum: only tyre forces remain.
  const VehicleParameters v = testing::SeedDesign().vehicle;
  const LinearHalfCar m = BuildLinearHalfCar(v, {1.5, -0.1}, {1.5, -0.1});
  const double a = v.front.cg_distance, b = v.rear.cg_distance, L = a + b;
  const Eigen::Matrix<double, 1, 10> momentum_rate =
      v.sprung_mass * (b * m.A.row(kFrontBodyVelocity) + a * m.A.row(kRearBodyVelocity)) / L +
      v.front.unsprung_mass * m.A.row(kFrontWheelVelocity) +
      v.rear.unsprung_mass * m.A.row(kRearWheelVelocity);
  Eigen::Matrix<double, 1, 10> tyre_only = Eigen::Matrix<double, 1, 10>::Zero();
  tyre_only(kFrontTyreDeflection) = -v.front.tyre_stiffness;
  tyre_only(kRearTyreDeflection) = -v.rear.tyre_stiffness;
  EXPECT_LT((momentum_rate - tyre_only).norm(), 1e-9 * tyre_only.norm());
  // Same for the control forces: actuators push body and wheel apart.
  const Eigen::RowVector2d control_momentum =
      v.sprung_mass * (b * m.G.row(kFrontBodyVelocity) + a * m.G.row(kRearBodyVelocity)) / L +
      v.front.unsprung_mass * m.G.row(kFrontWheelVelocity) +
      v.rear.unsprung_mass * m.G.row(kRearWheelVelocity);
  EXPECT_LT(control_momentum.norm(), 1e-12);
  // The hysteretic force acts with opposite sign on wheel and body (paper erratum 1).
  EXPECT_GT(m.A(kFrontWheelVelocity, kFrontHysteretic), 0.0);
  EXPECT_LT(m.A(kFrontBodyVelocity, kFrontHysteretic), 0.0);
}

TEST(HalfCarModel, NonlinearRateAgreesWithLinearModelOutsideHysteresisRows) {
  const VehicleParameters v = testing::SeedDesign().vehicle;
  const NonlinearHalfCar nl(v);
  const LinearHalfCar lin = BuildLinearHalfCar(v, {1.5, -0.1}, {1.5, -0.1});
  std::mt19937_64 rng(3);
  // Rate sums only the nonzeros of [A G D]; the linear model is the dense product.
  for (int trial = 0; trial < 20; ++trial) {
    const StateVector x = RandomState(rng);
    const Eigen::Vector2d u(120.0 - 13 * trial, -80 + 7.5 * trial), w(0.1, 0.05 - 0.01 * trial);
    const StateVector dn = nl.Rate(x, u, w);
    const StateVector dl = lin.A * x + lin.G * u + lin.D * w;
    for (int r = 0; r < 8; ++r) {
      EXPECT_NEAR(dn(r), dl(r), 1e-13 * dl.head(8).cwiseAbs().maxCoeff()) << trial << " row " << r;
    }
    const double vf = x(kFrontBodyVelocity) - x(kFrontWheelVelocity);
    EXPECT_DOUBLE_EQ(dn(kFrontHysteretic), BoucWenRate(v.front.bouc_wen, x(kFrontHysteretic), vf));
  }
}

// Rate on Lanes (four states side by side) gives each lane the bits of Rate on doubles, for
// integer and non-integer Bouc–Wen exponents, with z of either sign and zero.
TEST(HalfCarModel, RateOnLanesIsRateOnEachLane) {
  for (double n : {1.0, 2.0, 1.7}) {
    VehicleParameters v = testing::SeedDesign().vehicle;
    v.front.bouc_wen.n = v.rear.bouc_wen.n = n;
    const NonlinearHalfCar nl(v);
    std::mt19937_64 rng(11);
    StateVector x[kLanes];
    for (int l = 0; l < kLanes; ++l) x[l] = RandomState(rng);
    x[2](kFrontHysteretic) = 0.0;
    x[3](kRearHysteretic) = -x[3](kRearHysteretic);
    const Eigen::Vector2d u[kLanes] = {{120, -80}, {-3, 4}, {0, 0}, {55.5, 1e3}};
    const Eigen::Vector2d w[kLanes] = {{0.1, 0.05}, {-0.2, 0}, {0, -0.3}, {1e-3, 2e-3}};
    Lanes xl[kSize], ul[2], wl[2], dl[kSize];
    for (int l = 0; l < kLanes; ++l) {
      for (int i = 0; i < kSize; ++i) xl[i][l] = x[l](i);
      for (int i = 0; i < 2; ++i) {
        ul[i][l] = u[l](i);
        wl[i][l] = w[l](i);
      }
    }
    nl.Rate(xl, ul, wl, dl);
    for (int l = 0; l < kLanes; ++l) {
      const StateVector d = nl.Rate(x[l], u[l], w[l]);
      for (int i = 0; i < kSize; ++i) {
        EXPECT_EQ(std::memcmp(&dl[i][l], &d(i), sizeof(double)), 0) << "n " << n << " lane " << l << " row " << i;
      }
    }
  }
}

TEST(HalfCarModel, BodyAccelerationsInvertTheAxleKinematics) {
  const VehicleParameters v = testing::SeedDesign().vehicle;
  // Pure heave: both ends accelerate equally. Pure pitch: ends move by a theta, -b theta.
  EXPECT_NEAR(BodyAccelerations(v, 2.0, 2.0)(0), 2.0, 1e-15);
  EXPECT_NEAR(BodyAccelerations(v, 2.0, 2.0)(1), 0.0, 1e-15);
  const double th = 0.3;
  const Eigen::Vector2d hp = BodyAccelerations(v, v.front.cg_distance * th, -v.rear.cg_distance * th);
  EXPECT_NEAR(hp(0), 0.0, 1e-15);
  EXPECT_NEAR(hp(1), th, 1e-15);
}

// [A G D] of the equivalent linear model, one value for the differences, and the tangent's
// [dA dG 0] (D does not depend on the parameters).
using ModelMatrices = Eigen::Matrix<double, kSize, kSize + 4>;

ModelMatrices Matrices(const VehicleParameters& v, const LinearizedHysteresis& front,
                       const LinearizedHysteresis& rear) {
  const LinearHalfCar m = BuildLinearHalfCar(v, front, rear);
  ModelMatrices x;
  x << m.A, m.G, m.D;
  return x;
}

ModelMatrices Matrices(const LinearHalfCarTangent& t) {
  ModelMatrices x;
  x << t.dA, t.dG, InputMatrix::Zero();
  return x;
}

// The model's entries are products and quotients of the parameters, each computed once: its
// differences carry round-off of the order of 1e-16 / 1e-3 of each entry, so every entry above
// 1e-12 of the largest is held to 1e-8 of itself (1.1e-12 the worst measured), and the whole
// to 1e-10 of the largest (4e-13 measured).
void ExpectModelTangentMatches(const Design& d, const LinearizedHysteresis& front,
                               const LinearizedHysteresis& rear, const std::string& label) {
  auto expect = [&](const ModelMatrices& exact, const ModelMatrices& fd, const std::string& along) {
    const testing::Disagreement e = testing::Compare(exact, fd, 1e-12);
    EXPECT_LT(e.on_scale, 1e-10) << label << ", along " << along;
    EXPECT_LT(e.on_entry, 1e-8) << label << ", along " << along << ": entry (" << e.row << ", "
                                << e.col << ") exact " << exact(e.row, e.col) << ", differences "
                                << fd(e.row, e.col);
  };
  // Every design field: the vehicle's fields change A and G, the others (Bouc–Wen law, road,
  // controller) must leave them alone.
  for (const DesignParameter p : AllDesignParameters()) {
    const ModelMatrices exact = Matrices(
        BuildLinearHalfCarTangent(d.vehicle, UnitDesignTangent(p).vehicle, {0, 0}, {0, 0}));
    const ModelMatrices fd = testing::RichardsonDerivative(
        d, p, testing::ScaleAtZero(d, p),
        [&](const Design& e) { return Matrices(e.vehicle, front, rear); });
    expect(exact, fd, Describe(p));
  }
  // The equivalent coefficients C_f, K_f, C_r, K_r.
  const char* names[4] = {"C_f", "K_f", "C_r", "K_r"};
  const double theta[4] = {front.C, front.K, rear.C, rear.K};
  for (int k = 0; k < 4; ++k) {
    double u[4] = {0, 0, 0, 0};
    u[k] = 1;
    const ModelMatrices exact = Matrices(BuildLinearHalfCarTangent(
        d.vehicle, ZeroDesignTangent().vehicle, {u[0], u[1]}, {u[2], u[3]}));
    auto at = [&](double t) {
      double x[4] = {theta[0], theta[1], theta[2], theta[3]};
      x[k] += t;
      return Matrices(d.vehicle, {x[0], x[1]}, {x[2], x[3]});
    };
    expect(exact, testing::RichardsonAlong(at, 1e-3 * std::abs(theta[k])), names[k]);
  }
}

TEST(BuildLinearHalfCarTangent, MatchesRichardsonDifferencesOnTheSeedVehicle) {
  ExpectModelTangentMatches(testing::SeedDesign(), {1.495, -0.091}, {1.496, -0.087}, "seed");
}

TEST(BuildLinearHalfCarTangent, MatchesRichardsonDifferencesWithLinearSprings) {
  // alpha = 1: the hysteretic column of the mechanical rows vanishes, its derivative does not.
  ExpectModelTangentMatches(testing::SeedDesign(2.0, 1.0), {1.5, -0.1}, {1.5, -0.1}, "alpha 1");
}

TEST(BuildLinearHalfCarTangent, MatchesRichardsonDifferencesOnACampaignDesign) {
  // Other masses, geometry and stiffnesses, alpha and coefficients far from the seed's.
  for (int index : {231, 7}) {
    ExpectModelTangentMatches(testing::CampaignDesign(testing::kCampaignSeed, index), {1.83, -1.75},
                              {0.9, -2.03}, "campaign " + std::to_string(index));
  }
}

}  // namespace
}  // namespace halfcar
