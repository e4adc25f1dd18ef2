#include "study/study_runner.h"

#include <chrono>
#include <filesystem>

#include "base/errors.h"
#include "base/parallel_for.h"
#include "base/version.h"
#include "control/slicot.h"
#include "optimization/optimizer.h"
#include "report/chart_library.h"
#include "study/base_design.h"
#include "study/correction.h"
#include "study/design_evaluator.h"
#include "study/evaluation_store.h"
#include "study/optimize_study.h"
#include "study/output_lock.h"
#include "study/pareto_study.h"
#include "study/study_problem.h"
#include "study/study_report.h"
#include "study/study_writer.h"
#include "study/sweep_study.h"
#include "study/verification.h"

namespace halfcar {

std::string DefaultOutputDirectory(const StudySpec& spec) {
  return (std::filesystem::path("results") / spec.name).string();
}

RunResult RunStudy(const StudySpec& spec, const RunOptions& options) {
  namespace fs = std::filesystem;
  const auto start = std::chrono::steady_clock::now();
  // Every plugin the study can need, before any file: a design must not fail (and be stored
  // as failed) because halfcar is incompletely installed.
  slicot::RequirePlugin();
  if (spec.kind == StudyKind::kPareto) RequireParetoMethod(spec.pareto);
  if (spec.kind == StudyKind::kOptimize) RequireOptimizer(spec.optimizer);
  if (options.report) RequireChartLibrary();
  const fs::path dir = options.out_dir.empty() ? fs::path(DefaultOutputDirectory(spec))
                                               : fs::path(options.out_dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) {
    throw InputError("the output directory " + dir.string() + " cannot be created (" +
                     ec.message() + ")");
  }
  const OutputDirectoryLock lock(dir.string());
  EvaluationStore store((dir / "evaluations.sqlite").string());
  std::vector<std::string> store_warnings;
  if (!store.recovery().empty()) {
    store_warnings.push_back("evaluations.sqlite: " + store.recovery());
  }
  const long stored_before = store.Count();
  const int threads = options.threads > 0 ? options.threads
                      : spec.threads > 0  ? spec.threads
                                          : HardwareThreads();

  DesignEvaluator evaluator(std::make_shared<const StudyDesigns>(StudyDesigns::Of(spec)), &store);
  evaluator.SetExecutor(options.executor);
  if (spec.for_each) evaluator.SetFixed({spec.for_each->values.front()});
  const StudyProblem problem = MakeStudyProblem(spec, evaluator, threads);

  StudyWriter writer(spec, problem, evaluator, dir, options.plots, options.plot_format);
  nlohmann::json summary = {{"name", spec.name}, {"kind", ToString(spec.kind)}};
  // The designs the study reports, for the verification; with verify.correct, the corrected
  // runs' designs.
  std::vector<ReportedDesign> reported;
  const bool correct = spec.verify && spec.verify->correct;
  const auto report_corrected = [&](const std::vector<CorrectedRun>& corrected) {
    summary["correction"] = writer.WriteCorrection(corrected);
    reported = CorrectedDesigns(spec, problem, corrected);
  };
  switch (spec.kind) {
    case StudyKind::kSweep: {
      const SweepStudyResult sweep = RunSweepStudy(
          spec, problem, evaluator, store, threads, writer.RoadPsdWanted(), options.progress,
          [&writer](const std::vector<EvaluationRecord>& rows) {
            writer.AddSweepRows(rows);
            writer.AddEvaluations(rows);
          });
      summary.update(writer.WriteSweep(sweep));
      reported = ReportedDesigns(spec, problem, &sweep, nullptr, nullptr);
      break;
    }
    case StudyKind::kOptimize: {
      const OptimizeStudyResult optimum = RunOptimizeStudy(spec, problem, evaluator, options.progress);
      summary.update(writer.WriteOptimize(optimum));
      if (correct) {
        report_corrected(CorrectOptimizeStudy(spec, problem, evaluator, store, optimum, options.progress,
                                              options.executor, threads));
      } else {
        reported = ReportedDesigns(spec, problem, nullptr, &optimum, nullptr);
      }
      break;
    }
    case StudyKind::kPareto: {
      const ParetoResult front = RunParetoStudy(spec, problem, options.progress);
      summary.update(writer.WritePareto(front));
      if (correct) {
        report_corrected(CorrectParetoStudy(spec, problem, evaluator, store, front, options.progress,
                                            options.executor, threads));
      } else {
        reported = ReportedDesigns(spec, problem, nullptr, nullptr, &front);
      }
      break;
    }
  }
  std::vector<std::string> verification_warnings;
  if (spec.verify) {
    const VerificationResult verification = VerifyDesigns(
        spec, *spec.verify, evaluator, problem, reported, store, options.progress, options.executor, threads);
    summary["verification"] = writer.WriteVerification(verification);
    verification_warnings = VerificationWarnings(*spec.verify, verification);
  }
  writer.AddEvaluations(evaluator.TakeRecords());
  const StudyWriter::Feasibility feasibility = writer.Finish();
  summary.update(feasibility.summary);
  writer.WriteEvaluations();
  writer.DrawPlots(threads);  // after evaluations.csv, which the Pareto figure plots

  RunResult result;
  result.feasible = feasibility.feasible;
  result.infeasibility = feasibility.message;
  result.evaluations = evaluator.rows();
  result.computed = evaluator.computed();
  result.from_store = evaluator.from_store();
  result.repeated = evaluator.repeated();
  result.failed = evaluator.failed();
  result.warnings = problem.warnings;
  result.warnings.insert(result.warnings.end(), writer.warnings().begin(), writer.warnings().end());
  result.warnings.insert(result.warnings.end(), verification_warnings.begin(), verification_warnings.end());
  if (store.damaged_records() > 0) {
    store_warnings.push_back("evaluations.sqlite: " + std::to_string(store.damaged_records()) +
                             " stored records failed their checksum and were recomputed");
  }
  result.warnings.insert(result.warnings.begin(), store_warnings.begin(), store_warnings.end());
  summary["evaluations"] = {{"requested", result.evaluations},
                            {"computed", result.computed},
                            {"from_store", result.from_store},
                            {"repeated", result.repeated},
                            {"failed", result.failed},
                            {"store", {{"file", "evaluations.sqlite"},
                                       {"records_before", stored_before},
                                       {"records_after", store.Count()}}}};
  // How the run was spread (like the wall time, not part of the results).
  summary["parallel"] = {
      {"ranks", options.executor ? options.executor->ranks() : 1},
      {"threads_per_rank", options.executor ? options.executor->threads_per_rank() : threads}};
  summary["wall_time"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary["units"] = writer.Units();
  summary["warnings"] = result.warnings;
  summary["study"] = spec.document;
  summary["version"] = kVersion;
  summary["base"] = BaseDesignSummary(spec, problem, evaluator);
  writer.WriteSummary(summary);
  if (options.report) WriteStudyReport(dir);
  result.summary = summary;
  return result;
}

}  // namespace halfcar
