cmake_minimum_required(VERSION 3.25)
project(gnclab VERSION 0.2.0 LANGUAGES C CXX)

option(GNCLAB_WERROR "Treat warnings in project code as errors" OFF)
option(GNCLAB_BUILD_TESTS "Build the tests and benchmarks" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
# Build tree mirrors the install tree, so the host finds its built-in plugins the same way in
# both: <prefix>/bin/gnclab and <prefix>/lib/gnclab/plugins/*.so.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(GNCLAB_PLUGIN_DIR_NAME "${CMAKE_INSTALL_LIBDIR}/gnclab/plugins")
set(GNCLAB_BUILTIN_PLUGIN_DIR "${CMAKE_BINARY_DIR}/${GNCLAB_PLUGIN_DIR_NAME}")

add_compile_options(-Wall -Wextra -Wpedantic)
if(GNCLAB_WERROR)
  add_compile_options(-Werror)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)
find_package(Threads REQUIRED)  # the output folder lock's refresher  # SHA-256 of plugin libraries (manifests)

add_subdirectory(plugin_api)
add_subdirectory(firmware)
add_subdirectory(plugins)
add_subdirectory(host)

if(GNCLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
