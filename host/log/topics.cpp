#include "log/topics.hpp"

#include <fmt/format.h>

namespace gnc::ulog {

std::string format_string(std::string_view topic, std::span<const FieldSpec> fields) {
  std::string text = fmt::format("{}:", topic);
  for (const FieldSpec& f : fields) {
    if (f.count) text += fmt::format("{}[{}] {};", f.type, f.count, f.name);
    else text += fmt::format("{} {};", f.type, f.name);
  }
  return text;
}

}  // namespace gnc::ulog
