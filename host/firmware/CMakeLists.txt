# The host side of the firmware: the static-plugin catalog, the registry generator, the image
# build driver and the boards in the loop (SITL process, QEMU processor-in-the-loop).

# ---- the static catalog ------------------------------------------------------------------------
# Every built-in plugin library (plugins/CMakeLists.txt records them) is linked here as its
# <lib>_static object library, and a generated table lists each GNC_PLUGIN(Class) line found in
# its sources as `&gnc_plugin_descriptor_<Class>`. The host then knows, from the compiled
# descriptors themselves, which plugin id has which static symbol and which sources (with the
# static libraries they link, e.g. the LQR design math) an image must compile to get it.

# The sources of `target` and of every static/object library of this project it links.
function(gnc_static_sources target out)
  set(result "")
  get_target_property(aliased ${target} ALIASED_TARGET)
  if(aliased)
    set(target ${aliased})
  endif()
  get_target_property(type ${target} TYPE)
  get_target_property(imported ${target} IMPORTED)
  if(imported OR type STREQUAL "INTERFACE_LIBRARY")
    set(${out} "" PARENT_SCOPE)
    return()
  endif()
  get_target_property(sources ${target} SOURCES)
  get_target_property(dir ${target} SOURCE_DIR)
  foreach(source IN LISTS sources)
    if(NOT source MATCHES "^\\$<")
      cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY "${dir}" NORMALIZE)
      list(APPEND result "${source}")
    endif()
  endforeach()
  get_target_property(links ${target} LINK_LIBRARIES)
  foreach(link IN LISTS links)
    if(TARGET ${link})
      gnc_static_sources(${link} more)
      list(APPEND result ${more})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES result)
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

# The include folders `target` compiles with: its own and its linked targets' interfaces, the
# build-tree side of $<BUILD_INTERFACE:...> (the image compiles from the source tree's copy).
function(gnc_static_include_dirs target out)
  set(result "")
  get_target_property(aliased ${target} ALIASED_TARGET)
  if(aliased)
    set(target ${aliased})
  endif()
  set(dirs "")
  get_target_property(type ${target} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    get_target_property(own ${target} INCLUDE_DIRECTORIES)
    if(own)
      list(APPEND dirs ${own})
    endif()
  endif()
  get_target_property(interface ${target} INTERFACE_INCLUDE_DIRECTORIES)
  if(interface)
    list(APPEND dirs ${interface})
  endif()
  foreach(dir IN LISTS dirs)
    if(dir MATCHES "^\\$<BUILD_INTERFACE:(.*)>$")
      list(APPEND result "${CMAKE_MATCH_1}")
    elseif(NOT dir MATCHES "^\\$<")
      list(APPEND result "${dir}")
    endif()
  endforeach()
  get_target_property(links ${target} LINK_LIBRARIES)
  get_target_property(interface_links ${target} INTERFACE_LINK_LIBRARIES)
  foreach(link IN LISTS links interface_links)
    if(TARGET ${link})
      gnc_static_include_dirs(${link} more)
      list(APPEND result ${more})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES result)
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

# Paths under the source tree are written relative to it: gnclab finds its sources at
# <prefix>/share/gnclab/source (installed, or a link to the tree in a build), so neither the
# binary nor the catalog names the tree it was built from.
function(gnc_relative_to_source paths out)
  set(result "")
  foreach(path IN LISTS ${paths})
    cmake_path(IS_PREFIX PROJECT_SOURCE_DIR "${path}" NORMALIZE inside)
    if(inside)
      cmake_path(RELATIVE_PATH path BASE_DIRECTORY "${PROJECT_SOURCE_DIR}")
    endif()
    list(APPEND result "${path}")
  endforeach()
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

get_property(plugin_libraries GLOBAL PROPERTY GNCLAB_BUILTIN_PLUGINS)
set(declarations "")
set(library_rows "")
set(plugin_rows "")
set(library_index 0)
foreach(library IN LISTS plugin_libraries)
  gnc_static_sources(${library}_static sources)
  get_target_property(own_sources ${library}_static SOURCES)
  get_target_property(own_dir ${library}_static SOURCE_DIR)
  foreach(source IN LISTS own_sources)
    cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY "${own_dir}" NORMALIZE)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${source}")
    file(STRINGS "${source}" lines REGEX "^GNC_PLUGIN\\([A-Za-z_][A-Za-z0-9_]*\\)")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^GNC_PLUGIN\\(([A-Za-z0-9_]+)\\).*" "\\1" class "${line}")
      string(APPEND declarations
        "extern \"C\" const gnc_plugin_descriptor gnc_plugin_descriptor_${class};\n")
      string(APPEND plugin_rows
        "    {&gnc_plugin_descriptor_${class}, \"gnc_plugin_descriptor_${class}\", ${library_index}},\n")
    endforeach()
  endforeach()
  gnc_relative_to_source(sources relative_sources)
  string(JOIN ";" source_list ${relative_sources})
  gnc_static_include_dirs(${library}_static include_dirs)
  gnc_relative_to_source(include_dirs relative_include_dirs)
  string(JOIN ";" include_list ${relative_include_dirs})
  string(APPEND library_rows "    {\"${library}\", \"${source_list}\",\n     \"${include_list}\"},\n")
  math(EXPR library_index "${library_index} + 1")
endforeach()

set(catalog "${CMAKE_CURRENT_BINARY_DIR}/static_catalog_table.cpp")
file(GENERATE OUTPUT "${catalog}" CONTENT
"// Generated by host/firmware/CMakeLists.txt from the built-in plugin libraries. Do not edit.
#include \"firmware/static_catalog.hpp\"

${declarations}
namespace gnc::firmware {

const CatalogLibrary catalog_libraries[] = {
${library_rows}};
const CatalogPlugin catalog_plugins[] = {
${plugin_rows}};
const std::size_t catalog_library_count = ${library_index};
const std::size_t catalog_plugin_count = sizeof catalog_plugins / sizeof catalog_plugins[0];

}  // namespace gnc::firmware
")

add_library(gnclab_firmware_host STATIC static_catalog.cpp generator.cpp host_design.cpp process.cpp
  image_build.cpp board_computer.cpp "${catalog}")
target_include_directories(gnclab_firmware_host PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(gnclab_firmware_host PUBLIC gnclab_run gnclab_scenario gnclab_flight_core
  gnclab_common fmt::fmt PRIVATE gnc_lqr_math)
foreach(library IN LISTS plugin_libraries)
  target_link_libraries(gnclab_firmware_host PRIVATE ${library}_static)
endforeach()
target_compile_definitions(gnclab_firmware_host PRIVATE
  GNCLAB_SOURCE_ROOT="share/gnclab/source"
  GNCLAB_EIGEN_INCLUDE_DIRS="$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,;>")

# What an image compiles, where gnclab looks for it (<exe>/../share/gnclab/source): in a build
# tree a link to the source tree, in an install a copy of the parts an image needs.
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/share/gnclab")
file(CREATE_LINK "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}/share/gnclab/source" SYMBOLIC)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/firmware" "${PROJECT_SOURCE_DIR}/plugins"
  DESTINATION share/gnclab/source)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/plugin_api/include" DESTINATION share/gnclab/source/plugin_api)
