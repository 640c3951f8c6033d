# The navigation estimators through their static descriptors, and their pure algorithms in
# plugins/lib/nav.
gnc_label_tests(quick)
gnc_add_test(test_estimators
  SOURCES test_first_order.cpp test_attitude.cpp test_kalman.cpp test_altitude_kf.cpp
          test_lateral_kf.cpp test_descriptors.cpp
  LIBS gnc_estimators_static gnclab_plugins_lib)
