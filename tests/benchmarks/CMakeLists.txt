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

# Flash, RAM and instructions per flight step on the Cortex-M4F under QEMU -icount (needs the
# Arm toolchain and QEMU); run on demand: build/bin/bench_firmware [--duration S] [SCENARIO...].
# Its default set includes a scenario of the two out-of-tree example plugins, built here with
# gnc_add_plugin as their authors' projects do (plugin_api/examples), outside the plugin folders.
set(bench_plugins "${CMAKE_CURRENT_BINARY_DIR}/plugins")
gnc_add_plugin(example_hover_pd_c C SOURCES "${PROJECT_SOURCE_DIR}/plugin_api/examples/hover_pd_c/hover_pd.c"
  OUTPUT_DIRECTORY "${bench_plugins}")
gnc_add_plugin(example_height_ab SOURCES "${PROJECT_SOURCE_DIR}/plugin_api/examples/height_ab/height_ab.cpp"
  OUTPUT_DIRECTORY "${bench_plugins}")
target_link_libraries(example_height_ab PRIVATE Eigen3::Eigen)
add_executable(bench_firmware bench_firmware.cpp)
target_link_libraries(bench_firmware PRIVATE gnclab_firmware_host fmt::fmt)
target_compile_definitions(bench_firmware PRIVATE GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}" GNCLAB_BENCH_PLUGIN_DIR="${bench_plugins}")
add_dependencies(bench_firmware gnc_guidance gnc_controllers gnc_estimators gnc_lqr example_hover_pd_c
  example_height_ab)

# The ground station's telemetry throughput (link frames/s and bytes/s with a page attached) and
# its emergency stop's latency in SITL; run on demand: build/bin/bench_station [--repeat N].
add_executable(bench_station bench_station.cpp)
target_link_libraries(bench_station PRIVATE gnclab_station fmt::fmt)
target_compile_definitions(bench_station PRIVATE GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}")
add_dependencies(bench_station gnc_guidance gnc_controllers gnc_estimators)
