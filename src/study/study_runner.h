#pragma once
// Runs a study (study_spec.h) into an output directory: sweep, optimize (optionally once per
// value of a for_each path) or Pareto front, with every evaluation kept in the directory's
// evaluation store so an interrupted run resumes without repeating any.
//
// Files written (all atomically): evaluations.csv, evaluations_units.csv, summary.json,
// evaluations.sqlite, and
//   sweep:    <figure>.csv/.gp/.png per figure
//   optimize: convergence.csv/.png, best_design.json (for_each: optimum.csv and plots of the
//             optimal variables and objective against the for_each value)
//   pareto:   pareto.csv, pareto_knee.csv, pareto.png, best_design.json (the knee)
// and report.html (study_report.h), last, from the files before it.
// (.svg instead of .png with RunOptions::plot_format kSvg).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/task_executor.h"
#include "report/gnuplot.h"
#include "spec/study_spec.h"

namespace halfcar {

struct RunOptions {
  std::string out_dir;   // created if missing; empty: DefaultOutputDirectory
  bool plots = true;     // run gnuplot
  FigureFormat plot_format = FigureFormat::kPng;
  bool progress = true;  // progress lines on stderr
  bool report = true;    // report.html (needs the charting library: report/chart_library.h)
  int threads = 0;       // parallel sweep evaluations; 0 = the study's `threads`
  // Where evaluations and simulations run (running MakeStudyTaskFunction, study_tasks.h),
  // e.g. over the ranks of an MPI job; null: on this process's `threads`.
  TaskExecutor* executor = nullptr;
};

struct RunResult {
  nlohmann::json summary;          // what summary.json holds
  long evaluations = 0;            // evaluations the study asked for (evaluations.csv rows)
  long computed = 0;               // designs computed in this run
  long from_store = 0;             // rows served from the store's records of earlier runs
  long repeated = 0;               // rows repeating a design an earlier row has
  long failed = 0;
  std::vector<std::string> warnings;  // e.g. plots that could not be drawn
  // Whether a design met the study's constraints (an optimize study: in every run); else why
  // not, one line with the least violation (the CLI exits with kExitInfeasible).
  bool feasible = true;
  std::string infeasibility;
};

// The output directory when RunOptions::out_dir is empty: results/<study name>.
std::string DefaultOutputDirectory(const StudySpec& spec);

// Throws InputError for metric pointers that do not resolve to numbers in the evaluate
// output of the study's first design (naming /study/objectives/0/metric, ...), and
// SolverError if that first design cannot be evaluated at all.
RunResult RunStudy(const StudySpec& spec, const RunOptions& options);

}  // namespace halfcar
