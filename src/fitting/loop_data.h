#pragma once
// Measured force–displacement loops: reading and checking a test-rig CSV file.
//
// Format: one header line naming the columns, then one sample per line, cells separated by
// commas (surrounding blanks ignored). Blank lines and lines starting with '#' are skipped.
// Columns are SI: time [s], displacement [m], force [N]; other columns are ignored.
#include <istream>
#include <string>
#include <vector>

namespace halfcar {

// Names of the columns holding time, displacement and force.
struct LoopColumns {
  std::string time = "t";
  std::string displacement = "x";
  std::string force = "F";
};

struct LoopData {
  std::string source;                 // file name used in messages and reports
  std::vector<double> time;           // [s], strictly increasing
  std::vector<double> displacement;   // [m] suspension deflection x
  std::vector<double> force;          // [N] measured restoring force

  size_t size() const { return time.size(); }
};

// Fewest samples accepted in a loop; fewer cannot resolve a hysteresis cycle.
inline constexpr size_t kMinLoopSamples = 20;
// Most samples accepted: a few cycles at 1 kHz are 10^4; beyond 10^6 the file is a whole
// recording, read to fail early instead of fitting for hours.
inline constexpr size_t kMaxLoopSamples = 1000000;

// Parses CSV text. `source` names the input in errors, which read
//   loop1.csv:17:3: "abc" is not allowed (expected a finite number in column "F")
// Checks: header has the named columns, every row has all cells, every needed cell is a
// finite number, time strictly increases, and the displacement covers at least one full
// cycle (out and back, see CountDisplacementReversals) in kMinLoopSamples to kMaxLoopSamples
// samples.
LoopData ParseLoopCsv(std::istream& in, const std::string& source, const LoopColumns& columns);

// Opens `file` and parses it; a missing file is an InputError naming it.
LoopData ReadLoopCsv(const std::string& file, const LoopColumns& columns);

// Number of direction reversals of the displacement, counting a reversal only once the
// displacement has retreated from its running extreme by `fraction` of its total range (so
// sensor noise does not count). A closed loop needs at least 2.
int CountDisplacementReversals(const std::vector<double>& displacement, double fraction = 0.1);

}  // namespace halfcar
