// halfcar evaluate SPEC [-o FILE] [--gradient PTR ...] [--gradient-of OUTPUT ...]
#include <filesystem>
#include <iostream>

#include "cli/command.h"
#include "report/documents.h"
#include "report/result_writer.h"
#include "spec/json_reader.h"

namespace halfcar {

namespace {
struct EvaluateOptions {
  std::string spec_file;
  std::string output_file;
  std::vector<std::string> gradient;
  std::vector<std::string> gradient_of;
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
  app->add_option("--gradient", options->gradient,
                  "exact derivatives of every output with respect to this spec field, a JSON "
                  "Pointer such as /vehicle/front/damping (repeatable; \"all\": every "
                  "continuous field); adds \"gradient\": {output: {field: value}}")
      ->allow_extra_args(false);
  app->add_option("--gradient-of", options->gradient_of,
                  "only this output's derivatives, a JSON Pointer of the evaluate document such "
                  "as /comfort/cg/total_value (repeatable; the few outputs a study reads come "
                  "by the cheaper reduced route, docs/method.md section 9)")
      ->allow_extra_args(false);
  return {app, [options]() {
            const std::string base =
                std::filesystem::path(options->spec_file).parent_path().string();
            const nlohmann::json document = EvaluateDocument(
                ReadJsonFile(options->spec_file), base, options->gradient, "--gradient",
                options->gradient_of, "--gradient-of");
            WriteJsonResult(document, options->output_file);
            for (const auto& w : document["warnings"]) {
              std::cerr << "halfcar evaluate: warning: " << w.get<std::string>() << "\n";
            }
            return 0;
          }};
}

}  // namespace halfcar
