gnc_label_tests(quick)
gnc_add_test(test_log SOURCES ulog_reader_test.cpp ulog_run_test.cpp mat_export_test.cpp
  ulog_allocation_test.cpp
  LIBS gnclab_log_export gnclab_ulog gnclab_run gnclab_scenario gnclab_plugin_host PkgConfig::MATIO)
add_dependencies(test_log gnc_guidance gnc_controllers gnc_estimators gnc_lqr)
target_compile_definitions(test_log PRIVATE GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}"
  GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Foxglove's ULog reader (npm, third_party/ulog) opens every shipped scenario's log.ulg: every
# topic, field, count and value as gnclab's reader and CSV export give them, the sensors at their
# exact instants, and a log cut after its definitions.
add_test(NAME log.foxglove_reads_every_scenario
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/foxglove_reads_every_scenario.sh" $<TARGET_FILE:gnclab>
    "${CMAKE_CURRENT_BINARY_DIR}/out/foxglove" "${PROJECT_SOURCE_DIR}/third_party/ulog")
set_tests_properties(log.foxglove_reads_every_scenario PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  ENVIRONMENT "GNC_PLUGIN_PATH=")
