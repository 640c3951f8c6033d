gnc_label_tests(quick)
gnc_add_test(test_log SOURCES ulog_reader_test.cpp ulog_run_test.cpp mat_export_test.cpp
  ulog_allocation_test.cpp
  LIBS gnclab_log_export gnclab_ulog gnclab_run gnclab_scenario gnclab_plugin_host PkgConfig::MATIO)
add_dependencies(test_log gnc_guidance gnc_controllers gnc_estimators gnc_lqr)
target_compile_definitions(test_log PRIVATE GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}"
  GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

