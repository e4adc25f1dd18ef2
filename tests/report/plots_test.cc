#include "report/plots.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "report/evaluation_report.h"
#include "support/skip.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

PlotSpec Example() {
  return {"Fig. X: it's a title", "speed V [m/s]", "rms [mm]",
          {{"data.csv", 1, 2, "P_d = 0", "lines"}, {"data.csv", 1, 3, "P_d = 2", "lines"}},
          false, true, "top left", ""};
}

TEST(GnuplotScript, ReadsTheCsvAndQuotes) {
  const std::string s = GnuplotScript(Example(), "out.png");
  EXPECT_NE(s.find("set datafile separator ','"), std::string::npos);
  EXPECT_NE(s.find("set output 'out.png'"), std::string::npos);
  EXPECT_NE(s.find("'Fig. X: it''s a title'"), std::string::npos);
  EXPECT_NE(s.find("'data.csv' skip 1 using 1:3 with lines title 'P_d = 2'"), std::string::npos);
  EXPECT_NE(s.find("set logscale y"), std::string::npos);
}

TEST(GnuplotScript, ColourColumnFeedsThePalette) {
  PlotSpec plot = Example();
  plot.curves.resize(1);
  plot.curves[0].color_column = 4;
  plot.curves[0].style = "points palette";
  const std::string s = GnuplotScript(plot, "out.png");
  EXPECT_NE(s.find("'data.csv' skip 1 using 1:2:4 with points palette"), std::string::npos) << s;
}

TEST(MetricLabel, NamesTheQuantityAndItsUnit) {
  EXPECT_EQ(MetricLabel("/rms/front/tyre_deflection"), "rms front tyre deflection [m]");
  EXPECT_EQ(MetricLabel("/comfort/driver/total_value"), "ISO 2631-1 total value at driver [m/s²]");
  EXPECT_EQ(MetricLabel("/comfort/cg/total_value"),
            "ISO 2631-1 total value at the centre of gravity [m/s²]");
  EXPECT_EQ(MetricLabel("/road_holding/front/dynamic_load_coefficient"),
            "front dynamic load coefficient [-]");
  EXPECT_EQ(MetricLabel("/working_space/rear/bump_stop_hits_per_km"),
            "rear bump-stop hits per km [1/km]");
  EXPECT_EQ(MetricLabel("/rms/points/rear_seat/vertical_acceleration_weighted"),
            "ISO 2631-1 Wk-weighted rms vertical acceleration at rear_seat [m/s²]");
  // Anything else keeps its pointer: never a wrong label.
  EXPECT_EQ(MetricLabel("/controller/spectral_abscissa"), "spectral abscissa [1/s]");
  EXPECT_EQ(MetricLabel("/health/driver/vibration_dose_value"),
            "vibration dose value at driver [m/s^1.75]");
  EXPECT_EQ(MetricLabel("/comfort/cg/reaction"),
            "ISO 2631-1 comfort reaction at the centre of gravity");
  EXPECT_EQ(MetricLabel("/rms/middle/tyre_deflection"), "/rms/middle/tyre_deflection");
  EXPECT_EQ(MetricLabel("/no/such/output"), "/no/such/output");
  EXPECT_EQ(MetricLabel("/comfort/a/b/total_value"), "/comfort/a/b/total_value");
  // A figure's y_scale goes into the unit: an SI prefix where one fits, else the factor.
  EXPECT_EQ(MetricLabel("/rms/front/suspension_stroke", 1000), "rms front suspension stroke [mm]");
  EXPECT_EQ(MetricLabel("/rms/front/suspension_stroke", 1), "rms front suspension stroke [m]");
  EXPECT_EQ(MetricLabel("/rms/body/heave_acceleration", 1e3),
            "rms heave acceleration at the centre of gravity [mm/s²]");
  EXPECT_EQ(MetricLabel("/rms/front/control_force", 1e-3), "rms front control force [kN]");
  EXPECT_EQ(MetricLabel("/rms/front/tyre_deflection", 1e6), "rms front tyre deflection [µm]");
  EXPECT_EQ(MetricLabel("/rms/front/tyre_deflection", 100), "rms front tyre deflection [0.01 m]");
  EXPECT_EQ(MetricLabel("/working_space/rear/bump_stop_hits_per_km", 1000),
            "rear bump-stop hits per km [0.001 1/km]");
  EXPECT_EQ(MetricLabel("/road_holding/front/dynamic_load_coefficient", 100),
            "front dynamic load coefficient [0.01 -]");
  EXPECT_EQ(MetricLabel("/rms/body/pitch_acceleration", 1e3), "rms pitch acceleration [mrad/s²]");
  EXPECT_EQ(MetricLabel("/rms/front/stroke_velocity", 1e-3), "rms front stroke velocity [km/s]");
  EXPECT_EQ(MetricLabel("/rms/front/suspension_stroke", 3), "rms front suspension stroke [m] x 3");
  EXPECT_EQ(MetricLabel("/rms/front/suspension_stroke", 1e4),
            "rms front suspension stroke [1e-04 m]");
  EXPECT_EQ(MetricLabel("/controller/spectral_abscissa", 2), "spectral abscissa [0.5 1/s]");
  EXPECT_EQ(MetricLabel("/no/such/output", 2), "2 x /no/such/output");
  EXPECT_EQ(VariableLabel("/vehicle/front/damping"), "front damping [N s/m]");
  EXPECT_EQ(VariableLabel("/control/preview_distance"), "preview distance [m]");
  EXPECT_EQ(VariableLabel("/no/such/field"), "/no/such/field");
}

TEST(WritePlot, WritesAPngOrSaysWhyNot) {
  const auto dir = testing::FreshDir("plots");
  {
    std::ofstream out(dir / "data.csv");
    out << "x,a,b\n1,2,3\n2,3,NaN\n3,5,4\n";
  }
  const std::string png = (dir / "fig.png").string();
  const PlotOutcome outcome = WritePlot(Example(), png);
  EXPECT_TRUE(std::filesystem::exists(dir / "fig.gp"));
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    EXPECT_FALSE(outcome.written);
    EXPECT_NE(outcome.message.find("gnuplot"), std::string::npos);
    HALFCAR_SKIP_TEST("gnuplot not installed");
  }
  ASSERT_TRUE(outcome.written) << outcome.message;
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_FALSE(std::filesystem::exists(dir / "fig.partial.png"));
}

}  // namespace
}  // namespace halfcar
