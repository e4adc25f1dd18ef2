halfcar_add_test(csv_table_test)
halfcar_add_test(loop_plot_test)
halfcar_add_test(plots_test)
halfcar_add_test(comparison_test)
halfcar_add_test(html_page_test)
halfcar_add_test(chart_library_test)
halfcar_add_test(fit_html_report_test)

# The study and fit reports in Debian's headless Chromium, driven by puppeteer-core
# (scripts/setup.sh installs chromium and nodejs and runs npm ci). It fails, not skips, when
# either is missing. Screenshots: <build>/tests/report/screenshots/.
find_program(HALFCAR_NODE NAMES node nodejs)
find_program(HALFCAR_CHROMIUM NAMES chromium)
if(NOT HALFCAR_NODE OR NOT HALFCAR_CHROMIUM OR
   NOT EXISTS ${PROJECT_SOURCE_DIR}/node_modules/puppeteer-core/package.json)
  set(_halfcar_browser_missing "node (${HALFCAR_NODE}), chromium (${HALFCAR_CHROMIUM}) or "
      "node_modules/puppeteer-core: scripts/setup.sh installs them")
  if(HALFCAR_REQUIRE_ALL)
    message(FATAL_ERROR "HALFCAR_REQUIRE_ALL: Report.Browser cannot run: ${_halfcar_browser_missing}")
  endif()
  message(STATUS "Report.Browser will fail: missing ${_halfcar_browser_missing}")
endif()
if(NOT HALFCAR_NODE)
  set(HALFCAR_NODE node)
endif()
if(NOT HALFCAR_CHROMIUM)
  set(HALFCAR_CHROMIUM /usr/bin/chromium)
endif()
add_test(NAME Report.Browser
         COMMAND ${HALFCAR_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_browser_test.mjs
                 --halfcar $<TARGET_FILE:halfcar> --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/browser_work
                 --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
# Alone: Chromium renders and screenshots 12 pages, which a concurrent test under the
# sanitizers (MPI jobs of several processes) can starve for minutes.
set_tests_properties(Report.Browser PROPERTIES TIMEOUT 900 LABELS "browser" RUN_SERIAL TRUE
                     ENVIRONMENT "HALFCAR_CHROMIUM=${HALFCAR_CHROMIUM}")
