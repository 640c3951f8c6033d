# cmake -DOBJECTS=<o;...> -DLIBRARY=<name> -DLD=<ld> -DOBJCOPY=<objcopy> -DNM=<nm> -DAR=<ar>
#       -DOUTPUT=<name>.<target>.a -P gnclabFirmwareArchive.cmake
#
# A plugin library's firmware archive: its objects partially linked into one (section groups
# resolved inside it, so its inline and template code is its own), the descriptor section and
# the entry renamed after the library, and every other symbol made local. Several libraries
# then link into one image without a clash, each entry listing only its own descriptors.
string(MAKE_C_IDENTIFIER "${LIBRARY}" suffix)
get_filename_component(folder "${OUTPUT}" DIRECTORY)
set(partial "${OUTPUT}.o")
set(renamed "${OUTPUT}.renamed.o")

function(step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE failed ERROR_VARIABLE error)
  if(failed)
    list(GET ARGN 0 tool)
    message(FATAL_ERROR "${OUTPUT}: ${tool} failed: ${error}")
  endif()
endfunction()

step("${LD}" -r --force-group-allocation -o "${partial}" ${OBJECTS})
step("${OBJCOPY}" --rename-section gnc_plugins=gnc_plugins_${suffix}
     --redefine-sym __start_gnc_plugins=__start_gnc_plugins_${suffix}
     --redefine-sym __stop_gnc_plugins=__stop_gnc_plugins_${suffix}
     --redefine-sym gnclab_plugin_entry=gnclab_plugin_entry_${suffix}
     "${partial}" "${renamed}")
step("${OBJCOPY}" --keep-global-symbol=gnclab_plugin_entry_${suffix} "${renamed}" "${partial}")
execute_process(COMMAND "${NM}" --defined-only "${partial}" OUTPUT_VARIABLE symbols)
string(REGEX MATCHALL "[^\n]+" lines "${symbols}")
set(entry FALSE)
set(others "")
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-fA-F]* *([A-Zuvw]) (.+)$")
    if(CMAKE_MATCH_2 STREQUAL "gnclab_plugin_entry_${suffix}")
      set(entry TRUE)
    else()
      list(APPEND others "${CMAKE_MATCH_2}")
    endif()
  endif()
endforeach()
if(NOT entry)
  message(FATAL_ERROR "${LIBRARY} does not define gnclab_plugin_entry: a C plugin defines it with "
                      "GNC_PLUGIN_ENTRY(count, at) from gnclab/plugin_api.h; a C++ one with GNC_PLUGIN")
endif()
if(others)
  list(LENGTH others count)
  list(SUBLIST others 0 5 shown)
  message(FATAL_ERROR "${OUTPUT}: ${count} symbols besides the entry stay global (${shown} ...), "
                      "so it could clash with other libraries in an image")
endif()
file(REMOVE "${OUTPUT}" "${renamed}")
step("${AR}" rcs "${OUTPUT}" "${partial}")
file(REMOVE "${partial}")
