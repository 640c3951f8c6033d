// Statistics, best marks, formatting, and the record a child sends its parent.
#include <doctest/doctest.h>
#include <cmath>

#include "compare/summary.hpp"

using namespace gnc::compare;

namespace {

RunOutcome run(std::size_t variant, uint64_t seed, Outcome outcome, double error, double settling = 1) {
  RunOutcome r;
  r.variant = variant;
  r.seed = seed;
  r.outcome = outcome;
  r.figures = {{"flown", 10, "s"}, {"position_rms_error", error, "m"}, {"x_settling_time", settling, "s"}};
  return r;
}

// Runs of variant `variant` whose position_rms_error takes each of `errors`, all completed.
std::vector<RunOutcome> completed_runs(std::size_t variant, const std::vector<double>& errors) {
  std::vector<RunOutcome> runs;
  for (std::size_t i = 0; i < errors.size(); ++i) runs.push_back(run(variant, i + 1, Outcome::completed, errors[i]));
  return runs;
}

std::vector<RunOutcome> joined(std::vector<std::vector<RunOutcome>> parts) {
  std::vector<RunOutcome> all;
  for (auto& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

constexpr std::size_t error_figure = 1;  // position_rms_error in run()'s figures

}  // namespace

TEST_CASE("compare takes statistics over completed runs and says over how many of all the runs") {
  const std::vector<RunOutcome> runs = {run(0, 1, Outcome::completed, 1.0), run(0, 2, Outcome::completed, 3.0),
                                        run(0, 3, Outcome::non_finite, 0.001)};
  const Summary s = summarize({"a"}, runs);
  const Statistics& e = s.variants[0].statistics[error_figure];
  CHECK(e.mean == 2.0);
  CHECK(e.std == doctest::Approx(std::sqrt(2.0)));  // ((1-2)^2 + (3-2)^2) / (2 - 1)
  CHECK(e.worst == 3.0);
  CHECK(e.min == 1.0);
  CHECK(e.median == 2.0);
  CHECK(e.count == 2);  // taken over the two completed runs...
  CHECK(e.runs == 3);   // ...of three
  CHECK(s.variants[0].counts.runs == 3);
  CHECK(s.variants[0].counts[Outcome::completed] == 2);
  CHECK(s.variants[0].counts[Outcome::non_finite] == 1);
  CHECK_FALSE(s.variants[0].ranked);
}

TEST_CASE("compare counts crashes as an outcome, not as a figure over the completed runs") {
  std::vector<RunOutcome> runs = {run(0, 1, Outcome::completed, 1.0), run(0, 2, Outcome::crashed, 5.0)};
  for (RunOutcome& r : runs) r.figures.push_back({"crashed", r.outcome == Outcome::crashed ? 1.0 : 0.0, ""});
  const Summary s = summarize({"a"}, runs);
  for (const FigureInfo& f : s.figures) CHECK(f.name != "crashed");
  CHECK(s.variants[0].counts[Outcome::crashed] == 1);
  const std::string table = format_table(s);
  CHECK(table.find("a!") != std::string::npos);  // a run failed: marked, not ranked
  CHECK(table.find("50 %") != std::string::npos);  // the success rate...
  CHECK(table.find("1/2") != std::string::npos);   // ...and the crashes out of the runs
  CHECK(format_summary_csv(s).find("a,crashed,runs,2,1,,,,0.5,") != std::string::npos);
}

TEST_CASE("compare counts a never-settled run as an infinite settling time") {
  const Summary s = summarize({"a"}, {run(0, 1, Outcome::completed, 1, 2.0), run(0, 2, Outcome::completed, 1, -1)});
  CHECK(std::isinf(s.variants[0].statistics[2].worst));
  CHECK(std::isinf(s.variants[0].statistics[2].mean));
  CHECK(std::isinf(s.variants[0].statistics[2].median));  // (2 + inf) / 2
}

TEST_CASE("the bootstrap interval of the median is deterministic and holds the median") {
  const std::vector<double> values = {0.3, 0.1, 0.9, 0.5, 0.7, 0.2, 0.8, 0.4, 0.6, 1.0};
  const auto interval = median_interval(values);
  CHECK(interval == median_interval(values));  // fixed seed
  CHECK(interval[0] <= 0.55);                  // the median of 0.1 .. 1.0
  CHECK(interval[1] >= 0.55);
  CHECK(interval[0] >= 0.1);
  CHECK(interval[1] <= 1.0);
  CHECK(interval[1] > interval[0]);  // ten different values: the median varies between resamples
  CHECK(median_interval({2.0, 2.0, 2.0}) == std::array<double, 2>{2.0, 2.0});
  CHECK(std::isnan(median_interval({})[0]));
}

TEST_CASE("compare marks best only a clear, meaningful difference between fully completed variants") {
  const std::vector<double> low = {1.00, 1.02, 0.98, 1.01, 0.99, 1.03, 0.97, 1.00};
  const std::vector<double> high = {2.00, 2.02, 1.98, 2.01, 1.99, 2.03, 1.97, 2.00};
  SUBCASE("separated intervals, medians 2x apart: the lower is best") {
    const Summary s = summarize({"a", "b"}, joined({completed_runs(0, high), completed_runs(1, low)}));
    CHECK_FALSE(s.variants[0].best[error_figure]);
    CHECK(s.variants[1].best[error_figure]);
    CHECK_FALSE(s.variants[0].best[0]);  // flown: all 10 s, no difference
    CHECK(format_table(s).find("1*") != std::string::npos);
    CHECK(format_markdown(s).find("| **1** |") != std::string::npos);
  }
  SUBCASE("overlapping intervals: nothing is best") {
    const std::vector<double> overlapping = {1.05, 0.95, 1.10, 0.90, 1.02, 0.98, 1.04, 0.96};
    const Summary s = summarize({"a", "b"}, joined({completed_runs(0, low), completed_runs(1, overlapping)}));
    CHECK_FALSE(s.variants[0].best[error_figure]);
    CHECK_FALSE(s.variants[1].best[error_figure]);
  }
  SUBCASE("a 2e-16 difference (one seed each: intervals are points) is not meaningful") {
    const Summary s = summarize({"a", "b"}, joined({completed_runs(0, {0.1}), completed_runs(1, {0.1 + 2e-16})}));
    CHECK_FALSE(s.variants[0].best[error_figure]);
    CHECK_FALSE(s.variants[1].best[error_figure]);
  }
  SUBCASE("one seed each, 10 % apart: the 1 % rule alone decides") {
    const Summary s = summarize({"a", "b"}, joined({completed_runs(0, {0.1}), completed_runs(1, {0.11})}));
    CHECK(s.variants[0].best[error_figure]);
  }
  SUBCASE("a variant with a failed run is never best, even with the best median") {
    std::vector<RunOutcome> diverged = completed_runs(2, {0.01, 0.01, 0.01});
    diverged.push_back(run(2, 4, Outcome::crashed, 45));
    const Summary s = summarize({"a", "b", "c"},
                                joined({completed_runs(0, high), completed_runs(1, low), diverged}));
    CHECK_FALSE(s.variants[2].ranked);
    CHECK_FALSE(s.variants[2].best[error_figure]);
    CHECK(s.variants[1].best[error_figure]);  // the best of the two that always completed
  }
  SUBCASE("a variant whose guidance reports an unfinished mission is never best (ABI 1.1)") {
    // Every run completed its flight, but one of c's never reached its last waypoint.
    std::vector<RunOutcome> lazy = completed_runs(2, {0.01, 0.01, 0.01});
    for (RunOutcome& r : lazy) r.figures.push_back({"mission_completed", r.seed == 1 ? 0.0 : 1.0, ""});
    std::vector<RunOutcome> done = completed_runs(1, low);
    for (RunOutcome& r : done) r.figures.push_back({"mission_completed", 1.0, ""});
    const Summary s = summarize({"a", "b", "c"}, joined({completed_runs(0, high), done, lazy}));
    CHECK(s.variants[1].ranked);
    CHECK_FALSE(s.variants[2].ranked);
    CHECK_FALSE(s.variants[2].best[error_figure]);
    CHECK(s.variants[1].best[error_figure]);
  }
  SUBCASE("fewer than two fully completed variants: nothing to rank") {
    std::vector<RunOutcome> failed = completed_runs(1, high);
    failed.push_back(run(1, 9, Outcome::timed_out, 0));
    const Summary s = summarize({"a", "b"}, joined({completed_runs(0, low), failed}));
    CHECK_FALSE(s.variants[0].best[error_figure]);
    CHECK(s.variants[1].counts[Outcome::timed_out] == 1);
  }
}

TEST_CASE("compare counts the runs that completed their mission, in every run's outcome") {
  // a: 4 runs; seeds 2 and 3 never reach the last waypoint, seed 4 reaches it and crashes later.
  // b: its guidance reports no mission.
  std::vector<RunOutcome> a = completed_runs(0, {0.1, 0.2, 0.3, 0.4});
  a[3].outcome = Outcome::crashed;
  for (RunOutcome& r : a) r.figures.push_back({"mission_completed", r.seed == 2 || r.seed == 3 ? 0.0 : 1.0, ""});
  const Summary s = summarize({"a", "b"}, joined({a, completed_runs(1, {0.1, 0.2})}));
  CHECK(s.variants[0].counts.missions_reported == 4);
  CHECK(s.variants[0].counts.missions_completed == 2);
  CHECK(s.variants[1].counts.missions_reported == 0);
  CHECK_FALSE(s.variants[0].ranked);
  CHECK(s.variants[1].ranked);  // no mission reported: the flights alone decide
  const std::string table = format_table(s);
  const std::string header = table.substr(0, table.find('\n'));
  CHECK(header.find("success  mission completed  completed") != std::string::npos);
  const std::string row_a = table.substr(table.find("\na!") + 1, table.find('\n', table.find("\na!") + 1) - table.find("\na!") - 1);
  CHECK(row_a.find("75 %") != std::string::npos);  // 3 of 4 flights completed...
  CHECK(row_a.find("2/4") != std::string::npos);   // ...2 of 4 missions
  const std::string csv = format_summary_csv(s);
  CHECK(csv.find("a,missions_completed,runs,4,2,,,,0.5,") != std::string::npos);
  CHECK(csv.find("b,missions_completed") == std::string::npos);
}

TEST_CASE("compare prints an aligned table") {
  const Summary s = summarize({"first", "second_variant_with_a_long_name"},
                              {run(0, 1, Outcome::completed, 0.25), run(1, 1, Outcome::completed, 0.5)});
  const std::string table = format_table(s);
  CHECK(table.find("0.25*") != std::string::npos);  // 50 % lower, one seed each
  CHECK(table.find("0.5 ") != std::string::npos);
  CHECK(table.find("second_variant_with_a_long_name") != std::string::npos);
  CHECK(table.find("1/1") != std::string::npos);  // n: over 1 of 1 runs
  // The figure rows line up: each value column ends at the same place.
  std::vector<std::size_t> lengths;
  std::size_t start = table.find("flown");
  for (int i = 0; i < 3; ++i) {
    const std::size_t end = table.find('\n', start);
    lengths.push_back(end - start);
    start = end + 1;
  }
  CHECK(lengths[0] == lengths[1]);
  CHECK(lengths[1] == lengths[2]);
}

TEST_CASE("the outcome vocabulary is one table, its ids in files and its labels for people") {
  CHECK(std::string(outcome_name(Outcome::plugin_failed)) == "plugin_failed");
  CHECK(gnc::run::outcome_label(Outcome::plugin_failed) == "plugin failed");
  CHECK(std::string(gnc::run::status_name(gnc::run::RunStatus::non_finite)) == "non-finite");
  for (std::size_t i = 0; i < gnc::run::outcome_count; ++i) {
    CHECK(gnc::run::outcome_from_text(gnc::run::outcome_words[i].id) == Outcome(i));
    CHECK(gnc::run::outcome_from_text(gnc::run::outcome_words[i].label) == Outcome(i));
  }
  CHECK_FALSE(gnc::run::outcome_from_text("failed"));
}

TEST_CASE("compare quotes CSV fields that need it") {
  Plan plan;
  plan.variants.emplace_back().name = "a,b";
  RunOutcome r = run(0, 1, Outcome::plugin_failed, 1);
  r.message = "t = 1 s: controller 'x' failed: said \"no\"";
  const std::string csv = format_runs_csv(plan, {r});
  CHECK(csv.find("\"a,b\",1,plugin_failed") != std::string::npos);
  CHECK(csv.find("\"t = 1 s: controller 'x' failed: said \"\"no\"\"\"") != std::string::npos);
  CHECK(csv.find("position_rms_error_m") != std::string::npos);
}

TEST_CASE("compare sends a run's result to the parent exactly") {
  gnc::run::RunResult result;
  result.status = gnc::run::RunStatus::non_finite;
  result.message = "t = 1.0084 s: controller\n'x' produced NaN";
  result.end_time_s = 1.0084033613445378;
  result.ticks = 121;
  result.metrics.position_rms_error_m = 0.1 + 0.2;  // not a short decimal
  result.metrics.moment_rms_N_m = std::nan("");
  const std::optional<DecodedResult> r = decode_result(encode_result(result));
  REQUIRE(r);
  CHECK(r->outcome == Outcome::non_finite);
  CHECK(r->message == "t = 1.0084 s: controller 'x' produced NaN");
  CHECK(r->end_time_s == result.end_time_s);
  CHECK(r->ticks == 121);
  const auto figures = gnc::run::figures(result.metrics);
  REQUIRE(r->figures.size() == figures.size());
  for (std::size_t i = 0; i < figures.size(); ++i) {
    CHECK(r->figures[i].name == figures[i].name);
    CHECK(r->figures[i].unit == figures[i].unit);
    if (std::isnan(figures[i].value)) CHECK(std::isnan(r->figures[i].value));
    else CHECK(r->figures[i].value == figures[i].value);
  }
  CHECK_FALSE(decode_result("gnclab-compare-run/2\n"));
  CHECK_FALSE(decode_result(encode_result(result).substr(0, 40)));
}
