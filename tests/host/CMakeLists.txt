# Plugin libraries that are wrong on purpose, each in its own folder so that no other test
# (or the built-in folder) ever sees them.
gnc_label_tests(quick)
set(fixtures "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
add_library(fixture_wrong_abi MODULE fixtures/wrong_abi.c)
target_link_libraries(fixture_wrong_abi PRIVATE gnclab::plugin_api)
set_target_properties(fixture_wrong_abi PROPERTIES PREFIX "" OUTPUT_NAME wrong_abi
  LIBRARY_OUTPUT_DIRECTORY "${fixtures}/wrong_abi" C_VISIBILITY_PRESET hidden)
add_library(fixture_newer_minor MODULE fixtures/newer_minor.c)
target_link_libraries(fixture_newer_minor PRIVATE gnclab::plugin_api)
set_target_properties(fixture_newer_minor PROPERTIES PREFIX "" OUTPUT_NAME newer_minor
  LIBRARY_OUTPUT_DIRECTORY "${fixtures}/newer_minor" C_VISIBILITY_PRESET hidden)
add_library(fixture_not_a_plugin MODULE fixtures/not_a_plugin.c)
set_target_properties(fixture_not_a_plugin PROPERTIES PREFIX "" OUTPUT_NAME not_a_plugin
  LIBRARY_OUTPUT_DIRECTORY "${fixtures}/not_a_plugin" C_VISIBILITY_PRESET hidden)
file(WRITE "${fixtures}/not_a_library/notes.so" "this is a text file with a .so name\n")
gnc_add_plugin(duplicate_one SOURCES fixtures/duplicate.cpp OUTPUT_DIRECTORY "${fixtures}/duplicates")
gnc_add_plugin(duplicate_two SOURCES fixtures/duplicate.cpp OUTPUT_DIRECTORY "${fixtures}/duplicates")
# No firmware archives: a library the firmware build must refuse (firmware.plugin_without_archive_is_refused).
gnc_add_plugin(faulty SOURCES fixtures/faulty.cpp OUTPUT_DIRECTORY "${fixtures}/faulty" NO_FIRMWARE)
gnc_add_plugin(marks_its_loading SOURCES fixtures/marks_its_loading.cpp OUTPUT_DIRECTORY "${fixtures}/marks")
# Built without gnc_add_plugin's -z defs, so the missing symbol surfaces only at load time.
file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/unresolved_entry.cpp"
  CONTENT "#include <gnclab/plugin_entry.hpp>\n")
add_library(fixture_unresolved MODULE fixtures/unresolved.cpp "${CMAKE_CURRENT_BINARY_DIR}/unresolved_entry.cpp")
target_link_libraries(fixture_unresolved PRIVATE gnclab::plugin_api)
set_target_properties(fixture_unresolved PROPERTIES PREFIX "" OUTPUT_NAME unresolved
  LIBRARY_OUTPUT_DIRECTORY "${fixtures}/unresolved" CXX_VISIBILITY_PRESET hidden)
# Parameter specs the host refuses at load: 1 a NULL unit, 2 a default outside its range, 3 a
# name that is not an identifier.
foreach(bad 1 2 3)
  add_library(fixture_bad_spec_${bad} MODULE fixtures/bad_spec.c)
  target_link_libraries(fixture_bad_spec_${bad} PRIVATE gnclab::plugin_api)
  target_compile_definitions(fixture_bad_spec_${bad} PRIVATE BAD_SPEC=${bad})
  set_target_properties(fixture_bad_spec_${bad} PROPERTIES PREFIX "" OUTPUT_NAME bad_spec_${bad}
    LIBRARY_OUTPUT_DIRECTORY "${fixtures}/bad_spec_${bad}" C_VISIBILITY_PRESET hidden)
  list(APPEND bad_spec_fixtures fixture_bad_spec_${bad})
endforeach()
add_custom_target(test_fixtures DEPENDS fixture_wrong_abi fixture_newer_minor fixture_not_a_plugin duplicate_one
  duplicate_two faulty marks_its_loading fixture_unresolved ${bad_spec_fixtures})

gnc_add_test(test_host SOURCES registry_test.cpp simulation_test.cpp csv_log_test.cpp json_test.cpp folder_lock_test.cpp
  run_estimate_test.cpp metrics_test.cpp
  LIBS gnclab_run gnclab_scenario gnclab_plugin_host)
add_dependencies(test_host test_fixtures gnc_guidance gnc_controllers gnc_estimators)
target_compile_definitions(test_host PRIVATE
  GNCLAB_FIXTURES_DIR="${fixtures}" GNCLAB_BUILTIN_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}"
  GNCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The host loads only the libraries that provide the selected plugins: a library in the plugin
# path whose code marks being loaded leaves no mark for a run, a check or a listing of ids that
# do not select it, and leaves one when its plugin is selected.
set(mark "${CMAKE_CURRENT_BINARY_DIR}/out/loaded.mark")
add_test(NAME host.only_selected_libraries_are_loaded COMMAND sh -c "
  set -e; rm -f \"$GNCLAB_TEST_MARK\"; mkdir -p \"$(dirname \"$GNCLAB_TEST_MARK\")\"
  \"$0\" run scenarios/verification/motors_1_2.toml --no-log -o \"$(dirname \"$GNCLAB_TEST_MARK\")/run\" >/dev/null
  \"$0\" check tests/cli/bad/unknown_plugin.toml 2>/dev/null && exit 1
  if [ -e \"$GNCLAB_TEST_MARK\" ]; then echo 'an unselected library was loaded'; exit 1; fi
  \"$0\" check tests/host/marks_its_loading.toml >/dev/null
  if [ ! -e \"$GNCLAB_TEST_MARK\" ]; then echo 'the selected library was not loaded'; exit 1; fi
  echo ok" $<TARGET_FILE:gnclab>)
set_tests_properties(host.only_selected_libraries_are_loaded PROPERTIES WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  ENVIRONMENT "GNC_PLUGIN_PATH=${fixtures}/marks;GNCLAB_TEST_MARK=${mark}")
