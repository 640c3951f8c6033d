# Benchmarks print figures; they are not tests (nothing here asserts a time). Run on demand:
#   build/bin/bench_gnclab
gnc_label_tests(quick)
add_executable(bench_gnclab bench_gnclab.cpp)
target_link_libraries(bench_gnclab PRIVATE gnclab_run gnclab_plugins_lib fmt::fmt)
target_include_directories(bench_gnclab PRIVATE "${PROJECT_SOURCE_DIR}/plugins")
target_compile_definitions(bench_gnclab PRIVATE
  GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}")
add_dependencies(bench_gnclab gnc_guidance gnc_controllers gnc_estimators gnc_lqr)

# Runs per second of compare's isolated Monte Carlo runs at 1 and 2 jobs:
#   build/bin/bench_compare [--runs N]
add_executable(bench_compare bench_compare.cpp)
target_link_libraries(bench_compare PRIVATE gnclab_compare fmt::fmt)
target_compile_definitions(bench_compare PRIVATE
  GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}")
add_dependencies(bench_compare gnc_guidance gnc_controllers gnc_estimators)

# Instructions per flight step on the Cortex-M4F under QEMU -icount (needs the Arm toolchain
# and QEMU); run on demand: build/bin/bench_firmware [--duration S] [SCENARIO...]
add_executable(bench_firmware bench_firmware.cpp)
target_link_libraries(bench_firmware PRIVATE gnclab_firmware_host fmt::fmt)
target_compile_definitions(bench_firmware PRIVATE
  GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}")
add_dependencies(bench_firmware gnc_guidance gnc_controllers gnc_estimators gnc_lqr)
