gnc_label_tests(quick)
gnc_add_test(test_flight SOURCES mixer_test.cpp flight_core_test.cpp
  LIBS gnclab_flight_core gnclab_sim)
