// main() of the C++ test executables (all but cluster_executor_test, which runs under mpirun
// with a main of its own): GoogleTest in a scratch directory of its own.
//
// The tests make temporary files and directories under temp_directory_path(), often per
// process (halfcar_study_test_<pid>, ...), and so do the halfcar processes they start. Left
// in /tmp, every run of the suite added a few hundred of them (about 4 GB after a few dozen
// runs). Here TMPDIR points to a fresh <temp>/halfcar_test_XXXXXX for the test and every
// process it starts, and the directory is removed when all its tests passed; after a failure
// it stays for a look, and its path is printed.
#include <stdlib.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  ::testing::InitGoogleTest(&argc, argv);
  std::error_code ec;
  std::string pattern = (fs::temp_directory_path(ec) / "halfcar_test_XXXXXX").string();
  const bool own = !ec && ::mkdtemp(pattern.data()) != nullptr;
  const fs::path scratch = pattern;
  if (own) ::setenv("TMPDIR", scratch.c_str(), 1);
  const int status = RUN_ALL_TESTS();
  if (own) {
    if (status == 0) fs::remove_all(scratch, ec);
    if (status != 0 || ec) std::cerr << "test files kept in " << scratch.string() << "\n";
  }
  return status;
}
