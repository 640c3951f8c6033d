find_package(doctest REQUIRED)
include(doctest)

add_library(gnclab_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(gnclab_doctest_main PUBLIC doctest::doctest)

# gnc_add_test(<name> SOURCES <src>... LIBS <lib>...): a doctest executable whose TEST_CASEs
# each become one ctest test.
function(gnc_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "" "SOURCES;LIBS")
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE gnclab_doctest_main ${arg_LIBS})
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/tests")  # scratch.hpp
  doctest_discover_tests(${name} WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    PROPERTIES ENVIRONMENT "GNCLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};GNCLAB_BINARY_DIR=${PROJECT_BINARY_DIR}")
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
add_subdirectory(cli)
add_subdirectory(report)
add_subdirectory(compare)
add_subdirectory(abi)
add_subdirectory(firmware)
add_subdirectory(benchmarks)
