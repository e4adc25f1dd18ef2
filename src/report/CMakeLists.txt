# Result documents (JSON), CSV tables, gnuplot figures and the HTML report pages.
set(_halfcar_report_assets ${PROJECT_BINARY_DIR}/src/generated/report/report_assets.cc)
add_custom_command(OUTPUT ${_halfcar_report_assets}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${_halfcar_report_assets} -DNAMESPACE=halfcar::report_assets
          "-DFILES=kScript=${CMAKE_CURRENT_SOURCE_DIR}/html/report.js\;kStyle=${CMAKE_CURRENT_SOURCE_DIR}/html/report.css"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  DEPENDS html/report.js html/report.css ${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake
  COMMENT "Embedding the report page's script and style")
halfcar_add_module(report
  SOURCES result_writer.cc evaluation_report.cc simulation_report.cc fit_report.cc documents.cc
          output_reference.cc comparison.cc
          csv_table.cc gnuplot.cc plots.cc loop_plot.cc
          chart_library.cc html_page.cc fit_html_report.cc ${_halfcar_report_assets}
  DEPENDS spec)
add_dependencies(halfcar_report halfcar_ceres_fit)  # the fit plugin, built with whatever fits

# The charting library the report pages inline (report/chart_library.h): copied from the npm
# packages (scripts/setup.sh runs npm ci) on every build, installed with the program.
set(HALFCAR_REPORT_LIBRARY_DIR ${CMAKE_INSTALL_DATADIR}/halfcar/report)
add_custom_target(halfcar_chart_library ALL
  COMMAND ${CMAKE_COMMAND} -DNODE_MODULES=${PROJECT_SOURCE_DIR}/node_modules
          -DDESTINATION=${PROJECT_BINARY_DIR}/${HALFCAR_REPORT_LIBRARY_DIR}
          -P ${PROJECT_SOURCE_DIR}/cmake/CopyChartLibrary.cmake
  COMMENT "Copying the report's charting library")
add_dependencies(halfcar_report halfcar_chart_library)
if(HALFCAR_REQUIRE_ALL AND NOT EXISTS ${PROJECT_SOURCE_DIR}/node_modules/vega-lite/package.json)
  message(FATAL_ERROR "HALFCAR_REQUIRE_ALL: component missing: the report's charting library "
                      "(${PROJECT_SOURCE_DIR}/node_modules; scripts/setup.sh runs npm ci)")
endif()
install(DIRECTORY ${PROJECT_BINARY_DIR}/${HALFCAR_REPORT_LIBRARY_DIR}/
        DESTINATION ${HALFCAR_REPORT_LIBRARY_DIR} OPTIONAL)
file(RELATIVE_PATH _halfcar_bin_to_report ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${HALFCAR_REPORT_LIBRARY_DIR})
file(RELATIVE_PATH _halfcar_plugins_to_report ${CMAKE_INSTALL_PREFIX}/${HALFCAR_PLUGIN_DIR}
     ${CMAKE_INSTALL_PREFIX}/${HALFCAR_REPORT_LIBRARY_DIR})
set_source_files_properties(chart_library.cc PROPERTIES COMPILE_DEFINITIONS
  "HALFCAR_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";HALFCAR_BUILD_REPORT_LIBRARY_DIR=\"${PROJECT_BINARY_DIR}/${HALFCAR_REPORT_LIBRARY_DIR}\";HALFCAR_INSTALL_REPORT_LIBRARY_DIR=\"${CMAKE_INSTALL_PREFIX}/${HALFCAR_REPORT_LIBRARY_DIR}\";HALFCAR_RELATIVE_REPORT_LIBRARY_DIR=\"${_halfcar_bin_to_report}\";HALFCAR_PLUGIN_TO_REPORT_LIBRARY_DIR=\"${_halfcar_plugins_to_report}\"")
