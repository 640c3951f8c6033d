// The station's page: one HTML document with uPlot and the page's own script and style inlined
// (embedded at build time from third_party/report and host/station), so it works offline.
#pragma once

#include <string>

namespace gnc::station {

const std::string& page_html();

}  // namespace gnc::station
