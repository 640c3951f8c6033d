gnc_label_tests(quick)
gnc_add_test(test_sim_sensors
  SOURCES random_test.cpp inertial_test.cpp sensors_test.cpp environment_test.cpp wind_test.cpp
  LIBS gnclab_sim)
