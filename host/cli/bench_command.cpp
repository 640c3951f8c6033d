// gnclab bench fit MEASUREMENTS.csv: the thrust bench's per-motor ESC profiles, as the
// [vehicle.esc] table a scenario (and so its firmware image) takes.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>

#include "bench/measurements.hpp"
#include "bench/thrust_fit.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

const char* const bench_help = R"(usage: gnclab bench fit MEASUREMENTS.csv [--linear-up-to PCT] [--idle PCT] [-o FILE.toml]

The thrust bench (thesis procedure: each motor stepped 0 -> 100 % in 5 % increments, 4-5
repetitions). MEASUREMENTS.csv has a header and the columns motor (1-4), command_pct (0-100)
and thrust_g (any order; other columns are ignored), one row per reading. Fits each motor's
thrust profile, grams = grams_per_command * command - offset_g, on 0 .. PCT % (default 60),
prints each fit's residual and writes the [vehicle.esc] table for a scenario (default: to
stdout): the four profiles, idle_command (--idle, default 15 %) and weakest_max_g, the weakest
motor's thrust at PCT %, above which no request goes. `gnclab firmware build` bakes it in.
)";

namespace {

double percent_option(const Args& args, std::size_t& i, double low, double high) {
  if (i + 1 >= args.size()) throw UsageError{fmt::format("{} needs a percentage", args[i])};
  const std::string& text = args[++i];
  double v = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (error != std::errc() || end != text.data() + text.size() || !(v > low && v <= high))
    throw UsageError{fmt::format("{} needs a percentage in ({:g}, {:g}], got '{}'", args[i - 1], low, high, text)};
  return v / 100;
}

}  // namespace

int bench_command(const Args& args) {
  if (args.empty() || args[0] != "fit")
    throw UsageError{args.empty() ? "missing the sub-command: fit" : fmt::format("unknown sub-command '{}'; the one there is: fit", args[0])};
  fs::path measurements, output;
  double linear_top = 0.6, idle = 0.15;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "-o" || args[i] == "--output") {
      if (i + 1 >= args.size()) throw UsageError{fmt::format("{} needs a file name", args[i])};
      output = args[++i];
    } else if (args[i] == "--linear-up-to") {
      linear_top = percent_option(args, i, 0, 100);
    } else if (args[i] == "--idle") {
      idle = percent_option(args, i, 0, 100);
    } else if (args[i].starts_with("-")) {
      throw UsageError{fmt::format("unknown option '{}'", args[i])};
    } else if (measurements.empty()) {
      measurements = args[i];
    } else {
      throw UsageError{fmt::format("one MEASUREMENTS.csv expected, got a second: '{}'", args[i])};
    }
  }
  if (measurements.empty()) throw UsageError{"missing MEASUREMENTS.csv"};
  bench::ThrustFit fit;
  try {
    fit = bench::fit_thrust_profiles(bench::read_measurements(measurements), linear_top, idle);
  } catch (const Error& e) {
    if (std::string_view(e.what()).starts_with("motor "))
      throw Error(fmt::format("{}: {}", measurements.string(), e.what()));
    throw;
  }
  const std::string toml = bench::esc_toml(fit, measurements.string());
  if (output.empty()) {
    fmt::print("{}", toml);
    return exit_codes::ok;
  }
  std::ofstream out(output, std::ios::binary);
  out << toml;
  out.close();
  if (!out) throw Error(fmt::format("cannot write '{}'; check the folder", output.string()));
  fmt::print("{}wrote {}\n", toml, output.string());
  return exit_codes::ok;
}

}  // namespace gnc::cli
