gnc_label_tests(quick)
gnc_add_test(test_scenario
  SOURCES test_plugins.cpp scenario_files.cpp load_test.cpp errors_test.cpp
  LIBS gnclab_scenario)
