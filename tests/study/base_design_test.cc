// The base design a report compares with: the study's design at its start values, evaluated
// as `evaluate` evaluates that design's document.
#include "study/base_design.h"

#include <gtest/gtest.h>

#include "report/documents.h"
#include "spec/json_pointer.h"
#include "study/study_runner.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

using nlohmann::json;

TEST(BaseDesign, IsTheDesignAtTheStartValuesAsEvaluateGivesIt) {
  const json study = testing::StudyWith(json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/control/preview_distance", "lower": 0, "upper": 3, "initial": 1.25},
                  {"path": "/vehicle/front/damping", "lower": 500, "upper": 3000}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "optimizer": {"library": "nlopt", "algorithm": "LN_COBYLA", "max_evaluations": 6}})"), "base");
  RunOptions options;
  options.out_dir = testing::FreshDir("base_design").string();
  options.plots = false;
  options.progress = false;
  options.report = false;
  const RunResult run = RunStudy(ParseStudySpec(study, ""), options);
  const json& base = run.summary["base"];
  ASSERT_EQ(base["designs"].size(), 1u);
  const json& entry = base["designs"][0];
  EXPECT_TRUE(entry["ok"].get<bool>());
  EXPECT_EQ(entry["values"]["/control/preview_distance"], 1.25);
  // The damper's initial value defaults to the design's own.
  const double damping = study["vehicle"]["front"]["damping"];
  EXPECT_EQ(entry["values"]["/vehicle/front/damping"], damping);

  json design = study;
  design.erase("study");
  design["control"]["preview_distance"] = 1.25;
  const json evaluated = EvaluateDocument(design, "");
  size_t compared = 0;
  for (auto it = entry["metrics"].begin(); it != entry["metrics"].end(); ++it) {
    const auto value = ReadMetric(evaluated, it.key());
    if (!it.value().is_number()) continue;
    ASSERT_TRUE(value) << it.key();
    EXPECT_EQ(it.value().get<double>(), *value) << it.key();
    ++compared;
  }
  EXPECT_GT(compared, 30u);
  // Not an evaluation of the study: its rows and counts are those of the optimizer.
  EXPECT_EQ(run.summary["evaluations"]["requested"], run.evaluations);
}

TEST(BaseDesign, OneForEachForEachValue) {
  const json study = testing::StudyWith(json::parse(R"({
    "kind": "optimize",
    "variables": [{"path": "/control/preview_distance", "lower": 0, "upper": 3, "initial": 1}],
    "objectives": [{"metric": "/rms/body/heave_acceleration"}],
    "for_each": {"path": "/road/speed", "values": [10, 20]},
    "optimizer": {"library": "nlopt", "algorithm": "LN_COBYLA", "max_evaluations": 4}})"), "each");
  RunOptions options;
  options.out_dir = testing::FreshDir("base_for_each").string();
  options.plots = false;
  options.progress = false;
  options.report = false;
  const json base = RunStudy(ParseStudySpec(study, ""), options).summary["base"];
  ASSERT_EQ(base["designs"].size(), 2u);
  EXPECT_EQ(base["designs"][1]["fixed"]["/road/speed"], 20);
  EXPECT_LT(base["designs"][0]["metrics"]["/rms/body/heave_acceleration"].get<double>(),
            base["designs"][1]["metrics"]["/rms/body/heave_acceleration"].get<double>());
}

}  // namespace
}  // namespace halfcar
