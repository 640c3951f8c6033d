# The plugin ABI: C header, header-only C++ helper, and the CMake package plugin authors use.
add_library(gnclab_plugin_api INTERFACE)
add_library(gnclab::plugin_api ALIAS gnclab_plugin_api)
target_include_directories(gnclab_plugin_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(gnclab_plugin_api INTERFACE cxx_std_20)
set_target_properties(gnclab_plugin_api PROPERTIES EXPORT_NAME plugin_api)

include(cmake/gnclabPlugin.cmake)
# In this tree, the gnclab being built indexes the plugins built beside it.
set_property(GLOBAL PROPERTY gnclab_executable "$<TARGET_FILE:gnclab>")
set_property(GLOBAL PROPERTY gnclab_executable_target gnclab)

include(CMakePackageConfigHelpers)
set(config_dir "${CMAKE_INSTALL_LIBDIR}/cmake/gnclab")
install(DIRECTORY include/gnclab DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
install(TARGETS gnclab_plugin_api EXPORT gnclabTargets)
install(EXPORT gnclabTargets NAMESPACE gnclab:: DESTINATION "${config_dir}")
configure_package_config_file(cmake/gnclabConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/gnclabConfig.cmake" INSTALL_DESTINATION "${config_dir}")
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/gnclabConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/gnclabConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/gnclabConfigVersion.cmake" cmake/gnclabPlugin.cmake
  cmake/gnclabCheckExports.cmake cmake/gnclabFirmwareArchive.cmake cmake/gnclabEntrySymbols.cmake
  DESTINATION "${config_dir}")
