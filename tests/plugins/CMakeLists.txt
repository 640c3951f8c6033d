# The built-in plugins, driven through their static descriptors (the firmware build) and, for
# the library entries, the loadable modules themselves.
gnc_label_tests(quick)
gnc_add_test(test_plugins
  SOURCES test_pid.cpp test_angle.cpp test_descriptors.cpp test_controllers.cpp test_guidance.cpp
          test_estimators.cpp
  LIBS gnc_controllers_static gnc_guidance_static gnc_estimators_static gnclab_plugins_lib
       ${CMAKE_DL_LIBS})
target_compile_definitions(test_plugins PRIVATE
  GNCLAB_TEST_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}")
add_dependencies(test_plugins gnc_guidance gnc_controllers gnc_estimators)
