add_library(gnclab_plugin_host STATIC registry.cpp manifest.cpp)
target_include_directories(gnclab_plugin_host PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(gnclab_plugin_host
  PUBLIC gnclab::plugin_api gnclab_common
  PRIVATE gnclab_flight_core Boost::filesystem fmt::fmt OpenSSL::Crypto ${CMAKE_DL_LIBS})
target_compile_definitions(gnclab_plugin_host PRIVATE GNCLAB_PLUGIN_DIR_NAME="${GNCLAB_PLUGIN_DIR_NAME}")
