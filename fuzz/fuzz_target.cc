// One libFuzzer target per input reader (HALFCAR_FUZZ_READER names it): every input must end
// as the CLI is allowed to end, exit 0, 2 or 3 with one to three lines, else the target
// aborts, which libFuzzer records as a crash. Built without -fsanitize=fuzzer, the same
// target replays a corpus (replay_main.cc): that is how ctest re-runs every committed input.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "support/reader_outcome.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace halfcar::testing;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const ReaderOutcome outcome =
      ReadLikeTheCli(InputReader::HALFCAR_FUZZ_READER, text, HALFCAR_STUDIES_DIR);
  const std::string violation = ContractViolation(outcome);
  if (!violation.empty()) {
    std::fprintf(stderr, "contract violated: %s\n", violation.c_str());
    std::abort();
  }
  return 0;
}
