# The thrust bench: per-motor ESC thrust profiles fitted from bench measurements.
add_library(gnclab_bench STATIC thrust_fit.cpp measurements.cpp)
target_include_directories(gnclab_bench PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(gnclab_bench PUBLIC gnclab_common gnclab_flight_core PRIVATE fmt::fmt)
