find_package(doctest REQUIRED)
include(doctest)

add_library(gnclab_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(gnclab_doctest_main PUBLIC doctest::doctest)

# gnc_add_test(<name> SOURCES <src>... LIBS <lib>...): a doctest executable whose TEST_CASEs
# each become one ctest test.
# Labels, printed by ctest in its closing "Label Time Summary": quick (unit, CLI, whole runs; a
# few seconds each), firmware (tests/firmware's image builds and flights in the loop), pil (those
# that need QEMU), browser (those that need Chromium), slurm (those that need a Slurm cluster).
# `ctest -L quick` is the fast loop while editing; the README's test command runs every label.
# Each test folder calls gnc_label_tests(<label>) first: at the end of the folder (DEFER) it
# gives that label to each of the folder's tests that has none of its own.
function(gnc_label_folder label)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS tests)
    get_property(own TEST ${test} PROPERTY LABELS)
    if(NOT own)
      set_property(TEST ${test} PROPERTY LABELS ${label})
    endif()
  endforeach()
endfunction()
macro(gnc_label_tests label)
  set(GNCLAB_TEST_LABEL ${label})
  cmake_language(DEFER CALL gnc_label_folder ${label})
endmacro()

function(gnc_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE gnclab_doctest_main ${arg_LIBS})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # scratch.hpp
  if(NOT GNCLAB_TEST_LABEL)
    set(GNCLAB_TEST_LABEL quick)
  endif()
  doctest_discover_tests(${name} WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    PROPERTIES ENVIRONMENT "GNCLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};GNCLAB_BINARY_DIR=${PROJECT_BINARY_DIR}")
  # doctest sets its own (empty) LABELS on what it discovers; ctest reads this file after its
  # list (<name>_TESTS) and gives them the folder's label.
  set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${labels_file}"
       "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS ${GNCLAB_TEST_LABEL})\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
endfunction()

add_subdirectory(bench)
add_subdirectory(sim)
add_subdirectory(sim_sensors)
add_subdirectory(estimators)
add_subdirectory(lqr)
add_subdirectory(plugins)
add_subdirectory(scenario)
add_subdirectory(flight)
add_subdirectory(host)
add_subdirectory(log)
add_subdirectory(cli)
add_subdirectory(report)
add_subdirectory(compare)
add_subdirectory(abi)
add_subdirectory(station)
add_subdirectory(firmware)
add_subdirectory(benchmarks)
