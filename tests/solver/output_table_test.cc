#include "solver/output_table.h"

#include <cmath>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "support/seed_vehicle.h"

namespace halfcar {
namespace {

std::vector<std::string> Pointers(const OutputLayout& layout) {
  std::vector<std::string> out;
  for (const auto& e : layout.entries()) out.push_back(e.pointer);
  return out;
}

bool Has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(OutputTable, RowsAreInIdOrderWithUniquePointersUnitsAndLabels) {
  std::set<std::string_view> pointers;
  int i = 0;
  for (const OutputDeclaration& d : OutputTable()) {
    SCOPED_TRACE(std::string(d.pointer));
    EXPECT_EQ(static_cast<int>(d.id), i++);
    EXPECT_TRUE(pointers.insert(d.pointer).second);
    EXPECT_EQ(d.pointer.front(), '/');
    EXPECT_FALSE(d.label.empty());
    EXPECT_FALSE(d.description.empty());
    EXPECT_NE(d.commands, 0u);
    // A label has no unit; every number has one ("-" for a ratio or a count).
    EXPECT_EQ(d.unit.empty(), d.kind == OutputKind::kLabel);
    EXPECT_EQ(d.labels.empty(), d.kind != OutputKind::kLabel);
    // Simulate gives response outputs only, and only numbers.
    if (d.commands & kSimulate) {
      EXPECT_EQ(d.group, OutputGroup::kResponse);
      EXPECT_EQ(d.kind, OutputKind::kNumber);
    }
    // The placeholder of the scope is in the pointer and the label, no other.
    const std::string_view placeholder = d.scope == OutputScope::kOne      ? ""
                                         : d.scope == OutputScope::kPlace ? "<place>"
                                         : d.scope == OutputScope::kPoint ? "<point>"
                                                                          : "<axle>";
    if (!placeholder.empty()) {
      EXPECT_NE(d.pointer.find(placeholder), std::string_view::npos);
      EXPECT_NE(d.label.find(placeholder), std::string_view::npos);
    } else {
      EXPECT_EQ(d.pointer.find('<'), std::string_view::npos);
    }
  }
  EXPECT_EQ(i, static_cast<int>(OutputId::kCount));
}

TEST(OutputLayout, TheDesignsShapeDecidesWhichOutputsItHas) {
  Design seed = testing::SeedDesign();
  const OutputLayout plain(ShapeOf(seed));
  const std::vector<std::string> p = Pointers(plain);
  EXPECT_TRUE(Has(p, "/rms/front/tyre_deflection"));
  EXPECT_TRUE(Has(p, "/rms/rear/control_force"));
  EXPECT_TRUE(Has(p, "/comfort/cg/total_value"));
  EXPECT_TRUE(Has(p, "/health/cg/vibration_dose_value"));
  EXPECT_TRUE(Has(p, "/performance_index"));
  EXPECT_TRUE(Has(p, "/controller/feedback_gain"));
  EXPECT_FALSE(Has(p, "/working_space/front/exceedance_probability"));
  for (const std::string& s : p) EXPECT_EQ(s.find('<'), std::string::npos) << s;

  seed.vehicle.points = {{"driver", 0.3}, {"12", -0.5}};
  seed.vehicle.rear.rattle_space = 0.08;
  seed.control.law = ControlLaw::kPassive;
  const OutputLayout shaped(ShapeOf(seed));
  const std::vector<std::string> q = Pointers(shaped);
  EXPECT_TRUE(Has(q, "/rms/points/driver/vertical_acceleration_weighted"));
  EXPECT_TRUE(Has(q, "/comfort/12/total_value"));
  EXPECT_TRUE(Has(q, "/health/driver/zone"));
  EXPECT_TRUE(Has(q, "/working_space/rear/bump_stop_hits_per_km"));
  EXPECT_FALSE(Has(q, "/working_space/front/rattle_space"));
  EXPECT_FALSE(Has(q, "/performance_index"));
  EXPECT_FALSE(Has(q, "/controller/front_preview_time"));
  EXPECT_TRUE(Has(q, "/controller/spectral_abscissa"));
  // cg comes before the points, in the design's order.
  const auto at = [&](const std::string& s) { return *shaped.Find(s); };
  EXPECT_LT(at("/comfort/cg/total_value"), at("/comfort/driver/total_value"));
  EXPECT_LT(at("/comfort/driver/total_value"), at("/comfort/12/total_value"));
  EXPECT_NE(plain.id(), shaped.id());

  // Values are laid out without gaps; a matrix takes rows x columns of them.
  int next = 0;
  for (const auto& e : shaped.entries()) {
    EXPECT_EQ(e.offset, next) << e.pointer;
    next += e.size;
  }
  EXPECT_EQ(next, shaped.value_count());
  const auto& gain = plain.entries()[static_cast<size_t>(*plain.Find("/controller/feedback_gain"))];
  EXPECT_EQ(gain.size, 2 * state::kSize);
  // The differentiable entries are the rows that say so.
  for (int k : shaped.differentiable()) {
    EXPECT_TRUE(shaped.entries()[static_cast<size_t>(k)].declaration().differentiable);
  }
  EXPECT_EQ(LayoutOf(ShapeOf(seed)).get(), LayoutOf(ShapeOf(seed)).get());
  EXPECT_EQ(LayoutOf(ShapeOf(seed))->id(), shaped.id());
}

TEST(MatchOutput, FindsTheRowOfAnyDesignsPointer) {
  const auto m = MatchOutput("/health/rear_seat/daily_exposure");
  ASSERT_TRUE(m);
  EXPECT_EQ(m->declaration->id, OutputId::kDailyExposure);
  EXPECT_EQ(m->instance, "rear_seat");
  EXPECT_EQ(OutputLabel(*m->declaration, m->instance), "ISO 2631-1 daily exposure A(8) at rear_seat");
  const auto cg = MatchOutput("/comfort/cg/total_value");
  ASSERT_TRUE(cg);
  EXPECT_EQ(OutputLabel(*cg->declaration, cg->instance),
            "ISO 2631-1 total value at the centre of gravity");
  EXPECT_EQ(MatchOutput("/rms/front/tyre_deflection")->declaration->id, OutputId::kTyreDeflection);
  EXPECT_EQ(MatchOutput("/linearization/rear/K_eq")->declaration->id, OutputId::kEquivalentStiffness);
  EXPECT_FALSE(MatchOutput("/rms/middle/tyre_deflection"));  // no such axle
  EXPECT_FALSE(MatchOutput("/rms/points/cg/vertical_acceleration"));  // cg is no point
  EXPECT_FALSE(MatchOutput("/comfort/a/b/total_value"));
  EXPECT_FALSE(MatchOutput("/rms/front/tyre_deflection/"));
  EXPECT_FALSE(MatchOutput("/linearization/converged"));
}

// ISO 2631-1 health against their definitions by an independent route: the Gaussian fourth
// moment by quadrature of x^4 against the normal density, A(8) and eVDV by hand.
TEST(Health, MeasuresFollowTheirDefinitions) {
  const double a_w = 0.74, hours = 2.5, T = hours * 3600.0;
  EXPECT_DOUBLE_EQ(DailyExposure(a_w, 8.0), a_w);
  EXPECT_NEAR(DailyExposure(a_w, hours), a_w * std::sqrt(2.5 / 8.0), 1e-15);
  EXPECT_NEAR(EstimatedVibrationDoseValue(a_w, hours), 1.4 * a_w * std::pow(T, 0.25), 1e-12);
  // E[a^4] of N(0, a_w^2), by the trapezoidal rule over +-12 sigma.
  double m4 = 0;
  const int n = 200000;
  const double h = 24 * a_w / n;
  for (int i = 0; i <= n; ++i) {
    const double x = -12 * a_w + i * h;
    const double w = (i == 0 || i == n) ? 0.5 : 1.0;
    m4 += w * h * std::pow(x, 4) * std::exp(-0.5 * x * x / (a_w * a_w)) /
          (a_w * std::sqrt(2 * std::numbers::pi));
  }
  EXPECT_NEAR(VibrationDoseValue(3 * std::pow(a_w, 4), hours), std::pow(m4 * T, 0.25), 1e-9);
  // For a Gaussian response VDV / eVDV = 3^(1/4) / 1.4.
  EXPECT_NEAR(VibrationDoseValue(3 * std::pow(a_w, 4), hours) / EstimatedVibrationDoseValue(a_w, hours),
              std::pow(3.0, 0.25) / 1.4, 1e-14);
  // EU Directive 2002/44/EC: action 0.5, limit 1.15 m/s^2 A(8).
  EXPECT_EQ(HealthZone(0.4999), 0);
  EXPECT_EQ(HealthZone(0.5), 1);
  EXPECT_EQ(HealthZone(1.1499), 1);
  EXPECT_EQ(HealthZone(1.15), 2);
  const auto zone = MatchOutput("/health/cg/zone");
  ASSERT_TRUE(zone);
  EXPECT_EQ(zone->declaration->labels[1], "above action value");
}

}  // namespace
}  // namespace halfcar
