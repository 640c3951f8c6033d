add_library(gnclab_run STATIC plugin_instance.cpp flight_computer.cpp simulation.cpp metrics.cpp
  csv_log.cpp run_estimate.cpp ulog_recorder.cpp log_files.cpp)
target_include_directories(gnclab_run PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(gnclab_run PUBLIC gnclab_scenario gnclab_sim gnclab_flight_core
  gnclab_plugin_host gnclab_common gnclab_ulog fmt::fmt)
