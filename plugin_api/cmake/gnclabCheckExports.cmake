# cmake -DLIBRARY=<plugin.so> -DNM=<nm> -P gnclabCheckExports.cmake
# Fails the build unless the plugin library exports gnclab_plugin_entry and nothing else.
execute_process(COMMAND "${NM}" -D --defined-only "${LIBRARY}" OUTPUT_VARIABLE symbols
                RESULT_VARIABLE failed)
if(failed)
  message(FATAL_ERROR "${LIBRARY}: nm -D failed")
endif()
include("${CMAKE_CURRENT_LIST_DIR}/gnclabEntrySymbols.cmake")
gnc_check_entry_symbols("${symbols}" gnclab_plugin_entry "" "${LIBRARY}" "are exported")
