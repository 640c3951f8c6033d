# gnc_check_entry_symbols(<nm output> <entry> <allowed regex or ""> <library> <what the others mean>)
#
# Fails the build unless the global symbols the output of `nm --defined-only` lists are <entry>
# and those matching the regex: a plugin library (its dynamic symbols) or a firmware archive
# exports its entry and nothing else. <library> names the plugin in the message.
function(gnc_check_entry_symbols symbols entry allowed library others_mean)
  string(REGEX MATCHALL "[^\n]+" lines "${symbols}")
  set(found FALSE)
  set(others "")
  foreach(line IN LISTS lines)
    # Upper case: global; u, v, w: unique, weak object, weak (local symbols are lower case).
    if(NOT line MATCHES "^[0-9a-fA-F]* *([A-Zuvw]) (.+)$")
      continue()
    endif()
    set(symbol "${CMAKE_MATCH_2}")  # (a MATCHES below would clear CMAKE_MATCH_2)
    if(symbol STREQUAL entry)
      set(found TRUE)
    elseif(NOT allowed OR NOT symbol MATCHES "${allowed}")
      list(APPEND others "${symbol}")
    endif()
  endforeach()
  if(NOT found)
    message(FATAL_ERROR "${library} does not define gnclab_plugin_entry: a C plugin defines it with "
                        "GNC_PLUGIN_ENTRY(count, at) from gnclab/plugin_api.h; a C++ one with GNC_PLUGIN")
  endif()
  if(others)
    list(LENGTH others count)
    list(SUBLIST others 0 5 shown)
    message(FATAL_ERROR "${library}: ${count} symbols besides ${entry} (${shown} ...) ${others_mean}")
  endif()
endfunction()
