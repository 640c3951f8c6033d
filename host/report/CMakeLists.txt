# The HTML report (gnclab report, gnclab compare). uPlot, installed from the npm registry into
# third_party/report by third_party/setup.sh, is compiled in with the page's own script and
# style, so a report is one file that opens from disk and works offline.
set(uplot_dist "${PROJECT_SOURCE_DIR}/third_party/report/node_modules/uplot/dist")
if(NOT EXISTS "${uplot_dist}/uPlot.iife.min.js" OR NOT EXISTS "${uplot_dist}/uPlot.min.css")
  message(FATAL_ERROR "uPlot is missing from ${uplot_dist}: run third_party/setup.sh, then configure again")
endif()

set(assets_cpp "${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp")
set(asset_files "${uplot_dist}/uPlot.iife.min.js" "${uplot_dist}/uPlot.min.css"
  "${CMAKE_CURRENT_SOURCE_DIR}/page.js" "${CMAKE_CURRENT_SOURCE_DIR}/page.css")
add_custom_command(OUTPUT "${assets_cpp}"
  COMMAND "${CMAKE_COMMAND}" -D "OUTPUT=${assets_cpp}"
    -D "ASSETS=uplot_js=${uplot_dist}/uPlot.iife.min.js|uplot_css=${uplot_dist}/uPlot.min.css|page_js=${CMAKE_CURRENT_SOURCE_DIR}/page.js|page_css=${CMAKE_CURRENT_SOURCE_DIR}/page.css"
    -P "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  DEPENDS ${asset_files} "${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake"
  COMMENT "Embedding uPlot and the report page" VERBATIM)

add_library(gnclab_report STATIC report.cpp page.cpp layout.cpp decimate.cpp csv_reader.cpp cdf.cpp
  "${assets_cpp}")
# gnclab_run: the metrics' own rule for "never" (run::never_happened).
target_link_libraries(gnclab_report PUBLIC gnclab_common fmt::fmt PRIVATE gnclab_run gnclab_log_export)
