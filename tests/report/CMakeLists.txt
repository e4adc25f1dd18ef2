halfcar_add_test(csv_table_test)
halfcar_add_test(loop_plot_test)
halfcar_add_test(plots_test)
halfcar_add_test(html_page_test)
halfcar_add_test(chart_library_test)
halfcar_add_test(fit_html_report_test)

# The study and fit reports in Debian's headless Chromium, driven by puppeteer-core
# (scripts/setup.sh installs chromium and nodejs and runs npm ci). It fails, not skips, when
# either is missing. Screenshots: <build>/tests/report/screenshots/.
find_program(HALFCAR_NODE NAMES node nodejs)
if(NOT HALFCAR_NODE)
  set(HALFCAR_NODE node)
endif()
add_test(NAME Report.Browser
         COMMAND ${HALFCAR_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/report_browser_test.mjs
                 --halfcar $<TARGET_FILE:halfcar> --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/browser_work
                 --screenshots ${CMAKE_CURRENT_BINARY_DIR}/screenshots)
set_tests_properties(Report.Browser PROPERTIES TIMEOUT 900 LABELS "browser")
