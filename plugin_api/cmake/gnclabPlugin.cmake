# gnc_add_plugin(<name> [C] SOURCES <src>... [OUTPUT_DIRECTORY <dir>])
#
# Builds the plugin library <name>.so (a loadable module whose one exported symbol is
# gnclab_plugin_entry) from sources that use gnclab/plugin.hpp. Any number of GNC_PLUGIN lines
# may share one library. Also defines <name>_static, an object library of the same sources
# compiled with GNC_PLUGIN_STATIC for a firmware image's static registry; it is only built when
# something links it.
#
# C: the sources are C and define the entry themselves with GNC_PLUGIN_ENTRY(count, at) from
# gnclab/plugin_api.h (a C-only project needs no C++ compiler).
#
# After each build, `gnclab plugins index` checks the library and writes <name>.manifest.json
# beside it (its plugins, ABI, and the SHA-256 of the library and of its sources and flags):
# gnclab uses only indexed libraries, and loads one only when a scenario selects its plugins.
# gnc_install_plugin(<name> DESTINATION <dir>) installs the library and indexes the installed
# file (install rewrites it, so its hash changes).
#
# Every library exports its entry symbol and nothing else (a linker version script: symbols of
# static libraries it links, Eigen's templates, the linker's section bounds stay inside), and
# the build fails when the entry is missing.
# (A global property: the function is called from other directories than the one including this.)
set_property(GLOBAL PROPERTY gnclab_plugin_cmake_dir "${CMAKE_CURRENT_LIST_DIR}")

function(gnc_add_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "C" "OUTPUT_DIRECTORY" "SOURCES")
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "gnc_add_plugin(${name}): SOURCES is required")
  endif()
  get_property(languages GLOBAL PROPERTY ENABLED_LANGUAGES)
  if(NOT arg_C AND NOT "CXX" IN_LIST languages)
    message(FATAL_ERROR "gnc_add_plugin(${name}): this project does not enable C++; for C sources "
                        "write gnc_add_plugin(${name} C SOURCES ...) and define the entry with "
                        "GNC_PLUGIN_ENTRY(count, at) from gnclab/plugin_api.h")
  endif()

  set(sources ${arg_SOURCES})
  if(NOT arg_C)
    set(entry "${CMAKE_CURRENT_BINARY_DIR}/${name}_gnclab_entry.cpp")
    file(GENERATE OUTPUT "${entry}" CONTENT "#include <gnclab/plugin_entry.hpp>\n")
    list(APPEND sources "${entry}")
  endif()
  set(exports "${CMAKE_CURRENT_BINARY_DIR}/gnclab_plugin_exports.map")
  if(NOT EXISTS "${exports}")
    file(WRITE "${exports}" "{\n  global: gnclab_plugin_entry;\n  local: *;\n};\n")
  endif()

  add_library(${name} MODULE ${sources})
  target_link_libraries(${name} PRIVATE gnclab::plugin_api)
  if(NOT arg_C)
    target_compile_features(${name} PRIVATE cxx_std_20)
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX "" SUFFIX ".so"
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LINK_DEPENDS "${exports}")
  target_link_options(${name} PRIVATE "LINKER:-z,defs" "LINKER:--version-script=${exports}")
  if(arg_OUTPUT_DIRECTORY)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${arg_OUTPUT_DIRECTORY}")
  endif()
  get_property(cmake_dir GLOBAL PROPERTY gnclab_plugin_cmake_dir)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND "${CMAKE_COMMAND}" "-DLIBRARY=$<TARGET_FILE:${name}>" "-DNM=${CMAKE_NM}"
            -P "${cmake_dir}/gnclabCheckExports.cmake"
    VERBATIM)
  set(index_sources)
  foreach(source IN LISTS sources)
    get_filename_component(source "${source}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND index_sources "${source}")
  endforeach()
  if(arg_C)
    set(language C)
  else()
    set(language CXX)
  endif()
  string(TOUPPER "${CMAKE_BUILD_TYPE}" config)
  set(flags "${CMAKE_${language}_COMPILER_ID} ${CMAKE_${language}_COMPILER_VERSION} ${CMAKE_${language}_FLAGS} ${CMAKE_${language}_FLAGS_${config}}")
  set_target_properties(${name} PROPERTIES GNCLAB_INDEX_SOURCES "${index_sources}" GNCLAB_INDEX_FLAGS "${flags}")
  gnc_index_plugin(${name})

  add_library(${name}_static OBJECT EXCLUDE_FROM_ALL ${arg_SOURCES})
  target_link_libraries(${name}_static PUBLIC gnclab::plugin_api)
  if(NOT arg_C)
    target_compile_features(${name}_static PRIVATE cxx_std_20)
  endif()
  target_compile_definitions(${name}_static PRIVATE GNC_PLUGIN_STATIC)
endfunction()

# gnc_index_plugin(<target>): after each build of the MODULE library <target>, run
# `gnclab plugins index` on it (for a library not built by gnc_add_plugin).
function(gnc_index_plugin name)
  get_property(gnclab GLOBAL PROPERTY gnclab_executable)
  get_property(gnclab_target GLOBAL PROPERTY gnclab_executable_target)
  if(gnclab_target)
    add_dependencies(${name} ${gnclab_target})
  endif()
  get_target_property(sources ${name} GNCLAB_INDEX_SOURCES)
  get_target_property(flags ${name} GNCLAB_INDEX_FLAGS)
  set(with_sources)
  if(sources)
    set(with_sources --sources ${sources} --flags "${flags}")
  endif()
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND "${gnclab}" plugins index "$<TARGET_FILE:${name}>" ${with_sources}
    VERBATIM)
endfunction()

# gnc_install_plugin(<name> DESTINATION <dir>): installs the plugin library <name> into <dir>
# (relative to the install prefix, or absolute) and writes the installed file's manifest.
function(gnc_install_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "DESTINATION" "")
  if(NOT arg_DESTINATION)
    message(FATAL_ERROR "gnc_install_plugin(${name}): DESTINATION is required")
  endif()
  install(TARGETS ${name} LIBRARY DESTINATION "${arg_DESTINATION}")
  get_property(gnclab GLOBAL PROPERTY gnclab_executable)
  get_target_property(sources ${name} GNCLAB_INDEX_SOURCES)
  get_target_property(flags ${name} GNCLAB_INDEX_FLAGS)
  set(with_sources "")
  if(sources)
    string(REPLACE ";" "\" \"" quoted "${sources}")
    set(with_sources "--sources \"${quoted}\" --flags \"${flags}\"")
  endif()
  install(CODE "
    set(library \"${arg_DESTINATION}/$<TARGET_FILE_NAME:${name}>\")
    if(NOT IS_ABSOLUTE \"\${library}\")
      set(library \"\${CMAKE_INSTALL_PREFIX}/\${library}\")
    endif()
    execute_process(COMMAND \"${gnclab}\" plugins index \"\$ENV{DESTDIR}\${library}\" ${with_sources}
                    RESULT_VARIABLE failed)
    if(failed)
      message(FATAL_ERROR \"gnclab plugins index failed on the installed \${library}\")
    endif()")
endfunction()
