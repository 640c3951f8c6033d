#include "bench/measurements.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <string>
#include <string_view>

#include "common/error.hpp"

namespace gnc::bench {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// One line's fields, RFC 4180: a field in double quotes may hold commas, and "" stands for a
// quote; spaces around a field are not part of it. False for a quote left open.
bool split_fields(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::size_t at = 0;
  for (;;) {
    while (at < line.size() && (line[at] == ' ' || line[at] == '\t')) ++at;
    std::string field;
    if (at < line.size() && line[at] == '"') {
      for (++at;; ++at) {
        if (at >= line.size()) return false;
        if (line[at] != '"') {
          field += line[at];
        } else if (at + 1 < line.size() && line[at + 1] == '"') {
          field += '"';
          ++at;
        } else {
          ++at;
          break;
        }
      }
      const std::size_t comma = line.find(',', at);
      // Only spaces may follow a closing quote: `"a"b` is not a field a spreadsheet writes.
      if (!trim(line.substr(at, comma == std::string_view::npos ? line.npos : comma - at)).empty())
        return false;
      at = comma;
    } else {
      const std::size_t comma = line.find(',', at);
      field = trim(line.substr(at, comma == std::string_view::npos ? line.npos : comma - at));
      at = comma;
    }
    fields.push_back(std::move(field));
    if (at == std::string_view::npos) return true;
    ++at;  // past the comma
  }
}

bool number(const std::string& text, double& value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

}  // namespace

std::vector<Sample> read_measurements(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot open '{}': {}", name, std::strerror(errno)));
  std::string line;
  std::vector<std::string> fields;
  std::size_t line_number = 0;
  // The header: the first line that is not blank.
  bool have_header = false;
  while (!have_header && std::getline(in, line)) {
    ++line_number;
    if (line_number == 1 && line.starts_with("\xEF\xBB\xBF")) line.erase(0, 3);  // UTF-8 BOM
    if (!line.empty() && line.back() == '\r') line.pop_back();
    have_header = !trim(line).empty();
  }
  if (!have_header)
    throw Error(fmt::format("{}: no header row; give the columns motor, command_pct, thrust_g", name));
  if (!split_fields(line, fields))
    throw Error(fmt::format("{}:{}: a quote is not closed in the header", name, line_number));
  const char* const wanted[3] = {"motor", "command_pct", "thrust_g"};
  std::size_t column[3];
  for (int k = 0; k < 3; ++k) {
    const auto it = std::find(fields.begin(), fields.end(), wanted[k]);
    if (it == fields.end())
      throw Error(fmt::format("{}:{}: no '{}' column in the header; give the columns motor, "
                              "command_pct, thrust_g",
                              name, line_number, wanted[k]));
    column[k] = std::size_t(it - fields.begin());
  }
  const std::size_t needed = *std::max_element(column, column + 3) + 1;

  std::vector<Sample> samples;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (trim(line).empty()) continue;
    const std::string where = fmt::format("{}:{}", name, line_number);
    if (!split_fields(line, fields)) throw Error(fmt::format("{}: a quote is not closed", where));
    if (fields.size() < needed)
      throw Error(fmt::format("{}: {} values, but the '{}' column is number {}", where,
                              fields.size(), wanted[std::max_element(column, column + 3) - column],
                              needed));
    double value[3];
    for (int k = 0; k < 3; ++k)
      if (!number(fields[column[k]], value[k]))
        throw Error(fmt::format("{}: {} '{}' is not a number", where, wanted[k], fields[column[k]]));
    const double motor = value[0], pct = value[1], grams = value[2];
    if (motor != 1 && motor != 2 && motor != 3 && motor != 4)
      throw Error(fmt::format("{}: motor {} is not 1, 2, 3 or 4", where, motor));
    if (!(pct >= 0 && pct <= 100))
      throw Error(fmt::format("{}: command_pct {} is outside 0-100", where, pct));
    if (!std::isfinite(grams)) throw Error(fmt::format("{}: thrust_g {} is not a number", where, grams));
    samples.push_back({int(motor), pct / 100, grams});
  }
  if (in.bad()) throw Error(fmt::format("{}: read error: {}", name, std::strerror(errno)));
  if (samples.empty()) throw Error(fmt::format("{}: no readings below the header", name));
  return samples;
}

}  // namespace gnc::bench
