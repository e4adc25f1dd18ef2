#pragma once
// Shared utilities of the CLI-level fitting tests: temporary directories, CSV writing, running
// the halfcar executable.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli/cli_runner.h"
#include "fitting/loop_data.h"

namespace halfcar::testing {

inline std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("halfcar_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void WriteCsv(const LoopData& loop, const std::filesystem::path& file) {
  std::ofstream out(file);
  out.precision(12);
  out << "time,stroke,load\n";
  for (size_t i = 0; i < loop.size(); ++i)
    out << loop.time[i] << "," << loop.displacement[i] << "," << loop.force[i] << "\n";
}

// The CLI, stderr merged into stdout.
inline halfcar::testing::MergedCliResult Run(const std::string& arguments) {
  return halfcar::testing::RunHalfcarMerged(arguments);
}

}  // namespace halfcar::testing
