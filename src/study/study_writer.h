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
#include "study/design_evaluator.h"
#include "study/optimize_study.h"
#include "study/study_problem.h"
#include "study/sweep_study.h"

namespace halfcar {

class StudyWriter {
 public:
  // `plots`: queue the figures for DrawPlots, in `format` (<stem>.png or <stem>.svg).
  StudyWriter(const StudySpec& spec, const StudyProblem& problem,
              const DesignEvaluator& evaluator, std::filesystem::path dir, bool plots,
              FigureFormat format = FigureFormat::kPng);

  // evaluations.csv: one row per evaluation, every metric, status, reason, wall time, source.
  // Rows are added in row order (DesignEvaluator::TakeRecords), written as they come, and the
  // file appears whole when WriteEvaluations commits it (once, before DrawPlots: the Pareto
  // figure plots every evaluation from it).
  void AddEvaluations(const std::vector<EvaluationRecord>& records);
  void WriteEvaluations();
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
  // summary.json.
  void WriteSummary(const nlohmann::json& summary);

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
  bool evaluations_written_ = false;
  std::vector<SweepFigureCells> sweep_cells_;  // one per spec_.figures entry
};

}  // namespace halfcar
