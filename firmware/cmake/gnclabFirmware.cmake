# gnc_firmware_image(<name> BOARD <sitl|qemu-an386|nano33ble> REGISTRY <registry.cpp>
#                    [PLUGIN_ARCHIVES <archive>...] [INCLUDE_DIRS <dir>...]
#                    [SYSTEM_INCLUDE_DIRS <dir>...])
#
# One firmware image: the flight core, the firmware application, the board, the generated
# static registry (gnclab firmware build writes it) and the plugin libraries' firmware archives
# it references (gnc_add_plugin builds them: host-sitl for sitl, cortex-m4f for the others, with
# the flags this file gives the image's own code). For the Cortex-M4F boards configure the
# project with firmware/cmake/arm-none-eabi.cmake as the toolchain file; sitl uses the host
# compiler.
get_filename_component(GNCLAB_FIRMWARE_DIR "${CMAKE_CURRENT_LIST_DIR}/.." ABSOLUTE)

function(gnc_firmware_image name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "BOARD;REGISTRY"
    "PLUGIN_ARCHIVES;INCLUDE_DIRS;SYSTEM_INCLUDE_DIRS")
  set(fw "${GNCLAB_FIRMWARE_DIR}")
  set(firmware_sources
    "${fw}/core/mixer.cpp" "${fw}/core/calibration.cpp" "${fw}/core/supervisor.cpp"
    "${fw}/core/flight_core.cpp" "${fw}/core/esc.cpp" "${fw}/core/state_machine.cpp"
    "${fw}/core/link/cobs.cpp" "${fw}/core/link/messages.cpp"
    "${fw}/app/registry.cpp" "${fw}/app/firmware.cpp")
  set(cortex_m4 OFF)
  if(arg_BOARD STREQUAL "sitl")
    list(APPEND firmware_sources "${fw}/boards/sitl/main.cpp")
  elseif(arg_BOARD STREQUAL "qemu-an386" OR arg_BOARD STREQUAL "nano33ble")
    set(cortex_m4 ON)
    string(REPLACE "-" "_" board_dir "${arg_BOARD}")
    list(APPEND firmware_sources "${fw}/boards/cortex_m4/startup.cpp"
      "${fw}/boards/cortex_m4/runtime.cpp" "${fw}/boards/cortex_m4/main.cpp"
      "${fw}/boards/${board_dir}/board.cpp")
    if(arg_BOARD STREQUAL "qemu-an386")
      set(linker_script "${fw}/boards/qemu_an386/an386.ld")
    else()
      set(linker_script "${fw}/boards/nano33ble/nrf52840.ld")
    endif()
  else()
    message(FATAL_ERROR "gnc_firmware_image: unknown BOARD '${arg_BOARD}' "
                        "(sitl, qemu-an386, nano33ble)")
  endif()

  add_executable(${name} ${firmware_sources} "${arg_REGISTRY}")
  target_link_libraries(${name} PRIVATE ${arg_PLUGIN_ARCHIVES})
  target_include_directories(${name} PRIVATE "${fw}" ${arg_INCLUDE_DIRS})
  target_include_directories(${name} SYSTEM PRIVATE ${arg_SYSTEM_INCLUDE_DIRS})
  target_compile_features(${name} PRIVATE cxx_std_20)
  set_target_properties(${name} PROPERTIES CXX_EXTENSIONS OFF)
  # The board rules (no exceptions, no RTTI, single precision); gnc_add_plugin compiles the
  # cortex-m4f archives with the same (plugin_api/cmake/gnclabPlugin.cmake).
  target_compile_options(${name} PRIVATE -fno-exceptions -fno-rtti -fno-threadsafe-statics
    -ffunction-sections -fdata-sections -Wall -Wextra -Wpedantic -Wdouble-promotion -Werror)
  if(cortex_m4)
    set(cpu -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
    # -Os (after the build type's -O3): the image within 256 KB of flash; a flight step stays
    # well under the 8.4 ms period all the same (bench_firmware).
    target_compile_options(${name} PRIVATE ${cpu} -Os)
    # Eigen puts temporaries of up to 128 KB on the stack (alloca) by default: far more than a
    # board's stack. Above 4 KB they go to the (boot) heap instead.
    target_compile_definitions(${name} PRIVATE EIGEN_STACK_ALLOCATION_LIMIT=4096)
    target_link_options(${name} PRIVATE ${cpu} --specs=nano.specs -nostartfiles
      "-L${fw}/boards/cortex_m4" "-T${linker_script}" -Wl,--gc-sections -Wl,--wrap=malloc
      "-Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map")
    set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS "${linker_script}")
  else()
    target_link_options(${name} PRIVATE -Wl,--gc-sections)
  endif()
endfunction()
