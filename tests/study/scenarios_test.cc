// Multi-scenario studies: the spec's scenarios, their metrics and aggregates (values against
// direct evaluations of the patched designs, derivatives against central differences), the
// epigraph form of a worst case against a grid, scheduled variables against separate
// optimizations, and the same rows on any thread count.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "report/evaluation_report.h"
#include "solver/design_evaluation.h"
#include "spec/design_spec.h"
#include "spec/json_pointer.h"
#include "spec/study_spec.h"
#include "study/design_evaluator.h"
#include "study/study_designs.h"
#include "study/study_problem.h"
#include "study/study_runner.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

// Two scenarios of the seed vehicle: as it is, and laden at a higher speed on a rougher road.
nlohmann::json TwoScenarios() {
  return nlohmann::json::parse(R"([
    {"name": "empty", "patch": {}},
    {"name": "laden", "weight": 3,
     "patch": {"vehicle": {"sprung_mass": 900, "pitch_inertia": 1500, "front": {"cg_distance": 1.15}},
               "road": {"speed": 30, "roughness": 2e-5}}}])");
}

nlohmann::json OptimizeStudy(const nlohmann::json& scenarios, const nlohmann::json& variables,
                             const nlohmann::json& objective) {
  nlohmann::json doc = testing::SeedSpec();
  doc["name"] = "scenarios";
  doc["control"] = {{"law", "passive"}};
  doc["study"] = {{"kind", "optimize"},
                  {"scenarios", scenarios},
                  {"variables", variables},
                  {"objectives", {objective}},
                  {"optimizer", {{"library", "ipopt"}, {"relative_tolerance", 1e-10},
                                 {"max_evaluations", 400}}}};
  return doc;
}

std::string ErrorOf(const nlohmann::json& doc) {
  try {
    ParseStudySpec(doc, "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioSpec, EveryBadScenarioNamesItsPathValueAndWhatIsAllowed) {
  const nlohmann::json variables = nlohmann::json::parse(
      R"([{"path": "/vehicle/front/damping", "lower": 500, "upper": 3000}])");
  const nlohmann::json objective = {{"metric", "/rms/body/heave_acceleration"}};
  const auto with = [&](const std::string& pointer, const nlohmann::json& value) {
    nlohmann::json doc = OptimizeStudy(TwoScenarios(), variables, objective);
    doc[nlohmann::json::json_pointer(pointer)] = value;
    return ErrorOf(doc);
  };
  EXPECT_EQ(ErrorOf(OptimizeStudy(TwoScenarios(), variables, objective)), "");
  EXPECT_EQ(with("/study/scenarios/1/name", "a b").rfind("/study/scenarios/1/name: \"a b\"", 0), 0u)
      << with("/study/scenarios/1/name", "a b");
  EXPECT_NE(with("/study/scenarios/1/name", "max").find("other than max, mean, weighted and each"),
            std::string::npos);
  EXPECT_NE(with("/study/scenarios/1/name", "empty").find("a name no other scenario has"), std::string::npos);
  EXPECT_EQ(with("/study/scenarios/0/patch", 3).rfind("/study/scenarios/0/patch: 3", 0), 0u);
  EXPECT_EQ(with("/study/scenarios/0/patch", {{"vehicel", {}}}).rfind("/study/scenarios/0/patch/vehicel:", 0), 0u);
  // A value of the patch the design reader refuses is named inside the patch.
  const std::string mass = with("/study/scenarios/1/patch/vehicle/sprung_mass", -5);
  EXPECT_EQ(mass.rfind("/study/scenarios/1/patch/vehicle/sprung_mass: -5", 0), 0u) << mass;
  EXPECT_EQ(with("/study/scenarios/1/weight", 0).rfind("/study/scenarios/1/weight: 0", 0), 0u);
  EXPECT_EQ(with("/study/scenarios", nlohmann::json::array()).rfind("/study/scenarios:", 0), 0u);
  EXPECT_EQ(with("/study/objectives/0/over", "each").rfind("/study/objectives/0/over: \"each\"", 0), 0u);
  EXPECT_EQ(with("/study/variables/0/per_scenario", 1).rfind("/study/variables/0/per_scenario:", 0), 0u);
  EXPECT_EQ(with("/study/verify", {{"correct", true}}).rfind("/study/verify/correct:", 0), 0u);
  EXPECT_EQ(with("/study/kind", "sweep").rfind("/study/", 0), 0u);

  // Without scenarios neither "over" nor "per_scenario" nor a scenario's metric.
  nlohmann::json plain = OptimizeStudy(TwoScenarios(), variables, objective);
  plain["study"].erase("scenarios");
  EXPECT_EQ(ErrorOf(plain), "");
  plain["study"]["objectives"][0]["over"] = "max";
  EXPECT_EQ(ErrorOf(plain).rfind("/study/objectives/0/over: \"max\"", 0), 0u) << ErrorOf(plain);
  plain["study"]["objectives"][0].erase("over");
  plain["study"]["variables"][0]["per_scenario"] = true;
  EXPECT_EQ(ErrorOf(plain).rfind("/study/variables/0/per_scenario: true", 0), 0u) << ErrorOf(plain);
}

TEST(ScenarioSpec, ObjectivesAggregateAndConstraintsHoldInEachScenario) {
  nlohmann::json doc = OptimizeStudy(
      TwoScenarios(),
      nlohmann::json::parse(R"([{"path": "/vehicle/front/damping", "lower": 500, "upper": 3000},
                                {"path": "/vehicle/rear/damping", "lower": 500, "upper": 3000,
                                 "per_scenario": true}])"),
      {{"metric", "/rms/body/heave_acceleration"}});
  doc["study"]["constraints"] = nlohmann::json::parse(R"([
    {"metric": "/rms/front/suspension_stroke", "max": 0.02},
    {"metric": "/rms/rear/suspension_stroke", "max": 0.03, "over": "weighted"},
    {"metric": "/scenarios/laden/rms/front/tyre_deflection", "max": 0.01}])");
  const StudySpec spec = ParseStudySpec(doc, "");
  ASSERT_EQ(spec.objectives.size(), 1u);
  EXPECT_EQ(spec.objectives[0].metric, "/scenarios/max/rms/body/heave_acceleration");  // the default
  ASSERT_EQ(spec.constraints.size(), 4u);
  EXPECT_EQ(spec.constraints[0].metric, "/scenarios/empty/rms/front/suspension_stroke");
  EXPECT_EQ(spec.constraints[1].metric, "/scenarios/laden/rms/front/suspension_stroke");
  EXPECT_EQ(spec.constraints[2].metric, "/scenarios/weighted/rms/rear/suspension_stroke");
  EXPECT_EQ(spec.constraints[3].metric, "/scenarios/laden/rms/front/tyre_deflection");
  EXPECT_EQ(spec.constraints[3].index, 2u);
  const std::vector<Variable> variables = ToOptimizationVariables(spec);
  ASSERT_EQ(variables.size(), 3u);  // shared first, then one block per scenario
  EXPECT_EQ(variables[0].name, "/vehicle/front/damping");
  EXPECT_EQ(variables[1].name, "/scenarios/empty/vehicle/rear/damping");
  EXPECT_EQ(variables[2].name, "/scenarios/laden/vehicle/rear/damping");
}

// The design of a scenario at per-path values, built by hand: the study's design, the patch
// merged in, the values written at their paths.
DesignEvaluation DirectEvaluation(const StudySpec& spec, int scenario, const std::vector<double>& values,
                                  const std::vector<DesignParameter>& gradient = {}) {
  nlohmann::json design = spec.design;
  design.merge_patch(spec.scenarios[static_cast<size_t>(scenario)].patch);
  for (size_t j = 0; j < spec.variables.size(); ++j) {
    design[nlohmann::json::json_pointer(spec.variables[j].path)] = values[j];
  }
  const DesignSpec d = ParseDesignSpec(design, "");
  return EvaluateDesign(d.design, d.linearization, gradient);
}

double ValueIn(const DesignEvaluation& e, const std::string& pointer) {
  nlohmann::json document = nlohmann::json::object();
  WriteOutputs(*e.layout, e.values, document);
  return *ReadMetric(document, pointer);
}

TEST(ScenarioMetrics, AggregatesEqualTheScenariosOwnEvaluationsAndTheirDerivativesTheDifferences) {
  nlohmann::json doc = OptimizeStudy(
      TwoScenarios(),
      nlohmann::json::parse(R"([{"path": "/vehicle/front/damping", "lower": 500, "upper": 3000},
                                {"path": "/vehicle/rear/stiffness", "lower": 10000, "upper": 30000,
                                 "per_scenario": true}])"),
      {{"metric", "/rms/body/heave_acceleration"}});
  const StudySpec spec = ParseStudySpec(doc, "");
  DesignEvaluator evaluator(std::make_shared<const StudyDesigns>(StudyDesigns::Of(spec)), nullptr);
  const std::vector<DesignParameter> parameters = {*DesignParameterAt("/vehicle/front/damping"),
                                                   *DesignParameterAt("/vehicle/rear/stiffness")};
  const std::string a = "/rms/body/heave_acceleration", b = "/rms/front/suspension_stroke";
  evaluator.SetGradient(parameters, {a, b});
  const std::vector<std::string> metrics = {
      "/scenarios/empty" + a, "/scenarios/laden" + a, "/scenarios/max" + a,
      "/scenarios/mean" + b,  "/scenarios/weighted" + b, "/scenarios/laden" + b};
  evaluator.SetMetrics(metrics, {});
  // Point: shared front damping, then the rear stiffness of each scenario.
  const std::vector<double> x = {1500, 17000, 21000};
  const ProblemEvaluation e = evaluator.Evaluate(x);
  ASSERT_TRUE(e.ok) << e.reason;

  const DesignEvaluation empty = DirectEvaluation(spec, 0, {1500, 17000});
  const DesignEvaluation laden = DirectEvaluation(spec, 1, {1500, 21000});
  const double ea = ValueIn(empty, a), la = ValueIn(laden, a), eb = ValueIn(empty, b), lb = ValueIn(laden, b);
  EXPECT_EQ(e.metrics[0], ea);
  EXPECT_EQ(e.metrics[1], la);
  EXPECT_EQ(e.metrics[2], std::max(ea, la));
  EXPECT_NEAR(e.metrics[3], 0.5 * (eb + lb), 1e-15 * eb);
  EXPECT_NEAR(e.metrics[4], (1 * eb + 3 * lb) / 4, 1e-15 * eb);
  EXPECT_EQ(e.metrics[5], lb);
  ASSERT_NE(ea, la);  // the max has a derivative here

  // Central differences of the evaluator's own metrics along each of the point's values, on a
  // step of 1e-4 of the value (the fixed point to 1e-12: differences good to about 1e-7).
  ASSERT_EQ(e.jacobian.rows(), 6);
  ASSERT_EQ(e.jacobian.cols(), 3);
  for (Eigen::Index j = 0; j < 3; ++j) {
    std::vector<double> up = x, down = x;
    const double h = 1e-4 * x[static_cast<size_t>(j)];
    up[static_cast<size_t>(j)] += h;
    down[static_cast<size_t>(j)] -= h;
    const ProblemEvaluation eu = evaluator.Evaluate(up), ed = evaluator.Evaluate(down);
    for (Eigen::Index i = 0; i < 6; ++i) {
      const double fd = (eu.metrics[i] - ed.metrics[i]) / (2 * h);
      // On the scale of an elasticity: x df/dx / f.
      const double scale = x[static_cast<size_t>(j)] / std::abs(e.metrics[i]);
      EXPECT_NEAR(e.jacobian(i, j) * scale, fd * scale, 1e-6 + 1e-5 * std::abs(fd * scale))
          << metrics[static_cast<size_t>(i)] << " along column " << j;
    }
  }
  // A scenario's metric does not move with another scenario's own value.
  EXPECT_EQ(e.jacobian(0, 2), 0.0);
  EXPECT_EQ(e.jacobian(1, 1), 0.0);
  EXPECT_NE(e.jacobian(0, 1), 0.0);
  EXPECT_NE(e.jacobian(1, 2), 0.0);
}

TEST(ScenarioMetrics, AFailedScenarioFailsTheDesignAndNamesTheScenario) {
  nlohmann::json scenarios = TwoScenarios();
  // The laden car's linearization given one iteration: it does not converge.
  scenarios[1]["patch"]["linearization"] = {{"max_iterations", 1}};
  nlohmann::json doc = OptimizeStudy(
      scenarios, nlohmann::json::parse(R"([{"path": "/vehicle/front/damping", "lower": 500, "upper": 3000}])"),
      {{"metric", "/rms/body/heave_acceleration"}});
  const StudySpec spec = ParseStudySpec(doc, "");
  DesignEvaluator evaluator(std::make_shared<const StudyDesigns>(StudyDesigns::Of(spec)), nullptr);
  evaluator.SetMetrics({"/scenarios/max/rms/body/heave_acceleration"}, {});
  const ProblemEvaluation e = evaluator.Evaluate({1500});
  ASSERT_FALSE(e.ok);
  EXPECT_EQ(e.reason.rfind("scenario laden: ", 0), 0u) << e.reason;
  EXPECT_TRUE(std::isnan(e.metrics[0]));
}

// min over (front, rear damping) of the worst body acceleration of the two scenarios, by Ipopt
// on the epigraph form, against the best point of a 61 x 61 grid (log-spaced) and the grid's
// refinement around it.
TEST(ScenarioOptimize, AWorstCaseOptimumIsAFineGridsBestWithinTheGridSpacing) {
  const nlohmann::json variables = nlohmann::json::parse(
      R"([{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000, "scale": "log"},
          {"path": "/vehicle/rear/damping", "lower": 300, "upper": 6000, "scale": "log"}])");
  nlohmann::json doc = OptimizeStudy(TwoScenarios(), variables,
                                     {{"metric", "/rms/body/pitch_acceleration"}, {"over", "max"}});
  const StudySpec spec = ParseStudySpec(doc, "");
  DesignEvaluator evaluator(std::make_shared<const StudyDesigns>(StudyDesigns::Of(spec)), nullptr);
  const StudyProblem problem = MakeStudyProblem(spec, evaluator, 2);
  const OptimizationResult r = Optimize(problem.problem, spec.optimizer);
  ASSERT_TRUE(r.success) << r.message;
  const int worst = problem.MetricIndex("/scenarios/max/rms/body/pitch_acceleration");
  const double optimum = r.best.metrics[worst];

  const int n = 61;
  const double ratio = std::pow(6000.0 / 300.0, 1.0 / (n - 1));
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> at;
  std::vector<std::vector<double>> points;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) points.push_back({300 * std::pow(ratio, i), 300 * std::pow(ratio, j)});
  }
  const std::vector<ProblemEvaluation> grid = evaluator.EvaluateBatch(points, 2);
  for (size_t k = 0; k < grid.size(); ++k) {
    ASSERT_TRUE(grid[k].ok) << grid[k].reason;
    if (grid[k].metrics[worst] < best) {
      best = grid[k].metrics[worst];
      at = points[k];
    }
  }
  // The optimum is no worse than the grid's best, and lies within one grid step of it.
  EXPECT_LE(optimum, best * (1 + 1e-9));
  for (size_t j = 0; j < 2; ++j) {
    EXPECT_LE(std::abs(std::log(r.x[static_cast<Eigen::Index>(j)] / at[j])), std::log(ratio) * 1.01)
        << "variable " << j << ": optimum " << r.x[static_cast<Eigen::Index>(j)] << ", grid " << at[j];
  }
  // Whether the two scenarios tie at the optimum (where max has no derivative) is reported:
  const double empty = r.best.metrics[problem.MetricIndex("/scenarios/empty/rms/body/pitch_acceleration")];
  const double laden = r.best.metrics[problem.MetricIndex("/scenarios/laden/rms/body/pitch_acceleration")];
  RecordProperty("tie", std::abs(empty - laden) / optimum < 1e-6 ? "yes" : "no");
  std::printf("worst-case optimum %.9g (grid %.9g); empty %.9g, laden %.9g; %d evaluations\n", optimum,
              best, empty, laden, r.evaluations);
}

// With every variable scheduled and a weighted objective, the scenarios separate: each
// scenario's values are that scenario's own optimum, found by a study of its design alone.
TEST(ScenarioOptimize, ScheduledVariablesWithNothingSharedAreSeparateOptimizations) {
  const nlohmann::json variables = nlohmann::json::parse(
      R"([{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000, "scale": "log",
           "per_scenario": true},
          {"path": "/vehicle/rear/damping", "lower": 300, "upper": 6000, "scale": "log",
           "per_scenario": true}])");
  nlohmann::json doc = OptimizeStudy(TwoScenarios(), variables,
                                     {{"metric", "/rms/body/pitch_acceleration"}, {"over", "weighted"}});
  const StudySpec spec = ParseStudySpec(doc, "");
  DesignEvaluator evaluator(std::make_shared<const StudyDesigns>(StudyDesigns::Of(spec)), nullptr);
  const StudyProblem problem = MakeStudyProblem(spec, evaluator, 2);
  const OptimizationResult joint = Optimize(problem.problem, spec.optimizer);
  ASSERT_TRUE(joint.success) << joint.message;
  ASSERT_EQ(joint.x.size(), 4);
  for (int k = 0; k < 2; ++k) {
    nlohmann::json single = doc;
    single["study"].erase("scenarios");
    single["study"]["objectives"][0].erase("over");
    for (auto& v : single["study"]["variables"]) v.erase("per_scenario");
    single.merge_patch(spec.scenarios[static_cast<size_t>(k)].patch);
    const StudySpec one = ParseStudySpec(single, "");
    DesignEvaluator alone(std::make_shared<const StudyDesigns>(StudyDesigns::Of(one)), nullptr);
    const StudyProblem p = MakeStudyProblem(one, alone, 2);
    const OptimizationResult r = Optimize(p.problem, one.optimizer);
    ASSERT_TRUE(r.success) << r.message;
    for (Eigen::Index j = 0; j < 2; ++j) {
      EXPECT_NEAR(joint.x[2 * k + j], r.x[j], 1e-4 * r.x[j]) << "scenario " << k << ", variable " << j;
    }
  }
}

// A study of 3 scenarios run on 1 and on 2 threads: the same evaluations.csv, wall times aside.
TEST(ScenarioStudy, TheSameRowsOnAnyThreadCount) {
  nlohmann::json scenarios = TwoScenarios();
  scenarios.push_back({{"name", "fast"}, {"patch", {{"road", {{"speed", 35}}}}}});
  nlohmann::json doc = OptimizeStudy(
      scenarios,
      nlohmann::json::parse(R"([{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000, "scale": "log"},
                                {"path": "/vehicle/rear/damping", "lower": 300, "upper": 6000, "scale": "log",
                                 "per_scenario": true}])"),
      {{"metric", "/rms/body/heave_acceleration"}, {"over", "max"}});
  doc["study"]["constraints"] = {{{"metric", "/rms/front/suspension_stroke"}, {"max", 0.02}}};
  const StudySpec spec = ParseStudySpec(doc, "");
  std::vector<testing::CsvRows> tables;
  for (int threads : {1, 2}) {
    const auto dir = testing::FreshDir("scenario_threads_" + std::to_string(threads));
    RunOptions options;
    options.out_dir = dir.string();
    options.plots = false;
    options.progress = false;
    options.threads = threads;
    const RunResult r = RunStudy(spec, options);
    EXPECT_TRUE(r.feasible) << r.infeasibility;
    testing::CsvRows rows = testing::ReadCsv(dir / "evaluations.csv");
    ASSERT_GT(rows.size(), 5u);
    const auto wall = std::find(rows[0].begin(), rows[0].end(), "wall_time") - rows[0].begin();
    for (auto& row : rows) row.erase(row.begin() + wall);
    tables.push_back(std::move(rows));
    for (const char* name : {"best_design.json", "best_design.empty.json", "best_design.laden.json",
                             "best_design.fast.json"}) {
      EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
    }
  }
  EXPECT_EQ(tables[0], tables[1]);
  // Per-scenario columns, the aggregate's and the scheduled variable's.
  const auto& header = tables[0][0];
  for (const char* column : {"/scenarios/laden/rms/body/heave_acceleration",
                             "/scenarios/max/rms/body/heave_acceleration",
                             "/scenarios/fast/vehicle/rear/damping", "/vehicle/front/damping"}) {
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  }
}

// A variable scheduled by a design field takes one value per value of that field: two speeds
// over three scenarios make two blocks, shared by the scenarios of one speed.
TEST(ScenarioSpec, AVariableScheduledByAFieldTakesOneValuePerValueOfIt) {
  nlohmann::json scenarios = TwoScenarios();  // 20 and 30 m/s
  scenarios.push_back({{"name", "fast_empty"}, {"patch", {{"road", {{"speed", 30}}}}}});
  nlohmann::json doc = OptimizeStudy(
      scenarios,
      nlohmann::json::parse(R"([{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000},
                                {"path": "/vehicle/rear/damping", "lower": 300, "upper": 6000,
                                 "per_scenario": "/road/speed"}])"),
      {{"metric", "/rms/body/heave_acceleration"}});
  const StudySpec spec = ParseStudySpec(doc, "");
  const std::vector<Variable> variables = ToOptimizationVariables(spec);
  ASSERT_EQ(variables.size(), 3u);
  EXPECT_EQ(variables[1].name, "/scenarios/speed=20/vehicle/rear/damping");
  EXPECT_EQ(variables[2].name, "/scenarios/speed=30/vehicle/rear/damping");
  const StudyDesigns designs = StudyDesigns::Of(spec);
  EXPECT_EQ(designs.columns(), (std::vector<std::string>{"/vehicle/front/damping",
                                                          "/scenarios/speed=20/vehicle/rear/damping",
                                                          "/scenarios/speed=30/vehicle/rear/damping"}));
  const std::vector<double> point = {1000, 1500, 2500};
  EXPECT_EQ(designs.ScenarioValues(point, 0), (std::vector<double>{1000, 1500}));
  EXPECT_EQ(designs.ScenarioValues(point, 1), (std::vector<double>{1000, 2500}));
  EXPECT_EQ(designs.ScenarioValues(point, 2), (std::vector<double>{1000, 2500}));
  // A field some scenario's design lacks, or a value that is neither true, false nor a pointer.
  doc["study"]["variables"][1]["per_scenario"] = "/control/preview_distance";
  EXPECT_EQ(ErrorOf(doc).rfind("/study/variables/1/per_scenario: \"/control/preview_distance\"", 0), 0u)
      << ErrorOf(doc);
  doc["study"]["variables"][1]["per_scenario"] = "speed";
  EXPECT_EQ(ErrorOf(doc).rfind("/study/variables/1/per_scenario: \"speed\"", 0), 0u) << ErrorOf(doc);
}

// A Pareto front of two worst cases: every front point is feasible and non-dominated, and the
// front's columns are the aggregates'.
TEST(ScenarioStudy, AParetoFrontOfWorstCases) {
  nlohmann::json doc = OptimizeStudy(
      TwoScenarios(),
      nlohmann::json::parse(R"([{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000, "scale": "log"},
                                {"path": "/vehicle/rear/damping", "lower": 300, "upper": 6000, "scale": "log"}])"),
      {{"metric", "/rms/body/heave_acceleration"}});
  doc["study"]["kind"] = "pareto";
  doc["study"]["objectives"].push_back({{"metric", "/rms/front/suspension_stroke"}});
  doc["study"]["pareto"] = {{"points", 5}};
  const StudySpec spec = ParseStudySpec(doc, "");
  const auto dir = testing::FreshDir("scenario_pareto");
  RunOptions options;
  options.out_dir = dir.string();
  options.plots = false;
  options.progress = false;
  const RunResult r = RunStudy(spec, options);
  ASSERT_TRUE(r.feasible) << r.infeasibility;
  const testing::CsvRows front = testing::ReadCsv(dir / "pareto.csv");
  ASSERT_GE(front.size(), 4u);
  ASSERT_EQ(front[0][2], "/scenarios/max/rms/body/heave_acceleration");
  ASSERT_EQ(front[0][3], "/scenarios/max/rms/front/suspension_stroke");
  for (size_t i = 2; i < front.size(); ++i) {
    // Sorted along the first objective, so the second falls.
    EXPECT_GE(std::stod(front[i][2]), std::stod(front[i - 1][2]));
    EXPECT_LE(std::stod(front[i][3]), std::stod(front[i - 1][3]) * (1 + 1e-9));
  }
}

// Verification simulates the optimum in every scenario. On linear springs (alpha = 1) the
// nonlinear car is the linear one, so each scenario's Monte Carlo agrees with its band-limited
// linear value, and its equivalent-linear value is that scenario's column of the optimum.
TEST(ScenarioStudy, VerificationSimulatesTheOptimumInEveryScenario) {
  nlohmann::json doc = OptimizeStudy(
      TwoScenarios(),
      nlohmann::json::parse(R"([{"path": "/vehicle/front/damping", "lower": 300, "upper": 6000, "scale": "log"}])"),
      {{"metric", "/rms/body/heave_acceleration"}, {"over", "max"}});
  for (const char* axle : {"front", "rear"}) doc["vehicle"][axle]["alpha"] = 1.0;
  doc["study"]["constraints"] = {{{"metric", "/rms/front/suspension_stroke"}, {"max", 0.02}}};
  doc["study"]["verify"] = {{"monte_carlo", {{"realizations", 4}, {"duration", 12}, {"transient", 2},
                                             {"seed", 7}, {"threads", 1}}}};
  const StudySpec spec = ParseStudySpec(doc, "");
  ASSERT_EQ(spec.verify->metrics,
            (std::vector<std::string>{"/rms/body/heave_acceleration", "/rms/front/suspension_stroke"}));
  const auto dir = testing::FreshDir("scenario_verify");
  RunOptions options;
  options.out_dir = dir.string();
  options.plots = false;
  options.progress = false;
  const RunResult r = RunStudy(spec, options);
  ASSERT_TRUE(r.feasible) << r.infeasibility;
  const nlohmann::json summary = r.summary;
  const nlohmann::json& verification = summary["verification"];
  ASSERT_EQ(verification["designs_verified"], 2);
  const nlohmann::json& metrics = summary["result"]["best"]["metrics"];
  const testing::CsvRows rows = testing::ReadCsv(dir / "verification.csv");
  ASSERT_EQ(rows.size(), 3u);
  const auto column = [&](const std::string& name) {
    return static_cast<size_t>(std::find(rows[0].begin(), rows[0].end(), name) - rows[0].begin());
  };
  const char* scenarios[] = {"empty", "laden"};
  for (size_t k = 0; k < 2; ++k) {
    const auto& row = rows[k + 1];
    EXPECT_EQ(row[0], std::string("optimum in ") + scenarios[k]);
    EXPECT_EQ(row[column("scenario")], scenarios[k]);
    for (const std::string m : {"/rms/body/heave_acceleration", "/rms/front/suspension_stroke"}) {
      const double el = std::stod(row[column(m + " equivalent_linear")]);
      EXPECT_NEAR(el, metrics[ScenarioMetric(scenarios[k], m)].get<double>(), 1e-12 * el) << m;
      const double band = std::stod(row[column(m + " band_limited_linear")]);
      const double mc = std::stod(row[column(m + " monte_carlo")]);
      const double se = std::stod(row[column(m + " monte_carlo_stderr")]);
      EXPECT_GT(se, 0);
      EXPECT_LE(std::abs(mc - band), 4 * se) << scenarios[k] << " " << m;
    }
  }
}

}  // namespace
}  // namespace halfcar
