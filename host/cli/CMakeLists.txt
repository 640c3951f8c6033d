add_executable(gnclab main.cpp validators.cpp run_command.cpp plugins_command.cpp compare_command.cpp report_command.cpp
  firmware_command.cpp bench_command.cpp log_command.cpp station_command.cpp)
target_link_libraries(gnclab PRIVATE gnclab_bench gnclab_station gnclab_firmware_host gnclab_compare gnclab_report gnclab_log_export gnclab_run gnclab_scenario gnclab_plugin_host gnc_lqr_math fmt::fmt CLI11::CLI11)
install(TARGETS gnclab RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
