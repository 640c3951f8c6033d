# The built-in plugins. Pure algorithms live header-only in lib/ (the firmware compiles the same
# code); the plugin glue is one source per plugin, grouped into one library per kind.
add_library(gnclab_plugins_lib INTERFACE)
target_include_directories(gnclab_plugins_lib INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(gnclab_plugins_lib INTERFACE gnclab::plugin_api)

function(gnc_add_builtin_plugin name)
  gnc_add_plugin(${name} ${ARGN} OUTPUT_DIRECTORY "${GNCLAB_BUILTIN_PLUGIN_DIR}")
  set_property(GLOBAL APPEND PROPERTY GNCLAB_BUILTIN_PLUGINS ${name})  # firmware's static catalog
  target_link_libraries(${name} PRIVATE gnclab_plugins_lib)
  target_link_libraries(${name}_static PUBLIC gnclab_plugins_lib)
  gnc_install_plugin(${name} DESTINATION "${GNCLAB_PLUGIN_DIR_NAME}")
endfunction()

gnc_add_builtin_plugin(gnc_guidance SOURCES
  guidance/go_to_point.cpp guidance/setpoint_schedule.cpp guidance/waypoint.cpp)
gnc_add_builtin_plugin(gnc_controllers SOURCES
  controllers/pid_inner.cpp controllers/pid_cascaded.cpp controllers/open_loop.cpp)
add_subdirectory(estimators)
add_subdirectory(controllers/lqr)
