#include "log/debug_topics.hpp"

#include <fmt/format.h>

namespace gnc::ulog {

std::string topic_name(std::string_view slot) {
  std::string name;
  for (char c : slot) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
    if (keep) name += c;
    else if (!name.empty() && name.back() != '_') name += '_';
  }
  while (!name.empty() && name.back() == '_') name.pop_back();
  return name;
}

std::vector<DebugTopic> debug_topics(const std::vector<std::string>& names) {
  std::vector<DebugTopic> topics;
  for (std::size_t i = 0; i < names.size();) {
    const std::string slot = names[i].substr(0, names[i].find('.'));
    std::size_t n = 0;
    while (i + n < names.size() && names[i + n].starts_with(slot + ".")) ++n;
    if (n == 0) n = 1;  // a name without its slot's prefix: a topic of its own
    topics.push_back({"debug_" + topic_name(slot), slot, i, n});
    i += n;
  }
  return topics;
}

void define_debug_topics(Writer& writer, const std::vector<DebugTopic>& topics,
                         const std::vector<std::string>& names, const std::vector<std::string>& units) {
  for (const DebugTopic& t : topics) {
    std::string format = t.name + ":uint64_t timestamp;double t_s;";
    for (std::size_t k = t.first; k < t.first + t.count; ++k) {
      const std::string signal = names[k].substr(names[k].find('.') + 1);  // (npos + 1: all of it)
      format += fmt::format("float {};", signal);
      if (k < units.size() && !units[k].empty()) writer.info(fmt::format("unit/{}/{}", t.name, signal), units[k]);
    }
    writer.format(format);
    writer.info(fmt::format("slot/{}", t.name), t.slot);
  }
}

}  // namespace gnc::ulog
