// Per-variant statistics of the runs' metrics and their outputs: the aligned table printed by
// `gnclab compare`, summary.md, summary.csv, summary.json and runs.csv. Schemas:
// host/compare/README.md.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "compare/plan.hpp"
#include "compare/runs.hpp"

namespace gnc::compare {

// Versions of the outputs' layouts (CHANGELOG.md): summary.json's `schema_version` member, and
// the last column of runs.csv and summary.csv.
constexpr int summary_schema_version = 2;  // 1 was "schema": "gnclab.compare.summary/1"
constexpr int csv_schema_version = 1;

// Statistics of one figure over a variant's completed runs. NaN when there are no values.
struct Statistics {
  double mean, std, min, max, worst;  // std: sample (n - 1), 0 for one value
  std::size_t count;                  // values that went in (runs where the event happened)
};
enum Column { mean_column, std_column, worst_column };  // the columns that get a best mark

// Which way a figure is better. Event times (recovery_entered, shutdown) have no better way.
enum class Better { lower, higher, none };

struct FigureInfo {
  std::string name, unit;
  Better better = Better::lower;  // worst = max for lower, min for higher; none: max, unmarked
};

// How gnclab's figures are compared: "flown" is better longer, event times have no direction,
// every other figure is better smaller.
Better figure_better(const std::string& name);

struct Counts {
  std::size_t runs = 0, completed = 0, crashed = 0, failed = 0, signalled = 0, timed_out = 0,
              interrupted = 0;
};

struct VariantSummary {
  std::string name;
  Counts counts;
  std::vector<Statistics> statistics;   // one per Summary::figures
  std::vector<std::array<bool, 3>> best;  // [figure][Column]: best of all variants
};

struct Summary {
  std::vector<FigureInfo> figures;  // in the order the runs report them
  std::vector<VariantSummary> variants;
};

// The value a figure contributes to the statistics, where its -1 means "never": a settling time
// that never settled counts as +infinity (never the best); an event that never happened
// (recovery_entered, shutdown) is NaN and left out, so the statistics are over the runs where
// it happened.
double comparable(const run::Figure& figure);

// Statistics over each variant's completed runs only: an early-ended run's metrics cover a
// shorter flight and would flatter it; the counts say how many runs ended otherwise. A column's
// best is marked when the variants' values differ (a tie for best marks each tied variant).
Summary summarize(const std::vector<std::string>& variant_names,
                  const std::vector<RunOutcome>& runs);

std::string format_table(const Summary& summary);     // aligned text, best marked '*'
std::string format_markdown(const Summary& summary);  // best in bold
std::string format_summary_csv(const Summary& summary);
std::string format_summary_json(const Summary& summary, const Plan& plan,
                                const std::vector<RunOutcome>& runs);
std::string format_runs_csv(const Plan& plan, const std::vector<RunOutcome>& runs);
// "pid_inner seed 3: timeout: no result after ..." for each run that did not complete.
std::string format_failures(const Plan& plan, const std::vector<RunOutcome>& runs,
                            std::size_t at_most);

// Writes summary.csv, summary.json, summary.md and runs.csv into `folder`. Throws gnc::Error.
void write_summary_files(const std::filesystem::path& folder, const Summary& summary,
                         const Plan& plan, const std::vector<RunOutcome>& runs);

}  // namespace gnc::compare
