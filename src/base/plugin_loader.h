#pragma once
// Plugins: parts of halfcar built as loadable modules (halfcar_<name>.so in lib/halfcar/) so
// that only the commands that use a heavy library load it and pay for its start-up: pagmo2
// (NSGA-II), Ipopt, Ceres (the fit). Each plugin exports a function returning its interface
// version, checked on load, and its entry points.
#include <filesystem>
#include <string>
#include <vector>

// The plugin directory of the installation a program was built against: halfcarConfig.cmake
// adds a generated source defining it to every target that links halfcar::base, with the
// directory of the installation it found (wherever that was installed or moved to before the
// program was configured). Linked into a program, the static libraries know only the
// program's location and the prefix halfcar was configured with. A program built without
// CMake may define it itself. Weak: null in halfcar's own executables and extensions.
extern "C" const char* halfcar_installed_plugin_dir() __attribute__((weak));

namespace halfcar {

// Where `file_name` is looked for, in order: $HALFCAR_PLUGIN_DIR alone when that is set;
// otherwise the build tree's plugin directory when the calling executable or extension lives
// in the build tree; the plugin directory of the installation a program was built against
// (halfcar_installed_plugin_dir, which the installed package config defines in every target
// linking halfcar::base); the calling object's own directory, the install tree's plugin
// directory relative to it, and the configured install prefix's.
std::vector<std::filesystem::path> PluginCandidates(const std::string& file_name);

// The file of the object this code is linked into (the executable, or the Python extension),
// canonical where it can be; empty if the system does not say.
std::filesystem::path LinkedObjectPath();

// A plugin opened once and kept for the life of the process (its libraries' thread pools and
// registries may outlive any one call).
struct OpenedPlugin {
  void* handle = nullptr;  // null when it could not be loaded
  std::string error;       // why not: one line naming the file(s) and the remedy
  // The symbol `name` of the plugin (null if it has none).
  void* Symbol(const char* name) const;
};

// Opens the first candidate for `file_name` that exists and checks that its function
// `abi_symbol` returns `abi` and that it has every one of `entry_points`, so that Symbol of
// any of them is then never null. `what` names it in messages ("the NSGA-II plugin").
// `global`: its symbols and its libraries' join the global scope (RTLD_GLOBAL), for libraries
// that load components of their own which look there.
OpenedPlugin OpenPlugin(const std::string& file_name, const std::string& what,
                        const char* abi_symbol, const std::string& abi,
                        const std::vector<std::string>& entry_points, bool global = false);

}  // namespace halfcar
