// The fit's report page: one chart per loop with its measured and fitted force at the same
// samples (an even sample beyond kReportLoopPoints, said in the title), the parameters with
// their units and standard errors, and nothing that is not inlined.
#include "report/fit_html_report.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace halfcar {
namespace {

using nlohmann::json;

LoopData Loop(size_t n, const std::string& source) {
  LoopData loop;
  loop.source = source;
  for (size_t i = 0; i < n; ++i) {
    const double t = 0.001 * static_cast<double>(i);
    loop.time.push_back(t);
    loop.displacement.push_back(0.02 * std::sin(2 * M_PI * t));
    loop.force.push_back(1000.0 * std::sin(2 * M_PI * t + 0.3));
  }
  return loop;
}

const json& Layer(const json& spec, const std::string& name) {
  for (const json& layer : spec["layer"]) {
    if (layer["name"] == name) return layer;
  }
  static const json none;
  ADD_FAILURE() << "no layer " << name;
  return none;
}

TEST(FitHtmlReport, EachLoopDrawsItsSamplesMeasuredAndFitted) {
  const std::vector<LoopData> loops{Loop(1200, "a.csv"), Loop(12001, "b.csv")};
  std::vector<std::vector<double>> model;
  for (const LoopData& loop : loops) {
    std::vector<double> f;
    for (double x : loop.displacement) f.push_back(5e4 * x);
    model.push_back(f);
  }
  const std::vector<json> charts = FitCharts(loops, model);
  ASSERT_EQ(charts.size(), 2u);

  // Every sample of the short loop, the fitted force at the measured displacement.
  const json& measured = Layer(charts[0], "measured")["data"]["values"];
  const json& fitted = Layer(charts[0], "fitted")["data"]["values"];
  ASSERT_EQ(measured.size(), 1200u);
  ASSERT_EQ(fitted.size(), 1200u);
  for (size_t i : {0u, 517u, 1199u}) {
    EXPECT_EQ(measured[i]["force"].get<double>(), loops[0].force[i]);
    EXPECT_EQ(measured[i]["x"].get<double>(), loops[0].displacement[i]);
    EXPECT_EQ(fitted[i]["force"].get<double>(), model[0][i]);
    EXPECT_EQ(fitted[i]["t"].get<double>(), loops[0].time[i]);
  }
  EXPECT_EQ(charts[0]["title"]["text"], "loop 1: a.csv");

  // The long one: every 3rd sample (12001 / 5000 rounded up), which the title says.
  const json& long_measured = Layer(charts[1], "measured")["data"]["values"];
  EXPECT_EQ(long_measured.size(), 4001u);
  EXPECT_LE(long_measured.size(), kReportLoopPoints);
  EXPECT_EQ(long_measured[1]["t"].get<double>(), loops[1].time[3]);
  EXPECT_EQ(Layer(charts[1], "fitted")["data"]["values"].size(), 4001u);
  EXPECT_EQ(charts[1]["title"]["text"], "loop 2: b.csv (4001 of its 12001 samples, evenly spaced)");
  EXPECT_EQ(Layer(charts[1], "measured")["encoding"]["x"]["title"], "displacement [m]");
  EXPECT_EQ(Layer(charts[1], "measured")["encoding"]["y"]["title"], "restoring force [N]");
}

TEST(FitHtmlReport, ThePageNamesEachParameterWithItsUnitAndStandardError) {
  const json document = {
      {"parameters", {{"damping", 1520.5}, {"stiffness", 21000.0}, {"A", 1.0}}},
      {"std_errors", {{"damping", 12.25}, {"stiffness", 80.0}, {"A", nullptr}}},
      {"fixed", {{"A", 1.0}}},
      {"loops", {{{"file", "a.csv"}, {"samples", 1200}, {"rmse", 4.5}, {"nrmse", 0.01}, {"r2", 0.999}}}},
      {"warnings", {"the <loop> is short"}},
      {"version", "9.9.9"}};
  ChartLibrary library;
  library.scripts.push_back({"vega", "5.33.0", "var vega = {};", "license"});
  const std::string html = FitReportHtml(document, {Loop(1200, "a.csv")}, {std::vector<double>(1200, 0.0)},
                                         library);
  EXPECT_NE(html.find("<tr><td>damping</td><td>N s/m</td><td class=\"num\"><span title=\"1520.5\">1520.5</span>"
                      "</td><td class=\"num\"><span title=\"12.25\">12.25</span></td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>A (held)</td><td>-</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>stiffness</td><td>N/m</td>"), std::string::npos);
  EXPECT_NE(html.find("the &lt;loop&gt; is short"), std::string::npos);
  EXPECT_NE(html.find("halfcar 9.9.9"), std::string::npos);
  EXPECT_NE(html.find("id=\"chart-0\""), std::string::npos);
  EXPECT_EQ(html.find(" src="), std::string::npos);
}

}  // namespace
}  // namespace halfcar
