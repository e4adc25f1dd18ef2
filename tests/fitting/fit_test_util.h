#pragma once
// Shared utilities of the CLI-level fitting tests: temporary directories, CSV writing, running
// the halfcar executable.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "fitting/loop_data.h"

namespace halfcar::fitting::testing {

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

struct RunResult {
  int exit_code = -1;
  std::string output;  // stderr and stdout together
};

inline RunResult Run(const std::string& arguments) {
  RunResult r;
  const std::string command = std::string(HALFCAR_BINARY) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (pipe && fgets(buffer, sizeof buffer, pipe)) r.output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace halfcar::fitting::testing
