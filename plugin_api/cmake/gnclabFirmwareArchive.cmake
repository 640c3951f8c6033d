# cmake -DOBJECTS=<o;...> -DLIBRARY=<name> -DLD=<ld> -DOBJCOPY=<objcopy> -DNM=<nm> -DAR=<ar>
#       [-DREADELF=<readelf> -DOBJDUMP=<objdump>] -DOUTPUT=<name>.<target>.a
#       -DINDEX=<the gnclab plugins index command that records it> -P gnclabFirmwareArchive.cmake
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

step("${LD}" -r --force-group-allocation "--unique=.rodata.*" -o "${partial}" ${OBJECTS})
step("${OBJCOPY}" --rename-section gnc_plugins=gnc_plugins_${suffix}
     --redefine-sym __start_gnc_plugins=__start_gnc_plugins_${suffix}
     --redefine-sym __stop_gnc_plugins=__stop_gnc_plugins_${suffix}
     --redefine-sym gnclab_plugin_entry=gnclab_plugin_entry_${suffix}
     "${partial}" "${renamed}")

# With READELF and OBJDUMP (the cortex-m4f archive, where flash counts): a global symbol
# gnclab_plugin_<name>_<i> for the i-th descriptor the section lists (GNC_PLUGIN's, in the order
# the library's entry gives them), so an image can refer to the plugins it selects alone and the
# linker drops the others. Only when every slot is a plain reference to a descriptor's own
# section (GCC with -fdata-sections); otherwise, and for C libraries (no such section), the
# image goes through the entry.
set(keep gnclab_plugin_entry_${suffix})
set(plugin_symbols 0)
if(READELF AND OBJDUMP)
  execute_process(COMMAND "${READELF}" -rW "${renamed}" OUTPUT_VARIABLE relocations)
  execute_process(COMMAND "${OBJDUMP}" -s -j gnc_plugins_${suffix} "${renamed}" OUTPUT_VARIABLE contents)
  string(REGEX MATCH "Relocation section '\\.relgnc_plugins_${suffix}'[^\n]*\n[^\n]*\n([^\n]+\n)*" block
         "${relocations}")
  string(REGEX MATCHALL "[^\n]+" lines "${block}")
  list(POP_FRONT lines)  # the heading
  list(POP_FRONT lines)  # the column names
  set(add "")
  set(ok TRUE)
  set(index 0)
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "^([0-9a-f]+) +[0-9a-f]+ +R_ARM_ABS32 +0+ +(\\.[^ ]+)$")
      set(ok FALSE)
      break()
    endif()
    math(EXPR expected "${index} * 4" OUTPUT_FORMAT DECIMAL)
    math(EXPR offset "0x${CMAKE_MATCH_1}" OUTPUT_FORMAT DECIMAL)
    if(NOT offset EQUAL expected)
      set(ok FALSE)
      break()
    endif()
    list(APPEND add --add-symbol "gnclab_plugin_${suffix}_${index}=${CMAKE_MATCH_2}:0,global,object")
    list(APPEND keep gnclab_plugin_${suffix}_${index})
    math(EXPR index "${index} + 1")
  endforeach()
  # REL relocations keep their addends in the section: all zero, each slot the start of its target.
  if(ok AND index GREATER 0 AND NOT contents MATCHES "\n [0-9a-f]+ [0-9a-f ]*[1-9a-f][0-9a-f ]*  ")
    set(plugin_symbols ${index})
    step("${OBJCOPY}" ${add} "${renamed}" "${partial}")
    file(RENAME "${partial}" "${renamed}")
  endif()
endif()
list(TRANSFORM keep PREPEND --keep-global-symbol=)
step("${OBJCOPY}" ${keep} "${renamed}" "${partial}")
execute_process(COMMAND "${NM}" --defined-only "${partial}" OUTPUT_VARIABLE symbols)
include("${CMAKE_CURRENT_LIST_DIR}/gnclabEntrySymbols.cmake")
gnc_check_entry_symbols("${symbols}" gnclab_plugin_entry_${suffix} "^gnclab_plugin_${suffix}_[0-9]+$" "${OUTPUT}"
                        "stay global, so the archive could clash with other libraries in an image")
file(REMOVE "${OUTPUT}" "${renamed}")
step("${AR}" rcs "${OUTPUT}" "${partial}")
file(REMOVE "${partial}")

# Recorded in the library's manifest: the archive, what it was built from, and how many plugin
# symbols it has.
step(${INDEX} --plugin-symbols ${plugin_symbols})
