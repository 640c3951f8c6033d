gnc_label_tests(quick)
gnc_add_test(test_sim
  SOURCES rotation_test.cpp dynamics_test.cpp ground_test.cpp ideal_sensors_test.cpp
          vehicle_test.cpp
  LIBS gnclab_sim)
