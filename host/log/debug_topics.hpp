// The plugins' debug signals as ULog topics: one topic per plugin instance, "debug_<slot>", its
// fields the signals the instance declared, in declaration order, after timestamp and t_s.
// A flight's signals are named "<slot>.<signal>" and each instance's are consecutive (the
// simulator's and the board's tables alike), so the topics follow from the names alone.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "log/ulog_writer.hpp"

namespace gnc::ulog {

struct DebugTopic {
  std::string name;  // "debug_navigation_1"
  std::string slot;  // "navigation[1]"
  std::size_t first = 0, count = 0;  // its signals in the flight's table
};

// `slot` as a ULog topic name may spell it ([a-zA-Z0-9_]; "navigation[1]" -> "navigation_1").
std::string topic_name(std::string_view slot);

std::vector<DebugTopic> debug_topics(const std::vector<std::string>& signal_names);

// Writes each topic's format, its fields' units (unit/<topic>/<field>) and its slot
// (slot/<topic>) as definitions; subscribe to each by name afterwards.
void define_debug_topics(Writer& writer, const std::vector<DebugTopic>& topics,
                         const std::vector<std::string>& signal_names,
                         const std::vector<std::string>& signal_units);

}  // namespace gnc::ulog
