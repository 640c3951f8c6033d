gnc_label_tests(quick)
gnc_add_test(test_sim
  SOURCES rotation_test.cpp dynamics_test.cpp ground_test.cpp ideal_sensors_test.cpp
          vehicle_test.cpp
  LIBS gnclab_sim)

# The plant through whole runs: scenario files, the built-in plugins, the flight core.
gnc_add_test(test_sim_runs SOURCES plant_runs_test.cpp
  LIBS gnclab_run gnclab_scenario gnclab_plugin_host)
add_dependencies(test_sim_runs gnc_guidance gnc_controllers gnc_estimators gnc_lqr)
target_compile_definitions(test_sim_runs PRIVATE
  GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}" GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
