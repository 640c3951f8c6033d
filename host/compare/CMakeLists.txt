# gnclab compare: variants, Monte Carlo seeds and dispersions, isolated parallel runs, summary.
add_library(gnclab_compare STATIC
  merge.cpp monte_carlo.cpp plan.cpp fingerprint.cpp isolated.cpp interrupt.cpp progress.cpp runs.cpp
  summary.cpp report_table.cpp)
target_include_directories(gnclab_compare PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(gnclab_compare
  PUBLIC gnclab_run gnclab_report gnclab_scenario gnclab_plugin_host gnclab_common tomlplusplus::tomlplusplus
  PRIVATE Boost::filesystem fmt::fmt)
