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
  double median, median_low, median_high;  // the median and its 95 % bootstrap interval
  std::size_t count;                  // values that went in (runs where the event happened)
  std::size_t runs;                   // the variant's runs, completed or not: "count of runs"
};

// Which way a figure is better. Event times (recovery_entered, shutdown) have no better way.
enum class Better { lower, higher, none };

struct FigureInfo {
  std::string name, unit;
  Better better = Better::lower;  // worst = max for lower, min for higher; none: max, unmarked
};

// How gnclab's figures are compared: "flown" is better longer; event times and a step's time
// and size (`*_at`, `*_size`) have no direction; every other figure is better smaller.
Better figure_better(const std::string& name);

// How many of a variant's runs ended each way (run/outcome.hpp).
struct Counts {
  std::size_t runs = 0;
  std::array<std::size_t, run::outcome_count> outcomes{};
  std::size_t operator[](Outcome o) const { return outcomes[std::size_t(o)]; }
  bool all_completed() const { return runs > 0 && (*this)[Outcome::completed] == runs; }
  // The runs whose guidance reported its mission (ABI 1.1 report_mission: the metric
  // mission_completed), and those of them that completed it, whatever the run's outcome.
  std::size_t missions_reported = 0, missions_completed = 0;
};

struct VariantSummary {
  std::string name;
  Counts counts;
  bool ranked = false;                  // every run completed (and its mission): may be best
  std::vector<Statistics> statistics;   // one per Summary::figures
  std::vector<bool> best;               // per figure: meaningfully the best (see summarize)
};

struct Summary {
  std::vector<FigureInfo> figures;  // in the order the runs report them, without "crashed"
  std::vector<VariantSummary> variants;
};

// The value a figure contributes to the statistics, where its -1 means "never": a settling or
// rise time that never came counts as +infinity (never the best); an event that never happened
// (recovery_entered, shutdown) is NaN and left out, so the statistics are over the runs where
// it happened.
double comparable(const run::Figure& figure);

// The 95 % percentile-bootstrap interval of the median of `values` (1000 resamples from a
// fixed seed: the same values give the same interval). {NaN, NaN} for no values.
std::array<double, 2> median_interval(std::vector<double> values);

// Statistics over each variant's completed runs (an early-ended run's metrics cover a shorter
// flight and would flatter it); each Statistics says over how many of the runs it is taken and
// the counts how every run ended ("crashed" is a count there, not a figure). The one ranking
// rule: among the ranked variants (every run completed, and completed its mission where the
// guidance reports one through ABI 1.1's report_mission; at least two of them), the one with
// the best median is marked best on a figure when, against every other ranked variant, the two
// medians' 95 % bootstrap intervals do not overlap and the medians differ by at least 1 % of
// the larger magnitude. A variant with a run that did not complete is never best.
Summary summarize(const std::vector<std::string>& variant_names,
                  const std::vector<RunOutcome>& runs);
extern const char* const best_rule;  // that rule in a sentence, for the tables' notes

std::string format_table(const Summary& summary);     // aligned text, best marked '*', unranked '!'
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
