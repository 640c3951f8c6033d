# The host side of the firmware: the registry generator, the image
# build driver and the boards in the loop (SITL process, QEMU processor-in-the-loop).

add_library(gnclab_firmware_host STATIC generator.cpp host_design.cpp process.cpp image_build.cpp
  link_budget.cpp telemetry_log.cpp byte_stream.cpp pacer.cpp
  board_link.cpp lockstep.cpp board_computer.cpp uplink.cpp bridge.cpp)
target_include_directories(gnclab_firmware_host PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(gnclab_firmware_host PUBLIC gnclab_run gnclab_scenario gnclab_flight_core
  gnclab_plugin_host gnclab_ulog gnclab_common fmt::fmt Threads::Threads PRIVATE gnc_lqr_math Boost::headers)
target_compile_definitions(gnclab_firmware_host PRIVATE
  GNCLAB_SOURCE_ROOT="share/gnclab/source"
  GNCLAB_EIGEN_INCLUDE_DIRS="$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;>")

# What an image compiles, where gnclab looks for it (<exe>/../share/gnclab/source): in a build
# tree a link to the source tree, in an install a copy of the parts an image needs.
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/share/gnclab")
file(CREATE_LINK "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/share/gnclab/source" SYMBOLIC)
# (The plugins go into an image as their libraries' firmware archives, installed beside them.)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/firmware" DESTINATION share/gnclab/source)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/plugin_api/include" DESTINATION share/gnclab/source/plugin_api)
