// halfcar compare SPEC_OR_RESULT... [--csv FILE]
#include <iostream>

#include "base/errors.h"
#include "cli/command.h"
#include "report/comparison.h"

namespace halfcar {

namespace {
struct CompareOptions {
  std::vector<std::string> inputs;
  std::string csv_file;
};
}  // namespace

Command RegisterCompareCommand(CLI::App& parent) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* app = parent.add_subcommand(
      "compare",
      "Designs side by side: ISO 2631-1 comfort at every place, body heave acceleration, "
      "dynamic load coefficients, working space, rms strokes, tyre deflections and control "
      "forces of each, with the change in percent against the first. Each input is a design "
      "spec (evaluated), an evaluate or simulate result (simulate: its Monte Carlo values) or "
      "a study's results folder (its best_design.json). Markdown on stdout.");
  app->add_option("inputs", options->inputs,
                  "two or more design specs, result files or study results folders")
      ->required();
  app->add_option("--csv", options->csv_file,
                  "also write the table as CSV (output, label, unit, values, changes [%])");
  return {app, [options]() {
            if (options->inputs.size() < 2) {
              throw InputError("inputs: " + std::to_string(options->inputs.size()) +
                               " is not allowed (expected two or more designs to compare)");
            }
            std::vector<nlohmann::json> documents;
            for (const std::string& input : options->inputs) documents.push_back(ComparableFile(input));
            const std::vector<ComparisonRow> rows = CompareMeasures(documents);
            if (!options->csv_file.empty()) WriteCsv(options->csv_file, ComparisonCsv(options->inputs, rows));
            std::cout << ComparisonMarkdown(options->inputs, rows);
            return 0;
          }};
}

}  // namespace halfcar
