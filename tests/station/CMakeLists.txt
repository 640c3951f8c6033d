# The ground station: its pure parts and its server (quick), and gnclab station flying the
# demo's SITL image (firmware): the recording equal to gnclab firmware sitl's, the page in
# headless Chromium (browser): start, plots, emergency stop; and a board that flies on its own
# (gnclab firmware bridge) over TCP and a pseudo-terminal.
gnc_label_tests(quick)
gnc_add_test(test_station SOURCES access_test.cpp sample_ring_test.cpp pacer_test.cpp hub_test.cpp link_watch_test.cpp
  remote_board_test.cpp
  server_test.cpp LIBS gnclab_station)

set(here "${CMAKE_CURRENT_SOURCE_DIR}")
set(out "${CMAKE_CURRENT_BINARY_DIR}/out")
# The demo's SITL image that the firmware tests fly (target firmware_test_images).
set(image "${PROJECT_BINARY_DIR}/tests/firmware/out/demo/sitl/image")
add_test(NAME station.recording_equals_firmware_sitl
  COMMAND sh "${here}/station_equals_sitl.sh" $<TARGET_FILE:gnclab> "${image}" "${out}/equals")
add_test(NAME station.page_starts_plots_and_stops_in_headless_chromium
  COMMAND bash "${here}/browser_check.sh" $<TARGET_FILE:gnclab> "${image}" "${out}/browser")
add_test(NAME station.ctrl_c_sends_the_emergency_stop
  COMMAND python3 "${here}/ctrl_c.py" $<TARGET_FILE:gnclab> "${image}" "${out}/ctrl_c")
set_tests_properties(station.recording_equals_firmware_sitl station.page_starts_plots_and_stops_in_headless_chromium
  station.ctrl_c_sends_the_emergency_stop PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" ENVIRONMENT "GNC_PLUGIN_PATH=" TIMEOUT 300
  RESOURCE_LOCK firmware_demo_sitl)
set_tests_properties(station.recording_equals_firmware_sitl station.ctrl_c_sends_the_emergency_stop
  PROPERTIES LABELS firmware)
set_tests_properties(station.page_starts_plots_and_stops_in_headless_chromium PROPERTIES LABELS browser)
# --pil: the demo's qemu-an386 image under QEMU, its first 6 s, as gnclab firmware pil records it.
set(pil_image "${PROJECT_BINARY_DIR}/tests/firmware/out/demo/pil/image")
add_test(NAME station.pil_recording_equals_firmware_pil COMMAND sh -c [[
  set -e; rm -rf "$2" && mkdir -p "$2"
  "$0" firmware pil scenarios/demo/hover_waypoints.toml --image "$1" --duration 6 -o "$2/pil" > "$2/pil.txt"
  "$0" station --pil scenarios/demo/hover_waypoints.toml --image "$1" --duration 6 --start-at-tick 0 --rate 1000     --exit-when-done -o "$2/station" > "$2/station.txt"
  grep -q "on the qemu-an386 board" "$2/station.txt"
  cmp "$2/pil/log.ulg" "$2/station/log.ulg" && echo "the station's PIL recording equals gnclab firmware pil's"]]
  $<TARGET_FILE:gnclab> "${pil_image}" "${out}/pil")
set_tests_properties(station.pil_recording_equals_firmware_pil PROPERTIES LABELS pil WORKING_DIRECTORY
  "${PROJECT_SOURCE_DIR}" ENVIRONMENT "GNC_PLUGIN_PATH=" TIMEOUT 300 RESOURCE_LOCK firmware_demo_pil)
# --controller: the faulty-ESC flight with its recovery controller chosen before flight: the board
# acks, flies with it (another flight than the default), station.json and the log say so.
set(faulty_image "${PROJECT_BINARY_DIR}/tests/firmware/out/faulty/sitl/image")
add_test(NAME station.controller_chosen_before_flight COMMAND sh -c [[
  set -e; rm -rf "$2" && mkdir -p "$2"
  for c in "" "--controller recovery_controller"; do
    d="$2/run${c:+_recovery}"
    "$0" station --sitl scenarios/faults/faulty_esc_free_flight.toml --image "$1" --rate 1000 --start-at-tick 0       --exit-when-done -o "$d" $c > "$d.txt" 2>&1 || [ $? = 3 ]
  done
  grep -q '"controller": "recovery_controller"' "$2/run_recovery/station.json"
  grep -q '"controller": null' "$2/run/station.json"
  "$0" log info "$2/run_recovery" | grep -q "controller recovery_controller 'gnclab.pid_inner' selected before flight"
  ! cmp -s "$2/run/log.ulg" "$2/run_recovery/log.ulg"
  echo "the board flew with the recovery controller chosen before flight"]]
  $<TARGET_FILE:gnclab> "${faulty_image}" "${out}/controller")
set_tests_properties(station.controller_chosen_before_flight PROPERTIES LABELS firmware WORKING_DIRECTORY
  "${PROJECT_SOURCE_DIR}" ENVIRONMENT "GNC_PLUGIN_PATH=" TIMEOUT 300 RESOURCE_LOCK firmware_faulty_sitl)
add_test(NAME station.error_unknown_controller COMMAND "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 1
  "--controller 'nope': the image has no controller in that slot" -- $<TARGET_FILE:gnclab> station --sitl
  scenarios/faults/faulty_esc_free_flight.toml --image "${faulty_image}" --start-at-tick 0 --exit-when-done
  --controller nope -o "${out}/nope")
set_tests_properties(station.error_unknown_controller PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  ENVIRONMENT "GNC_PLUGIN_PATH=" RESOURCE_LOCK firmware_faulty_sitl)
add_test(NAME station.usage_no_board COMMAND "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 2
  "give the board: --sitl SCENARIO, --pil SCENARIO, --serial DEVICE or --connect HOST:PORT" -- $<TARGET_FILE:gnclab> station)
# A board that flies on its own: the demo's SITL image behind gnclab firmware bridge, over TCP
# (through a link that adds noise, a fade and a lost ack), a pseudo-terminal (as a serial port)
# and a bridge killed and started again.
foreach(case tcp serial reconnect)
  add_test(NAME station.free_running_board.${case}
    COMMAND python3 "${here}/free_running.py" $<TARGET_FILE:gnclab> "${image}" "${out}/free_running_${case}" ${case})
  set_tests_properties(station.free_running_board.${case} PROPERTIES LABELS firmware WORKING_DIRECTORY
    "${PROJECT_SOURCE_DIR}" ENVIRONMENT "GNC_PLUGIN_PATH=" TIMEOUT 300 RESOURCE_LOCK firmware_demo_sitl)
endforeach()
add_test(NAME station.free_running_board.another
  COMMAND python3 "${here}/free_running.py" $<TARGET_FILE:gnclab> "${image}" "${out}/free_running_another" another
    "${PROJECT_BINARY_DIR}/tests/firmware/out/faulty/sitl/image")
set_tests_properties(station.free_running_board.another PROPERTIES LABELS firmware WORKING_DIRECTORY
  "${PROJECT_SOURCE_DIR}" ENVIRONMENT "GNC_PLUGIN_PATH=" TIMEOUT 300 RESOURCE_LOCK "firmware_demo_sitl;firmware_faulty_sitl")
add_test(NAME station.free_running_board_page_in_headless_chromium
  COMMAND bash "${here}/free_running_browser.sh" $<TARGET_FILE:gnclab> "${image}" "${out}/free_running_browser")
set_tests_properties(station.free_running_board_page_in_headless_chromium PROPERTIES LABELS browser WORKING_DIRECTORY
  "${PROJECT_SOURCE_DIR}" ENVIRONMENT "GNC_PLUGIN_PATH=" TIMEOUT 300 RESOURCE_LOCK firmware_demo_sitl)
add_test(NAME station.error_connect_malformed COMMAND "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 1
  "--connect 'localhost': give HOST:PORT" -- $<TARGET_FILE:gnclab> station --connect localhost -o "${out}/malformed")
add_test(NAME station.error_serial_missing COMMAND "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 1
  "cannot open the serial device '/dev/gnclab-no-such-port'" -- $<TARGET_FILE:gnclab> station --serial
  /dev/gnclab-no-such-port -o "${out}/missing_port")
add_test(NAME station.usage_lockstep_option_with_a_free_running_board COMMAND
  "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 2 "--rate is for a board in the simulator's loop" --
  $<TARGET_FILE:gnclab> station --connect 127.0.0.1:5760 --rate 2)
add_test(NAME station.usage_baud_without_serial COMMAND "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 2
  "--baud is the serial line's speed: give --serial DEVICE" -- $<TARGET_FILE:gnclab> station --connect 127.0.0.1:5760
  --baud 9600)
add_test(NAME firmware.usage_bridge_needs_a_link COMMAND "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 2
  "give where the link goes: --tcp ADDR:PORT or --pty PATH" -- $<TARGET_FILE:gnclab> firmware bridge
  scenarios/demo/hover_waypoints.toml)
add_test(NAME station.help COMMAND gnclab station --help)
set_tests_properties(station.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: gnclab station .*--sitl SCENARIO")
add_test(NAME station.error_unknown_scenario COMMAND "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 1
  "no_such_scenario\\.toml" -- $<TARGET_FILE:gnclab> station --sitl tests/no_such_scenario.toml -o "${out}/missing")
add_test(NAME station.usage_bad_rate COMMAND "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 2
  "--rate '0': give a number > 0" -- $<TARGET_FILE:gnclab> station --sitl scenarios/demo/hover_waypoints.toml --rate 0)
add_test(NAME station.error_bad_listen_address COMMAND "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 1
  "--listen 'nowhere' is not an IP address" -- $<TARGET_FILE:gnclab> station --sitl scenarios/demo/hover_waypoints.toml
  --listen nowhere -o "${out}/listen")
set_tests_properties(station.help station.error_unknown_scenario station.usage_bad_rate station.error_bad_listen_address
  station.usage_no_board station.usage_lockstep_option_with_a_free_running_board station.usage_baud_without_serial
  station.error_connect_malformed station.error_serial_missing firmware.usage_bridge_needs_a_link
  PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
