# One firmware image, as its own CMake project (a board needs its own toolchain). Configured
# and built by `gnclab firmware build`, which generates its inputs:
#   GNC_BOARD          sitl | qemu-an386 | nano33ble
#   GNC_GENERATED_DIR  the folder with registry.cpp and plugins.cmake (the plugins' firmware
#                      archives and the include folders)
# Cortex-M4F boards: -DCMAKE_TOOLCHAIN_FILE=<gnclab>/firmware/cmake/arm-none-eabi.cmake
cmake_minimum_required(VERSION 3.25)
project(gnclab_firmware_image LANGUAGES C CXX)

foreach(input GNC_BOARD GNC_GENERATED_DIR)
  if(NOT ${input})
    message(FATAL_ERROR "${input} is not set; build images with `gnclab firmware build`")
  endif()
endforeach()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# gnclab checks these against the compilers that built each plugin archive.
file(WRITE "${CMAKE_BINARY_DIR}/compiler.txt"
  "C ${CMAKE_C_COMPILER_ID} ${CMAKE_C_COMPILER_VERSION}\nCXX ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\n")

include("${GNC_GENERATED_DIR}/plugins.cmake")
include("${CMAKE_CURRENT_LIST_DIR}/../cmake/gnclabFirmware.cmake")
gnc_firmware_image(gnclab_firmware BOARD "${GNC_BOARD}" REGISTRY "${GNC_GENERATED_DIR}/registry.cpp"
  PLUGIN_ARCHIVES ${GNC_PLUGIN_ARCHIVES} INCLUDE_DIRS ${GNC_INCLUDE_DIRS}
  SYSTEM_INCLUDE_DIRS ${GNC_SYSTEM_INCLUDE_DIRS})
