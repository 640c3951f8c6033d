#include "compare/report_table.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <set>

namespace gnc::compare {

report::MetricsTable report_table(const Summary& summary) {
  report::MetricsTable table;
  const report::Better better[] = {report::Better::lower, report::Better::higher, report::Better::none};
  for (const FigureInfo& f : summary.figures) table.columns.push_back({f.name, f.unit, better[int(f.better)]});
  for (const VariantSummary& v : summary.variants) {
    report::MetricsRow row;
    row.label = v.name;
    row.runs = v.counts.runs;
    row.outcomes = v.counts.outcomes;
    row.ranked = v.ranked;
    row.missions_reported = v.counts.missions_reported;
    row.missions_completed = v.counts.missions_completed;
    for (std::size_t f = 0; f < v.statistics.size(); ++f) {
      const Statistics& s = v.statistics[f];
      report::MetricCell cell;
      cell.mean = s.mean;
      cell.std = s.std;
      cell.worst = s.worst;
      cell.median = s.median;
      cell.median_low = s.median_low;
      cell.median_high = s.median_high;
      cell.count = s.count;
      cell.best = v.best[f];
      row.cells.push_back(cell);
    }
    table.rows.push_back(std::move(row));
  }
  table.best_rule = best_rule;
  return table;
}

void write_run_reports(const Plan& plan, const std::vector<RunOutcome>& runs, report::ReportInput& input) {
  const std::vector<std::size_t> traced = report::traced_runs(input.runs);
  std::set<std::size_t> chosen(traced.begin(), traced.end());
  // A run whose process died before it wrote a row has nothing to draw.
  const auto has_log = [&](std::size_t i) {
    std::error_code error;
    return !input.runs[i].log_csv.empty() && std::filesystem::file_size(input.runs[i].log_csv, error) > 0 && !error;
  };
  std::size_t failed = 0;
  for (std::size_t i = 0; i < runs.size() && failed < failed_run_reports; ++i)
    if (runs[i].outcome != Outcome::completed && has_log(i)) {
      chosen.insert(i);
      ++failed;
    }
  for (std::size_t i : chosen) {
    const Variant& variant = plan.variants[runs[i].variant];
    report::ReportInput own;
    own.scenario_name = variant.scenario.name;
    own.title = fmt::format("gnclab report: {} seed {}", variant.name, runs[i].seed);
    own.scenario_text = variant.scenario.text;
    own.runs.push_back(input.runs[i]);
    report::write_report(own, runs[i].folder / "report.html");
    input.runs[i].own_report = true;
  }
}

}  // namespace gnc::compare
