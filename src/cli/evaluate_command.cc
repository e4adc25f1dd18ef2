// halfcar evaluate SPEC [-o FILE]
#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "report/evaluation_report.h"
#include "report/result_writer.h"
#include "spec/design_spec.h"
#include "spec/json_reader.h"

namespace halfcar {

namespace {
struct EvaluateOptions {
  std::string spec_file;
  std::string output_file;
};
}  // namespace

Command RegisterEvaluateCommand(CLI::App& parent) {
  auto options = std::make_shared<EvaluateOptions>();
  CLI::App* app = parent.add_subcommand(
      "evaluate",
      "Equivalent-linear rms response of one design: Bouc-Wen springs statistically "
      "linearized, optimal preview LQR designed on the linear model, rms from the spectral "
      "decomposition of the road-step response, iterated to a fixed point. Writes JSON.");
  app->add_option("spec", options->spec_file, "design spec (JSON; see docs/spec.md)")
      ->required();
  app->add_option("-o,--output", options->output_file,
                  "write the result here instead of stdout (written atomically)");
  return {app, [options]() {
            const nlohmann::json spec = ReadJsonFile(options->spec_file);
            const std::string base =
                std::filesystem::path(options->spec_file).parent_path().string();
            // Blocks used by other commands may sit in the same file.
            const DesignSpec design = ParseDesignSpec(spec, base, {"monte_carlo", "name"});
            const EquivalentLinearSolution solution =
                SolveEquivalentLinearization(design.design, design.linearization);
            WriteJsonResult(EvaluationToJson(design.design, design.linearization, solution, spec),
                            options->output_file);
            return 0;
          }};
}

}  // namespace halfcar
