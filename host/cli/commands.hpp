// The gnclab sub-commands. Each returns the process exit code (see exit_codes) and throws
// gnc::Error for anything the user can fix.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "plugins/registry.hpp"

namespace gnc::cli {

namespace exit_codes {
constexpr int ok = 0;
constexpr int error = 1;         // bad input: scenario, plugin, file
constexpr int usage = 2;         // bad command line
constexpr int run_stopped = 3;   // the flight ended early: crash, plugin failure, NaN
}  // namespace exit_codes

using Args = std::vector<std::string>;

// Thrown for a malformed command line; main prints it with the command's usage.
struct UsageError {
  std::string message;
};

// A whole number >= 0 given to `option`; UsageError otherwise.
uint64_t parse_count(std::string_view option, std::string_view text);

// The registry over the default folders (built-in, GNC_PLUGIN_PATH).
plugins::Registry default_registry();

int run_command(const Args& args);
int check_command(const Args& args);
int plugins_command(const Args& args);
int compare_command(const Args& args);
int report_command(const Args& args);
int firmware_command(const Args& args);
int bench_command(const Args& args);

extern const char* const run_help;
extern const char* const check_help;
extern const char* const plugins_help;
extern const char* const compare_help;
extern const char* const report_help;
extern const char* const firmware_help;
extern const char* const bench_help;

}  // namespace gnc::cli
