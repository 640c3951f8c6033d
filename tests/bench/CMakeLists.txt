gnc_label_tests(quick)
gnc_add_test(test_bench SOURCES thrust_fit_test.cpp measurements_test.cpp LIBS gnclab_bench)
add_test(NAME bench.fit_writes_a_valid_esc_table
  COMMAND sh "${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh" $<TARGET_FILE:gnclab> "${CMAKE_CURRENT_BINARY_DIR}/out"
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
