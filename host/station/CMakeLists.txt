# The ground station (gnclab station): the SITL board paced to the wall clock, its web server
# (Boost.Beast) and page. uPlot (third_party/report, as the report's) and the page's own files
# are compiled in, so the page works offline.
set(uplot_dist "${PROJECT_SOURCE_DIR}/third_party/report/node_modules/uplot/dist")
set(here "${CMAKE_CURRENT_SOURCE_DIR}")
set(assets_cpp "${CMAKE_CURRENT_BINARY_DIR}/station_assets.cpp")
add_custom_command(OUTPUT "${assets_cpp}"
  COMMAND "${CMAKE_COMMAND}" -D "OUTPUT=${assets_cpp}" -D MODULE=station
    -D "ASSETS=uplot_js=${uplot_dist}/uPlot.iife.min.js|uplot_css=${uplot_dist}/uPlot.min.css|page_body=${here}/page.html|page_js=${here}/page.js|page_css=${here}/page.css"
    -P "${PROJECT_SOURCE_DIR}/host/report/embed_assets.cmake"
  DEPENDS "${uplot_dist}/uPlot.iife.min.js" "${uplot_dist}/uPlot.min.css" "${here}/page.html" "${here}/page.js"
    "${here}/page.css" "${PROJECT_SOURCE_DIR}/host/report/embed_assets.cmake"
  COMMENT "Embedding uPlot and the station page" VERBATIM)

# Pure parts (access, pacing, the sample ring, the hub) apart from the I/O (board, server).
add_library(gnclab_station STATIC access.cpp sample_ring.cpp hub.cpp link_watch.cpp board_view.cpp
  station_board.cpp remote_board.cpp
  server.cpp page.cpp events_file.cpp "${assets_cpp}")
target_include_directories(gnclab_station PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/..")
target_link_libraries(gnclab_station PUBLIC gnclab_firmware_host gnclab_run gnclab_common
  nlohmann_json::nlohmann_json fmt::fmt Threads::Threads)
