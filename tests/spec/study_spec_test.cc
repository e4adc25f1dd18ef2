#include "spec/study_spec.h"

#include <unistd.h>

#include <fstream>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

using testing::StudyWith;

std::string ErrorOf(const nlohmann::json& doc, const std::string& dir = "") {
  try {
    ParseStudySpec(doc, dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const nlohmann::json kPareto = nlohmann::json::parse(R"({
  "kind": "pareto",
  "variables": [{"path": "/control/weights/front/tyre_deflection", "lower": 1, "upper": 1e5,
                 "initial": 10, "scale": "log"},
                {"path": "/control/preview_distance", "lower": 0, "upper": 3, "initial": 1}],
  "objectives": [{"metric": "/rms/body/heave_acceleration"}, {"metric": "/rms/front/tyre_deflection"}],
  "constraints": [{"metric": "/rms/front/suspension_stroke", "max": 0.015}],
  "optimizer": {"library": "ipopt"},
  "pareto": {"method": "epsilon_constraint", "points": 20}})");

TEST(ParseStudySpec, ReadsTheParetoExample) {
  const StudySpec s = ParseStudySpec(StudyWith(kPareto), "");
  EXPECT_EQ(s.kind, StudyKind::kPareto);
  ASSERT_EQ(s.variables.size(), 2u);
  EXPECT_EQ(s.variables[0].scale, VariableScale::kLog);
  EXPECT_EQ(s.variables[0].lower, 1);
  EXPECT_EQ(s.variables[0].upper, 1e5);
  EXPECT_EQ(s.variables[1].scale, VariableScale::kLinear);
  ASSERT_EQ(s.objectives.size(), 2u);
  EXPECT_FALSE(s.objectives[0].maximize);
  ASSERT_EQ(s.constraints.size(), 1u);
  EXPECT_EQ(*s.constraints[0].max, 0.015);
  EXPECT_FALSE(s.constraints[0].min);
  EXPECT_EQ(s.pareto.points, 20);
  EXPECT_EQ(s.pareto.optimizer.library, "ipopt");
}

TEST(ParseStudySpec, BaseIsMergedUnderTheStudysOwnBlocks) {
  const auto dir = testing::FreshDir("spec_base");
  {
    std::ofstream(dir / "base.json") << testing::SeedSpec().dump();
  }
  nlohmann::json doc = {{"name", "b"},
                        {"base", "base.json"},
                        {"road", {{"speed", 30}}},
                        {"vehicle", {{"front", {{"damping", 1500}}}}},
                        {"study", {{"kind", "sweep"},
                                   {"variables", {{{"path", "/control/preview_distance"}, {"values", {0, 1}}}}}}}};
  const StudySpec s = ParseStudySpec(doc, dir.string());
  EXPECT_EQ(s.design["road"]["speed"], 30);
  EXPECT_EQ(s.design["road"]["roughness"], 1e-5);               // kept from the base
  EXPECT_EQ(s.design["vehicle"]["front"]["damping"], 1500);     // overridden
  EXPECT_EQ(s.design["vehicle"]["front"]["stiffness"], 19960);  // kept
  EXPECT_EQ(s.design["vehicle"]["rear"]["damping"], 1620);
  doc["base"] = "missing.json";
  EXPECT_NE(ErrorOf(doc, dir.string()).find("/base: \"missing.json\""), std::string::npos);
}

TEST(ParseStudySpec, ErrorsNameThePathTheValueAndWhatIsAllowed) {
  auto with = [](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json study = kPareto;
    edit(study);
    return ErrorOf(StudyWith(study));
  };
  // Not a pointer into the design.
  EXPECT_EQ(with([](auto& s) { s["variables"][0]["path"] = "/control/weights/middle/x"; })
                .rfind("/study/variables/0/path: \"/control/weights/middle/x\" is not allowed", 0),
            0u);
  // A typo in the last token: the design reader rejects the key.
  EXPECT_EQ(with([](auto& s) { s["variables"][1]["path"] = "/control/preview_distanse"; })
                .rfind("/study/variables/1/path: ", 0),
            0u);
  // Not a number.
  EXPECT_NE(with([](auto& s) { s["variables"][0]["path"] = "/control/law"; }).find("string"),
            std::string::npos);
  // Bounds out of order.
  EXPECT_EQ(with([](auto& s) { s["variables"][1]["lower"] = 4; }).rfind("/study/variables/1: ", 0), 0u);
  // Log scale needs positive bounds.
  EXPECT_EQ(with([](auto& s) { s["variables"][0]["lower"] = 0; }).rfind("/study/variables/0/lower: 0", 0), 0u);
  // Initial outside the bounds.
  EXPECT_EQ(with([](auto& s) { s["variables"][1]["initial"] = 7; }).rfind("/study/variables/1/initial: 7", 0), 0u);
  // A bound the design rejects (negative damping).
  EXPECT_EQ(with([](auto& s) {
              s["variables"][1] = {{"path", "/vehicle/front/damping"}, {"lower", -5}, {"upper", 2000}};
            }).rfind("/study/variables/1/lower: -5", 0),
            0u);
  // Unknown NLopt algorithm.
  const std::string algo = with([](auto& s) { s["optimizer"] = {{"library", "nlopt"}, {"algorithm", "LN_NOPE"}}; });
  EXPECT_EQ(algo.rfind("/study/optimizer/algorithm: \"LN_NOPE\" is not allowed", 0), 0u) << algo;
  // Unknown keys, kinds and senses.
  EXPECT_EQ(with([](auto& s) { s["pareto"]["pointz"] = 3; }).rfind("/study/pareto/pointz: unknown key", 0), 0u);
  EXPECT_EQ(with([](auto& s) { s["kind"] = "search"; }).rfind("/study/kind: \"search\"", 0), 0u);
  EXPECT_EQ(with([](auto& s) { s["objectives"][1]["sense"] = "down"; }).rfind("/study/objectives/1/sense", 0), 0u);
  EXPECT_EQ(with([](auto& s) { s["objectives"][1]["metric"] = "rms/x"; }).rfind("/study/objectives/1/metric", 0), 0u);
  // Pareto needs 2-3 objectives.
  EXPECT_EQ(with([](auto& s) { s["objectives"].erase(1); }).rfind("/study/objectives: 1", 0), 0u);
  // Constraint without bounds, and min > max.
  EXPECT_EQ(with([](auto& s) { s["constraints"][0].erase("max"); }).rfind("/study/constraints/0: ", 0), 0u);
  EXPECT_EQ(with([](auto& s) { s["constraints"][0]["min"] = 0.02; }).rfind("/study/constraints/0: ", 0), 0u);
  // The same path twice.
  EXPECT_EQ(with([](auto& s) { s["variables"][1] = s["variables"][0]; }).rfind("/study/variables/1/path", 0), 0u);
}

TEST(ParseStudySpec, SweepValidation) {
  nlohmann::json study = {{"kind", "sweep"},
                          {"mode", "points"},
                          {"variables", {{{"path", "/road/speed"}, {"values", {10, 20}}},
                                         {{"path", "/control/preview_distance"}, {"values", {0, 1, 2}}}}}};
  EXPECT_EQ(ErrorOf(StudyWith(study)).rfind("/study/variables/1/values: 3", 0), 0u);
  study["mode"] = "grid";
  EXPECT_EQ(ErrorOf(StudyWith(study)), "");
  study["variables"][0]["values"] = {10, -20};
  EXPECT_EQ(ErrorOf(StudyWith(study)).rfind("/study/variables/0/values/1: -20", 0), 0u);
  study["variables"][0]["values"] = nlohmann::json::array();
  EXPECT_EQ(ErrorOf(StudyWith(study)).rfind("/study/variables/0/values: []", 0), 0u);
  study["variables"][0]["values"] = {10, 20};
  study["figures"] = {{{"name", "f"}, {"x", "/road/speed"}, {"series", "/control/preview_distance"},
                       {"series_values", {0, 5}}, {"y", "/performance_index"}}};
  EXPECT_EQ(ErrorOf(StudyWith(study)).rfind("/study/figures/0/series_values/1: 5", 0), 0u);
  study["figures"][0]["series_values"] = {0, 2};
  study["figures"][0]["x"] = "/road/roughness";
  EXPECT_EQ(ErrorOf(StudyWith(study)).rfind("/study/figures/0/x: \"/road/roughness\"", 0), 0u);
}

// A sweep may have up to 10^6 designs (its rows and outputs leave memory as they come), an
// optimize or Pareto study up to 10^5 evaluations (its rows stay in memory); more is one line
// naming /study, before anything runs.
TEST(ParseStudySpec, EvaluationLimitsBySweepAndOptimizer) {
  auto values = [](int n, double first, double step) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(first + step * i);
    return v;
  };
  nlohmann::json sweep = {{"kind", "sweep"},
                          {"variables", {{{"path", "/road/speed"}, {"values", values(1000, 10, 0.01)}},
                                         {{"path", "/vehicle/front/damping"}, {"values", values(1000, 500, 1)}}}}};
  EXPECT_EQ(ErrorOf(StudyWith(sweep)), "");  // 10^6 designs
  sweep["variables"][1]["values"] = values(1001, 500, 1);
  const std::string too_many = ErrorOf(StudyWith(sweep));
  EXPECT_EQ(too_many.rfind("/study: up to 1.001e+06 evaluations are too many (a sweep may have at "
                           "most 1000000 designs", 0),
            0u)
      << too_many;
  EXPECT_EQ(too_many.find('\n'), std::string::npos);

  nlohmann::json pareto = kPareto;
  pareto["optimizer"]["max_evaluations"] = 5000;  // x 20 points: 10^5
  EXPECT_EQ(ErrorOf(StudyWith(pareto)), "");
  pareto["optimizer"]["max_evaluations"] = 5001;
  const std::string budget = ErrorOf(StudyWith(pareto));
  EXPECT_EQ(budget.rfind("/study: up to 100020 evaluations are too many (a study may ask for at "
                         "most 100000 evaluations", 0),
            0u)
      << budget;
}

// Outputs are files named after the figures: no two may share one (nor the study's
// evaluations.csv), across the sweep figures, the Monte Carlo figures (NAME and NAME_2se) and
// the road PSD figure.
TEST(ParseStudySpec, FigureFileNamesAreDistinct) {
  nlohmann::json study = {{"kind", "sweep"},
                          {"mode", "grid"},
                          {"variables", {{{"path", "/road/speed"}, {"values", {10, 20}}},
                                         {{"path", "/control/preview_distance"}, {"values", {0, 1}}}}}};
  study["figures"] = {{{"name", "f_2se"}, {"x", "/road/speed"}, {"series", "/control/preview_distance"},
                       {"series_values", {0, 1}}, {"y", "/performance_index"}}};
  study["monte_carlo"] = {{"x", "/road/speed"}, {"x_values", {10}},
                          {"series", "/control/preview_distance"}, {"series_values", {0}},
                          {"figures", {{{"name", "g"}, {"y", "/rms/front/suspension_stroke"}}}}};
  nlohmann::json doc = StudyWith(study);
  EXPECT_EQ(ErrorOf(doc), "");
  doc["study"]["monte_carlo"]["figures"][0]["name"] = "f";  // its f_2se.csv is the sweep figure's
  const std::string clash = ErrorOf(doc);
  EXPECT_EQ(clash.rfind("/study/monte_carlo/figures/0/name: \"f\"", 0), 0u) << clash;
  EXPECT_NE(clash.find("f_2se.csv is also /study/figures/0/name's"), std::string::npos) << clash;
  doc["study"]["monte_carlo"]["figures"][0]["name"] = "g";
  doc["study"]["monte_carlo"]["psd_figure"] = "g";
  EXPECT_EQ(ErrorOf(doc).rfind("/study/monte_carlo/psd_figure: \"g\"", 0), 0u) << ErrorOf(doc);
  doc["study"]["monte_carlo"]["psd_figure"] = "psd";
  EXPECT_EQ(ErrorOf(doc), "");
  doc["study"]["figures"][0]["name"] = "evaluations";
  EXPECT_NE(ErrorOf(doc).find("the study's evaluations.csv"), std::string::npos) << ErrorOf(doc);
}

TEST(ParseStudySpec, ShippedStudiesParse) {
  for (const char* name : {"seed_paper.json", "comfort_vs_road_holding.json", "preview_per_speed.json"}) {
    EXPECT_NO_THROW(LoadStudySpec(testing::StudiesDir() + "/" + name)) << name;
  }
}

}  // namespace
}  // namespace halfcar
