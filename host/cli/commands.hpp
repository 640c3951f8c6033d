// The gnclab sub-commands, defined with CLI11. Each add_*_command registers its sub-command
// (options, positionals and help, from one definition) on the `gnclab` app and returns what
// runs once the command line has parsed: the process exit code (see exit_codes). Commands
// throw gnc::Error for anything the user can fix and UsageError for a malformed command line.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "plugins/registry.hpp"
#include "scenario/scenario.hpp"

namespace gnc::run {
struct RunResult;
}

namespace gnc::cli {

namespace exit_codes {
constexpr int ok = 0;
constexpr int error = 1;         // bad input: scenario, plugin, file
constexpr int usage = 2;         // bad command line
constexpr int run_stopped = 3;   // the flight ended early: crash, plugin failure, NaN
}  // namespace exit_codes

// A malformed command line found after parsing (two options that contradict each other);
// main prints it as it prints CLI11's own errors.
struct UsageError {
  std::string message;
};

using Action = std::function<int()>;

Action add_run_command(CLI::App& gnclab);
Action add_check_command(CLI::App& gnclab);
Action add_plugins_command(CLI::App& gnclab);
Action add_compare_command(CLI::App& gnclab);
Action add_report_command(CLI::App& gnclab);
Action add_firmware_command(CLI::App& gnclab);
Action add_bench_command(CLI::App& gnclab);
Action add_log_command(CLI::App& gnclab);
Action add_station_command(CLI::App& gnclab);

// Validators shared by the commands.
// A whole number >= 0 (CLI11 alone would read "-1" as 2^64 - 1 for an unsigned option).
extern const CLI::Validator non_negative_integer;
// A finite number of seconds > 0 and at most `max_s`.
CLI::Validator seconds_up_to(double max_s);
// A pacing rate: simulated seconds per wall second, > 0 and <= 1e6.
extern const CLI::Validator pacing_rate;

// The registry over the default folders (built-in, GNC_PLUGIN_PATH).
plugins::Registry default_registry();

// The scenario one run flies: the file's only scenario, or one of its [[variant]]s (required
// when it has them), for a seed (default: the scenario's first) with that seed's dispersion
// draw, exactly as compare builds it. Throws gnc::Error naming the variants on a wrong name.
struct OneRun {
  scenario::Scenario scenario;
  std::string variant_folder;  // <variant folder>/seed_<n>; empty for a file without [[variant]]
  std::string variant;         // the [[variant]]'s name; empty likewise
};
OneRun select_run(const std::filesystem::path& file, const std::optional<std::string>& variant,
                  std::optional<uint64_t> seed, plugins::Registry& registry);

// metrics.json of one flight (`gnclab run`, `firmware sitl|pil`): outcome, status, message,
// end time, ticks, plugin messages, every metric. `flown_by`: "simulator", "sitl", "pil".
void write_metrics_json(const std::filesystem::path& file, const scenario::Scenario& sc,
                        const run::RunResult& result, std::string_view flown_by);

// Warnings the scenario loader collected, one line each on stderr.
void print_scenario_warnings(const scenario::Scenario& sc);

}  // namespace gnc::cli
