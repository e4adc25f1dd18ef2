// halfcar outputs [--format markdown|json] [--command evaluate|simulate]
#include <iostream>

#include "cli/command.h"
#include "report/output_reference.h"
#include "solver/output_table.h"

namespace halfcar {

namespace {
struct OutputsOptions {
  std::string format = "markdown";
  std::string command = "evaluate";
};
}  // namespace

Command RegisterOutputsCommand(CLI::App& parent) {
  auto options = std::make_shared<OutputsOptions>();
  CLI::App* app = parent.add_subcommand(
      "outputs",
      "List every output of evaluate and simulate: its JSON Pointer in the result documents "
      "(<axle> is front or rear, <place> cg or a body point, <point> a body point), unit, "
      "meaning and whether it has an exact derivative. Any number among them is a study "
      "metric.");
  app->add_option("--format", options->format, "markdown (a table) or json (one object per output)")
      ->check(CLI::IsMember({"markdown", "json"}));
  app->add_option("--command", options->command,
                  "with --format markdown: the outputs of evaluate or of simulate")
      ->check(CLI::IsMember({"evaluate", "simulate"}));
  return {app, [options]() {
            if (options->format == "json") {
              std::cout << OutputTableToJson().dump(1) << "\n";
            } else {
              std::cout << OutputTableMarkdown(options->command == "evaluate" ? kEvaluate
                                                                             : kSimulate);
            }
            return 0;
          }};
}

}  // namespace halfcar
