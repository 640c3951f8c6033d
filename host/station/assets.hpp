// Text compiled into the station by host/report/embed_assets.cmake (NUL-terminated): uPlot's
// minified script and style (third_party/report) and the page's body, script and style.
#pragma once

namespace gnc::station::assets {

extern const char uplot_js[];
extern const char uplot_css[];
extern const char page_body[];
extern const char page_js[];
extern const char page_css[];

}  // namespace gnc::station::assets
