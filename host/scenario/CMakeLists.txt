# The scenario loader: TOML -> a validated, immutable gnc::scenario::Scenario.
add_library(gnclab_scenario STATIC
  toml_reader.cpp vehicle_section.cpp plugin_slot.cpp scenario_table.cpp scenario.cpp)
target_link_libraries(gnclab_scenario
  PUBLIC gnclab_common gnclab_sim gnclab_plugin_host gnclab_flight_core tomlplusplus::tomlplusplus
  PRIVATE fmt::fmt)
