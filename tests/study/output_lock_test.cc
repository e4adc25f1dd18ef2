#include "study/output_lock.h"

#include <unistd.h>

#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "base/errors.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

fs::path FreshDir() {
  const fs::path dir = fs::temp_directory_path() / ("halfcar_lock_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(OutputDirectoryLock, ASecondHolderIsRefusedWithTheFirstOnesPid) {
  const fs::path dir = FreshDir();
  std::optional<OutputDirectoryLock> first(std::in_place, dir.string());
  // flock belongs to the open file, so a second open in this same process conflicts just as
  // another process does.
  try {
    OutputDirectoryLock second(dir.string());
    FAIL() << "the second lock was granted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(dir.string() + ": in use by another halfcar run (pid " +
                                std::to_string(::getpid()) + " on ",
                            0),
              0u)
        << message;
    EXPECT_NE(message.find("); wait for it to finish or choose another output folder"), std::string::npos);
  }
  first.reset();  // released: the directory is free again
  EXPECT_NO_THROW(OutputDirectoryLock again(dir.string()));
}

TEST(OutputDirectoryLock, AnUncreatableLockFileIsAnInputError) {
  EXPECT_THROW(OutputDirectoryLock("/nonexistent_dir_halfcar/out"), InputError);
}

}  // namespace
}  // namespace halfcar
