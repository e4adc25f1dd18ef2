#pragma once
// Runs the halfcar executable in a child shell and captures exit code, stdout and stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace halfcar::testing {

struct CliResult {
  int exit_code = -1;
  std::string out, err;
};

inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A name part no other call in any test process uses: the pid tells processes apart, the
// counter calls within one (also from several threads).
inline std::string UniqueTag() {
  static std::atomic<unsigned long> counter{0};
  return std::to_string(::getpid()) + "_" + std::to_string(counter++);
}

inline CliResult RunHalfcar(const std::string& args) {
  const auto dir = std::filesystem::temp_directory_path() / "halfcar_cli_test";
  std::filesystem::create_directories(dir);
  const std::string tag = UniqueTag();
  const std::string out = (dir / ("out_" + tag)).string(), err = (dir / ("err_" + tag)).string();
  const std::string cmd =
      std::string(HALFCAR_BINARY) + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadWholeFile(out);
  r.err = ReadWholeFile(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

// Runs the halfcar executable with stderr merged into stdout (for messages whose stream
// does not matter to the test).
struct MergedCliResult {
  int exit_code = -1;
  std::string output;  // stderr and stdout together
};

inline MergedCliResult RunHalfcarMerged(const std::string& arguments) {
  MergedCliResult r;
  const std::string command = std::string(HALFCAR_BINARY) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  char buffer[4096];
  while (pipe && fgets(buffer, sizeof buffer, pipe)) r.output += buffer;
  const int status = pipe ? pclose(pipe) : -1;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Writes `text` to a fresh temporary spec file and returns its path.
inline std::string WriteTempFile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "halfcar_cli_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / (std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace halfcar::testing
