# One static library per folder of src/, halfcar_<module> (exported as halfcar::<module>),
# linking only the modules below it and the third-party libraries it uses. The table of
# modules, their module dependencies and libraries is written to <build>/layers.json, from
# which tests/layers checks that no source includes a header it does not link.

# Warnings for every target of the project (libraries, executables, tests, benchmarks).
function(halfcar_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  # GCC 12 reports -Wrestrict inside libstdc++'s std::string operator+ depending on what it
  # inlines (GCC bug 105329), so a warning-free tree can fail on another run of the optimiser.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(HALFCAR_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(HALFCAR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HALFCAR_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage feedback for every library; only the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# halfcar_add_module(<name> SOURCES <files> [DEPENDS <modules>] [LIBRARIES <targets>]
#                    [INTERNAL_HEADERS <files>])
# Every header of the folder is installed (the API) except the INTERNAL_HEADERS: the plugins'
# interfaces, the optimizer backends and what only the module's own sources include. No
# installed header may include an internal one (tests/install compiles them all alone).
function(halfcar_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPENDS;LIBRARIES;INTERNAL_HEADERS" ${ARGN})
  set(target halfcar_${name})
  add_library(${target} STATIC ${M_SOURCES})
  add_library(halfcar::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  # The headers are C++20: a program linking any module is compiled as C++20 at least.
  target_compile_features(${target} PUBLIC cxx_std_20)
  # The Python extension and the fit plugin are shared objects that take in the static
  # libraries.
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/src/generated>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/halfcar>)
  foreach(dep IN LISTS M_DEPENDS)
    target_link_libraries(${target} PUBLIC halfcar_${dep})
  endforeach()
  target_link_libraries(${target} PUBLIC ${M_LIBRARIES})
  # A sanitizer build's libraries call the sanitizer runtimes: whatever links them, in this
  # tree or from an installation (tests/install), links the runtimes too.
  if(HALFCAR_SANITIZE)
    target_link_options(${target} INTERFACE -fsanitize=address,undefined)
  endif()
  halfcar_set_warnings(${target})
  set_property(GLOBAL APPEND PROPERTY HALFCAR_MODULES ${name})
  set_property(GLOBAL PROPERTY HALFCAR_MODULE_DEPENDS_${name} "${M_DEPENDS}")
  set_property(GLOBAL PROPERTY HALFCAR_MODULE_LIBRARIES_${name} "${M_LIBRARIES}")
  install(TARGETS ${target} EXPORT halfcarTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  set(excluded PATTERN "tools" EXCLUDE)
  foreach(header IN LISTS M_INTERNAL_HEADERS)
    list(APPEND excluded PATTERN ${header} EXCLUDE)
  endforeach()
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/halfcar/${name}
          FILES_MATCHING PATTERN "*.h" ${excluded})
endfunction()

# Where plugins live, relative to the install prefix and, in the build tree, to the build
# directory (base/plugin_loader.cc looks there).
set(HALFCAR_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/halfcar)

# halfcar_add_plugin(<name> SOURCES <files> [HEADERS_OF <modules>] [MODULES <modules>]
#                    [LIBRARIES <targets>]):
# the loadable module halfcar_<name>.so in <build>/${HALFCAR_PLUGIN_DIR} and the install tree.
# A plugin behind a C interface links no halfcar library (the host hands it what it needs) but
# may include the headers of HEADERS_OF; one that takes halfcar's own types links MODULES.
# The layer table lists it as module plugins/<name>.
function(halfcar_add_plugin name)
  cmake_parse_arguments(M "" "" "SOURCES;HEADERS_OF;MODULES;LIBRARIES" ${ARGN})
  set(target halfcar_${name})
  add_library(${target} MODULE ${M_SOURCES})
  set_target_properties(${target} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON
                        LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${HALFCAR_PLUGIN_DIR})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src
                             ${PROJECT_BINARY_DIR}/src/generated)
  foreach(dep IN LISTS M_MODULES)
    target_link_libraries(${target} PRIVATE halfcar_${dep})
  endforeach()
  target_link_libraries(${target} PRIVATE ${M_LIBRARIES})
  # Only the plugin's entry points are exported, and its copies of the static libraries
  # resolve to themselves rather than to the host's.
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL)
  halfcar_set_warnings(${target})
  set_property(GLOBAL APPEND PROPERTY HALFCAR_MODULES plugins/${name})
  set(depends ${M_HEADERS_OF} ${M_MODULES})
  set_property(GLOBAL PROPERTY HALFCAR_MODULE_DEPENDS_plugins/${name} "${depends}")
  set_property(GLOBAL PROPERTY HALFCAR_MODULE_LIBRARIES_plugins/${name} "${M_LIBRARIES}")
  install(TARGETS ${target} LIBRARY DESTINATION ${HALFCAR_PLUGIN_DIR})
endfunction()

# Writes <build>/layers.json: {"modules": {name: {"depends": [...], "libraries": [...]}}}.
function(halfcar_write_layer_table)
  get_property(modules GLOBAL PROPERTY HALFCAR_MODULES)
  set(entries "")
  foreach(m IN LISTS modules)
    get_property(deps GLOBAL PROPERTY HALFCAR_MODULE_DEPENDS_${m})
    get_property(libs GLOBAL PROPERTY HALFCAR_MODULE_LIBRARIES_${m})
    list(TRANSFORM deps REPLACE "(.+)" "\"\\1\"")
    list(TRANSFORM libs REPLACE "(.+)" "\"\\1\"")
    list(JOIN deps ", " deps_text)
    list(JOIN libs ", " libs_text)
    list(APPEND entries "    \"${m}\": {\"depends\": [${deps_text}], \"libraries\": [${libs_text}]}")
  endforeach()
  list(JOIN entries ",\n" body)
  file(WRITE ${PROJECT_BINARY_DIR}/layers.json "{\"modules\": {\n${body}\n}}\n")
endfunction()
