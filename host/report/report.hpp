// The HTML report: one self-contained file (uPlot and the data embedded, opens from disk,
// works offline) with the metrics table, the thesis's plots and the scenario text.
//
// `gnclab report` passes one run; `gnclab compare` passes N variants x M seeds. Runs with the
// same `variant` form one group, drawn in one colour. When every group has one run, each run
// is drawn as its lines; otherwise (Monte Carlo) each group is drawn as its median over all its
// runs with the band from the 10th to the 90th percentile (report/decimate.hpp), and at most
// about 50 runs over all groups, spread evenly over each group's seeds, as thin traces of their
// own (the x-y view shows only those: a median of positions is a path nobody flew). Each group
// draws its own reference where it differs from the groups' before it. Curves are decimated
// for display (min/max preserving, about 2000 points per series; traces 250 bin averages);
// metrics are never computed here. With several runs the page also has the runs table (every
// run, its outcome and headline metrics, links to its folder and its own report) and, for
// Monte Carlo, the CDFs of the headline metrics over each group's runs (report/cdf.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "run/outcome.hpp"

namespace gnc::report {

inline constexpr double no_value = std::numeric_limits<double>::quiet_NaN();

struct ReportRun {
  std::string variant;            // group name; also the metrics column of a one-run report
  uint64_t seed = 0;
  std::filesystem::path log_csv;  // the run's log.ulg or log.csv; empty or missing: listed, not drawn
  std::string metrics_json;       // the run's metrics.json text; may be empty
  std::string status = "completed";  // an id or label of run/outcome.hpp, or "unknown"
  std::string message;            // why the run ended early, if it did
  std::filesystem::path folder{};  // the run's folder, linked from the runs table; empty: not linked
  bool own_report = false;        // folder/report.html is the run's own report: linked too
  double end_time_s = no_value;   // when the run ended (simulation time), for the runs table
};

// The runs a Monte Carlo report draws as thin traces (indices into `runs`, those with a log):
// at most about 50 over all groups, spread evenly over each group's runs in their order, the
// first and the last included. Deterministic; empty when no group has more than one run.
std::vector<std::size_t> traced_runs(const std::vector<ReportRun>& runs);

// Which value of a metric the table marks as best.
enum class Better { lower, higher, none };
// The rule gnclab uses: "flown" is better longer, every other metric is better smaller.
Better default_better(std::string_view metric_name);

struct MetricColumn {
  std::string name;  // e.g. "position_rms_error"
  std::string unit;  // e.g. "m"
  Better better = Better::lower;
};

// One table cell: a single run's value (the rest left NaN), or a variant's statistics over its
// seeds. NaN is shown as "-".
struct MetricCell {
  double mean = no_value;
  double std = no_value;
  double worst = no_value;
  double median = no_value, median_low = no_value, median_high = no_value;  // 95 % interval
  std::size_t count = 0;  // statistics: the runs they are taken over, of MetricsRow::runs
  bool best = false;      // marked best by the caller's ranking rule
  bool never = false;     // a single run's event or settling that never happened
};

struct MetricsRow {
  std::string label;  // variant (or run) name
  std::size_t runs = 1;
  std::array<std::size_t, run::outcome_count> outcomes{};  // how many runs ended each way
  bool ranked = true;  // may be marked best (every run completed)
  std::vector<MetricCell> cells;  // one per MetricsTable::columns
  // Runs whose guidance reported its mission (ABI 1.1), and those of them that completed it.
  std::size_t missions_reported = 0, missions_completed = 0;
};

struct MetricsTable {
  std::vector<MetricColumn> columns;
  std::vector<MetricsRow> rows;
  std::string best_rule;  // how `best` was decided, shown under the table; empty: no ranking
};

struct ReportInput {
  std::string title;          // page title and heading
  std::string scenario_name;  // shown in the heading line; may be empty
  std::string scenario_text;  // shown verbatim at the end; empty: left out
  std::vector<ReportRun> runs;  // groups appear in the order of their first run
  MetricsTable metrics;       // empty: one column per run, from its metrics_json
};

// Writes the report. Reads each log once, streaming. Throws gnc::Error naming the file (and
// line) for a log that cannot be read or is malformed, and for an output that cannot be
// written. A log's last line without a newline (a run killed mid-write) is ignored if it is
// incomplete.
void write_report(const ReportInput& input, const std::filesystem::path& html_file);

// What gnclab run writes to metrics.json. Throws gnc::Error for malformed JSON.
struct RunMetrics {
  struct Metric {
    std::string name;
    double value;  // NaN where the JSON has null
    std::string unit;
  };
  std::string scenario_file;  // as given to gnclab run; may be empty
  std::string name;
  uint64_t seed = 0;
  std::string status;
  std::string message;
  double end_time_s = no_value;  // when the run ended (simulation time); NaN where not given
  std::vector<Metric> metrics;
};
RunMetrics parse_metrics_json(std::string_view text);

}  // namespace gnc::report
