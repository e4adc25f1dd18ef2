#pragma once
// A plugin directory holding every plugin of the build but one, for tests of what a command
// does when exactly that plugin is missing (HALFCAR_PLUGIN_DIR pointed at it).
#include <filesystem>
#include <string>

namespace halfcar::testing {

// `dir` created and filled with the build's plugins (next to `halfcar_binary`'s build tree,
// <build>/lib/halfcar) except `missing` ("halfcar_ipopt.so", say; "" keeps them all).
inline std::filesystem::path PluginDirWithout(const std::filesystem::path& dir,
                                              const std::string& missing,
                                              const std::filesystem::path& halfcar_binary) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const fs::path built = halfcar_binary.parent_path().parent_path() / "lib" / "halfcar";
  for (const fs::directory_entry& entry : fs::directory_iterator(built)) {
    const std::string name = entry.path().filename().string();
    if (name != missing && entry.path().extension() == ".so") {
      fs::copy_file(entry.path(), dir / name, fs::copy_options::overwrite_existing);
    }
  }
  return dir;
}

}  // namespace halfcar::testing
