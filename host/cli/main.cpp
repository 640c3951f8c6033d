// gnclab: the command-line entry point.
#include <cstdio>
#include <cstring>
#include <fmt/format.h>
#include <string_view>

#include "cli/commands.hpp"
#include "common/error.hpp"

namespace {

constexpr const char* main_help = R"(gnclab: quadcopter GNC research platform

usage: gnclab <command> [options]

commands:
  run SCENARIO [-o DIR]   fly a scenario: CSV log, metrics table and metrics.json
  check SCENARIO          validate a scenario (and the plugins it selects) without flying
  plugins [--json]        list every plugin found, with its parameters
  compare SCENARIO... [-o DIR] [--jobs N] [--seeds N]
                          fly variants over the same seeds: statistics table, CSV, JSON
  report RUN_DIR [-o FILE.html]
                          one self-contained HTML report of a run: plots, metrics, scenario
  firmware build|sitl|pil SCENARIO [--board BOARD] [-o DIR]
                          firmware image of a scenario for a board; fly it in the loop
  bench fit MEASUREMENTS.csv [-o FILE.toml]
                          thrust bench: per-motor ESC profiles as [vehicle.esc]

Plugins are found in the built-in folder, in every folder of GNC_PLUGIN_PATH (':'-separated)
and in the folders a scenario names under [plugins] folders.
Run 'gnclab <command> --help' for a command's options.
Exit codes: 0 success, 1 bad input, 2 bad command line, 3 the flight ended early.
)";

struct Command {
  const char* name;
  int (*run)(const gnc::cli::Args&);
  const char* help;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace gnc::cli;
  const Command commands[] = {{"run", run_command, run_help},
                              {"check", check_command, check_help},
                              {"plugins", plugins_command, plugins_help},
                              {"compare", compare_command, compare_help},
                              {"report", report_command, report_help},
                              {"firmware", firmware_command, firmware_help},
                              {"bench", bench_command, bench_help}};
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0 ||
      std::strcmp(argv[1], "help") == 0) {
    std::fputs(main_help, argc < 2 ? stderr : stdout);
    return argc < 2 ? exit_codes::usage : exit_codes::ok;
  }
  const std::string_view name = argv[1];
  for (const Command& c : commands) {
    if (name != c.name) continue;
    const Args args(argv + 2, argv + argc);
    for (const std::string& a : args)
      if (a == "--help" || a == "-h") return std::fputs(c.help, stdout), exit_codes::ok;
    try {
      return c.run(args);
    } catch (const UsageError& e) {
      fmt::print(stderr, "gnclab {}: {} (see gnclab {} --help)\n", c.name, e.message, c.name);
      return exit_codes::usage;
    } catch (const gnc::Error& e) {
      fmt::print(stderr, "gnclab: error: {}\n", e.what());
      return exit_codes::error;
    } catch (const std::exception& e) {
      fmt::print(stderr, "gnclab: internal error: {}\n", e.what());
      return exit_codes::error;
    }
  }
  fmt::print(stderr, "gnclab: unknown command '{}'; commands: run, check, plugins, compare, report, firmware, bench (see gnclab --help)\n",
             name);
  return exit_codes::usage;
}
