// Just enough JSON reading for the files gnclab itself writes (metrics.json): the whole
// grammar, kept as a small tree.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace gnc::json {

struct Value {
  enum class Type { null, boolean, number, string, array, object };
  Type type = Type::null;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<Value> items;       // array elements, or object values
  std::vector<std::string> keys;  // object keys, one per item

  // The member named `key` of an object; nullptr when absent or not an object.
  const Value* find(std::string_view key) const;
};

// Throws gnc::Error "line L, column C: <what was expected>".
Value parse(std::string_view text);

}  // namespace gnc::json
