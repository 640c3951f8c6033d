# ULog: the writer, the reader and the flight log's topic definitions (one source for both).
add_library(gnclab_ulog STATIC ulog_writer.cpp ulog_reader.cpp topics.cpp debug_topics.cpp)
target_include_directories(gnclab_ulog PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(gnclab_ulog PUBLIC gnclab_common fmt::fmt)

# Reading a run's log out: CSV per topic, the wide flight-tick table, `gnclab log info`, and
# MATLAB's .mat (libmatio, Debian's libmatio-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET GLOBAL matio)  # GLOBAL: the tests read .mat files too
add_library(gnclab_log_export STATIC export.cpp mat_export.cpp)
target_link_libraries(gnclab_log_export PUBLIC gnclab_ulog gnclab_run gnclab_sim PRIVATE PkgConfig::MATIO)
