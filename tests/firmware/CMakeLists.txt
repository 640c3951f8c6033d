# Firmware tests. On the host: the link protocol, ESC profiles, state machine, firmware
# application and static registry (doctest), and a libFuzzer run of the link decoder. In the
# loop: the SITL image's log equals the simulator's own; the demo flown processor-in-the-loop
# under QEMU tracks SITL; the nano33ble image meets its budget. The images these tests fly are
# built with the project (target firmware_test_images), so each test only flies.
gnc_label_tests(firmware)

gnc_add_test(test_firmware
  SOURCES link_test.cpp link_budget_test.cpp telemetry_log_test.cpp esc_test.cpp state_machine_test.cpp app_test.cpp generator_test.cpp
          board_computer_test.cpp test_plugins.cpp
  LIBS gnclab_firmware_app gnclab_firmware_host gnclab_sim)
# A board that floods or poisons the link, started by the host in place of an image.
add_executable(fake_board fake_board.cpp)
target_link_libraries(fake_board PRIVATE gnclab_flight_core)
add_dependencies(test_firmware gnc_guidance gnc_controllers gnc_estimators gnc_lqr fake_board)
target_compile_definitions(test_firmware PRIVATE
  GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}" GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GNCLAB_FAKE_BOARD="$<TARGET_FILE:fake_board>")

# ---- images the in-the-loop tests fly, built with the project ---------------------------------
# Each is `gnclab firmware build` into the folder the flying command uses, so a test only finds
# its image up to date. Rebuilt when gnclab (which holds the generator), a built-in plugin's
# firmware archive, a firmware source or the scenario changes. Without the Arm toolchain
# the Cortex-M4F images are skipped here and their tests fail, saying what to install.
option(GNCLAB_FIRMWARE_TEST_IMAGES "Build the firmware images the firmware tests fly" ON)
find_program(GNCLAB_ARM_GXX arm-none-eabi-g++)
file(GLOB_RECURSE firmware_inputs CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/firmware/*")
set(out "${CMAKE_CURRENT_BINARY_DIR}/out")
set(demo "scenarios/demo/hover_waypoints.toml")
set(faulty "scenarios/faults/faulty_esc_free_flight.toml")
set(sim3 "scenarios/representative/sim3_full_lqr_waypoints.toml")
set(images "")
function(gnc_test_image scenario board folder)
  set(stamp "${folder}/image.stamp")
  set(archive cortex-m4f)
  if(board STREQUAL "sitl")
    set(archive host-sitl)
  endif()
  set(archives "")
  foreach(library gnc_guidance gnc_controllers gnc_estimators gnc_lqr)
    list(APPEND archives ${library}_firmware_archives "${GNCLAB_BUILTIN_PLUGIN_DIR}/${library}.${archive}.a")
  endforeach()
  add_custom_command(OUTPUT "${stamp}"
    COMMAND gnclab firmware build "${scenario}" --board ${board} -o "${folder}"
    COMMAND "${CMAKE_COMMAND}" -E touch "${stamp}"
    DEPENDS gnclab ${archives} ${firmware_inputs}
            "${PROJECT_SOURCE_DIR}/${scenario}"
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    COMMENT "Firmware image: ${scenario} for ${board}" VERBATIM)
  set(images ${images} "${stamp}" PARENT_SCOPE)
endfunction()
if(GNCLAB_FIRMWARE_TEST_IMAGES)
  gnc_test_image(${demo} sitl "${out}/demo/sitl/image")
  gnc_test_image(${faulty} sitl "${out}/faulty/sitl/image")
  gnc_test_image(${sim3} sitl "${out}/sim3/sitl/image")
  if(GNCLAB_ARM_GXX)
    gnc_test_image(${demo} qemu-an386 "${out}/demo/pil/image")
    gnc_test_image(${sim3} qemu-an386 "${out}/sim3/pil/image")
    gnc_test_image(${sim3} nano33ble "${out}/sim3/nano33ble")
  endif()
  add_custom_target(firmware_test_images ALL DEPENDS ${images})
endif()

# ---- in the loop -------------------------------------------------------------------------------
set(here "${CMAKE_CURRENT_SOURCE_DIR}")
function(gnc_firmware_test name)
  add_test(NAME firmware.${name} COMMAND ${ARGN})
  set_tests_properties(firmware.${name} PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
    ENVIRONMENT "GNC_PLUGIN_PATH=" TIMEOUT 120)
endfunction()

# SITL: the same log, byte for byte, as the simulator's own flight computer.
foreach(case demo faulty sim3)
  gnc_firmware_test(sitl_log_equals_simulator.${case} sh "${here}/sitl_equals_host.sh"
    $<TARGET_FILE:gnclab> ${${case}} "${out}/${case}")
endforeach()
# The board's telemetry holds the simulator's topics: at every tick equal to the log, within the
# nano33ble UART's budget every N-th tick of it; and on the Cortex-M4F under QEMU, none missed.
gnc_firmware_test(telemetry_equals_log.sim3 sh "${here}/telemetry_equals_log.sh" $<TARGET_FILE:gnclab>
  ${sim3} "${out}/telemetry")
gnc_firmware_test(telemetry_within_budget.pil sh -c "\"$0\" firmware pil $1 --duration 4 --telemetry-budget -o \"$2\" --image \"$3\" | grep \"^telemetry: every 3 flight ticks.* 0 missed, 0 rejected\" && test -s \"$2/telemetry.ulg\""
  $<TARGET_FILE:gnclab> ${demo} "${out}/telemetry-pil" "${out}/demo/pil/image")
set_tests_properties(firmware.telemetry_within_budget.pil PROPERTIES LABELS pil RESOURCE_LOCK firmware_demo_pil)
# A prebuilt image (the faulty scenario's, built with the project) flown with --image.
gnc_firmware_test(sitl_flies_a_prebuilt_image sh "${here}/prebuilt_image.sh" $<TARGET_FILE:gnclab>
  ${faulty} ${demo} "${out}/faulty/sitl/image" "${out}/prebuilt")
set_tests_properties(firmware.sitl_flies_a_prebuilt_image firmware.sitl_log_equals_simulator.faulty
  PROPERTIES RESOURCE_LOCK firmware_faulty_sitl)
# An installed gnclab builds and flies images with the source and build trees out of the way.
gnc_firmware_test(installed_gnclab_builds_images_alone bash "${here}/installed_standalone.sh"
  "${CMAKE_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
# (cmake --install writes the build tree's install_manifest.txt: one install at a time.)
set_tests_properties(firmware.installed_gnclab_builds_images_alone PROPERTIES LABELS pil TIMEOUT 600
  SKIP_RETURN_CODE 77 RESOURCE_LOCK gnclab_install)
# Out-of-tree C and C++ plugins, built against the installed prefix alone, in run, SITL and PIL;
# a stale and a missing archive refused.
gnc_firmware_test(out_of_tree_plugins_fly_in_sitl_and_pil bash "${here}/out_of_tree_firmware.sh"
  "${CMAKE_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
set_tests_properties(firmware.out_of_tree_plugins_fly_in_sitl_and_pil PROPERTIES LABELS pil TIMEOUT 900
  SKIP_RETURN_CODE 77 RESOURCE_LOCK gnclab_install)
# Two libraries whose code has the same names (the class, a function, an inline template): one
# image links both, each running its own code (SITL flies as gnclab run, where each library is
# loaded apart), and their Cortex-M4F archives link into one image.
set(same_names "${CMAKE_CURRENT_BINARY_DIR}/same_names")
gnc_add_plugin(same_names_guidance SOURCES fixtures/same_names_guidance.cpp OUTPUT_DIRECTORY "${same_names}")
gnc_add_plugin(same_names_controller SOURCES fixtures/same_names_controller.cpp OUTPUT_DIRECTORY "${same_names}")
add_dependencies(test_firmware same_names_guidance_firmware_archives same_names_controller_firmware_archives)
gnc_firmware_test(same_names_in_two_libraries_fly_apart.sitl sh "${here}/sitl_equals_host.sh"
  $<TARGET_FILE:gnclab> tests/firmware/scenarios/same_names.toml "${out}/same_names")
gnc_firmware_test(same_names_in_two_libraries_fly_apart.cortex_m4f_links $<TARGET_FILE:gnclab> firmware build
  tests/firmware/scenarios/same_names.toml --board qemu-an386 -o "${out}/same_names/qemu")
set_tests_properties(firmware.same_names_in_two_libraries_fly_apart.sitl
  firmware.same_names_in_two_libraries_fly_apart.cortex_m4f_links PROPERTIES
  ENVIRONMENT "GNC_PLUGIN_PATH=${same_names}" RESOURCE_LOCK firmware_same_names)
# firmware build takes a compare file's variant and seed, as gnclab run does.
gnc_firmware_test(build_a_variant sh -c "\"$0\" firmware build tests/compare/scenarios/identical.toml --variant b --seed 2 --board sitl -o \"$1\" && test -x \"$1/build-sitl/gnclab_firmware\""
  $<TARGET_FILE:gnclab> "${out}/variant")
gnc_firmware_test(build_an_unknown_variant "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 1
  "identical\\.toml: no variant 'c'.*its variants: 'a', 'b'"
  -- $<TARGET_FILE:gnclab> firmware build tests/compare/scenarios/identical.toml --variant c --board sitl -o "${out}/refused")
# PIL: the first 15 s of the demo (calibration, take-off, the first waypoints) under QEMU
# track SITL within 5 cm; the lockstep UART carries about 80 ticks a second on this machine.
gnc_firmware_test(pil_tracks_sitl.demo python3 "${here}/pil_tracks_sitl.py" $<TARGET_FILE:gnclab>
  ${demo} "${out}/demo" 15 0.05)
set_tests_properties(firmware.pil_tracks_sitl.demo PROPERTIES LABELS pil)
# Both fly the demo's SITL image from out/demo/sitl: one at a time under ctest -j.
set_tests_properties(firmware.sitl_log_equals_simulator.demo PROPERTIES RESOURCE_LOCK firmware_demo_sitl)
# (It also flies out/demo/pil, whose image the demo's other PIL tests fly.)
set_tests_properties(firmware.pil_tracks_sitl.demo PROPERTIES RESOURCE_LOCK "firmware_demo_sitl;firmware_demo_pil")
# The Sim 3 plugin set boots on the Cortex-M4F (the LQR gain designed on the host), flies, and
# its flight step stays within the 100,000-instruction budget.
gnc_firmware_test(pil_step_budget.sim3 sh "${here}/pil_step_budget.sh" $<TARGET_FILE:gnclab>
  ${sim3} "${out}/sim3/pil" 8 100000)
set_tests_properties(firmware.pil_step_budget.sim3 PROPERTIES LABELS pil)
# The nano33ble image of the Sim 3 set meets 256 KB flash and 64 KB RAM.
gnc_firmware_test(nano33ble_budget.sim3 $<TARGET_FILE:gnclab> firmware build ${sim3}
  --board nano33ble -o "${out}/sim3/nano33ble")
set_tests_properties(firmware.nano33ble_budget.sim3 PROPERTIES
  PASS_REGULAR_EXPRESSION "flash [0-9]+ B .* of 256 KiB budget.*RAM [0-9]+ B .* of 64 KiB budget")
# The image holds the descriptors of exactly the scenario's plugins (each reached by its own
# symbol in its library's cortex-m4f archive, so gc-sections drops the libraries' others).
gnc_firmware_test(image_holds_exactly_the_selected_plugins sh "${here}/image_plugins.sh"
  "${out}/demo/pil/image/build-qemu-an386/gnclab_firmware.elf" "PidCascaded Verbatim Waypoint")

# ---- bad input ---------------------------------------------------------------------------------
set(fixtures "${CMAKE_BINARY_DIR}/tests/host/fixtures")
# (The fixture library is built with NO_FIRMWARE.)
gnc_firmware_test(plugin_without_archive_is_refused "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 1
  "init_fails\\.toml:11:[0-9]+: controller 'test\\.init_fails' has no host-sitl archive, so it cannot go into a sitl image"
  -- $<TARGET_FILE:gnclab> firmware build tests/cli/bad/init_fails.toml --board sitl -o "${out}/refused")
set_tests_properties(firmware.plugin_without_archive_is_refused PROPERTIES
  ENVIRONMENT "GNC_PLUGIN_PATH=${fixtures}/faulty")
gnc_firmware_test(usage_unknown_board "${PROJECT_SOURCE_DIR}/tests/cli/expect_error.sh" 2
  "unknown board 'arduino'" -- $<TARGET_FILE:gnclab> firmware build ${demo} --board arduino)
gnc_firmware_test(help $<TARGET_FILE:gnclab> firmware --help)
set_tests_properties(firmware.help PROPERTIES PASS_REGULAR_EXPRESSION "usage: gnclab firmware .*build.*sitl.*pil")
gnc_firmware_test(help_build $<TARGET_FILE:gnclab> firmware build --help)
set_tests_properties(firmware.help_build PROPERTIES PASS_REGULAR_EXPRESSION "usage: gnclab firmware build .*SCENARIO.*--board BOARD")

# ---- fuzzing -----------------------------------------------------------------------------------
# Under libFuzzer (clang, with address and undefined-behaviour sanitizers): the link decoder
# alone, and the firmware application behind it (fuzz_app.cpp: every frame decoded and flown,
# its invariants checked). Each test runs a fixed number of inputs from a fixed seed, the app's
# from its committed corpus, so a CI run is the same every time; longer on demand, e.g.
#   build/tests/firmware/fuzz_app -max_total_time=3600 NEW_FOLDER tests/firmware/fuzz_app_corpus
find_program(GNCLAB_CLANGXX NAMES clang++-14 clang++)
set(link_sources "${PROJECT_SOURCE_DIR}/firmware/core/link/cobs.cpp"
  "${PROJECT_SOURCE_DIR}/firmware/core/link/messages.cpp")
file(GLOB core_sources CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/firmware/core/*.cpp")
set(app_sources ${link_sources} ${core_sources} "${PROJECT_SOURCE_DIR}/firmware/app/firmware.cpp"
  "${PROJECT_SOURCE_DIR}/firmware/app/registry.cpp" "${here}/test_plugins.cpp")
set(fuzz_flags -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -Wall -Wextra -Werror "-I${PROJECT_SOURCE_DIR}/firmware" "-I${PROJECT_SOURCE_DIR}/plugin_api/include")
set(link_fuzzer "${CMAKE_CURRENT_BINARY_DIR}/fuzz_link")
set(app_fuzzer "${CMAKE_CURRENT_BINARY_DIR}/fuzz_app")
if(GNCLAB_CLANGXX)
  get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  add_custom_command(OUTPUT "${link_fuzzer}"
    COMMAND "${GNCLAB_CLANGXX}" ${fuzz_flags} ${link_sources} "${here}/fuzz_link.cpp"
            -o "${link_fuzzer}"
    DEPENDS ${link_sources} "${here}/fuzz_link.cpp" ${firmware_inputs}
    COMMENT "libFuzzer target for the link decoder" VERBATIM)
  add_custom_command(OUTPUT "${app_fuzzer}"
    COMMAND "${GNCLAB_CLANGXX}" ${fuzz_flags} "-isystem${eigen_includes}" "-I${here}"
            ${app_sources} "${here}/fuzz_app.cpp" -o "${app_fuzzer}"
    DEPENDS ${app_sources} "${here}/fuzz_app.cpp" "${here}/test_plugins.hpp" ${firmware_inputs}
    COMMENT "libFuzzer target for the firmware application" VERBATIM)
  add_custom_target(firmware_link_fuzzer ALL DEPENDS "${link_fuzzer}" "${app_fuzzer}")
  gnc_firmware_test(link_decoder_survives_fuzzing "${link_fuzzer}" -runs=200000 -seed=1
    -print_final_stats=1)
  # libFuzzer writes what it finds into its first corpus folder: a scratch copy, not the source.
  gnc_firmware_test(app_survives_fuzzed_link sh -c
    "rm -rf \"$1\" && cp -r \"$2\" \"$1\" && exec \"$0\" -runs=3000 -seed=1 -max_len=4096 -print_final_stats=1 \"$1\""
    "${app_fuzzer}" "${CMAKE_CURRENT_BINARY_DIR}/fuzz_app_corpus" "${here}/fuzz_app_corpus")
else()
  foreach(fuzz_test link_decoder_survives_fuzzing app_survives_fuzzed_link)
    gnc_firmware_test(${fuzz_test} sh -c
      "echo 'clang++ not found: the link fuzzers need clang and libclang-rt-14-dev (third_party/setup.sh installs them)'; exit 1")
  endforeach()
endif()
