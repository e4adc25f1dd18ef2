// Every CARE route on SLICOT's CAREX collection (tests/support/carex.h; docs/method.md §3,
// "The Riccati routes on CAREX"): the 15 examples BB01AD makes without data files and group
// 2's parameter sweeps towards ill-conditioning. Each route answers within the bounds of
// Judge or declines (nullopt, SolverError); an answer outside them fails.
//
// Against: the solution BB01AD knows (1.1, 1.2, 2.1, 2.3-2.6, 3.2), else a long-double
// Newton–Kleinman solution started from the Schur answer (its last changes, an estimate of
// its error, must be below a hundredth of the bound tested against it).
#include "support/carex.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "control/riccati.h"
#include "numerics/modal_decomposition.h"

namespace halfcar {
namespace {

using Eigen::MatrixXd;
using testing::CarexConditioning;
using testing::CarexExample;

enum class Route { kSchur, kEigenvectors, kNewtonKleinman, kChord };
constexpr Route kRoutes[] = {Route::kSchur, Route::kEigenvectors, Route::kNewtonKleinman,
                             Route::kChord};
const char* RouteName(Route route) {
  switch (route) {
    case Route::kSchur:
      return "CareBySchur";
    case Route::kEigenvectors:
      return "CareByEigenvectors";
    case Route::kNewtonKleinman:
      return "CareByNewtonKleinman";
    case Route::kChord:
      return "CareByChord";
  }
  return "?";
}

struct Outcome {
  bool answered = false;
  std::string declined;  // why not: the SolverError's message, or "nullopt"
  MatrixXd S;
  CareMethod method = CareMethod::kSchur;
  double residual = 0;   // in long double (CarexLongDoubleResidual), not the solver's
  double error = std::numeric_limits<double>::quiet_NaN();  // against the reference
};

// A warm start: the reference with every entry changed by up to 1e-3 of itself (a nearby
// design's solution, as the fixed point hands the next iterate), the same change each run.
MatrixXd PerturbedStart(const MatrixXd& X, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  MatrixXd S = X;
  for (Eigen::Index j = 0; j < X.cols(); ++j) {
    for (Eigen::Index i = 0; i <= j; ++i) S(i, j) = S(j, i) = X(i, j) * (1 + 1e-3 * unit(rng));
  }
  return S;
}

Outcome Run(Route route, const CarexExample& e, const std::optional<MatrixXd>& start) {
  Outcome out;
  if ((route == Route::kNewtonKleinman || route == Route::kChord) && !start) {
    out.declined = "no start (no reference)";
    return out;
  }
  try {
    std::optional<CareSolution> sol;
    switch (route) {
      case Route::kSchur:
        sol = CareBySchur(e.A, e.B, e.Q, e.R);
        break;
      case Route::kEigenvectors:
        sol = CareByEigenvectors(e.A, e.B, e.Q, e.R);
        break;
      case Route::kNewtonKleinman:
        sol = CareByNewtonKleinman(e.A, e.B, e.Q, e.R, *start);
        break;
      case Route::kChord:
        // Its frozen closed loop: the start's, as the fixed point hands it the previous one.
        sol = CareByChord(e.A, e.B, e.Q, e.R, *start,
                          Diagonalize(e.A - testing::CarexControlGramian(e) * *start));
        break;
    }
    if (!sol) {
      out.declined = "nullopt";
      return out;
    }
    out.answered = true;
    out.S = std::move(sol->S);
    out.method = sol->method;
  } catch (const SolverError& error) {
    out.declined = error.what();
    return out;
  }
  out.residual = testing::CarexLongDoubleResidual(e, out.S);
  return out;
}

struct ExampleRun {
  CarexExample example;
  std::optional<MatrixXd> reference;
  bool reference_known = false;
  double reference_change = 0;  // the long-double reference's last changes (0 if known)
  CarexConditioning conditioning;  // at the reference (else at the Schur answer, if any)
  std::vector<Outcome> outcomes;   // in the order of kRoutes
};

ExampleRun RunExample(const CarexExample& e, unsigned seed) {
  ExampleRun run;
  run.example = e;
  const Outcome schur = Run(Route::kSchur, e, std::nullopt);
  if (e.X) {
    run.reference = e.X;
    run.reference_known = true;
  } else if (schur.answered) {
    run.reference = testing::CarexLongDoubleSolution(e, schur.S, &run.reference_change);
  }
  if (run.reference) {
    run.conditioning = testing::EstimateCarexConditioning(e, *run.reference);
  } else if (schur.answered) {
    run.conditioning = testing::EstimateCarexConditioning(e, schur.S);
  } else {
    run.conditioning.condition = run.conditioning.residual_condition =
        std::numeric_limits<double>::infinity();
  }
  std::optional<MatrixXd> start;
  if (run.reference) start = PerturbedStart(*run.reference, seed);
  for (Route route : kRoutes) {
    Outcome o = route == Route::kSchur ? schur : Run(route, e, start);
    if (o.answered && run.reference) {
      o.error = (o.S - *run.reference).norm() / run.reference->norm();
    }
    run.outcomes.push_back(std::move(o));
  }
  return run;
}

std::string Sci(double value) {
  if (std::isnan(value)) return "–";
  if (std::isinf(value)) return "∞";
  char text[32];
  std::snprintf(text, sizeof text, "%.1e", value);
  return text;
}

// The residual a route's answer may have: CarexResidualBound, with the Schur forms' share
// for CareBySchur (SB02MD) and CareByNewtonKleinman (Bartels–Stewart steps, SB03MD).
// Newton–Kleinman and the chord end where a step no longer contracts the residual enough,
// accepting up to 1e3 times their tolerance (1e-10) there (control/riccati.cc); they stall
// that early only where the closed loop is nearly singular, residual_condition > 1e8 (sep(Ac)
// tiny against the data: Newton converges only linearly).
double ResidualBound(const ExampleRun& run, Route route) {
  const bool orthogonal = route == Route::kSchur || route == Route::kNewtonKleinman;
  const double bound = testing::CarexResidualBound(run.conditioning, orthogonal);
  const bool floor_rule = route == Route::kNewtonKleinman || route == Route::kChord;
  return floor_rule && run.conditioning.residual_condition > 1e8 ? std::max(bound, 1e-10)
                                                                 : bound;
}

// What is wrong with an answer ("" when nothing): its closed loop must be stable, S
// symmetric, the residual within ResidualBound and the error within what conditioning and
// residual (CarexErrorBound), against a reference at least a hundred times as accurate as
// that bound.
std::string Judge(const ExampleRun& run, Route route, const Outcome& o) {
  const CarexExample& e = run.example;
  const std::string what = std::string(RouteName(route)) + " on " + e.name + ": ";
  const MatrixXd Ac = e.A - testing::CarexControlGramian(e) * o.S;
  if (!(Ac.eigenvalues().real().maxCoeff() < 0)) return what + "closed loop not stable";
  if (!((o.S - o.S.transpose()).norm() <= 1e-13 * o.S.norm())) return what + "S not symmetric";
  if (!(o.residual <= ResidualBound(run, route))) {
    return what + "relative residual " + Sci(o.residual) + " above " +
           Sci(ResidualBound(run, route));
  }
  if (run.reference) {
    const double bound = testing::CarexErrorBound(run.conditioning, o.residual);
    if (!(run.reference_change <= 0.01 * bound)) {
      return what + "the reference (change " + Sci(run.reference_change) +
             ") is not accurate enough for the bound " + Sci(bound);
    }
    if (!(o.error <= bound)) {
      return what + "relative error " + Sci(o.error) + " above " + Sci(bound);
    }
  }
  return "";
}

std::vector<CarexExample> Sweeps() {
  struct Sweep {
    int number;
    std::vector<double> parameters;
  };
  // Towards each example's ill-conditioning, through and beyond its default (which
  // CarexDefaults has).
  const Sweep sweeps[] = {
      {1, {1, 1e-2, 1e-4, 1e-8, 1e-10}},         // (A, B) unstabilizable as eps -> 0
      {2, {1, 1e-2, 1e-4, 1e-6, 1e-10, 1e-12}},  // R singular as eps -> 0
      {3, {1, 1e2, 1e4, 1e8, 1e10}},             // ill-conditioned as eps -> oo
      {4, {1, 1e-1, 1e-3, 1e-5, 1e-9}},          // ill-conditioned Hamiltonian as eps -> 0
      {5, {1, 1e-1, 1e-2, 1e-4, 1e-6, 1e-8}},    // closed loop -eps +- i as eps -> 0
      {6, {1, 1e2, 1e4, 1e8, 1e10}},             // badly scaled as eps -> oo
      {7, {1, 1e-2, 1e-4, 1e-8, 1e-10}},         // stiff as eps -> 0
      {8, {1, 1e-2, 1e-4, 1e-8, 1e-10}},         // closed-loop poles close as eps -> 0
  };
  std::vector<CarexExample> all;
  for (const Sweep& s : sweeps) {
    for (double p : s.parameters) all.push_back(testing::GenerateCarex(2, s.number, p));
  }
  return all;
}

// Every example, defaults first, every route: made once for the tests of this file.
const std::vector<ExampleRun>& AllRuns() {
  static const std::vector<ExampleRun> runs = [] {
    std::vector<CarexExample> examples = testing::CarexDefaults();
    for (CarexExample& e : Sweeps()) examples.push_back(std::move(e));
    std::vector<ExampleRun> all;
    unsigned seed = 1;
    for (const CarexExample& e : examples) all.push_back(RunExample(e, seed++));
    return all;
  }();
  return runs;
}

// One row of docs/method.md's table: example, n, m, condition, residual condition, and per
// route "residual / error" or why it declined.
std::string TableRow(const ExampleRun& run) {
  const CarexExample& e = run.example;
  std::string row = "| " + e.name + " | " + std::to_string(e.A.rows()) + " | " +
                    std::to_string(e.B.cols()) + " | " + Sci(run.conditioning.condition) +
                    " | " + Sci(run.conditioning.residual_condition) + " |";
  for (std::size_t r = 0; r < run.outcomes.size(); ++r) {
    const Outcome& o = run.outcomes[r];
    if (!o.answered) {
      row += o.declined == "nullopt" ? " declines |" : " declines (SolverError) |";
      continue;
    }
    row += " " + Sci(o.residual) + " / " + Sci(o.error);
    if (kRoutes[r] == Route::kNewtonKleinman && o.method == CareMethod::kSchur) row += " (Schur)";
    row += " |";
  }
  return row;
}

TEST(Carex, TheGeneratorMakesTheCollectionsExamples) {
  // The sizes of Abels & Benner's tables, and the known solutions solve their equations.
  const int sizes[][2] = {{2, 1}, {2, 1}, {2, 1}, {2, 2}, {2, 1}, {2, 2},  {2, 1},  {3, 3},
                          {4, 1}, {4, 1}, {39, 20}, {64, 64}, {21, 1}, {100, 1}, {60, 2}};
  const std::vector<CarexExample> examples = testing::CarexDefaults();
  ASSERT_EQ(examples.size(), 15u);
  const std::set<std::string> known = {"1.1", "1.2", "2.1", "2.3", "2.4", "2.5", "2.6", "3.2"};
  for (std::size_t i = 0; i < examples.size(); ++i) {
    const CarexExample& e = examples[i];
    EXPECT_EQ(e.A.rows(), sizes[i][0]) << e.name;
    EXPECT_EQ(e.B.cols(), sizes[i][1]) << e.name;
    EXPECT_FALSE(e.note.empty()) << e.name;
    EXPECT_LT((e.Q - e.Q.transpose()).norm(), 1e-15 * e.Q.norm()) << e.name;
    EXPECT_LT((e.R - e.R.transpose()).norm(), 1e-15 * e.R.norm()) << e.name;
    EXPECT_EQ(e.X.has_value(), known.count(e.name) == 1) << e.name;
    if (!e.X) continue;
    const CarexConditioning c = testing::EstimateCarexConditioning(e, *e.X);
    EXPECT_LE(testing::CarexLongDoubleResidual(e, *e.X), testing::CarexResidualBound(c, false))
        << e.name;
  }
  EXPECT_EQ(testing::GenerateCarex(2, 3, 1e8).name, "2.3 eps=1e8");
  EXPECT_THROW(testing::GenerateCarex(2, 1, 0.0), std::runtime_error);  // BB01AD: division by 0
}

TEST(Carex, TheLongDoubleReferenceAgreesWithTheKnownSolutions) {
  // The reference the unknown solutions are judged against, where BB01AD knows the answer:
  // started from the Schur answer, it must land on the known solution within what rounding
  // the data to double explains.
  std::vector<CarexExample> examples = testing::CarexDefaults();
  for (CarexExample& e : Sweeps()) examples.push_back(std::move(e));
  int compared = 0;
  for (const CarexExample& e : examples) {
    if (!e.X) continue;
    double change = 0;
    const CareSolution schur = CareBySchur(e.A, e.B, e.Q, e.R);
    const std::optional<MatrixXd> reference =
        testing::CarexLongDoubleSolution(e, schur.S, &change);
    if (e.name == "2.5") {
      // At eps = 0 the closed loop of the solution has the poles +-i: there is no
      // stabilizing solution to converge to, only its limit, which BB01AD gives.
      EXPECT_FALSE(reference);
      continue;
    }
    ASSERT_TRUE(reference) << e.name;
    const CarexConditioning c = testing::EstimateCarexConditioning(e, *e.X);
    const double error = (*reference - *e.X).norm() / e.X->norm();
    EXPECT_LE(error, testing::CarexErrorBound(c, 0) + 100 * change) << e.name;
    ++compared;
  }
  EXPECT_EQ(compared, 33);
}

TEST(Carex, SchurSolvesEveryExampleOfTheCollection) {
  const std::vector<ExampleRun>& runs = AllRuns();
  for (auto run = runs.begin(); run != runs.begin() + 15; ++run) {
    ASSERT_TRUE(run->example.default_parameter);
    const Outcome& schur = run->outcomes[0];
    ASSERT_TRUE(schur.answered) << run->example.name << ": " << schur.declined;
    EXPECT_EQ(Judge(*run, Route::kSchur, schur), "");
    EXPECT_TRUE(run->reference) << run->example.name;
  }
}

TEST(Carex, EveryRouteAnswersWithinItsBoundsOrDeclines) {
  const std::vector<ExampleRun>& runs = AllRuns();
  // The routes that decline examples at their defaults, and which (docs/method.md §3).
  const std::set<std::string> declines_at_default[] = {
      {}, {"2.2", "2.8", "4.1"}, {}, {"2.2", "4.1"}};
  std::printf("| example | n | m | condition | residual condition | CareBySchur | "
              "CareByEigenvectors | CareByNewtonKleinman | CareByChord |\n");
  int answers = 0;
  double residual_share[4] = {}, error_share[4] = {};  // the largest fraction of a bound used
  for (const ExampleRun& run : runs) {
    std::printf("%s\n", TableRow(run).c_str());
    for (std::size_t r = 0; r < run.outcomes.size(); ++r) {
      const Outcome& o = run.outcomes[r];
      if (o.answered) {
        ++answers;
        EXPECT_EQ(Judge(run, kRoutes[r], o), "");
        residual_share[r] =
            std::max(residual_share[r], o.residual / ResidualBound(run, kRoutes[r]));
        if (run.reference) {
          error_share[r] = std::max(
              error_share[r], o.error / testing::CarexErrorBound(run.conditioning, o.residual));
        }
      } else if (run.example.default_parameter) {
        EXPECT_EQ(declines_at_default[r].count(run.example.name), 1u)
            << RouteName(kRoutes[r]) << " declines " << run.example.name << ": " << o.declined;
      }
    }
  }
  std::printf("%d answers of %zu\n", answers, 4 * runs.size());
  for (std::size_t r = 0; r < 4; ++r) {
    std::printf("%s: residuals within %.2g, errors within %.2g of their bounds\n",
                RouteName(kRoutes[r]), residual_share[r], error_share[r]);
  }
}

TEST(Carex, JudgeRejectsWrongAnswers) {
  // The anti-stabilizing solution of 1.1 (minus the stabilizing one of A -> -A) solves the
  // equation to round-off: only its closed loop gives it away.
  CarexExample e = testing::GenerateCarex(1, 1);
  ExampleRun run = RunExample(e, 1);
  Outcome wrong;
  wrong.answered = true;
  wrong.S = -CareBySchur(-e.A, e.B, e.Q, e.R).S;
  wrong.residual = testing::CarexLongDoubleResidual(e, wrong.S);
  EXPECT_LT(wrong.residual, 1e-14);
  EXPECT_NE(Judge(run, Route::kSchur, wrong).find("closed loop not stable"), std::string::npos);
  // The known solution of 1.2 changed by 1e-10 of itself: a residual above the bound.
  e = testing::GenerateCarex(1, 2);
  run = RunExample(e, 1);
  wrong.S = *e.X * (1 + 1e-10);
  wrong.residual = testing::CarexLongDoubleResidual(e, wrong.S);
  wrong.error = 1e-10;
  EXPECT_NE(Judge(run, Route::kSchur, wrong).find("relative residual"), std::string::npos);
  // The Schur answer of 3.2 against a reference 1e-11 off: an error above the bound.
  e = testing::GenerateCarex(3, 2);
  run = RunExample(e, 1);
  Outcome schur = run.outcomes[0];
  ASSERT_EQ(Judge(run, Route::kSchur, schur), "");
  run.reference = *run.reference * (1 + 1e-11);
  schur.error = (schur.S - *run.reference).norm() / run.reference->norm();
  EXPECT_NE(Judge(run, Route::kSchur, schur).find("relative error"), std::string::npos);
}

}  // namespace
}  // namespace halfcar
