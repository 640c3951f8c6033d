# The desktop host: simulator, plugin loader, scenario loader, runner and the gnclab CLI.
add_library(gnclab_common STATIC common/suggest.cpp common/json.cpp common/json_reader.cpp
  common/text_file.cpp)
target_include_directories(gnclab_common PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(gnclab_common PUBLIC fmt::fmt)

add_subdirectory(sim)
add_subdirectory(plugins)
add_subdirectory(scenario)
add_subdirectory(run)
add_subdirectory(compare)
add_subdirectory(report)
add_subdirectory(firmware)
add_subdirectory(bench)
add_subdirectory(cli)
