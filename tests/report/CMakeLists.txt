# The report: unit tests of its parts, the report command's errors, and the whole chain (fly the
# demo, write its report, open it in headless Chromium) end to end.
gnc_label_tests(quick)
gnc_add_test(test_report SOURCES decimate_test.cpp reader_test.cpp page_test.cpp LIBS gnclab_report)
target_compile_definitions(test_report PRIVATE GNCLAB_REPORT_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")

set(expect "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh")
set(out "${CMAKE_CURRENT_BINARY_DIR}/out")
# report_error(<name> <exit code> <regex> <gnclab args>...)
function(report_error name code regex)
  add_test(NAME report.${name} COMMAND "${expect}" ${code} "${regex}" -- $<TARGET_FILE:gnclab> report ${ARGN}
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
endfunction()
set(f "tests/report/fixtures")
report_error(error_missing_folder 1 "'tests/report/fixtures/no_such_run' is not a folder" ${f}/no_such_run)
report_error(error_no_log 1 "no log\\.ulg or log\\.csv in 'tests/report/fixtures/metrics_only'" ${f}/metrics_only)
report_error(error_malformed_csv 1 "malformed_log/log\\.csv:4: 2 values, the header has 3 columns"
             ${f}/malformed_log -o "${out}/malformed.html")
report_error(error_malformed_metrics 1 "bad_metrics/metrics\\.json: line 3, column 1: syntax error"
             ${f}/bad_metrics -o "${out}/bad_metrics.html")
report_error(error_unwritable_output 1 "cannot write '/proc/gnclab_cannot_write_here/report\\.html'"
             ${f}/tiny_run -o /proc/gnclab_cannot_write_here/report.html)
report_error(usage_missing_run_dir 2 "gnclab report: missing RUN_DIR")
report_error(usage_several_without_output 2 "several RUN_DIRs: give the report's file with -o FILE\\.html"
             ${f}/tiny_run ${f}/metrics_only)
report_error(usage_folder_twice 2 "'tests/report/fixtures/tiny_run/' is given twice"
             ${f}/tiny_run ${f}/tiny_run/ -o "${out}/twice.html")
report_error(error_several_one_without_log 1 "no log\\.ulg or log\\.csv in 'tests/report/fixtures/metrics_only'"
             ${f}/tiny_run ${f}/metrics_only -o "${out}/several.html")
add_test(NAME report.scenario_text_is_the_recorded_copy COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/scenario_text.sh"
  $<TARGET_FILE:gnclab> "${CMAKE_CURRENT_BINARY_DIR}/out/scenario_text")
set_tests_properties(report.scenario_text_is_the_recorded_copy PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  ENVIRONMENT "GNC_PLUGIN_PATH=")
add_test(NAME report.help COMMAND gnclab report --help)
set_tests_properties(report.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: gnclab report \\[OPTIONS\\] RUN_DIR")

# Needs the built-in plugins the demo and the compares fly with, Debian's chromium and
# puppeteer-core (third_party/setup.sh). check_report.mjs reads what page.js recorded of each
# drawn chart.
add_test(NAME report.demo_opens_in_headless_chromium
         COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/browser_check.sh" $<TARGET_FILE:gnclab> "${out}/demo"
         WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
# Chromium starts slowly on a loaded 2-core machine; the test itself takes a few seconds.
set_tests_properties(report.demo_opens_in_headless_chromium PROPERTIES TIMEOUT 600 LABELS browser)
