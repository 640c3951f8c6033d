#include <algorithm>
#include <numeric>
#include <sched.h>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <set>
#include <map>
#include <optional>
#include <thread>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/folder_lock.hpp"
#include "common/text_file.hpp"
#include "compare/interrupt.hpp"
#include "compare/plan.hpp"
#include "compare/runs.hpp"
#include "compare/report_table.hpp"
#include "compare/summary.hpp"
#include "report/report.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

constexpr const char* compare_description = R"(Flies every variant over the same seeds and compares their metrics. Each SCENARIO is one
variant (named by its name), or, when it has [[variant]] tables, one variant per table. A
scenario's [monte_carlo] gives the seeds and the dispersions drawn per seed; every variant gets
the same draw for a seed (format: scenarios/README.md, "Compare").)";

constexpr const char* compare_footer = R"(Writes into DIR: <variant>/seed_<n>/ (log.ulg, metrics.json) for every run, runs.csv (one row
per run), summary.csv, summary.json and summary.md (schemas: host/compare/README.md), and
report.html (every variant's plots overlaid; Monte Carlo as each variant's median, its 10-90 %
band and up to 50 runs' own traces, and the CDFs of the headline metrics; a runs table linking
each run's folder, and the own report.html written for the traced runs and the first 50 that
did not complete), and prints per variant the success and mission counts, the median with its
95 % interval, mean, standard deviation and worst case of every metric over its completed runs,
the best of the variants marked '*' by one stated rule, and the runs that did not complete.
Ctrl-C (or SIGTERM) stops the runs under way (their logs keep what they flew), starts no more,
and writes all of the above for the runs so far (the others' outcome: interrupted); a second
Ctrl-C ends at once.
Exit code 0 when every run completed, 3 when some did not (a crash, plugin failure, NaN, a
killed or hanging process), 1 for bad input, 2 for a bad command line, 128 + the signal when
interrupted (130 for Ctrl-C).)";

namespace {

// At most this many seeds in one compare (a cluster campaign's size; each run keeps a record).
constexpr uint64_t max_seeds = 1'000'000;
// A run's wall-time limit stays far below what the nanosecond clocks can hold (~292 years).
constexpr double max_timeout_s = 1e6;
constexpr double default_timeout_s = 120;

// The CPUs this process may run on (its affinity mask: a cluster job's share, not the machine's).
unsigned usable_cpus() {
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return unsigned(CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

struct CompareArgs {
  std::vector<fs::path> scenarios;
  fs::path output;
  unsigned jobs = usable_cpus();
  std::optional<uint64_t> seed_count;
  std::vector<uint64_t> seed_list;
  std::optional<double> timeout_s;  // else the variants' longest wall_time_limit_s, else 120
  bool no_log = false;
  compare::KeepLogs keep_logs = compare::KeepLogs::all;
  bool resume = false;

  std::optional<std::vector<uint64_t>> seeds() const {
    if (seed_count) {
      std::vector<uint64_t> seeds(*seed_count);
      std::iota(seeds.begin(), seeds.end(), uint64_t{1});
      return seeds;
    }
    if (!seed_list.empty()) return seed_list;
    return std::nullopt;
  }
};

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
    // A run stopped mid-flight (a crash, the timeout) leaves its log under the partial name.
    fs::path log = r.folder / "log.ulg";
    for (const char* other : {"log.ulg.partial", "log.csv"})
      if (!fs::exists(log)) log = r.folder / other;
    in.runs.push_back({plan.variants[r.variant].name, r.seed, fs::exists(log) ? log : fs::path(),
                       read_text_file(r.folder / "metrics.json").value_or(""), compare::outcome_name(r.outcome),
                       r.message, r.folder, false, r.end_time_s});
  }
  in.metrics = compare::report_table(summary);
  return in;
}


int compare(CompareArgs a) {
  std::vector<uint64_t> sorted = a.seed_list;
  std::sort(sorted.begin(), sorted.end());
  if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
    throw UsageError{fmt::format("--seed-list lists seed {} twice", *twice)};
  if (a.output.empty()) a.output = fs::path("out") / "compare" / a.scenarios.front().stem();
  plugins::Registry registry = default_registry();
  // Everything is loaded and validated before the first run is forked.
  compare::Plan plan = compare::load_plan(a.scenarios, a.seeds(), registry);
  plan.keep_logs = a.no_log ? compare::KeepLogs::none : a.keep_logs;
  if (plan.keep_logs == compare::KeepLogs::none)
    for (compare::Variant& v : plan.variants) v.scenario.output.log = false;

  std::error_code ec;
  fs::create_directories(a.output, ec);
  if (ec || !fs::is_directory(a.output))
    throw Error(fmt::format("cannot create the output folder '{}': {}; choose another with -o",
                            a.output.string(), ec ? ec.message() : "not a folder"));
  const FolderLock lock(a.output);  // one compare per folder: two would mix their runs
  // An earlier compare's tables describe its runs, not this one's: gone before the first run, so
  // a compare killed part-way never leaves them beside new runs.
  for (const char* table : {"runs.csv", "summary.csv", "summary.json", "summary.md", "report.html"})
    fs::remove(a.output / table, ec);
  // Each scenario file as read, once, in DIR/scenarios/: what gnclab report shows of a run
  // (never a path its metrics.json names). Two files of one name would be one copy: neither.
  std::map<std::string, std::string> copies;
  std::set<std::string> clashing;
  for (const compare::Variant& v : plan.variants) {
    const std::string name = v.scenario.file.filename().string();
    const auto [it, added] = copies.emplace(name, v.file_text);
    if (!added && it->second != v.file_text) clashing.insert(name);
  }
  fs::create_directories(a.output / "scenarios", ec);
  for (const auto& [name, text] : copies)
    if (!clashing.count(name)) write_text_file(a.output / "scenarios" / name, text);

  const std::size_t total = plan.variants.size() * plan.monte_carlo.seeds.size();
  fmt::print(stderr, "compare: {} variants x {} seeds = {} runs, {} at a time, into {}\n",
             plan.variants.size(), plan.monte_carlo.seeds.size(), total, a.jobs, a.output.string());
  compare::Progress progress(total, stderr);
  const compare::InterruptRequests interrupt;
  double timeout_s = 0;
  for (const compare::Variant& v : plan.variants)
    timeout_s = std::max(timeout_s, v.scenario.simulation.wall_time_limit_s.value_or(0));
  if (a.timeout_s) timeout_s = *a.timeout_s;
  if (timeout_s == 0) timeout_s = default_timeout_s;
  const std::vector<compare::RunOutcome> runs = compare::run_plan(
      plan, a.output, {a.jobs, timeout_s, [&] { return interrupt.signal() != 0; }}, &progress,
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
  report::ReportInput input = report_input(plan, summary, runs);
  compare::write_run_reports(plan, runs, input);
  report::write_report(input, a.output / "report.html");
  fmt::print("wrote {} (report.html, summary.md, summary.csv, summary.json, runs.csv)\n",
             a.output.string());
  if (interrupted) return 128 + interrupt.signal();  // as the shell reports it
  return failures.empty() ? exit_codes::ok : exit_codes::run_stopped;
}

}  // namespace

Action add_compare_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("compare", "fly variants over the same seeds: statistics table, CSV, JSON, report");
  cmd->footer(fmt::format("{}\n\n{}", compare_description, compare_footer));
  auto a = std::make_shared<CompareArgs>();
  cmd->add_option("SCENARIO", a->scenarios, "the scenario files, one variant each (or their [[variant]] tables)")
      ->required();
  cmd->add_option("-o,--output", a->output, "output folder (default: out/compare/<first scenario's file name>)")
      ->type_name("DIR");
  cmd->add_option("-j,--jobs", a->jobs, "runs at once, each in its own process (default: the CPUs this process may use)")
      ->type_name("N")
      ->check(non_negative_integer & CLI::Range(1u, 1024u));
  CLI::Option* seeds = cmd->add_option("--seeds", a->seed_count, "seeds 1..N, overriding the scenarios' [monte_carlo]")
                           ->type_name("N")
                           ->check(non_negative_integer & CLI::Range(uint64_t{1}, max_seeds));
  cmd->add_option("--seed-list", a->seed_list, "exactly these seeds, comma-separated")
      ->type_name("A,B,...")
      ->delimiter(',')
      ->check(non_negative_integer)
      ->excludes(seeds);
  cmd->add_option("--timeout", a->timeout_s, "seconds of wall time after which a run is killed (default: the scenarios' longest "
                  "[simulation] wall_time_limit_s, else 120)")
      ->type_name("S")
      ->check(seconds_up_to(max_timeout_s));
  cmd->add_flag("--no-log", a->no_log,
                "no run writes its log.csv (as [output] log = false in every scenario): a large Monte "
                "Carlo's metrics without ~7 MB of log per minute flown");
  cmd->add_option("--keep-logs", a->keep_logs,
                  "which runs keep their log: all (default), failed (only the runs that did not complete: a "
                  "large campaign's logs to look at), none (as --no-log)")
      ->type_name("all|failed|none")
      ->transform(CLI::CheckedTransformer(std::map<std::string, compare::KeepLogs>{
          {"all", compare::KeepLogs::all}, {"failed", compare::KeepLogs::failed}, {"none", compare::KeepLogs::none}}))
      ->excludes("--no-log");
  cmd->add_flag("--resume", a->resume,
                "keep the runs an earlier compare into DIR flew with exactly this setup (same gnclab, "
                "scenario text, plugin libraries, dispersion and seed: the fingerprint in each "
                "metrics.json) and fly only the others, e.g. after Ctrl-C");
  return [a] { return compare(*a); };
}

}  // namespace gnc::cli
