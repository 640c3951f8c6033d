// gnclab log info | export: what a run's ULog log (log.ulg) holds, and its CSV exports.
#include <filesystem>
#include <fmt/format.h>
#include <fmt/std.h>
#include <memory>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "log/export.hpp"
#include "log/mat_export.hpp"
#include "log/ulog_reader.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

constexpr const char* info_description = R"(Prints what a ULog file holds: each topic with its records, fields and rate, the info
entries (gnclab's version, the scenario, seed, plugins, settings), the parameters and the
logged messages. LOG is a .ulg file or the output folder of 'gnclab run'. A file cut short
(a run stopped mid-flight) is read up to its last complete message, with a warning.)";

constexpr const char* export_description = R"(Writes a ULog file's data into DIR (default: the log's folder). --csv:
  <stem>_<topic>_<instance>.csv   one per topic, each record at its own instant (as PX4's
                                  ulog2csv names them), a column per field
  log.csv                         the wide flight-tick table: one row per flight tick, the
                                  columns of a run with [output] log_format = "csv"
--mat:
  <stem>.mat                      MATLAB level 5: one struct per topic, a column per field
                                  in its own type (load it in MATLAB, Octave or SciPy)
LOG is a .ulg file or the output folder of 'gnclab run'. Column and field names are
identifiers in MATLAB, numpy and pandas. A log cut short is exported up to its last complete
message (the flight-tick table up to its last complete tick).)";

namespace {

ulog::Log read_log(const fs::path& given) {
  ulog::Log log = ulog::read(ulog::log_file_of(given));
  for (const std::string& w : log.warnings) fmt::print(stderr, "gnclab: warning: {}\n", w);
  return log;
}

int info(const fs::path& given) {
  const ulog::Log log = read_log(given);
  fmt::print("{}: {}", ulog::log_file_of(given).string(), ulog::describe(log));
  return exit_codes::ok;
}

int export_log(const fs::path& given, bool csv, bool mat, fs::path output) {
  if (!csv && !mat) throw UsageError{"say what to export: --csv, --mat or both"};
  const fs::path file = ulog::log_file_of(given);
  const ulog::Log log = read_log(given);
  if (output.empty()) output = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  std::error_code ec;
  fs::create_directories(output, ec);
  if (!fs::is_directory(output, ec))
    throw Error(fmt::format("cannot create the folder '{}'; choose another with -o", output.string()));
  std::string stem = file.filename().string();
  stem = stem.substr(0, stem.find('.'));
  if (csv) {
    const std::vector<fs::path> files = ulog::export_topic_csvs(log, output, stem);
    fmt::print("wrote {} topic CSV files into {}\n", files.size(), output.string());
  }
  if (mat) {
    ulog::export_mat(log, output / (stem + ".mat"));
    fmt::print("wrote {}\n", (output / (stem + ".mat")).string());
  }
  // Last: a log that is not gnclab's has no flight-tick table, and says so after the rest. A
  // board's telemetry (gnclab firmware ... --telemetry) has none by nature: no truth, no sensors.
  if (csv && log.find_info("telemetry/every_ticks")) {
    fmt::print("no flight-tick table (log.csv): a board's telemetry holds no truth or sensors\n");
  } else if (csv) {
    ulog::export_flight_table(log, output / "log.csv");
    fmt::print("wrote {}\n", (output / "log.csv").string());
  }
  return exit_codes::ok;
}

}  // namespace

Action add_log_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("log", "read a run's ULog log: info, CSV export");
  cmd->require_subcommand(1);
  auto file = std::make_shared<fs::path>();
  auto action = std::make_shared<std::string>();
  auto csv = std::make_shared<bool>(false);
  auto mat = std::make_shared<bool>(false);
  auto output = std::make_shared<fs::path>();

  CLI::App* info_cmd = cmd->add_subcommand("info", "topics, rates, counts, info, parameters and messages of a log");
  info_cmd->footer(info_description);
  info_cmd->add_option("LOG", *file, "a .ulg file or a run's output folder")->required();
  info_cmd->callback([action] { *action = "info"; });

  CLI::App* export_cmd = cmd->add_subcommand("export", "a log's topics as CSV or MATLAB files, and the wide flight-tick log.csv");
  export_cmd->footer(export_description);
  export_cmd->add_option("LOG", *file, "a .ulg file or a run's output folder")->required();
  export_cmd->add_flag("--csv", *csv, "CSV files: one per topic, and log.csv");
  export_cmd->add_flag("--mat", *mat, "a MATLAB .mat file: one struct per topic");
  export_cmd->add_option("-o,--output", *output, "the folder to write into (default: the log's)")->type_name("DIR");
  export_cmd->callback([action] { *action = "export"; });

  return [=] { return *action == "info" ? info(*file) : export_log(*file, *csv, *mat, *output); };
}

}  // namespace gnc::cli
