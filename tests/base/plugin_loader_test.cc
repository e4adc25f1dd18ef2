// The plugin loader against the build's own SLICOT plugin, a missing file and files that are
// no plugin of this version. OpenPlugin is not cached, so each case opens afresh.
#include "base/plugin_loader.h"

#include <dlfcn.h>
#include <stdlib.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "control/slicot_plugin_abi.h"
#include "support/study_builders.h"

// The hook the installed package config generates for a program built against an installed
// tree (base/plugin_loader.h), here pointing wherever a test sets it ("": nowhere).
namespace {
std::string installed_plugin_dir;
}  // namespace
extern "C" const char* halfcar_installed_plugin_dir() { return installed_plugin_dir.c_str(); }

namespace halfcar {
namespace {

namespace fs = std::filesystem;

// HALFCAR_PLUGIN_DIR set for the lifetime of the object.
class PluginDir {
 public:
  explicit PluginDir(const fs::path& dir) { ::setenv("HALFCAR_PLUGIN_DIR", dir.c_str(), 1); }
  ~PluginDir() { ::unsetenv("HALFCAR_PLUGIN_DIR"); }
};

OpenedPlugin OpenSlicot(const std::string& abi = HALFCAR_SLICOT_ABI,
                        const std::vector<std::string>& entry_points = {"halfcar_slicot_sb02md"}) {
  return OpenPlugin("halfcar_slicot.so", "the SLICOT plugin", "halfcar_slicot_abi", abi,
                    entry_points);
}

TEST(PluginLoader, TheBuildTreeIsSearchedFirstForAnExecutableInIt) {
  const std::vector<fs::path> candidates = PluginCandidates("halfcar_slicot.so");
  ASSERT_GE(candidates.size(), 3u);
  EXPECT_EQ(candidates.front(), fs::path(HALFCAR_TEST_PLUGIN_DIR) / "halfcar_slicot.so");
  const OpenedPlugin plugin = OpenSlicot();
  ASSERT_NE(plugin.handle, nullptr) << plugin.error;
  EXPECT_TRUE(plugin.error.empty());
  EXPECT_NE(plugin.Symbol("halfcar_slicot_sb02md"), nullptr);
  // Opened locally: SLICOT's own symbols do not join the process's global scope.
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "sb02md_"), nullptr);
  EXPECT_EQ(plugin.Symbol("no_such_symbol"), nullptr);
}

TEST(PluginLoader, TheInstallationTheProgramWasBuiltAgainstComesNext) {
  const std::vector<fs::path> without = PluginCandidates("halfcar_slicot.so");
  installed_plugin_dir = "/scratch/prefix/lib/halfcar";
  const std::vector<fs::path> with = PluginCandidates("halfcar_slicot.so");
  installed_plugin_dir.clear();
  ASSERT_EQ(with.size(), without.size() + 1);
  EXPECT_EQ(with[0], without[0]);  // this executable lives in the build tree
  EXPECT_EQ(with[1], fs::path("/scratch/prefix/lib/halfcar/halfcar_slicot.so"));
  EXPECT_TRUE(std::equal(with.begin() + 2, with.end(), without.begin() + 1));
  // The environment still overrides it.
  const fs::path dir = testing::FreshDir("plugin_loader_hook_env");
  const PluginDir env(dir);
  installed_plugin_dir = "/scratch/prefix/lib/halfcar";
  EXPECT_EQ(PluginCandidates("halfcar_slicot.so"),
            std::vector<fs::path>{dir / "halfcar_slicot.so"});
  installed_plugin_dir.clear();
}

TEST(PluginLoader, TheDirectoryInTheEnvironmentIsTheOnlyPlaceLookedIn) {
  const fs::path dir = testing::FreshDir("plugin_loader_env");
  const PluginDir env(dir);
  EXPECT_EQ(PluginCandidates("halfcar_slicot.so"),
            std::vector<fs::path>{dir / "halfcar_slicot.so"});
  const OpenedPlugin missing = OpenSlicot();
  EXPECT_EQ(missing.handle, nullptr);
  EXPECT_EQ(missing.error, "the SLICOT plugin halfcar_slicot.so is not installed (looked for " +
                               (dir / "halfcar_slicot.so").string() +
                               "); reinstall halfcar or set HALFCAR_PLUGIN_DIR to its directory");
  fs::copy_file(fs::path(HALFCAR_TEST_PLUGIN_DIR) / "halfcar_slicot.so", dir / "halfcar_slicot.so");
  const OpenedPlugin found = OpenSlicot();
  EXPECT_NE(found.handle, nullptr) << found.error;
}

TEST(PluginLoader, AFileThatIsNoPluginOfThisVersionIsRefusedAsSuch) {
  const fs::path dir = testing::FreshDir("plugin_loader_bad");
  const PluginDir env(dir);
  std::ofstream(dir / "halfcar_slicot.so") << "not a shared object";
  const OpenedPlugin garbage = OpenSlicot();
  EXPECT_EQ(garbage.handle, nullptr);
  EXPECT_EQ(garbage.error.rfind("cannot load the SLICOT plugin " +
                                    (dir / "halfcar_slicot.so").string() + ": ",
                                0),
            0u)
      << garbage.error;
  // A real plugin, but another one's interface (or another version's).
  fs::remove(dir / "halfcar_slicot.so");
  fs::copy_file(fs::path(HALFCAR_TEST_PLUGIN_DIR) / "halfcar_slicot.so", dir / "halfcar_slicot.so");
  const OpenedPlugin other = OpenSlicot("halfcar-slicot-abi-0");
  EXPECT_EQ(other.handle, nullptr);
  EXPECT_EQ(other.error, "the SLICOT plugin " + (dir / "halfcar_slicot.so").string() +
                             " is not halfcar-slicot-abi-0 (built from another version of "
                             "halfcar); reinstall halfcar");
  // The right interface without an entry point the host needs, named with the file.
  const OpenedPlugin no_entry = OpenSlicot(HALFCAR_SLICOT_ABI, {"halfcar_slicot_sb02md", "sb99zz"});
  EXPECT_EQ(no_entry.handle, nullptr);
  EXPECT_EQ(no_entry.error, "the SLICOT plugin " + (dir / "halfcar_slicot.so").string() +
                                " has no sb99zz; reinstall halfcar");
  const OpenedPlugin no_version =
      OpenPlugin("halfcar_slicot.so", "the SLICOT plugin", "halfcar_nsga2_abi", "x", {});
  EXPECT_EQ(no_version.handle, nullptr);
  EXPECT_NE(no_version.error.find("is not x (built from another version"), std::string::npos);
}

}  // namespace
}  // namespace halfcar
