# The plugin ABI as an author meets it: built out of the tree against the installed package.
gnc_label_tests(quick)
add_test(NAME abi.out_of_tree_plugin_is_found_and_flown
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree_plugin.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
# One C source built against the published 1.0 header and the current 1.1 header, both flown
# by the installed 1.1 host: the compatibility rule holds.
add_test(NAME abi.one_source_built_at_1_0_and_1_1_flies_on_1_1
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/abi_conformance.sh" "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}")
# Both install into their own temporary prefix from the same build tree.
set_tests_properties(abi.out_of_tree_plugin_is_found_and_flown abi.one_source_built_at_1_0_and_1_1_flies_on_1_1
  PROPERTIES RESOURCE_LOCK gnclab_install)
# The build's entry-only check (gnclabEntrySymbols.cmake) accepts and refuses what it should.
add_test(NAME abi.entry_only_check COMMAND "${CMAKE_COMMAND}"
  "-DCHECK=${PROJECT_SOURCE_DIR}/plugin_api/cmake/gnclabEntrySymbols.cmake" -P "${CMAKE_CURRENT_SOURCE_DIR}/entry_symbols_check.cmake")
