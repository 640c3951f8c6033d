# The LQR library (Riccati solvers, hover model, design) and the two LQR controller plugins,
# the latter through their static descriptors and the loadable gnc_lqr.so.
gnc_label_tests(quick)
gnc_add_test(test_lqr
  SOURCES test_riccati.cpp test_design.cpp test_plugins.cpp
  LIBS gnc_lqr_static gnc_lqr_math gnclab_plugins_lib ${CMAKE_DL_LIBS})
target_compile_definitions(test_lqr PRIVATE GNCLAB_TEST_PLUGIN_DIR="${GNCLAB_BUILTIN_PLUGIN_DIR}")
add_dependencies(test_lqr gnc_lqr)
