// gnclab report RUN_DIR...: the HTML report of one run's output folder, or of several overlaid.
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <vector>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/text_file.hpp"
#include "report/report.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

constexpr const char* report_description = R"(Writes one self-contained HTML file (default RUN_DIR/report.html) from the output folder of
'gnclab run': the run's status and metrics (metrics.json), the thesis's plots of its log (log.ulg, or log.csv)
(position, the trajectory from above and from two sides, velocity, attitude, angular rate,
estimation error with +-3 sigma where a filter declares its variances, control and motor output;
truth, estimate, reference), the tracking error, the sensor readings, the flight mode and faults
(recovery, shutdown and fault windows shaded on every chart), the plugin debug signals and the scenario
text when the scenario file is still where the run read it.
The file opens from disk without network: drag to zoom, double-click to reset, click a legend
entry to hide or show a curve, save a chart as PNG or its data as CSV. Several RUN_DIRs (a run
beside its SITL or PIL flight, two runs) are overlaid on every chart, each in its own colour
and named by its folder, with a metrics column and a runs-table row each.)";

namespace {

std::string read_text(const fs::path& file) {
  std::optional<std::string> text = read_text_file(file);
  if (!text) throw Error(fmt::format("cannot read '{}'", file.string()));
  return std::move(*text);
}

// One run's folder as the report reads it: its log, and its metrics.json where there is one.
struct FolderRun {
  report::ReportRun run;
  std::string scenario_name, scenario_text;
};

FolderRun read_run_folder(const fs::path& run_dir) {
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
  FolderRun out{{folder.filename().string(), 0, log, "", "unknown", ""}, "", ""};
  report::ReportRun& run = out.run;
  run.folder = run_dir;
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
    run.end_time_s = m.end_time_s;
    out.scenario_name = m.name;
    // Only the copy the run recorded beside its outputs, never the path metrics.json names (a
    // metrics.json could name any file on the machine): scenario.toml in the run's folder, or
    // the compare's copy of the run's scenario file two folders up (<compare>/scenarios/).
    const fs::path compare_copy = folder / ".." / ".." / "scenarios" / fs::path(m.scenario_file).filename();
    for (const fs::path& copy : {folder / "scenario.toml", compare_copy})
      if (!fs::path(m.scenario_file).filename().empty() && fs::is_regular_file(copy, ec) &&
          !fs::is_symlink(copy, ec)) {
        out.scenario_text = read_text(copy);
        break;
      }
  }
  return out;
}

// The last `depth` names of a folder's path ("omega_c_0.2/seed_1").
std::string path_tail(const fs::path& folder, std::size_t depth) {
  const std::vector<fs::path> parts(folder.begin(), folder.end());
  fs::path tail;
  for (std::size_t i = parts.size() > depth ? parts.size() - depth : 0; i < parts.size(); ++i) tail /= parts[i];
  return tail.generic_string();
}

// Each folder's group name: its own name, with as many of its parents as it takes to tell it
// from the others' (two compares' seed_1 become omega_c_0.2/seed_1 and omega_c_0.5/seed_1).
// The folders are distinct, so their full paths differ and the loop ends.
std::vector<std::string> group_names(const std::vector<fs::path>& run_dirs) {
  std::vector<fs::path> folders;
  for (const fs::path& dir : run_dirs) {
    fs::path folder = fs::weakly_canonical(fs::absolute(dir));
    if (folder.filename().empty()) folder = folder.parent_path();  // "out/demo/"
    folders.push_back(folder);
  }
  std::vector<std::size_t> depth(folders.size(), 1);
  for (;;) {
    std::vector<std::string> names;
    for (std::size_t i = 0; i < folders.size(); ++i) names.push_back(path_tail(folders[i], depth[i]));
    bool clash = false;
    for (std::size_t i = 0; i < folders.size(); ++i)
      if (std::count(names.begin(), names.end(), names[i]) > 1) {
        ++depth[i];
        clash = true;
      }
    if (!clash) return names;
  }
}

// Several folders (a run beside its SITL or PIL flight, two runs): each is a group of its own,
// named by group_names.
int report(const std::vector<fs::path>& run_dirs, fs::path output) {
  if (run_dirs.size() > 1 && output.empty())
    throw UsageError{"several RUN_DIRs: give the report's file with -o FILE.html"};
  std::vector<FolderRun> folders;
  for (const fs::path& dir : run_dirs) folders.push_back(read_run_folder(dir));
  for (std::size_t i = 0; i < folders.size(); ++i)
    for (std::size_t k = 0; k < i; ++k) {
      std::error_code ec;
      if (fs::equivalent(run_dirs[i], run_dirs[k], ec))
        throw UsageError{fmt::format("'{}' is given twice", run_dirs[i].string())};
    }
  if (folders.size() > 1) {
    const std::vector<std::string> names = group_names(run_dirs);
    for (std::size_t i = 0; i < folders.size(); ++i) folders[i].run.variant = names[i];
  }

  report::ReportInput input;
  const FolderRun& first = folders.front();
  input.scenario_name = first.scenario_name;
  // One scenario text where every folder flew the same file; none where they differ.
  if (std::all_of(folders.begin(), folders.end(), [&](const FolderRun& f) { return f.scenario_text == first.scenario_text; }))
    input.scenario_text = first.scenario_text;
  std::string groups;
  for (const FolderRun& f : folders) groups += (groups.empty() ? "" : " vs ") + f.run.variant;
  input.title = "gnclab report: " + (folders.size() == 1 && !first.scenario_name.empty() ? first.scenario_name : groups);
  for (FolderRun& f : folders) input.runs.push_back(std::move(f.run));
  if (output.empty()) output = run_dirs.front() / "report.html";
  report::write_report(input, output);
  fmt::print("wrote {}\n", output.string());
  return exit_codes::ok;
}

}  // namespace

Action add_report_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("report", "one self-contained HTML report of a run: plots, metrics, scenario");
  cmd->footer(report_description);
  auto run_dirs = std::make_shared<std::vector<fs::path>>();
  auto output = std::make_shared<fs::path>();
  cmd->add_option("RUN_DIR", *run_dirs, "the output folder of gnclab run; several: overlaid, each a group")
      ->required();
  cmd->add_option("-o,--output", *output, "the HTML file (default RUN_DIR/report.html; required with several)")
      ->type_name("FILE.html");
  return [run_dirs, output] { return report(*run_dirs, *output); };
}

}  // namespace gnc::cli
