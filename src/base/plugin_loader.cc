#include "base/plugin_loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <sstream>
#include <system_error>

namespace halfcar {

std::filesystem::path LinkedObjectPath() {
  namespace fs = std::filesystem;
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&LinkedObjectPath), &info) == 0 || info.dli_fname == nullptr ||
      *info.dli_fname == '\0') {
    return {};
  }
  std::error_code ec;
  fs::path self = fs::canonical(fs::path(info.dli_fname), ec);
  return ec ? fs::path(info.dli_fname) : self;
}

std::vector<std::filesystem::path> PluginCandidates(const std::string& file_name) {
  namespace fs = std::filesystem;
  if (const char* dir = std::getenv("HALFCAR_PLUGIN_DIR"); dir != nullptr && *dir != '\0') {
    return {fs::path(dir) / file_name};
  }
  const fs::path self = LinkedObjectPath();
  std::vector<fs::path> candidates;
  const std::string build = HALFCAR_BUILD_DIR "/";
  if (!self.empty() && self.string().compare(0, build.size(), build) == 0) {
    candidates.push_back(fs::path(HALFCAR_BUILD_PLUGIN_DIR) / file_name);
  }
  if (halfcar_installed_plugin_dir != nullptr) {
    if (const char* dir = halfcar_installed_plugin_dir(); dir != nullptr && *dir != '\0') {
      candidates.push_back(fs::path(dir) / file_name);
    }
  }
  if (!self.empty()) {
    const fs::path here = self.parent_path();
    candidates.push_back(here / file_name);
    candidates.push_back((here / HALFCAR_RELATIVE_PLUGIN_DIR / file_name).lexically_normal());
  }
  candidates.push_back(fs::path(HALFCAR_INSTALL_PLUGIN_DIR) / file_name);
  return candidates;
}

void* OpenedPlugin::Symbol(const char* name) const {
  return handle == nullptr ? nullptr : dlsym(handle, name);
}

OpenedPlugin OpenPlugin(const std::string& file_name, const std::string& what,
                        const char* abi_symbol, const std::string& abi,
                        const std::vector<std::string>& entry_points, bool global) {
  OpenedPlugin plugin;
  std::ostringstream tried;
  for (const std::filesystem::path& path : PluginCandidates(file_name)) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      tried << (tried.tellp() > 0 ? ", " : "") << path.string();
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | (global ? RTLD_GLOBAL : RTLD_LOCAL));
    if (handle == nullptr) {
      plugin.error = "cannot load " + what + " " + path.string() + ": " + dlerror();
      return plugin;
    }
    using AbiFunction = const char* (*)();
    const auto version = reinterpret_cast<AbiFunction>(dlsym(handle, abi_symbol));
    if (version == nullptr || abi != version()) {
      plugin.error = what + " " + path.string() + " is not " + abi +
                     " (built from another version of halfcar); reinstall halfcar";
      dlclose(handle);
      return plugin;
    }
    for (const std::string& entry : entry_points) {
      if (dlsym(handle, entry.c_str()) == nullptr) {
        plugin.error = what + " " + path.string() + " has no " + entry + "; reinstall halfcar";
        dlclose(handle);
        return plugin;
      }
    }
    plugin.handle = handle;
    return plugin;
  }
  plugin.error = what + " " + file_name + " is not installed (looked for " + tried.str() +
                 "); reinstall halfcar or set HALFCAR_PLUGIN_DIR to its directory";
  return plugin;
}

}  // namespace halfcar
