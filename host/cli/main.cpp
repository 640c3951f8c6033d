// gnclab: the command-line entry point. Every sub-command is defined once with CLI11 (its
// options, help and checks); this file turns what goes wrong into one line and an exit code.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fmt/format.h>
#include <map>
#include <string>
#include <string_view>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/version.hpp"

namespace {

constexpr const char* footer = R"(Plugins are found in the built-in folder, in every folder of GNC_PLUGIN_PATH (':'-separated)
and in the folders a scenario names under [plugins] folders.
Run 'gnclab COMMAND --help' for a command's options.
Exit codes: 0 success, 1 bad input, 2 bad command line, 3 the flight ended early.)";

// The sub-command path of `app` ("run", "firmware build").
std::string command_path(const CLI::App* app) {
  std::string path;
  for (; app && app->get_parent(); app = app->get_parent())
    path = path.empty() ? app->get_name() : app->get_name() + " " + path;
  return path;
}

// The deepest sub-command the command line selected (the app itself when none).
const CLI::App* selected(const CLI::App& app) {
  const CLI::App* at = &app;
  while (!at->get_subcommands().empty()) at = at->get_subcommands().front();
  return at;
}

// CLI11's wording, with the two everyone meets first said as gnclab has always said them.
std::string usage_message(const CLI::ParseError& e) {
  std::string message = e.what();
  if (message.ends_with(" is required") && message.find(' ') == message.rfind(" is required"))
    return "missing " + message.substr(0, message.size() - 12);
  if (message == "A subcommand is required") return "missing the sub-command";
  return message;
}

int usage_error(const CLI::App& app, std::string_view message) {
  const std::string path = command_path(selected(app));
  const std::string name = path.empty() ? "gnclab" : "gnclab " + path;
  fmt::print(stderr, "{}: {} (see {} --help)\n", name, message, name);
  return gnc::cli::exit_codes::usage;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gnc::cli;
  CLI::App app("gnclab: quadcopter GNC research platform", "gnclab");
  app.get_formatter()->label("Usage", "usage");
  app.get_formatter()->column_width(28);
  app.footer(footer);
  app.set_version_flag("--version", fmt::format("gnclab {} (git {})", gnc::version, gnc::git_revision),
                       "print the version and the git revision gnclab was built from");
  app.require_subcommand(1);
  app.allow_extras();  // every sub-command inherits it; the extras are named below
  const std::pair<const char*, Action (*)(CLI::App&)> definitions[] = {
      {"run", add_run_command},         {"check", add_check_command},   {"plugins", add_plugins_command},
      {"compare", add_compare_command}, {"report", add_report_command}, {"firmware", add_firmware_command},
      {"bench", add_bench_command},     {"log", add_log_command},       {"station", add_station_command}};
  std::map<std::string, Action> actions;
  for (const auto& [name, add] : definitions) actions[name] = add(app);

  if (argc < 2) {
    std::fputs(app.help().c_str(), stderr);
    return exit_codes::usage;
  }
  const std::string_view first = argv[1];
  if (first == "help") return std::fputs(app.help().c_str(), stdout), exit_codes::ok;
  if (!first.starts_with("-") && !actions.count(std::string(first))) {
    std::string names;
    for (const auto& [name, add] : definitions) names += fmt::format("{}{}", names.empty() ? "" : ", ", name);
    fmt::print(stderr, "gnclab: unknown command '{}'; commands: {} (see gnclab --help)\n", first, names);
    return exit_codes::usage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    // The usage line names the whole command: "usage: gnclab firmware build ...".
    const CLI::App* command = selected(app);
    const std::string parents = command_path(command->get_parent());
    const std::string help = command == &app ? app.help() : command->help(parents.empty() ? "gnclab" : "gnclab " + parents);
    return std::fputs(help.c_str(), stdout), exit_codes::ok;
  } catch (const CLI::CallForVersion& e) {
    return std::puts(e.what()), exit_codes::ok;
  } catch (const CLI::ParseError& e) {
    return usage_error(app, usage_message(e));
  }
  // Arguments no option took: allow_extras keeps them so that the message can name them.
  for (const CLI::App* at = selected(app); at; at = at->get_parent())
    for (const std::string& extra : at->remaining(false))
      return usage_error(app, extra.starts_with("-") ? fmt::format("unknown option '{}'", extra)
                                                     : fmt::format("unexpected argument '{}'", extra));
  try {
    return actions.at(app.get_subcommands().front()->get_name())();
  } catch (const UsageError& e) {
    return usage_error(app, e.message);
  } catch (const gnc::Error& e) {
    fmt::print(stderr, "gnclab: error: {}\n", e.what());
    return exit_codes::error;
  } catch (const std::exception& e) {
    fmt::print(stderr, "gnclab: internal error: {}\n", e.what());
    return exit_codes::error;
  }
}
