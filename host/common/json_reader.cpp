#include "common/json_reader.hpp"

#include <algorithm>
#include <charconv>
#include <fmt/format.h>

#include "common/error.hpp"

namespace gnc::json {

const Value* Value::find(std::string_view key) const {
  if (type != Type::object) return nullptr;
  const auto it = std::find(keys.begin(), keys.end(), key);
  return it == keys.end() ? nullptr : &items[std::size_t(it - keys.begin())];
}

namespace {

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text) {}

  Value document() {
    Value v = value();
    skip_space();
    if (pos_ != text_.size()) fail("end of the document");
    return v;
  }

 private:
  [[noreturn]] void fail(std::string_view expected) const {
    const std::string_view before = text_.substr(0, pos_);
    const std::size_t line = 1 + std::size_t(std::count(before.begin(), before.end(), '\n'));
    const std::size_t line_start = before.rfind('\n') + 1;  // npos + 1 == 0: the first line
    const std::size_t column = pos_ - line_start + 1;
    throw Error(fmt::format("line {}, column {}: expected {}", line, column, expected));
  }

  void skip_space() {
    while (pos_ < text_.size() && std::string_view(" \t\r\n").find(text_[pos_]) != std::string_view::npos) ++pos_;
  }

  bool take(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) return ++pos_, true;
    return false;
  }

  bool take_word(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  Value value() {
    skip_space();
    Value v;
    if (take('{')) {
      v.type = Value::Type::object;
      if (take('}')) return v;
      do {
        skip_space();
        v.keys.push_back(string());
        if (!take(':')) fail("':'");
        v.items.push_back(value());
      } while (take(','));
      if (!take('}')) fail("',' or '}'");
    } else if (take('[')) {
      v.type = Value::Type::array;
      if (take(']')) return v;
      do v.items.push_back(value());
      while (take(','));
      if (!take(']')) fail("',' or ']'");
    } else if (pos_ < text_.size() && text_[pos_] == '"') {
      v.type = Value::Type::string;
      v.string = string();
    } else if (take_word("true")) {
      v.type = Value::Type::boolean;
      v.boolean = true;
    } else if (take_word("false")) {
      v.type = Value::Type::boolean;
    } else if (take_word("null")) {
    } else {
      v.type = Value::Type::number;
      const char* begin = text_.data() + pos_;
      const auto [end, ec] = std::from_chars(begin, text_.data() + text_.size(), v.number);
      if (ec != std::errc() || *begin == '+') fail("a value");
      pos_ += std::size_t(end - begin);
    }
    return v;
  }

  std::string string() {
    if (pos_ >= text_.size() || text_[pos_] != '"') fail("a string");
    ++pos_;
    std::string out;
    while (pos_ < text_.size() && text_[pos_] != '"') {
      char c = text_[pos_++];
      if (c == '\\') {
        if (pos_ >= text_.size()) break;
        c = text_[pos_++];
        switch (c) {
          case 'n': out += '\n'; break;
          case 't': out += '\t'; break;
          case 'r': out += '\r'; break;
          case 'b': out += '\b'; break;
          case 'f': out += '\f'; break;
          case 'u': out += unicode_escape(); break;
          default: out += c;  // \" \\ \/
        }
      } else {
        out += c;
      }
    }
    if (pos_ >= text_.size()) fail("the closing '\"'");
    ++pos_;
    return out;
  }

  // \uXXXX as UTF-8 (a lone surrogate is kept as its three-byte form: display only).
  std::string unicode_escape() {
    unsigned code = 0;
    const char* begin = text_.data() + pos_;
    const auto [end, ec] = std::from_chars(begin, begin + std::min<std::size_t>(4, text_.size() - pos_), code, 16);
    if (ec != std::errc() || end != begin + 4) fail("four hex digits after \\u");
    pos_ += 4;
    std::string out;
    if (code < 0x80) {
      out += char(code);
    } else if (code < 0x800) {
      out += char(0xC0 | (code >> 6));
      out += char(0x80 | (code & 0x3F));
    } else {
      out += char(0xE0 | (code >> 12));
      out += char(0x80 | ((code >> 6) & 0x3F));
      out += char(0x80 | (code & 0x3F));
    }
    return out;
  }

  std::string_view text_;
  std::size_t pos_ = 0;
};

}  // namespace

Value parse(std::string_view text) { return Parser(text).document(); }

}  // namespace gnc::json
