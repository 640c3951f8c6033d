// gnclab bench fit MEASUREMENTS.csv: the thrust bench's per-motor ESC profiles, as the
// [vehicle.esc] table a scenario (and so its firmware image) takes.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <memory>

#include "bench/measurements.hpp"
#include "bench/thrust_fit.hpp"
#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/text_file.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

constexpr const char* fit_description = R"(The thrust bench (thesis procedure: each motor stepped 0 -> 100 % in 5 % increments, 4-5
repetitions). MEASUREMENTS.csv has a header and the columns motor (1-4), command_pct (0-100)
and thrust_g (any order; other columns are ignored), one row per reading. Fits each motor's
thrust profile, grams = grams_per_command * command - offset_g, on 0 .. PCT % (default 60),
prints each fit's residual and writes the [vehicle.esc] table for a scenario (default: to
stdout): the four profiles, idle_command (--idle, default 15 %) and weakest_max_g, the weakest
motor's thrust at PCT %, above which no request goes. `gnclab firmware build` bakes it in.)";

namespace {


struct FitArgs {
  fs::path measurements, output;
  double linear_top_pct = 60, idle_pct = 15;
};

int fit_command(const FitArgs& a) {
  const fs::path& measurements = a.measurements;
  const fs::path& output = a.output;
  const double linear_top = a.linear_top_pct / 100, idle = a.idle_pct / 100;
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
  write_text_file(output, toml);
  fmt::print("{}wrote {}\n", toml, output.string());
  return exit_codes::ok;
}

}  // namespace

Action add_bench_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("bench", "thrust bench: per-motor ESC profiles as [vehicle.esc]");
  cmd->require_subcommand(1);
  CLI::App* fit = cmd->add_subcommand("fit", "fit the ESC thrust profiles of a thrust bench's measurements");
  fit->footer(fit_description);
  auto a = std::make_shared<FitArgs>();
  fit->add_option("MEASUREMENTS.csv", a->measurements, "the bench's readings")->required();
  fit->add_option("-o,--output", a->output, "write the [vehicle.esc] table to FILE.toml (default: stdout)")
      ->type_name("FILE.toml");
  const auto percent = CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || error != std::errc() || end != text.data() + text.size() || !(v > 0 && v <= 100))
          return fmt::format("expected a percentage in (0, 100], got '{}'", text);
        return {};
      },
      "", "percentage");
  fit->add_option("--linear-up-to", a->linear_top_pct, "fit the profiles on 0 .. PCT % (default 60)")->check(percent);
  fit->add_option("--idle", a->idle_pct, "the ESC's idle command, % (default 15)")->check(percent);
  return [a] { return fit_command(*a); };
}

}  // namespace gnc::cli
