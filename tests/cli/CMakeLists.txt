# End-to-end CLI tests: every user error gives one clear line on stderr and the right exit code.
set(expect "${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh")
set(bad "${CMAKE_CURRENT_SOURCE_DIR}/bad")
set(fixtures "${CMAKE_BINARY_DIR}/tests/host/fixtures")

# cli_error(<name> <exit code> <regex> [ENV <var=value>...] COMMAND <gnclab args>...)
function(cli_error name code regex)
  cmake_parse_arguments(PARSE_ARGV 3 arg "" "" "ENV;COMMAND")
  add_test(NAME cli.${name} COMMAND "${expect}" ${code} "${regex}" -- $<TARGET_FILE:gnclab> ${arg_COMMAND}
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(cli.${name} PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH=;${arg_ENV}")
endfunction()

set(t "tests/cli/bad")
cli_error(malformed_toml 1 "malformed\\.toml:5:[0-9]+: " COMMAND check ${t}/malformed.toml)
cli_error(unknown_top_level_key 1 "unknown_top_key\\.toml:1:1: .*colour" COMMAND check ${t}/unknown_top_key.toml)
cli_error(unknown_nested_key 1 "unknown_nested_key\\.toml:6:1: .*physic_rate_hz.*did you mean 'physics_rate_hz'"
          COMMAND check ${t}/unknown_nested_key.toml)
cli_error(wrong_value_type 1 "wrong_type\\.toml:5:[0-9]+: .*duration_s" COMMAND check ${t}/wrong_type.toml)
cli_error(param_out_of_range 1 "out_of_range\\.toml:12:[0-9]+: .*gains_roll" COMMAND check ${t}/out_of_range.toml)
cli_error(unknown_plugin 1 "unknown_plugin\\.toml:11:[0-9]+: .*gnclab\\.pid_iner.*gnclab\\.pid_inner"
          COMMAND check ${t}/unknown_plugin.toml)
cli_error(plugin_of_wrong_kind 1 "wrong_kind\\.toml:11:[0-9]+: .*gnclab\\.waypoint.*guidance"
          COMMAND check ${t}/wrong_kind.toml)
cli_error(missing_section 1 "missing_section\\.toml:.*controller" COMMAND check ${t}/missing_section.toml)
cli_error(zero_duration 1 "zero_duration\\.toml:5:[0-9]+: .*duration_s" COMMAND check ${t}/zero_duration.toml)
cli_error(zero_rate 1 "zero_rate\\.toml:8:[0-9]+: .*rate_hz" COMMAND check ${t}/zero_rate.toml)
cli_error(zero_log_decimation 1 "zero_log_decimation\\.toml:14:18: output\\.log_decimation: expected an integer >= 1, got 0"
          COMMAND check ${t}/zero_log_decimation.toml)
cli_error(missing_scenario_file 1 "no_such_scenario\\.toml" COMMAND run ${t}/no_such_scenario.toml)
cli_error(missing_plugin_folder 1 "missing_plugin_folder\\.toml:2:[0-9]+: .*no_such_folder"
          COMMAND check ${t}/missing_plugin_folder.toml)
cli_error(missing_plugin_path_folder 1 "GNC_PLUGIN_PATH: .*no_such_folder' does not exist"
          ENV "GNC_PLUGIN_PATH=/nonexistent/no_such_folder" COMMAND plugins)
cli_error(other_abi_major 1 "wrong_abi\\.so: plugin ABI 99\\.0 is not compatible"
          ENV "GNC_PLUGIN_PATH=${fixtures}/wrong_abi" COMMAND plugins)
cli_error(not_a_shared_library 1 "notes\\.so: not a shared library"
          ENV "GNC_PLUGIN_PATH=${fixtures}/not_a_library" COMMAND plugins)
cli_error(not_a_plugin 1 "not_a_plugin\\.so: not a gnclab plugin"
          ENV "GNC_PLUGIN_PATH=${fixtures}/not_a_plugin" COMMAND plugins)
cli_error(duplicate_ids 1 "duplicate plugin id 'test\\.duplicate': in .*duplicate_one\\.so and in .*duplicate_two\\.so"
          ENV "GNC_PLUGIN_PATH=${fixtures}/duplicates" COMMAND plugins)
cli_error(plugin_init_fails 1 "init_fails\\.toml:11:[0-9]+: controller 'test\\.init_fails': init failed: gain must be > 0, got -2"
          ENV "GNC_PLUGIN_PATH=${fixtures}/faulty" COMMAND run ${t}/init_fails.toml -o "${CMAKE_CURRENT_BINARY_DIR}/out/init_fails")
cli_error(check_runs_plugin_init 1 "init_fails\\.toml:11:[0-9]+: controller 'test\\.init_fails': init failed: gain must be > 0"
          ENV "GNC_PLUGIN_PATH=${fixtures}/faulty" COMMAND check ${t}/init_fails.toml)
cli_error(plugin_produces_nan 3 "t = 1\\.0+ s: controller 'test\\.nan_after_1s' .*NaN"
          ENV "GNC_PLUGIN_PATH=${fixtures}/faulty" COMMAND run ${t}/nan.toml -o "${CMAKE_CURRENT_BINARY_DIR}/out/nan")
cli_error(fault_on_motor_5 1 "fault_motor_5\\.toml:15:9: fault\\[0\\]\\.motor: .*5" COMMAND check ${t}/fault_motor_5.toml)
cli_error(fault_after_the_end 1 "fault_after_end\\.toml:16:11: fault\\[0\\]\\.start_s: .*after the run ends" COMMAND check ${t}/fault_after_end.toml)
cli_error(calibration_longer_than_run 1 "calibration_longer_than_run\\.toml:9:17: flight_computer\\.calibration_s: .*never fly"
          COMMAND check ${t}/calibration_longer_than_run.toml)
cli_error(default_calibration_longer_than_run 1 "default_calibration_longer_than_run\\.toml:6:14: simulation\\.duration_s: .*never fly.*5 s unless"
          COMMAND run ${t}/default_calibration_longer_than_run.toml -o "${CMAKE_CURRENT_BINARY_DIR}/out/calibration")
cli_error(gust_without_drag 1 "gust_without_drag\\.toml:15:8: fault\\[0\\]\\.type: a wind gust moves the vehicle only through drag.*drag_coeff_N_s_m"
          COMMAND check ${t}/gust_without_drag.toml)
cli_error(bench_motor_5 1 "bench_motor_5\\.csv:4: motor 5 is not 1, 2, 3 or 4" COMMAND bench fit ${t}/bench_motor_5.csv)
cli_error(bench_no_thrust_column 1 "bench_no_thrust\\.csv:1: no 'thrust_g' column" COMMAND bench fit ${t}/bench_no_thrust.csv)
cli_error(bench_one_command 1 "bench_one_command\\.csv: motor 3: 1 distinct command\\(s\\) up to 60 %: a line needs two" COMMAND bench fit tests/cli/bad/bench_one_command.csv)
cli_error(wind_without_drag 1 "wind_without_drag\\.toml:8:1: environment\\.wind: wind moves the vehicle only through drag.*drag_coeff_N_s_m > 0"
          COMMAND check ${t}/wind_without_drag.toml)
cli_error(negative_noise_density 1 "negative_noise_density\\.toml:15:33: sensors\\.imu\\.gyro_noise_density_rad_s_rtHz: expected a number >= 0"
          COMMAND check ${t}/negative_noise_density.toml)
cli_error(unknown_sensor 1 "unknown_sensor\\.toml:13:10: sensors\\.barometr: unknown sensor.*did you mean 'barometer'"
          COMMAND check ${t}/unknown_sensor.toml)
cli_error(output_folder_not_writable 1 "cannot create the output folder"
          COMMAND run scenarios/verification/motors_1_2.toml -o /proc/gnclab_cannot_write_here)
cli_error(usage_missing_scenario 2 "gnclab run: missing SCENARIO" COMMAND run)
cli_error(usage_unknown_command 2 "unknown command 'fly'" COMMAND fly)
cli_error(usage_unknown_option 2 "unknown option '--fast'" COMMAND run scenarios/demo/hover_waypoints.toml --fast)

foreach(cmd run check plugins)
  add_test(NAME cli.help_${cmd} COMMAND gnclab ${cmd} --help)
  set_tests_properties(cli.help_${cmd} PROPERTIES PASS_REGULAR_EXPRESSION "usage: gnclab ${cmd}")
endforeach()

# The happy paths: run writes its outputs; plugins lists the built-ins as text and JSON.
add_test(NAME cli.run_writes_log_and_metrics COMMAND sh -c
  "rm -rf \"$1\" && \"$0\" run scenarios/verification/motors_1_2.toml -o \"$1\" && test -s \"$1/log.csv\" && grep -q '\"status\": \"completed\"' \"$1/metrics.json\""
  $<TARGET_FILE:gnclab> "${CMAKE_CURRENT_BINARY_DIR}/out/run")
set_tests_properties(cli.run_writes_log_and_metrics PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
add_test(NAME cli.plugins_lists_builtins COMMAND gnclab plugins)
set_tests_properties(cli.plugins_lists_builtins PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH="
  PASS_REGULAR_EXPRESSION "gnclab\\.pid_cascaded.*gnclab\\.setpoint_schedule.*gnclab\\.verbatim.*gnclab\\.waypoint")
add_test(NAME cli.plugins_json COMMAND sh -c "\"$0\" plugins --json | python3 -c 'import json,sys; d=json.load(sys.stdin); ids=[p[\"id\"] for p in d]; assert \"gnclab.waypoint\" in ids and all(p[\"parameters\"] is not None for p in d), ids'"
  $<TARGET_FILE:gnclab>)
set_tests_properties(cli.plugins_json PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH=")

# The run's metrics table: events and settling that never happened read "never", not -1.
add_test(NAME cli.run_table_never COMMAND $<TARGET_FILE:gnclab> run scenarios/demo/hover_waypoints.toml
         --no-log -o "${CMAKE_CURRENT_BINARY_DIR}/run_table_never" WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties(cli.run_table_never PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH="
  PASS_REGULAR_EXPRESSION "z_settling_time +[0-9.]+ s\n.*recovery_entered +never\n.*shutdown +never\n")
add_test(NAME cli.run_table_events COMMAND $<TARGET_FILE:gnclab> run scenarios/faults/faulty_esc_free_flight.toml
         --no-log -o "${CMAKE_CURRENT_BINARY_DIR}/run_table_events" WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
set_tests_properties(cli.run_table_events PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH="
  PASS_REGULAR_EXPRESSION "x_settling_time +never\n.*recovery_entered +16\\.[0-9]+ s\n.*shutdown +16\\.[0-9]+ s\n")
