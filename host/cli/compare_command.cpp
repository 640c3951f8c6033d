#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <optional>
#include <thread>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/text_file.hpp"
#include "compare/interrupt.hpp"
#include "compare/plan.hpp"
#include "compare/runs.hpp"
#include "compare/report_table.hpp"
#include "compare/summary.hpp"
#include "report/report.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

const char* const compare_help = R"(usage: gnclab compare SCENARIO... [-o DIR] [--jobs N] [--seeds N | --seed-list A,B,C] [--timeout S] [--no-log] [--resume]

Flies every variant over the same seeds and compares their metrics. Each SCENARIO is one
variant (named by its name), or, when it has [[variant]] tables, one variant per table. A
scenario's [monte_carlo] gives the seeds and the dispersions drawn per seed; every variant gets
the same draw for a seed (format: scenarios/README.md, "Compare").

  -o DIR            output folder (default: out/compare/<first scenario's file name>)
  --jobs N          runs at once, each in its own process (default: the number of cores)
  --seeds N         seeds 1..N, overriding the scenarios' [monte_carlo]
  --seed-list A,B   exactly these seeds
  --timeout S       seconds of wall time after which a run is killed (default 120)
  --no-log          no run writes its log.csv (as [output] log = false in every scenario): a
                    large Monte Carlo's metrics without ~7 MB of log per minute flown
  --resume          keep the runs an earlier compare into DIR flew with exactly this setup
                    (same gnclab, scenario text, plugin libraries, dispersion and seed: the
                    fingerprint in each metrics.json) and fly only the others, e.g. after Ctrl-C

Writes into DIR: <variant>/seed_<n>/ (log.csv, metrics.json) for every run, runs.csv (one row
per run), summary.csv, summary.json and summary.md (schemas: host/compare/README.md), and
report.html (every variant's plots overlaid, Monte Carlo as mean and min-max band), and prints
per variant the mean, standard deviation and worst case of every metric over its completed
runs, the best of the variants marked '*', and the runs that did not complete, with the cause.
Ctrl-C (or SIGTERM) stops the runs under way (their logs keep what they flew), starts no more,
and writes all of the above for the runs so far (the others' outcome: interrupted); a second
Ctrl-C ends at once.
Exit code 0 when every run completed, 3 when some did not (a crash, plugin failure, NaN, a
killed or hanging process), 1 for bad input, 2 for a bad command line, 128 + the signal when
interrupted (130 for Ctrl-C).
)";

uint64_t parse_count(std::string_view option, std::string_view text) {
  uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || text.empty())
    throw UsageError{fmt::format("{} expects a non-negative integer, got '{}'", option, text)};
  return value;
}

namespace {

struct CompareArgs {
  std::vector<fs::path> scenarios;
  fs::path output;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  std::optional<std::vector<uint64_t>> seeds;
  double timeout_s = 120;
  bool no_log = false;
  bool resume = false;
};

CompareArgs parse_compare_args(const Args& args) {
  CompareArgs a;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& option = args[i];
    const auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError{fmt::format("{} needs a value", option)};
      return args[++i];
    };
    if (option == "-o" || option == "--output") {
      a.output = value();
    } else if (option == "--jobs") {
      const uint64_t jobs = parse_count(option, value());
      if (jobs == 0) throw UsageError{"--jobs 0: give at least 1"};
      a.jobs = unsigned(std::min<uint64_t>(jobs, 1024));
    } else if (option == "--seeds" || option == "--seed-list") {
      if (a.seeds) throw UsageError{"give either --seeds or --seed-list, once"};
      a.seeds.emplace();
      const std::string& text = value();
      if (option == "--seeds") {
        const uint64_t n = parse_count(option, text);
        if (n == 0) throw UsageError{"--seeds 0: zero seeds; give at least 1"};
        for (uint64_t s = 1; s <= n; ++s) a.seeds->push_back(s);
      } else {
        for (std::size_t start = 0; start <= text.size();) {
          const std::size_t comma = std::min(text.find(',', start), text.size());
          const uint64_t seed = parse_count(option, std::string_view(text).substr(start, comma - start));
          if (std::find(a.seeds->begin(), a.seeds->end(), seed) != a.seeds->end())
            throw UsageError{fmt::format("--seed-list lists seed {} twice", seed)};
          a.seeds->push_back(seed);
          start = comma + 1;
        }
      }
    } else if (option == "--timeout") {
      const std::string& text = value();
      double t = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), t);
      if (error != std::errc{} || end != text.data() + text.size() || !(t > 0) || !std::isfinite(t))
        throw UsageError{fmt::format("--timeout expects a number of seconds > 0, got '{}'", text)};
      a.timeout_s = t;
    } else if (option == "--no-log") {
      a.no_log = true;
    } else if (option == "--resume") {
      a.resume = true;
    } else if (option.starts_with("-")) {
      throw UsageError{fmt::format("unknown option '{}'", option)};
    } else {
      a.scenarios.emplace_back(option);
    }
  }
  if (a.scenarios.empty()) throw UsageError{"missing SCENARIO"};
  if (a.output.empty()) a.output = fs::path("out") / "compare" / a.scenarios.front().stem();
  return a;
}

// The HTML report's view of the compare: every run (its log and metrics.json), the statistics
// table, and the scenario files' text.
report::ReportInput report_input(const compare::Plan& plan, const compare::Summary& summary,
                                 const std::vector<compare::RunOutcome>& runs) {
  report::ReportInput in;
  std::vector<std::string> names, files;
  for (const compare::Variant& v : plan.variants) {
    names.push_back(v.name);
    if (std::find(files.begin(), files.end(), v.scenario.file.string()) != files.end()) continue;
    files.push_back(v.scenario.file.string());
    if (!in.scenario_text.empty()) in.scenario_text += "\n";
    in.scenario_text += fmt::format("# {}\n{}", v.scenario.file.string(), v.scenario.text);
  }
  in.title = fmt::format("gnclab compare: {}", fmt::join(names, " vs "));
  in.scenario_name = plan.variants.front().scenario.name;
  for (const compare::RunOutcome& r : runs) {
    const fs::path log = r.folder / "log.csv";
    in.runs.push_back({plan.variants[r.variant].name, r.seed, fs::exists(log) ? log : fs::path(),
                       read_text_file(r.folder / "metrics.json").value_or(""), compare::outcome_name(r.outcome),
                       r.message});
  }
  in.metrics = compare::report_table(summary);
  return in;
}

}  // namespace

int compare_command(const Args& args) {
  const CompareArgs a = parse_compare_args(args);
  plugins::Registry registry = default_registry();
  // Everything is loaded and validated before the first run is forked.
  compare::Plan plan = compare::load_plan(a.scenarios, a.seeds, registry);
  if (a.no_log)
    for (compare::Variant& v : plan.variants) v.scenario.output.log = false;

  std::error_code ec;
  fs::create_directories(a.output, ec);
  if (ec || !fs::is_directory(a.output))
    throw Error(fmt::format("cannot create the output folder '{}': {}; choose another with -o",
                            a.output.string(), ec ? ec.message() : "not a folder"));

  const std::size_t total = plan.variants.size() * plan.monte_carlo.seeds.size();
  fmt::print(stderr, "compare: {} variants x {} seeds = {} runs, {} at a time, into {}\n",
             plan.variants.size(), plan.monte_carlo.seeds.size(), total, a.jobs, a.output.string());
  compare::Progress progress(total, stderr);
  const compare::InterruptRequests interrupt;
  const std::vector<compare::RunOutcome> runs = compare::run_plan(
      plan, a.output, {a.jobs, a.timeout_s, [&] { return interrupt.signal() != 0; }}, &progress,
      a.resume);
  if (a.resume) {
    const auto kept = std::count_if(runs.begin(), runs.end(), [](const compare::RunOutcome& r) { return r.kept; });
    fmt::print(stderr, "compare: --resume kept {} of {} runs from {}; flew the others\n", kept,
               runs.size(), a.output.string());
  }
  // (A signal after the last run has ended interrupts nothing.)
  const bool interrupted = std::any_of(runs.begin(), runs.end(), [](const compare::RunOutcome& r) {
    return r.outcome == compare::Outcome::interrupted;
  });
  if (interrupted)
    fmt::print(stderr, "compare: interrupted by {}: the runs under way were stopped, the rest not "
                       "started; the summaries cover the runs that completed\n",
               compare::signal_description(interrupt.signal()));

  std::vector<std::string> names;
  for (const compare::Variant& v : plan.variants) names.push_back(v.name);
  const compare::Summary summary = compare::summarize(names, runs);
  compare::write_summary_files(a.output, summary, plan, runs);

  fmt::print("{}", compare::format_table(summary));
  const std::string failures = compare::format_failures(plan, runs, 20);
  if (!failures.empty()) fmt::print("\nruns that did not complete:\n{}", failures);
  // Last: the results above are already written when the report fails.
  report::write_report(report_input(plan, summary, runs), a.output / "report.html");
  fmt::print("wrote {} (report.html, summary.md, summary.csv, summary.json, runs.csv)\n",
             a.output.string());
  if (interrupted) return 128 + interrupt.signal();  // as the shell reports it
  return failures.empty() ? exit_codes::ok : exit_codes::run_stopped;
}

}  // namespace gnc::cli
