# cmake -DCHECK=<gnclabEntrySymbols.cmake> -P entry_symbols_check.cmake
# The entry-only rule of plugin libraries and firmware archives, on nm listings: the entry with
# its plugin symbols passes (locals do not count); another global symbol, or no entry, fails.
function(run_check listing expect_failure what)
  file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/entry_symbols_case.cmake"
       "include(\"${CHECK}\")\ngnc_check_entry_symbols(\"${listing}\" gnclab_plugin_entry_x \"^gnclab_plugin_x_[0-9]+$\" lib \"stay global\")\n")
  execute_process(COMMAND "${CMAKE_COMMAND}" -P "${CMAKE_CURRENT_BINARY_DIR}/entry_symbols_case.cmake"
                  RESULT_VARIABLE failed ERROR_VARIABLE error)
  if(expect_failure AND NOT failed)
    message(FATAL_ERROR "accepted ${what}")
  elseif(NOT expect_failure AND failed)
    message(FATAL_ERROR "refused ${what}: ${error}")
  endif()
endfunction()
run_check("00000000 R gnclab_plugin_entry_x\n00000010 T gnclab_plugin_x_0\n00000020 t local_helper\n" FALSE
          "the entry, a plugin symbol and a local")
run_check("00000000 R gnclab_plugin_entry_x\n00000010 T _Z11same_numberv\n" TRUE "a global helper")
run_check("00000000 R gnclab_plugin_entry_x\n00000010 u _ZZ1fvE1n\n" TRUE "a unique symbol")
run_check("00000010 T gnclab_plugin_x_0\n" TRUE "no entry")
message(STATUS "the entry-only rule holds on all four listings")
