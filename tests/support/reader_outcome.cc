#include "support/reader_outcome.h"

#include <algorithm>
#include <exception>
#include <sstream>

#include "base/errors.h"
#include "fitting/loop_data.h"
#include "report/documents.h"
#include "spec/fit_spec.h"
#include "spec/json_reader.h"
#include "spec/study_spec.h"

namespace halfcar::testing {

namespace {

void Read(InputReader reader, std::string_view text, const std::string& base_dir) {
  if (reader == InputReader::kLoopCsv) {
    std::istringstream in{std::string(text)};
    ParseLoopCsv(in, "loop.csv", LoopColumns{});
    return;
  }
  const nlohmann::json document = ParseJsonText(text, "input.json");
  switch (reader) {
    case InputReader::kDesign:
      EvaluateDocument(document, base_dir);
      return;
    case InputReader::kStudy:
      ParseStudySpec(document, base_dir);
      return;
    case InputReader::kFit:
      ReadLoops(ParseFitSpec(document, base_dir));
      return;
    case InputReader::kLoopCsv:
      return;
  }
}

}  // namespace

ReaderOutcome ReadLikeTheCli(InputReader reader, std::string_view text,
                             const std::string& base_dir) {
  // The same classification as src/cli/main.cc.
  try {
    Read(reader, text, base_dir);
    return {0, ""};
  } catch (const InputError& e) {
    return {2, e.what()};
  } catch (const SolverError& e) {
    return {3, e.what()};
  } catch (const std::exception& e) {
    return {1, std::string("internal error: ") + e.what()};
  }
}

std::string ContractViolation(const ReaderOutcome& outcome) {
  if (outcome.exit_code == 0) return "";
  if (outcome.exit_code != 2 && outcome.exit_code != 3) {
    return "exit " + std::to_string(outcome.exit_code) + ": " + outcome.message;
  }
  if (outcome.message.empty()) return "exit " + std::to_string(outcome.exit_code) + " without a message";
  const auto lines = 1 + std::count(outcome.message.begin(), outcome.message.end(), '\n');
  if (lines > 3) return std::to_string(lines) + " lines: " + outcome.message;
  return "";
}

}  // namespace halfcar::testing
