# Errors and exit codes, numeric ranges and their messages, number text, atomic files, version,
# the parallel loop, the task executor interface, the progress countdown, the plugin loader,
# SHA-256 and the "did you mean" of unknown names.
halfcar_add_module(base
  SOURCES number_rule.cc number_text.cc atomic_file.cc parallel_for.cc task_executor.cc
          plugin_loader.cc sha256.cc did_you_mean.cc
  LIBRARIES Threads::Threads ${CMAKE_DL_LIBS})
# Where plugin_loader.cc looks for plugins: next to the calling executable or extension, the
# install tree's plugin directory relative to bin/ and absolute, or the build tree's.
file(RELATIVE_PATH _halfcar_bin_to_plugins ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${HALFCAR_PLUGIN_DIR})
set_source_files_properties(plugin_loader.cc PROPERTIES COMPILE_DEFINITIONS
  "HALFCAR_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";HALFCAR_BUILD_PLUGIN_DIR=\"${PROJECT_BINARY_DIR}/${HALFCAR_PLUGIN_DIR}\";HALFCAR_INSTALL_PLUGIN_DIR=\"${CMAKE_INSTALL_PREFIX}/${HALFCAR_PLUGIN_DIR}\";HALFCAR_RELATIVE_PLUGIN_DIR=\"${_halfcar_bin_to_plugins}\"")
