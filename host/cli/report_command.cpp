// gnclab report RUN_DIR: the HTML report of one run's output folder.
#include <filesystem>
#include <fmt/format.h>
#include <memory>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/text_file.hpp"
#include "report/report.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

constexpr const char* report_description = R"(Writes one self-contained HTML file (default RUN_DIR/report.html) from the output folder of
'gnclab run': the run's status and metrics (metrics.json), the thesis's plots of its log (log.ulg, or log.csv)
(position, XY trajectory, velocity, attitude, angular rate, estimation error, control and
motor output, plugin debug signals; truth, estimate, reference) and the scenario text when
the scenario file is still where the run read it. The file opens from disk without network:
drag to zoom, double-click to reset, click a legend entry to hide or show a curve.)";

namespace {

std::string read_text(const fs::path& file) {
  std::optional<std::string> text = read_text_file(file);
  if (!text) throw Error(fmt::format("cannot read '{}'", file.string()));
  return std::move(*text);
}

int report(const fs::path& run_dir, fs::path output) {
  std::error_code ec;
  if (!fs::is_directory(run_dir, ec))
    throw Error(fmt::format("'{}' is not a folder; give the output folder of 'gnclab run'", run_dir.string()));
  fs::path log = run_dir / "log.ulg";
  for (const char* other : {"log.ulg.partial", "log.csv"})  // a run stopped mid-flight: partial
    if (!fs::is_regular_file(log, ec)) log = run_dir / other;
  if (!fs::is_regular_file(log, ec))
    throw Error(fmt::format("no log.ulg or log.csv in '{}'; was it written by 'gnclab run' with the log on?",
                            run_dir.string()));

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

}  // namespace

Action add_report_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("report", "one self-contained HTML report of a run: plots, metrics, scenario");
  cmd->footer(report_description);
  auto run_dir = std::make_shared<fs::path>();
  auto output = std::make_shared<fs::path>();
  cmd->add_option("RUN_DIR", *run_dir, "the output folder of gnclab run")->required();
  cmd->add_option("-o,--output", *output, "the HTML file (default RUN_DIR/report.html)")->type_name("FILE.html");
  return [run_dir, output] { return report(*run_dir, *output); };
}

}  // namespace gnc::cli
