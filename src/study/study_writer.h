#pragma once
// Everything a study run leaves in its output directory, from the runners' results: CSV
// tables, gnuplot figures, best_design.json and the parts of summary.json. Every file is
// written atomically; a figure gnuplot cannot draw becomes a warning, its CSV stands.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimization/optimizer.h"
#include "report/csv_table.h"
#include "report/plots.h"
#include "spec/study_spec.h"
#include "study/correction.h"
#include "study/design_evaluator.h"
#include "study/optimize_study.h"
#include "study/study_problem.h"
#include "study/sweep_study.h"
#include "study/verification.h"

namespace halfcar {

class StudyWriter {
 public:
  // `plots`: queue the figures for DrawPlots, in `format` (<stem>.png or <stem>.svg).
  StudyWriter(const StudySpec& spec, const StudyProblem& problem,
              const DesignEvaluator& evaluator, std::filesystem::path dir, bool plots,
              FigureFormat format = FigureFormat::kPng);

  // evaluations.csv: one row per evaluation, every metric (labels as their text), `feasible`
  // (studies with constraints), status, reason, wall time, source. Rows are added in row order
  // (DesignEvaluator::TakeRecords), written as they come, and the file appears whole when
  // WriteEvaluations commits it (once, before DrawPlots: the Pareto figure plots every
  // evaluation from it), with evaluations_units.csv beside it: each column's SI unit.
  void AddEvaluations(const std::vector<EvaluationRecord>& records);
  void WriteEvaluations();
  // Once every row is added: whether the study found a design meeting its constraints (an
  // optimize study: every run), with the summary entries saying so ("feasible", and without
  // one "infeasible": the least violation and where), best_design.json of a sweep or Pareto
  // study that found none (the least infeasible row, marked), and the Pareto figure, whose
  // axes span the feasible evaluations.
  struct Feasibility {
    bool feasible = true;
    std::string message;  // without a feasible design: one line saying so, with the violation
    nlohmann::json summary;
  };
  Feasibility Finish();
  // A sweep's rows in sweep order, for its figures (what they plot is kept, not the rows).
  void AddSweepRows(const std::vector<EvaluationRecord>& records);
  // The figures, Monte Carlo figures and best design of a sweep whose rows have been added;
  // returns its summary entries (sweep, figures, monte_carlo, best).
  nlohmann::json WriteSweep(const SweepStudyResult& result);
  // convergence.csv and its figure, best_design.json, and with for_each optimum.csv and its plots;
  // returns the summary entries (optimizer, result or runs).
  nlohmann::json WriteOptimize(const OptimizeStudyResult& result);
  // pareto.csv, pareto_knee.csv, the pareto figure (the first two objectives),
  // best_design.json (the knee); returns the summary entry (pareto).
  nlohmann::json WritePareto(const ParetoResult& result);
  // verification.csv (one row per verified design: its label, values and, for each compared
  // metric, "<metric> equivalent_linear", "band_limited_linear", "monte_carlo",
  // "monte_carlo_stderr", "nonlinear_estimate", "deviation", with a correction "bias", and
  // "agrees"; then agrees, realizations, status, reason,
  // wall_time, source) with verification_units.csv; the verified points on the Pareto figure
  // and on the sweep figures; returns summary.json's "verification" entry. Before Finish (which
  // queues the Pareto figure).
  nlohmann::json WriteVerification(const VerificationResult& result);
  // The correction of an optimize study's optimum (study.verify.correct): correction.csv (one
  // row per run and iterate: the values, and for each compared metric the equivalent-linear
  // value, the Monte Carlo value and standard error, the bias the iterate was optimized
  // with), best_design.json (without for_each: the corrected optimum, its feasibility judged
  // on the simulated values) beside linear_optimum.json (the linear optimum); returns
  // summary.json's "correction" entry. After WriteOptimize.
  nlohmann::json WriteCorrection(const std::vector<CorrectedRun>& runs);
  // summary.json.
  void WriteSummary(const nlohmann::json& summary);
  // summary.json's "units": {pointer: SI unit} of the study's variables and of every metric
  // with a unit (those its values, metrics and designs' outputs are named by).
  nlohmann::json Units() const;

  // Draws the figures the Write* calls have queued, up to `threads` gnuplot processes at a
  // time (threads <= 0: one per hardware thread); their warnings follow in queue order. The
  // paper's study has 12 figures, which drawn one after another were a quarter of its run.
  void DrawPlots(int threads);
  // Whether the sweep makes a road PSD figure (drawn again on every run, resumes included).
  bool RoadPsdWanted() const;
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  std::string File(const std::string& name) const { return (dir_ / name).string(); }
  // Queues figure <stem>.<format's extension> in the output directory.
  void Plot(const PlotSpec& plot, const std::string& stem);
  std::string FigureFile(const std::string& stem) const {
    return stem + "." + FileExtension(format_);
  }
  // A complete spec `halfcar evaluate` accepts, at these variable values and (for_each
  // studies) this for_each value.
  nlohmann::json DesignSpecAt(const std::vector<double>& values,
                              const std::vector<double>* fixed = nullptr) const;
  // best_design.json: the spec, and for a study with constraints whether the design meets
  // them ("feasible") and its largest scaled violation ("constraint_violation").
  void WriteBestDesign(const std::vector<double>& values, const ProblemEvaluation& evaluation,
                       const std::vector<double>* fixed = nullptr) const;
  // "feasible", "constraint_violation" and the violated constraints of an evaluation.
  nlohmann::json FeasibilityJson(const ProblemEvaluation& evaluation) const;
  // The violated constraints in words: "/rms/front/suspension_stroke = 0.0123 m above its
  // max 0.01 m (scaled violation 0.23)", joined by "; ".
  std::string ViolationText(const ProblemEvaluation& evaluation) const;
  void QueueParetoPlot();
  nlohmann::json ValuesJson(const std::vector<double>& values) const;
  nlohmann::json MetricsJson(const ProblemEvaluation& evaluation) const;
  nlohmann::json OptimizationJson(const OptimizationResult& result,
                                  const std::vector<double>* fixed = nullptr) const;
  // What a sweep figure plots: the value of its metric (NaN where the evaluation failed) at
  // each (x, series) point the rows have had so far.
  struct SweepFigureCells {
    size_t x = 0, series = 0;    // indices of the variables (series: none if past the last)
    std::vector<double> series_values;
    int metric = 0;
    std::map<std::pair<double, double>, double> value;
  };
  SweepFigureCells CellsOf(const SweepFigure& figure) const;
  void WriteSweepFigure(const SweepFigure& figure, const SweepFigureCells& cells);
  nlohmann::json WriteMonteCarloFigures(const MonteCarloPoints& points);

  const StudySpec& spec_;
  const StudyProblem& problem_;
  const DesignEvaluator& evaluator_;
  std::filesystem::path dir_;
  bool plots_;
  FigureFormat format_;
  std::vector<std::string> warnings_;
  struct QueuedPlot {
    PlotSpec plot;
    std::string file;  // full path
  };
  std::vector<QueuedPlot> queued_plots_;
  std::optional<CsvWriter> evaluations_;  // evaluations.csv, open from the first row on
  std::vector<std::string> evaluations_header_;
  bool evaluations_written_ = false;
  std::vector<SweepFigureCells> sweep_cells_;  // one per spec_.figures entry
  // Of the rows so far: whether one met the constraints, the one of least violation, and the
  // range of the first two objectives over the feasible ones (the Pareto figure's axes).
  bool any_feasible_ = false;
  std::optional<EvaluationRecord> least_violation_;
  double least_violation_value_ = 0;
  double range_[2][2] = {{0, 0}, {0, 0}};
  bool have_range_ = false;
  // An optimize study's runs that ended without a feasible design ("" for the single run, else
  // the for_each value's text), and the violations of their designs.
  std::vector<std::pair<std::string, std::string>> infeasible_runs_;
  bool wrote_best_ = false;  // best_design.json written
  std::optional<PlotSpec> pareto_plot_;
  bool verified_pareto_ = false;  // the Pareto figure draws verification.csv's points
  // The span of the verified points with their bars (the Pareto figure's axes include it).
  double verified_range_[2][2] = {{0, 0}, {0, 0}};
  bool have_verified_range_ = false;
  std::vector<std::string> verification_header_;  // verification.csv's columns (none: not written)
  // Column (1-based) of a verification.csv column; 0 if none.
  int VerificationColumn(const std::string& name) const;
};

}  // namespace halfcar
