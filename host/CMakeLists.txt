# The desktop host: simulator, plugin loader, scenario loader, runner and the gnclab CLI.
# The version and git revision, regenerated at every build (written only when they change).
set(version_cpp "${CMAKE_CURRENT_BINARY_DIR}/version.cpp")
add_custom_target(gnclab_version_stamp
  COMMAND "${CMAKE_COMMAND}" -D "OUTPUT=${version_cpp}" -D "SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    -D "VERSION=${PROJECT_VERSION}" -P "${CMAKE_CURRENT_SOURCE_DIR}/common/version.cmake"
  BYPRODUCTS "${version_cpp}" VERBATIM)
add_library(gnclab_common STATIC common/suggest.cpp common/json.cpp common/text_file.cpp common/fatal_signal.cpp
  common/folder_lock.cpp common/content_hash.cpp common/write_fully.cpp
  "${version_cpp}")
add_dependencies(gnclab_common gnclab_version_stamp)
target_include_directories(gnclab_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(gnclab_common PUBLIC fmt::fmt nlohmann_json::nlohmann_json Threads::Threads)

add_subdirectory(sim)
add_subdirectory(plugins)
add_subdirectory(scenario)
add_subdirectory(log)
add_subdirectory(run)
add_subdirectory(compare)
add_subdirectory(report)
add_subdirectory(firmware)
add_subdirectory(station)
add_subdirectory(bench)
add_subdirectory(cli)
