# gnc_add_plugin(<name> [C] SOURCES <src>... [OUTPUT_DIRECTORY <dir>]
#                [FIRMWARE_TARGETS <host-sitl|cortex-m4f>...] [NO_FIRMWARE])
#
# Builds the plugin library <name>.so (a loadable module whose one exported symbol is
# gnclab_plugin_entry) from sources that use gnclab/plugin.hpp. Any number of GNC_PLUGIN lines
# may share one library.
#
# C: the sources are C and define the entry themselves with GNC_PLUGIN_ENTRY(count, at) from
# gnclab/plugin_api.h (a C-only project needs no C++ compiler).
#
# From the same sources it builds the firmware archives an image links (`gnclab firmware
# build`), beside the library (FIRMWARE_TARGETS picks some, NO_FIRMWARE none: for plugins
# that use what a board lacks, files or threads):
#   <name>.host-sitl.a    for the SITL board: the host compiler and the library's own flags
#   <name>.cortex-m4f.a   for the Cortex-M4F boards, when arm-none-eabi-g++ is on PATH: the
#                         image's flags (-Os, hard float, no exceptions, no RTTI)
# Each is one partially linked object (ld -r) whose only global symbols are its entry
# gnclab_plugin_entry_<name> (<name> with any character outside [A-Za-z0-9_] as '_') and, in
# the cortex-m4f archive of C++ plugins, gnclab_plugin_<name>_<i>, the i-th plugin's descriptor
# (so an image holds only the plugins it selects); its descriptors are in its own section
# gnc_plugins_<name>. So libraries with the same class, helper or template names link into one
# image side by side. The archives compile the
# library's sources and those of the static and object libraries of this project it links, with
# its include folders and compile definitions (its compile options are host options: they go
# into the host-sitl archive only).
#
# After each build, `gnclab plugins index` checks the library and writes <name>.manifest.json
# beside it (its plugins, ABI, the SHA-256 of the library and of its sources and flags, and each
# archive with the sources hash it was built from): gnclab uses only indexed libraries, loads
# one only when a scenario selects its plugins, and refuses an archive built from other sources.
# gnc_install_plugin(<name> DESTINATION <dir>) installs the library, its archives and manifest,
# and indexes the installed file (install rewrites it, so its hash changes).
#
# Also defines <name>_static, an object library of the same sources compiled with
# GNC_PLUGIN_STATIC (each GNC_PLUGIN(Class) then defines `gnc_plugin_descriptor_<Class>`), for
# unit tests that link plugins directly; it is only built when something links it.
#
# Every library exports its entry symbol and nothing else (a linker version script: symbols of
# static libraries it links, Eigen's templates, the linker's section bounds stay inside), and
# the build fails when the entry is missing.
# (A global property: the function is called from other directories than the one including this.)
set_property(GLOBAL PROPERTY gnclab_plugin_cmake_dir "${CMAKE_CURRENT_LIST_DIR}")

function(gnc_add_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "C;NO_FIRMWARE" "OUTPUT_DIRECTORY" "SOURCES;FIRMWARE_TARGETS")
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
  set_target_properties(${name} PROPERTIES GNCLAB_INDEX_SOURCES "${index_sources}" GNCLAB_INDEX_FLAGS "${flags}"
    GNCLAB_LANGUAGE ${language})
  gnc_index_plugin(${name})
  # At the end of the configuration, when every target_link_libraries and
  # target_include_directories of the library has been seen (EVAL: a deferred call's arguments
  # are otherwise expanded when it runs, after this function's variables are gone).
  if(NOT arg_FIRMWARE_TARGETS)
    set(arg_FIRMWARE_TARGETS host-sitl cortex-m4f)
  endif()
  foreach(target IN LISTS arg_FIRMWARE_TARGETS)
    if(NOT target MATCHES "^(host-sitl|cortex-m4f)$")
      message(FATAL_ERROR "gnc_add_plugin(${name}): FIRMWARE_TARGETS '${target}' is not host-sitl or cortex-m4f")
    endif()
  endforeach()
  if(NOT arg_NO_FIRMWARE)
    cmake_language(EVAL CODE
      "cmake_language(DEFER DIRECTORY [[${CMAKE_SOURCE_DIR}]] CALL _gnc_add_firmware_archives [[${name}]] ${arg_FIRMWARE_TARGETS})")
  endif()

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

# gnc_install_plugin(<name> DESTINATION <dir>): installs the plugin library <name> with its
# firmware archives into <dir> (relative to the install prefix, or absolute) and writes the
# installed file's manifest.
function(gnc_install_plugin name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "DESTINATION" "")
  if(NOT arg_DESTINATION)
    message(FATAL_ERROR "gnc_install_plugin(${name}): DESTINATION is required")
  endif()
  # The build's manifest first: indexing the installed library keeps its archives' entries
  # (each with the sources hash it was built from).
  set(folder "$<TARGET_FILE_DIR:${name}>")
  install(FILES "${folder}/${name}.manifest.json" DESTINATION "${arg_DESTINATION}")
  install(TARGETS ${name} LIBRARY DESTINATION "${arg_DESTINATION}")
  install(FILES "${folder}/${name}.host-sitl.a" "${folder}/${name}.cortex-m4f.a" DESTINATION "${arg_DESTINATION}"
          OPTIONAL)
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

# ---- firmware archives ------------------------------------------------------------------------
# The image's Cortex-M4F tools.
find_program(GNCLAB_ARM_CXX arm-none-eabi-g++)
find_program(GNCLAB_ARM_CC arm-none-eabi-gcc)
find_program(GNCLAB_ARM_LD arm-none-eabi-ld)
find_program(GNCLAB_ARM_OBJCOPY arm-none-eabi-objcopy)
find_program(GNCLAB_ARM_AR arm-none-eabi-ar)
find_program(GNCLAB_ARM_NM arm-none-eabi-nm)
find_program(GNCLAB_ARM_READELF arm-none-eabi-readelf)
find_program(GNCLAB_ARM_OBJDUMP arm-none-eabi-objdump)
if(NOT GNCLAB_ARM_CXX OR NOT GNCLAB_ARM_CC OR NOT GNCLAB_ARM_OBJDUMP)
  message(STATUS "gnclab: no arm-none-eabi-gcc toolchain on PATH, so plugins get no cortex-m4f firmware "
                 "archive (install gcc-arm-none-eabi, binutils-arm-none-eabi and libstdc++-arm-none-eabi-newlib, "
                 "then configure again)")
endif()

# The sources of `target` and of the static and object libraries of this project it links.
function(_gnc_archive_sources target out)
  get_target_property(aliased ${target} ALIASED_TARGET)
  if(aliased)
    set(target ${aliased})
  endif()
  get_target_property(type ${target} TYPE)
  get_target_property(imported ${target} IMPORTED)
  set(result "")
  if(type STREQUAL "INTERFACE_LIBRARY" OR (imported AND NOT type MATCHES "STATIC|OBJECT"))
    set(${out} "" PARENT_SCOPE)
    return()
  endif()
  if(imported)
    message(WARNING "gnc_add_plugin: the plugin library links the prebuilt ${target}, which a "
                    "firmware archive cannot contain: no firmware archives are built")
    set(${out} "NOTFOUND" PARENT_SCOPE)
    return()
  endif()
  get_target_property(sources ${target} SOURCES)
  get_target_property(dir ${target} SOURCE_DIR)
  foreach(source IN LISTS sources)
    if(NOT source MATCHES "^\\$<" AND NOT source MATCHES "\\.(h|hh|hpp|hxx|inl)$")
      cmake_path(ABSOLUTE_PATH source BASE_DIRECTORY "${dir}" NORMALIZE)
      list(APPEND result "${source}")
    endif()
  endforeach()
  get_target_property(links ${target} LINK_LIBRARIES)
  foreach(link IN LISTS links)
    if(TARGET ${link})
      _gnc_archive_sources(${link} more)
      if(more STREQUAL "NOTFOUND")
        set(${out} "NOTFOUND" PARENT_SCOPE)
        return()
      endif()
      list(APPEND result ${more})
    endif()
  endforeach()
  list(REMOVE_DUPLICATES result)
  set(${out} "${result}" PARENT_SCOPE)
endfunction()

# The folder the library <name> is built into (where its manifest and archives go).
function(_gnc_library_folder name out)
  get_target_property(folder ${name} LIBRARY_OUTPUT_DIRECTORY)
  if(NOT folder)
    get_target_property(folder ${name} BINARY_DIR)
  endif()
  set(${out} "${folder}" PARENT_SCOPE)
endfunction()

# One archive from `objects`: partially linked, its descriptors' section and entry renamed after
# the library, every other symbol made local; then recorded in the library's manifest.
function(_gnc_archive_command name target objects depends ld objcopy nm ar readelf objdump compiler out)
  get_property(cmake_dir GLOBAL PROPERTY gnclab_plugin_cmake_dir)
  get_property(gnclab GLOBAL PROPERTY gnclab_executable)
  get_target_property(sources ${name} GNCLAB_INDEX_SOURCES)
  get_target_property(flags ${name} GNCLAB_INDEX_FLAGS)
  _gnc_library_folder(${name} folder)
  set(archive "${folder}/${name}.${target}.a")
  set(index "${gnclab}" plugins index "$<TARGET_FILE:${name}>" --archive "${target}=${archive}"
    --compiler "${compiler}" --sources ${sources} --flags "${flags}")
  add_custom_command(OUTPUT "${archive}"
    COMMAND "${CMAKE_COMMAND}" "-DOBJECTS=${objects}" "-DLIBRARY=${name}" "-DLD=${ld}"
            "-DOBJCOPY=${objcopy}" "-DNM=${nm}" "-DAR=${ar}" "-DREADELF=${readelf}"
            "-DOBJDUMP=${objdump}" "-DOUTPUT=${archive}" "-DINDEX=${index}"
            -P "${cmake_dir}/gnclabFirmwareArchive.cmake"
    DEPENDS ${depends} "${cmake_dir}/gnclabFirmwareArchive.cmake" "${cmake_dir}/gnclabEntrySymbols.cmake"
    COMMENT "Firmware archive ${name}.${target}.a"
    VERBATIM)
  set(${out} "${archive}" PARENT_SCOPE)
endfunction()

function(_gnc_add_firmware_archives name)
  set(targets ${ARGN})
  _gnc_archive_sources(${name} sources)
  if(sources STREQUAL "NOTFOUND")
    return()
  endif()
  get_target_property(language ${name} GNCLAB_LANGUAGE)
  set(includes "$<TARGET_PROPERTY:${name},INCLUDE_DIRECTORIES>")
  set(definitions "$<TARGET_PROPERTY:${name},COMPILE_DEFINITIONS>")

  # host-sitl: the host compiler with the library's own settings and links (so the usage
  # requirements it gets from them, system include folders among them, are the same), as
  # position-independent code (the SITL program is a PIE).
  set(archives "")
  if("host-sitl" IN_LIST targets)
    add_library(${name}_host_sitl OBJECT ${sources})
    foreach(property INCLUDE_DIRECTORIES COMPILE_DEFINITIONS COMPILE_OPTIONS LINK_LIBRARIES)
      get_target_property(value ${name} ${property})
      if(value)
        set_property(TARGET ${name}_host_sitl APPEND PROPERTY ${property} "${value}")
      endif()
    endforeach()
    # GCC's "unique" symbols (static locals of inline functions, inline variables) cannot be
    # made local; as plain weak symbols they can.
    target_compile_options(${name}_host_sitl PRIVATE $<$<COMPILE_LANG_AND_ID:CXX,GNU>:-fno-gnu-unique>)
    set_target_properties(${name}_host_sitl PROPERTIES POSITION_INDEPENDENT_CODE ON
      C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
    foreach(property C_STANDARD CXX_STANDARD CXX_EXTENSIONS C_EXTENSIONS)
      get_target_property(value ${name} ${property})
      if(value)
        set_target_properties(${name}_host_sitl PROPERTIES ${property} "${value}")
      endif()
    endforeach()
    if(language STREQUAL "CXX")
      target_compile_features(${name}_host_sitl PRIVATE cxx_std_20)
    endif()
    _gnc_archive_command(${name} host-sitl "$<TARGET_OBJECTS:${name}_host_sitl>"
      "${name}_host_sitl;$<TARGET_OBJECTS:${name}_host_sitl>" "${CMAKE_LINKER}" "${CMAKE_OBJCOPY}"
      "${CMAKE_NM}" "${CMAKE_AR}" "" "" "${CMAKE_${language}_COMPILER_ID} ${CMAKE_${language}_COMPILER_VERSION}" host_sitl)
    list(APPEND archives "${host_sitl}")
  endif()

  # cortex-m4f: arm-none-eabi-gcc with the flags the image compiles its own code with
  # (firmware/cmake/gnclabFirmware.cmake), one command per source.
  set(cortex_flags -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -Os -DNDEBUG
    -ffunction-sections -fdata-sections -DEIGEN_STACK_ALLOCATION_LIMIT=4096)
  set(cortex_cxx_flags -fno-exceptions -fno-rtti -fno-threadsafe-statics)
  if("cortex-m4f" IN_LIST targets AND GNCLAB_ARM_CXX AND GNCLAB_ARM_CC AND GNCLAB_ARM_LD AND GNCLAB_ARM_OBJCOPY AND GNCLAB_ARM_AR
     AND GNCLAB_ARM_NM AND GNCLAB_ARM_READELF AND GNCLAB_ARM_OBJDUMP)
    execute_process(COMMAND "${GNCLAB_ARM_CXX}" -dumpfullversion OUTPUT_VARIABLE arm_version
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    get_target_property(binary_dir ${name} BINARY_DIR)
    set(objects "")
    set(index 0)
    set(c_standard "$<TARGET_PROPERTY:${name},C_STANDARD>")
    set(cxx_standard "$<TARGET_PROPERTY:${name},CXX_STANDARD>")
    foreach(source IN LISTS sources)
      get_filename_component(stem "${source}" NAME)
      set(object "${binary_dir}/${name}.cortex-m4f/${index}_${stem}.o")
      if(source MATCHES "\\.c$")
        set(compile "${GNCLAB_ARM_CC}" ${cortex_flags}
          "-std=$<IF:$<BOOL:${c_standard}>,c${c_standard},gnu17>")
      else()
        set(compile "${GNCLAB_ARM_CXX}" ${cortex_flags} ${cortex_cxx_flags}
          "-std=$<IF:$<BOOL:${cxx_standard}>,c++${cxx_standard},c++20>")
      endif()
      add_custom_command(OUTPUT "${object}"
        COMMAND ${compile} "$<$<BOOL:${includes}>:-I$<JOIN:${includes},;-I>>"
                "$<$<BOOL:${definitions}>:-D$<JOIN:${definitions},;-D>>"
                -MD -MF "${object}.d" -c "${source}" -o "${object}"
        DEPENDS "${source}" DEPFILE "${object}.d"
        COMMENT "Building ${stem} for cortex-m4f (${name})"
        COMMAND_EXPAND_LISTS VERBATIM)
      list(APPEND objects "${object}")
      math(EXPR index "${index} + 1")
    endforeach()
    _gnc_archive_command(${name} cortex-m4f "${objects}" "${objects}" "${GNCLAB_ARM_LD}"
      "${GNCLAB_ARM_OBJCOPY}" "${GNCLAB_ARM_NM}" "${GNCLAB_ARM_AR}" "${GNCLAB_ARM_READELF}" "${GNCLAB_ARM_OBJDUMP}"
      "GNU ${arm_version}" cortex)
    list(APPEND archives "${cortex}")
  endif()

  if(NOT archives)
    return()
  endif()
  add_custom_target(${name}_firmware_archives ALL DEPENDS ${archives})
  # After the library: its post-build step writes the manifest the archives are added to.
  add_dependencies(${name}_firmware_archives ${name})
endfunction()
