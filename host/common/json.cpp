#include "common/json.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "common/error.hpp"

namespace gnc::json {

Json number(double value) {
  if (std::isnan(value)) return "NaN";
  if (std::isinf(value)) return value > 0 ? "Infinity" : "-Infinity";
  return value;
}

std::optional<double> to_number(const Json& value) {
  if (value.is_number()) return value.get<double>();
  if (!value.is_string()) return std::nullopt;
  const std::string& name = value.get_ref<const std::string&>();
  if (name == "NaN") return std::numeric_limits<double>::quiet_NaN();
  if (name == "Infinity") return std::numeric_limits<double>::infinity();
  if (name == "-Infinity") return -std::numeric_limits<double>::infinity();
  return std::nullopt;
}

std::string quote(std::string_view text) {
  return Json(text).dump(-1, ' ', false, Json::error_handler_t::replace);
}

namespace {

class Writer {
 public:
  Writer(Layout layout, std::string& out) : pretty_(layout == Layout::pretty), out_(out) {}

  void value(const Json& v, int depth) {
    switch (v.type()) {
      case Json::value_t::object: return container(v, depth, '{', '}', true);
      case Json::value_t::array: return container(v, depth, '[', ']', false);
      case Json::value_t::number_float: return floating(v.get<double>());
      case Json::value_t::number_integer: return integer(v.get<int64_t>());
      case Json::value_t::number_unsigned: return integer(v.get<uint64_t>());
      case Json::value_t::string: out_ += quote(v.get_ref<const std::string&>()); return;
      default: out_ += v.dump(); return;  // null, true, false
    }
  }

 private:
  void container(const Json& v, int depth, char open, char close, bool object) {
    out_ += open;
    if (v.empty()) {
      out_ += close;
      return;
    }
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (!first) out_ += ',';
      first = false;
      newline(depth + 1);
      if (object) {
        out_ += quote(it.key());
        out_ += pretty_ ? ": " : ":";
      }
      value(*it, depth + 1);
    }
    newline(depth);
    out_ += close;
  }

  void newline(int depth) {
    if (!pretty_) return;
    out_ += '\n';
    out_.append(std::size_t(2 * depth), ' ');
  }

  void floating(double x) {
    if (!std::isfinite(x)) {  // never invalid JSON, whoever built the document
      out_ += number(x).dump();
      return;
    }
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;  // shortest round trip
    out_.append(buffer, end);
  }

  template <typename Integer>
  void integer(Integer i) {
    char buffer[24];
    out_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, i).ptr);
  }

  bool pretty_;
  std::string& out_;
};

// "line L, column C" of byte `offset` (1-based, as editors count).
std::string position(std::string_view text, std::size_t offset) {
  const std::string_view before = text.substr(0, offset);
  const std::size_t line = 1 + std::size_t(std::count(before.begin(), before.end(), '\n'));
  const std::size_t line_start = before.rfind('\n') + 1;  // npos + 1 == 0 on the first line
  return fmt::format("line {}, column {}", line, offset - line_start + 1);
}

// Refuses nesting beyond max_depth before nlohmann builds (and later destroys) the tree.
void check_depth(std::string_view text) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth)
        throw Error(fmt::format("{}: nested deeper than {} levels; gnclab's files nest a few levels, "
                                "so this is not one of them",
                                position(text, i), max_depth));
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

}  // namespace

std::string dump(const Json& document, Layout layout) {
  std::string out;
  Writer(layout, out).value(document, 0);
  if (layout == Layout::pretty) out += '\n';
  return out;
}

std::string script_safe(std::string_view json_text) {
  std::string safe;
  safe.reserve(json_text.size());
  for (const char c : json_text) c == '<' ? safe += "\\u003c" : safe += c;
  return safe;
}

Json parse(std::string_view text) {
  check_depth(text);
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // nlohmann: "[json.exception.parse_error.101] parse error at line 3, column 1: syntax
    // error while parsing ..."; keep what follows "at", which names the place and the problem.
    std::string what = e.what();
    const std::size_t at = what.find(" at line ");
    if (at != std::string::npos) what = what.substr(at + 4);
    else what = fmt::format("{}: {}", position(text, std::min<std::size_t>(e.byte, text.size())), what);
    throw Error(what);
  }
}

}  // namespace gnc::json
