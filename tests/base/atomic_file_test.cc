// Whole files or none: WriteFileAtomically and the piecewise AtomicFileWriter.
#include "base/atomic_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "support/study_builders.h"

namespace halfcar {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(AtomicFileWriter, NothingAppearsUntilCommitThenTheWholeText) {
  const fs::path dir = testing::FreshDir("atomic_writer");
  const fs::path file = dir / "sub" / "table.csv";
  std::ofstream(dir / "old.csv") << "old";
  AtomicFileWriter writer(file.string());
  std::string expected;
  for (int i = 0; i < 100000; ++i) {
    const std::string line = std::to_string(i) + ",x\n";
    writer.Append(line);
    expected += line;
  }
  EXPECT_FALSE(fs::exists(file));
  EXPECT_TRUE(fs::exists(file.string() + ".partial"));
  writer.Commit();
  EXPECT_EQ(Read(file), expected);
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
}

TEST(AtomicFileWriter, AWriterLeftWithoutCommitLeavesTheTargetAsItWas) {
  const fs::path dir = testing::FreshDir("atomic_abandoned");
  const fs::path file = dir / "table.csv";
  std::ofstream(file) << "before";
  try {
    AtomicFileWriter writer(file.string());
    writer.Append("half of a tab");
    throw std::runtime_error("a row failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(Read(file), "before");
  EXPECT_FALSE(fs::exists(file.string() + ".partial"));
}

TEST(AtomicFileWriter, AFileThatCannotBeWrittenIsAnInputErrorNamingIt) {
  const fs::path dir = testing::FreshDir("atomic_unwritable");
  std::ofstream(dir / "plain") << "a file, not a directory";
  const std::string file = (dir / "plain" / "table.csv").string();
  try {
    AtomicFileWriter writer(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file + ": cannot create directory", 0), 0u) << e.what();
  }
  // A full disk shows at the commit: /dev/full takes the open and fails every write.
  if (fs::exists("/dev/full")) {
    const fs::path link = dir / "full";
    fs::create_symlink("/dev/full", link.string() + ".partial");
    AtomicFileWriter writer(link.string());
    writer.Append(std::string(1 << 16, 'x'));
    EXPECT_THROW(writer.Commit(), InputError);
    EXPECT_FALSE(fs::exists(link));
  }
}

}  // namespace
}  // namespace halfcar
