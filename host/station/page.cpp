#include "station/page.hpp"

#include "station/assets.hpp"

namespace gnc::station {

const std::string& page_html() {
  static const std::string html = std::string(
      "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
      "<title>gnclab station</title><style>") + assets::uplot_css + assets::page_css +
      "</style></head><body>" + assets::page_body + "<script>" + assets::uplot_js +
      "</script><script>" + assets::page_js + "</script></body></html>\n";
  return html;
}

}  // namespace gnc::station
