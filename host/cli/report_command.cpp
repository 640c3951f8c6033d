// gnclab report RUN_DIR: the HTML report of one run's output folder.
#include <filesystem>
#include <fmt/format.h>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/text_file.hpp"
#include "report/report.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

const char* const report_help = R"(usage: gnclab report RUN_DIR [-o FILE.html]

Writes one self-contained HTML file (default RUN_DIR/report.html) from the output folder of
'gnclab run': the run's status and metrics (metrics.json), the thesis's plots of log.csv
(position, XY trajectory, velocity, attitude, angular rate, estimation error, control and
motor output, plugin debug signals; truth, estimate, reference) and the scenario text when
the scenario file is still where the run read it. The file opens from disk without network:
drag to zoom, double-click to reset, click a legend entry to hide or show a curve.
)";

namespace {

std::string read_text(const fs::path& file) {
  std::optional<std::string> text = read_text_file(file);
  if (!text) throw Error(fmt::format("cannot read '{}'", file.string()));
  return std::move(*text);
}

}  // namespace

int report_command(const Args& args) {
  fs::path run_dir, output;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "-o" || args[i] == "--output") {
      if (i + 1 >= args.size()) throw UsageError{fmt::format("{} needs a file name", args[i])};
      output = args[++i];
    } else if (args[i].starts_with("-")) {
      throw UsageError{fmt::format("unknown option '{}'", args[i])};
    } else if (run_dir.empty()) {
      run_dir = args[i];
    } else {
      throw UsageError{fmt::format("one RUN_DIR expected, got a second: '{}'", args[i])};
    }
  }
  if (run_dir.empty()) throw UsageError{"missing RUN_DIR"};
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec))
    throw Error(fmt::format("'{}' is not a folder; give the output folder of 'gnclab run'", run_dir.string()));
  const fs::path log = run_dir / "log.csv";
  if (!fs::is_regular_file(log, ec))
    throw Error(fmt::format("no log.csv in '{}'; was it written by 'gnclab run' with the log on?", run_dir.string()));

  fs::path folder = fs::absolute(run_dir).lexically_normal();
  if (folder.filename().empty()) folder = folder.parent_path();  // "out/demo/"
  report::ReportRun run{folder.filename().string(), 0, log, "", "unknown", ""};
  report::ReportInput input;
  const fs::path metrics_file = run_dir / "metrics.json";
  if (fs::is_regular_file(metrics_file, ec)) {
    run.metrics_json = read_text(metrics_file);
    report::RunMetrics m;
    try {
      m = report::parse_metrics_json(run.metrics_json);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", metrics_file.string(), e.what()));
    }
    run.seed = m.seed;
    run.status = m.status;
    run.message = m.message;
    input.scenario_name = m.name;
    // The path is as gnclab run was given it: found when run from the same folder.
    if (!m.scenario_file.empty() && fs::is_regular_file(m.scenario_file, ec))
      input.scenario_text = read_text(m.scenario_file);
  }
  input.title = "gnclab report: " + (input.scenario_name.empty() ? run.variant : input.scenario_name);
  input.runs.push_back(std::move(run));
  if (output.empty()) output = run_dir / "report.html";
  report::write_report(input, output);
  fmt::print("wrote {}\n", output.string());
  return exit_codes::ok;
}

}  // namespace gnc::cli
