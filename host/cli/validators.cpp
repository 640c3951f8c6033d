#include <charconv>
#include <cmath>
#include <fmt/format.h>

#include "cli/commands.hpp"

namespace gnc::cli {

const CLI::Validator non_negative_integer(
    [](std::string& text) -> std::string {
      uint64_t value = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
      if (text.empty() || error != std::errc{} || end != text.data() + text.size())
        return fmt::format("expected a whole number >= 0, got '{}'", text);
      return {};
    },
    "", "non-negative integer");

CLI::Validator seconds_up_to(double max_s) {
  return CLI::Validator(
      [max_s](std::string& text) -> std::string {
        double value = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || error != std::errc{} || end != text.data() + text.size() ||
            !(value > 0 && value <= max_s))
          return fmt::format("expected seconds > 0 and at most {:g}, got '{}'", max_s, text);
        return {};
      },
      "", "seconds");
}

const CLI::Validator pacing_rate(
    [](std::string& text) -> std::string {
      double r = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), r);
      if (text.empty() || error != std::errc{} || end != text.data() + text.size() || !(r > 0 && r <= 1e6))
        return fmt::format("--rate '{}': give a number > 0 and <= 1e6 (1 = real time)", text);
      return {};
    },
    "", "rate");

}  // namespace gnc::cli
