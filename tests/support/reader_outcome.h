#pragma once
// What the CLI makes of an input text, in process: the exit code it would return and the
// message it would print. Shared by the libFuzzer targets under fuzz/ and the deterministic
// mutation test (tests/spec/spec_mutation_test.cc), so both hold every reader to the same
// contract: exit 0, 2 (bad input) or 3 (numerical failure), with one to three lines of text.
#include <string>
#include <string_view>

namespace halfcar::testing {

enum class InputReader {
  kDesign,   // a design spec, read and evaluated as `halfcar evaluate` does
  kStudy,    // a study spec, read and validated as `halfcar run` does before it runs
  kFit,      // a fit spec with its loop files, read as `halfcar fit` does before it fits
  kLoopCsv,  // one measured-loop CSV file
};

struct ReaderOutcome {
  int exit_code = 0;    // 0, 2 (InputError), 3 (SolverError), 1 (anything else: a defect)
  std::string message;  // the error text ("" on success)
};

// `base_dir`: where the input's relative file references resolve (the shipped studies/).
ReaderOutcome ReadLikeTheCli(InputReader reader, std::string_view text,
                             const std::string& base_dir);

// "" when `outcome` is one the CLI may give; otherwise what is wrong with it.
std::string ContractViolation(const ReaderOutcome& outcome);

}  // namespace halfcar::testing
