# End-to-end CLI tests: every user error gives one clear line on stderr and the right exit code.
gnc_label_tests(quick)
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
# `gnclab plugins index` checks a library as the host would and refuses what cannot be used,
# naming the file and why (exit 1), without writing a manifest for it.
cli_error(other_abi_major 1 "^gnclab: error: .*wrong_abi\\.so: plugin ABI 99\\.0 is not compatible"
          COMMAND plugins index ${fixtures}/wrong_abi)
cli_error(not_a_shared_library 1 "^gnclab: error: .*notes\\.so: not a shared library \\(not an ELF file"
          COMMAND plugins index ${fixtures}/not_a_library)
cli_error(not_a_plugin 1 "^gnclab: error: .*not_a_plugin\\.so: not a gnclab plugin"
          COMMAND plugins index ${fixtures}/not_a_plugin)
cli_error(null_unit_spec 1 "^gnclab: error: .*bad_spec_1\\.so: plugin #0 'test\\.bad_spec': parameter 'gain': unit is NULL"
          COMMAND plugins index ${fixtures}/bad_spec_1)
cli_error(index_missing_path 1 "^gnclab: error: '/nonexistent/x\\.so' does not exist" COMMAND plugins index /nonexistent/x.so)
cli_error(usage_index_sources_for_a_folder 2 "^gnclab plugins index: --sources and --archive describe one library"
          COMMAND plugins index ${fixtures}/duplicates --sources CMakeLists.txt)
cli_error(usage_index_unknown_archive_target 2 "^gnclab plugins index: --archive 'arduino=x.a': expected TARGET=FILE with TARGET one of host-sitl, cortex-m4f"
          COMMAND plugins index ${fixtures}/duplicates/duplicate_one.so --archive arduino=x.a)
# A library without a manifest is one warning and disables nothing else (exit 0, the built-ins
# listed or flown).
cli_error(library_without_manifest 0 "^gnclab: warning: skipped .*wrong_abi\\.so: no manifest \\(wrong_abi\\.manifest\\.json\\); gnclab loads only indexed libraries: run `gnclab plugins index .*wrong_abi`"
          ENV "GNC_PLUGIN_PATH=${fixtures}/wrong_abi" COMMAND plugins)
cli_error(stale_library_beside_a_builtin_run 0 "^gnclab: warning: skipped .*wrong_abi\\.so"
          ENV "GNC_PLUGIN_PATH=${fixtures}/wrong_abi" COMMAND run scenarios/verification/motors_1_2.toml --no-log -o "${CMAKE_CURRENT_BINARY_DIR}/out/stale")
# (two lines on stderr: the warning, then the error)
add_test(NAME cli.unknown_plugin_names_the_skipped COMMAND sh -c
  "out=$(\"$0\" check tests/cli/bad/unknown_plugin.toml 2>&1); code=$?; echo \"$out\"; [ $code = 1 ] && echo \"$out\" | grep -Eq \"$1\""
  $<TARGET_FILE:gnclab> "unknown_plugin\\.toml:11:[0-9]+: .*searched .*; skipped 1 unusable library there \\(wrong_abi\\.so\\)")
set_tests_properties(cli.unknown_plugin_names_the_skipped PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  ENVIRONMENT "GNC_PLUGIN_PATH=${fixtures}/wrong_abi")
# Two libraries with one id: both listed; an error only when the id is selected.
add_test(NAME cli.duplicate_ids_listed COMMAND gnclab plugins)
set_tests_properties(cli.duplicate_ids_listed PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH=${fixtures}/duplicates"
  PASS_REGULAR_EXPRESSION "test\\.duplicate .*duplicate_one\\.so.*test\\.duplicate .*duplicate_two\\.so")
cli_error(duplicate_ids_selected 1 "duplicate_id\\.toml:11:[0-9]+: .*duplicate plugin id 'test\\.duplicate': in .*duplicate_one\\.so and in .*duplicate_two\\.so"
          ENV "GNC_PLUGIN_PATH=${fixtures}/duplicates" COMMAND check ${t}/duplicate_id.toml)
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

# One wording and exit code 2 for a malformed command line, whichever the command.
cli_error(usage_compare_missing_scenario 2 "^gnclab compare: missing SCENARIO \\(see gnclab compare --help\\)$" COMMAND compare)
cli_error(usage_plugins_unknown_option 2 "^gnclab plugins: unknown option '--yaml' \\(see gnclab plugins --help\\)$" COMMAND plugins --yaml)
cli_error(usage_check_second_scenario 2 "^gnclab check: unexpected argument 'b\\.toml' \\(see gnclab check --help\\)$" COMMAND check a.toml b.toml)
cli_error(usage_firmware_missing_action 2 "^gnclab firmware: missing the sub-command \\(see gnclab firmware --help\\)$" COMMAND firmware)
cli_error(usage_bench_fit_missing_file 2 "^gnclab bench fit: missing MEASUREMENTS\\.csv \\(see gnclab bench fit --help\\)$" COMMAND bench fit)
cli_error(usage_negative_seed 2 "^gnclab run: --seed: expected a whole number >= 0, got '-1'" COMMAND run scenarios/demo/hover_waypoints.toml --seed -1)
cli_error(usage_seeds_and_seed_list 2 "^gnclab compare: --seeds excludes --seed-list" COMMAND compare scenarios/demo/hover_waypoints.toml --seeds 2 --seed-list 1,2)
cli_error(usage_seeds_over_the_maximum 2 "^gnclab compare: --seeds: Value 1000000000 not in range 1 to 1000000" COMMAND compare scenarios/demo/hover_waypoints.toml --seeds 1000000000)
cli_error(usage_timeout_overflow 2 "^gnclab compare: --timeout: expected seconds > 0 and at most 1e\\+06, got '1e10'" COMMAND compare scenarios/demo/hover_waypoints.toml --timeout 1e10)
cli_error(usage_run_timeout_zero 2 "^gnclab run: --timeout: expected seconds > 0 and at most 1e\\+06, got '0'" COMMAND run scenarios/demo/hover_waypoints.toml --timeout 0)
cli_error(wall_time_limit_zero 1 "wall_time_limit_zero\\.toml:6:21: simulation\\.wall_time_limit_s: " COMMAND check ${t}/wall_time_limit_zero.toml)
cli_error(usage_duration_infinite 2 "^gnclab firmware sitl: --duration: expected seconds > 0 and at most 3600, got 'inf'" COMMAND firmware sitl scenarios/demo/hover_waypoints.toml --duration inf)

# A file that is not ULog: gnclab log and report name the byte where it goes wrong (the other
# cases, a cut file, unknown flags or message types, are tests/log's).
cli_error(log_not_ulog 1 "^gnclab: error: scenarios/demo/hover_waypoints\\.toml: byte 0: not a ULog file"
          COMMAND log info scenarios/demo/hover_waypoints.toml)
cli_error(log_missing_file 1 "^gnclab: error: no log 'no_such\\.ulg': give a log\\.ulg file or the folder of a run"
          COMMAND log export no_such.ulg --csv)
cli_error(log_export_without_format 2 "say what to export: --csv, --mat or both"
          COMMAND log export ${t}/not_ulog_run)
cli_error(report_not_ulog 1 "^gnclab: error: .*not_ulog_run/log\\.ulg: byte 0: not a ULog file"
          COMMAND report ${t}/not_ulog_run -o "${CMAKE_CURRENT_BINARY_DIR}/out/not_ulog_report.html")

# --help for every command, generated from the same definitions as the parser.
foreach(cmd run check plugins compare report "bench fit" "log info" "log export")
  string(REPLACE " " "_" test_name "${cmd}")
  string(REPLACE " " ";" args "${cmd}")
  add_test(NAME cli.help_${test_name} COMMAND gnclab ${args} --help)
  set_tests_properties(cli.help_${test_name} PROPERTIES PASS_REGULAR_EXPRESSION "usage: gnclab ${cmd} \\[OPTIONS\\]")
endforeach()
add_test(NAME cli.version COMMAND gnclab --version)
set_tests_properties(cli.version PROPERTIES PASS_REGULAR_EXPRESSION "^gnclab [0-9]+\\.[0-9]+\\.[0-9]+ \\(git [0-9a-f]+(-dirty)?|unknown\\)")
# --opt=value beside --opt value, and -j beside --jobs.
add_test(NAME cli.option_equals_form COMMAND sh -c
  "rm -rf \"$1\" && \"$0\" run scenarios/verification/motors_1_2.toml --output=\"$1\" --no-log && test -s \"$1/metrics.json\" && test ! -e \"$1/log.csv\" && test ! -e \"$1/log.ulg\""
  $<TARGET_FILE:gnclab> "${CMAKE_CURRENT_BINARY_DIR}/out/equals_form")
set_tests_properties(cli.option_equals_form PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
add_test(NAME cli.compare_short_jobs_option COMMAND sh -c
  "rm -rf \"$1\" && \"$0\" compare scenarios/verification/motors_1_2.toml -j 1 --seeds=2 --no-log -o \"$1\" && test -s \"$1/runs.csv\""
  $<TARGET_FILE:gnclab> "${CMAKE_CURRENT_BINARY_DIR}/out/short_jobs")
set_tests_properties(cli.compare_short_jobs_option PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")

# The happy paths: run writes its outputs; plugins lists the built-ins as text and JSON.
add_test(NAME cli.run_writes_log_and_metrics COMMAND sh -c
  "rm -rf \"$1\" && \"$0\" run scenarios/verification/motors_1_2.toml -o \"$1\" && test -s \"$1/log.ulg\" && test ! -e \"$1/log.ulg.partial\" && grep -q '\"status\": \"completed\"' \"$1/metrics.json\""
  $<TARGET_FILE:gnclab> "${CMAKE_CURRENT_BINARY_DIR}/out/run")
set_tests_properties(cli.run_writes_log_and_metrics PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
add_test(NAME cli.plugins_lists_builtins COMMAND gnclab plugins)
set_tests_properties(cli.plugins_lists_builtins PROPERTIES ENVIRONMENT "GNC_PLUGIN_PATH="
  PASS_REGULAR_EXPRESSION "gnclab\\.pid_cascaded.*gnclab\\.setpoint_schedule.*gnclab\\.verbatim.*gnclab\\.waypoint")
add_test(NAME cli.plugins_json COMMAND sh -c "\"$0\" plugins --json | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d[\"schema_version\"] == 1; d=d[\"plugins\"]; ids=[p[\"id\"] for p in d]; assert \"gnclab.waypoint\" in ids and all(p[\"parameters\"] is not None for p in d), ids'"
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

# The versioned outputs read as plain tables in pandas and numpy (Debian's python3 has them).
add_test(NAME cli.outputs_read_by_pandas_and_numpy
  COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/outputs_read_by_pandas_and_numpy.py"
    $<TARGET_FILE:gnclab> "${CMAKE_CURRENT_BINARY_DIR}/out/pandas")
set_tests_properties(cli.outputs_read_by_pandas_and_numpy PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  ENVIRONMENT "GNC_PLUGIN_PATH=")
# Durations and rates have a physical maximum (scenarios/README.md, Bounds): beyond it a run
# would never end or fill the disk.
cli_error(huge_duration 1 "huge_duration\\.toml:5:14: simulation\\.duration_s: expected a number in \\(0, 3600\\], got 1e\\+308"
          COMMAND check ${t}/huge_duration.toml)
cli_error(huge_physics_rate 1 "huge_physics_rate\\.toml:6:19: simulation\\.physics_rate_hz: expected a number in \\(0, 100000\\]"
          COMMAND check ${t}/huge_physics_rate.toml)
cli_error(huge_flight_rate 1 "huge_flight_rate\\.toml:8:11: flight_computer\\.rate_hz: expected a number in \\(0, 10000\\]"
          COMMAND check ${t}/huge_flight_rate.toml)
cli_error(huge_sensor_rate 1 "huge_sensor_rate\\.toml:8:11: sensors\\.barometer\\.rate_hz: expected a number in \\(0, 100000\\]"
          COMMAND check ${t}/huge_sensor_rate.toml)
cli_error(huge_motor_noise_rate 1 "huge_motor_noise_rate\\.toml:9:23: actuators\\.motor_noise_rate_hz: expected a number in \\(0, 100000\\]"
          COMMAND check ${t}/huge_motor_noise_rate.toml)
# A last line without its newline is a reading like the others, not a truncated log row.
cli_error(bench_garbage_last_line 1 "bench_garbage_last_line\\.csv:4: thrust_g 'garbage' is not a number"
          COMMAND bench fit ${t}/bench_garbage_last_line.csv)
