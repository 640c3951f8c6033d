#include <algorithm>
#include <numeric>
#include <sched.h>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <set>
#include <map>
#include <optional>
#include <thread>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/folder_lock.hpp"
#include "common/text_file.hpp"
#include "compare/fingerprint.hpp"
#include "common/json.hpp"
#include "compare/interrupt.hpp"
#include "compare/plan.hpp"
#include "compare/runs.hpp"
#include "compare/report_table.hpp"
#include "compare/summary.hpp"
#include "report/report.hpp"
#include "firmware/process.hpp"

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
// The CPUs this process may use: a Slurm task's own count (SLURM_CPUS_PER_TASK: without CPU
// binding its affinity mask is the whole node), else the affinity mask, else the machine's.
unsigned usable_cpus() {
  if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK")) {
    unsigned n = 0;
    const std::string_view text = slurm;
    if (const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), n);
        error == std::errc() && end == text.data() + text.size() && n > 0)
      return n;
  }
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
  std::optional<std::string> shard;  // "K/N"
  bool slurm = false, dry_run = false;
  std::optional<std::string> partition, time_limit;
  std::size_t shards = 8;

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


// runs.csv, the summaries and the report of `runs` into `folder`, and the table on stdout.
// Exit code 0 when every run completed, 3 otherwise.
int write_outputs(const fs::path& folder, const compare::Plan& plan, const std::vector<compare::RunOutcome>& runs) {
  std::vector<std::string> names;
  for (const compare::Variant& v : plan.variants) names.push_back(v.name);
  const compare::Summary summary = compare::summarize(names, runs);
  compare::write_summary_files(folder, summary, plan, runs);

  fmt::print("{}", compare::format_table(summary));
  const std::string failures = compare::format_failures(plan, runs, 20);
  if (!failures.empty()) fmt::print("\nruns that did not complete:\n{}", failures);
  // Last: the results above are already written when the report fails.
  report::ReportInput input = report_input(plan, summary, runs);
  compare::write_run_reports(plan, runs, input);
  report::write_report(input, folder / "report.html");
  fmt::print("wrote {} (report.html, summary.md, summary.csv, summary.json, runs.csv)\n", folder.string());
  return failures.empty() ? exit_codes::ok : exit_codes::run_stopped;
}

// "K/N" as a 0-based shard; a UsageError for anything else.
compare::Shard parse_shard(const std::string& text) {
  unsigned long k = 0, n = 0;
  char slash = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%lu%c%lu%c", &k, &slash, &n, &rest) != 3 || slash != '/' || text.find('-') != std::string::npos)
    throw UsageError{fmt::format("--shard: expected K/N (shard K of N, 1 <= K <= N), got '{}'", text)};
  if (n == 0 || k == 0 || k > n)
    throw UsageError{fmt::format("--shard {}: K must be 1 to N and N at least 1", text)};
  return {std::size_t(k - 1), std::size_t(n)};
}

// The version of shard.json's layout (CHANGELOG.md).
constexpr int shard_schema_version = 1;

// DIR/shard.json: what `compare merge` needs to rebuild the plan and check the shards share it.
void write_shard_record(const CompareArgs& a, const compare::Plan& plan, compare::Shard shard, std::size_t runs,
                        bool finished) {
  // As typed, with the folder they were typed in: merge, run from there, names them alike.
  json::Json scenarios = json::Json::array();
  for (const fs::path& f : a.scenarios) scenarios.push_back(f.string());
  std::error_code ec;
  const json::Json doc = {{"schema_version", shard_schema_version},
                          {"working_directory", fs::current_path(ec).string()},
                          {"plan_fingerprint", compare::plan_fingerprint(plan)},
                          {"shard", shard.index + 1},
                          {"of", shard.count},
                          {"runs", runs},
                          {"finished", finished},
                          {"scenarios", std::move(scenarios)},
                          {"seeds", plan.monte_carlo.seeds}};
  write_text_file(a.output / "shard.json", json::dump(doc));
}

struct MergeArgs {
  fs::path output;
  std::vector<fs::path> shards;
};

struct ShardRecord {
  fs::path folder;
  std::string fingerprint;
  compare::Shard shard;
  std::vector<fs::path> scenarios;
  std::vector<uint64_t> seeds;
  std::size_t runs = 0;   // the shard's share of the plan
  bool finished = false;  // written once its last run has ended
};

ShardRecord read_shard_record(const fs::path& folder) {
  const fs::path file = folder / "shard.json";
  const std::optional<std::string> text = read_text_file(file);
  if (!text)
    throw Error(fmt::format("'{}' has no shard.json: not the folder of a `gnclab compare --shard K/N`",
                            folder.string()));
  try {
    const json::Json doc = json::parse(*text);
    if (doc.at("schema_version") != shard_schema_version)
      throw Error(fmt::format("schema_version {} is not {}", doc.at("schema_version").dump(), shard_schema_version));
    ShardRecord r{folder, doc.at("plan_fingerprint").get<std::string>(),
                  {doc.at("shard").get<std::size_t>() - 1, doc.at("of").get<std::size_t>()}, {},
                  doc.at("seeds").get<std::vector<uint64_t>>(), doc.at("runs").get<std::size_t>(),
                  doc.at("finished").get<bool>()};
    // A relative path as typed where it still names the file from here, else from where it was.
    const fs::path typed_in = doc.at("working_directory").get<std::string>();
    std::error_code ec;
    for (const auto& f : doc.at("scenarios")) {
      const fs::path path = f.get<std::string>();
      r.scenarios.push_back(path.is_relative() && !fs::exists(path, ec) ? typed_in / path : path);
    }
    if (r.shard.count == 0 || r.shard.index >= r.shard.count) throw Error("shard is not 1 to of");
    return r;
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", file.string(), e.what()));
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: not a shard record ({})", file.string(), e.what()));
  }
}

// compare merge: the shards' runs, checked to be one plan's and to cover it, summarised as an
// unsharded compare of that plan would be.
int merge(const MergeArgs& a) {
  std::vector<ShardRecord> shards;
  for (const fs::path& folder : a.shards) shards.push_back(read_shard_record(folder));
  const ShardRecord& first = shards.front();
  for (const ShardRecord& s : shards) {
    if (s.fingerprint != first.fingerprint || s.shard.count != first.shard.count)
      throw Error(fmt::format("'{}' and '{}' are shards of different plans (plan fingerprints {} and {}, {} "
                              "and {} shards): merge the shards of one compare",
                              first.folder.string(), s.folder.string(), first.fingerprint, s.fingerprint,
                              first.shard.count, s.shard.count));
  }
  for (const ShardRecord& s : shards) {
    for (const ShardRecord& o : shards)
      if (&o != &s && o.shard.index == s.shard.index)
        throw Error(fmt::format("'{}' and '{}' are both shard {}/{}: give each shard once",
                                s.folder.string(), o.folder.string(), s.shard.index + 1, s.shard.count));
  }
  plugins::Registry registry = default_registry();
  const compare::Plan plan = compare::load_plan(first.scenarios, first.seeds, registry);
  if (compare::plan_fingerprint(plan) != first.fingerprint)
    throw Error(fmt::format("the scenarios, plugins or gnclab changed since the shards flew (plan fingerprint {} "
                            "now, {} in {}): merge with the gnclab and files that flew them",
                            compare::plan_fingerprint(plan), first.fingerprint, (first.folder / "shard.json").string()));
  std::vector<compare::RunOutcome> runs;
  std::vector<std::string> missing;
  for (std::size_t k = 0; k < first.shard.count; ++k) {
    const auto s = std::find_if(shards.begin(), shards.end(), [&](const ShardRecord& r) { return r.shard.index == k; });
    for (compare::RunOutcome& r : compare::plan_runs(plan, s == shards.end() ? fs::path() : s->folder, {k, first.shard.count})) {
      if (s != shards.end() && compare::read_flown_run(r)) runs.push_back(std::move(r));
      else missing.push_back(fmt::format("{} seed {} (shard {}/{}{})", plan.variants[r.variant].name, r.seed, k + 1,
                                         first.shard.count, s == shards.end() ? ", not given" : ""));
    }
  }
  if (!missing.empty())
    throw Error(fmt::format("the shards do not cover the plan: {} of {} runs missing: {}{}; fly them (`gnclab "
                            "compare ... --shard K/N --resume` into that shard's folder) and merge again",
                            missing.size(), missing.size() + runs.size(),
                            fmt::join(missing.begin(), missing.begin() + std::min<std::size_t>(missing.size(), 10), ", "),
                            missing.size() > 10 ? ", ..." : ""));
  std::sort(runs.begin(), runs.end(), [](const compare::RunOutcome& x, const compare::RunOutcome& y) {
    return x.variant != y.variant ? x.variant < y.variant : x.seed < y.seed;
  });
  std::error_code ec;
  fs::create_directories(a.output, ec);
  if (ec || !fs::is_directory(a.output))
    throw Error(fmt::format("cannot create the output folder '{}': {}; choose another", a.output.string(),
                            ec ? ec.message() : "not a folder"));
  const FolderLock lock(a.output);
  fmt::print(stderr, "compare merge: {} shards, {} runs, into {}\n", shards.size(), runs.size(), a.output.string());
  return write_outputs(a.output, plan, runs);
}

// A word for a POSIX shell, quoted when it needs to be.
std::string shell_word(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%") == std::string::npos)
    return word;
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// --slurm: a job array of --shards shards (one array task each, into DIR/shards/<K>) and a merge
// job that runs after the array whatever its tasks' ends (afterany: a failed shard still gets a
// merge, which names what is missing). The scripts go to DIR/slurm/; --dry-run prints them.
int submit_to_slurm(const CompareArgs& a) {
  if (a.shards == 0) throw UsageError{"--shards: at least 1"};
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  const fs::path out = fs::absolute(a.output);
  const std::string self = fs::read_symlink("/proc/self/exe", ec).string();
  std::string shard_args;
  for (const fs::path& f : a.scenarios) shard_args += " " + shell_word(f.string());
  if (a.seed_count) shard_args += fmt::format(" --seeds {}", *a.seed_count);
  if (!a.seed_list.empty()) shard_args += fmt::format(" --seed-list {}", fmt::join(a.seed_list, ","));
  if (a.timeout_s) shard_args += fmt::format(" --timeout {}", *a.timeout_s);
  if (a.no_log) shard_args += " --no-log";
  if (a.keep_logs == compare::KeepLogs::failed) shard_args += " --keep-logs failed";
  const char* plugin_path = std::getenv("GNC_PLUGIN_PATH");
  std::string header = fmt::format("#!/bin/bash\n#SBATCH --job-name=gnclab-{}\n", a.scenarios.front().stem().string());
  if (a.partition) header += fmt::format("#SBATCH --partition={}\n", *a.partition);
  if (a.time_limit) header += fmt::format("#SBATCH --time={}\n", *a.time_limit);
  const std::string environment = fmt::format("cd {}\n{}", shell_word(cwd.string()),
      plugin_path ? fmt::format("export GNC_PLUGIN_PATH={}\n", shell_word(plugin_path)) : std::string("unset GNC_PLUGIN_PATH\n"));
  const std::string array = fmt::format(
      "{}#SBATCH --array=1-{}\n#SBATCH --cpus-per-task={}\n#SBATCH --output={}/slurm-%A_%a.log\n"
      "# One shard of gnclab compare per array task (written by gnclab compare --slurm).\n{}"
      "exec {} compare{} --jobs {} --resume --shard \"$SLURM_ARRAY_TASK_ID/{}\" -o {}/shards/\"$SLURM_ARRAY_TASK_ID\"\n",
      header, a.shards, a.jobs, shell_word((out / "slurm").string()), environment, shell_word(self), shard_args, a.jobs,
      a.shards, shell_word(out.string()));
  std::string shard_dirs;
  for (std::size_t k = 1; k <= a.shards; ++k) shard_dirs += " " + shell_word((out / "shards" / std::to_string(k)).string());
  const std::string merge = fmt::format(
      "{}#SBATCH --output={}/slurm-merge-%j.log\n# The merge of the shards (written by gnclab compare --slurm).\n{}"
      "exec {} compare merge {}{}\n",
      header, shell_word((out / "slurm").string()), environment, shell_word(self), shell_word(out.string()), shard_dirs);
  if (a.dry_run) {
    fmt::print("# {}/slurm/array.sh\n{}\n# {}/slurm/merge.sh (sbatch --dependency=afterany:<array job>)\n{}",
               out.string(), array, out.string(), merge);
    return exit_codes::ok;
  }
  const std::string sbatch = firmware::find_program("sbatch").string();
  if (sbatch.empty())
    throw Error("'sbatch' is not on PATH: --slurm submits to Slurm from a machine that has it (a login node); "
                "--dry-run prints the scripts");
  fs::create_directories(out / "slurm", ec);
  write_text_file(out / "slurm" / "array.sh", array);
  write_text_file(out / "slurm" / "merge.sh", merge);
  auto submit = [&](const std::vector<std::string>& args) {
    const fs::path answer = out / "slurm" / ("sbatch-" + fs::path(args.back()).stem().string() + ".txt");
    fs::remove(answer, ec);
    if (firmware::run_program(args, answer) != 0)
      throw Error(fmt::format("sbatch failed: {}", firmware::tail_of(answer, 5)));
    std::string id = read_text_file(answer).value_or("");
    id.erase(id.find_last_not_of(" \n") + 1);
    return id.substr(0, id.find(';'));
  };
  const std::string array_id = submit({sbatch, "--parsable", (out / "slurm" / "array.sh").string()});
  const std::string merge_id =
      submit({sbatch, "--parsable", "--dependency=afterany:" + array_id, (out / "slurm" / "merge.sh").string()});
  fmt::print("submitted job array {} ({} shards into {}/shards) and merge job {} (after the array, into {}); "
             "follow it with `gnclab compare status {}`\n",
             array_id, a.shards, out.string(), merge_id, out.string(), out.string());
  return exit_codes::ok;
}

// compare status DIR...: each shard's progress from its folder (done, failed, running), read
// from the files alone: no Slurm query.
int status(const std::vector<fs::path>& folders) {
  std::vector<fs::path> shards;
  std::error_code ec;
  for (const fs::path& f : folders) {
    if (fs::exists(f / "shard.json", ec)) shards.push_back(f);
    else if (fs::is_directory(f / "shards", ec))
      for (const fs::directory_entry& e : fs::directory_iterator(f / "shards", ec))
        if (e.is_directory()) shards.push_back(e.path());
  }
  if (shards.empty()) {
    std::vector<std::string> names;
    for (const fs::path& f : folders) names.push_back(f.string());
    throw Error(fmt::format("no shard folders in {}: give the folders of `compare --shard` runs, or the -o folder of "
                            "`compare --slurm`", fmt::join(names, ", ")));
  }
  std::sort(shards.begin(), shards.end());
  std::size_t all_done = 0, all_runs = 0;
  for (const fs::path& folder : shards) {
    const ShardRecord r = read_shard_record(folder);
    std::size_t done = 0, failed = 0;
    for (const fs::directory_entry& v : fs::directory_iterator(folder, ec))
      if (v.is_directory())
        for (const fs::directory_entry& run : fs::directory_iterator(v.path(), ec))
          if (const std::optional<std::string> text = read_text_file(run.path() / "metrics.json")) {
            ++done;
            try {
              if (json::parse(*text).value("outcome", "") != "completed") ++failed;
            } catch (const Error&) {
              ++failed;  // cut short: its run did not end well
            }
          }
    const char* state = r.finished ? "finished" : fs::exists(folder / ".gnclab.lock", ec) ? "running" : "stopped";
    fmt::print("shard {}/{}  {:<8}  {} of {} runs done, {} did not complete  ({})\n", r.shard.index + 1,
               r.shard.count, state, done, r.runs, failed, folder.string());
    all_done += done;
    all_runs += r.runs;
  }
  fmt::print("{} of {} runs done in {} shard folders\n", all_done, all_runs, shards.size());
  return exit_codes::ok;
}

int compare(CompareArgs a) {
  std::vector<uint64_t> sorted = a.seed_list;
  std::sort(sorted.begin(), sorted.end());
  if (const auto twice = std::adjacent_find(sorted.begin(), sorted.end()); twice != sorted.end())
    throw UsageError{fmt::format("--seed-list lists seed {} twice", *twice)};
  if (a.scenarios.empty()) throw UsageError{"missing SCENARIO"};
  const bool sharded = a.shard.has_value();
  const compare::Shard shard = sharded ? parse_shard(*a.shard) : compare::Shard{};
  if (a.output.empty()) a.output = fs::path("out") / "compare" / a.scenarios.front().stem();
  if (a.slurm) return submit_to_slurm(a);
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

  const std::size_t total = compare::plan_runs(plan, a.output, shard).size();
  fmt::print(stderr, "compare: {} variants x {} seeds = {} runs, {} at a time, into {}\n",
             plan.variants.size(), plan.monte_carlo.seeds.size(), total, a.jobs, a.output.string());
  compare::Progress progress(total, stderr);
  const compare::InterruptRequests interrupt;
  double timeout_s = 0;
  for (const compare::Variant& v : plan.variants)
    timeout_s = std::max(timeout_s, v.scenario.simulation.wall_time_limit_s.value_or(0));
  if (a.timeout_s) timeout_s = *a.timeout_s;
  if (timeout_s == 0) timeout_s = default_timeout_s;
  if (sharded) write_shard_record(a, plan, shard, total, false);  // for `compare status` while it flies
  const std::vector<compare::RunOutcome> runs = compare::run_plan(
      plan, a.output, {a.jobs, timeout_s, [&] { return interrupt.signal() != 0; }}, &progress,
      a.resume, shard);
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

  if (sharded) {
    write_shard_record(a, plan, shard, runs.size(), true);
    const auto failed = std::count_if(runs.begin(), runs.end(), [](const compare::RunOutcome& r) {
      return r.outcome != compare::Outcome::completed;
    });
    fmt::print("shard {}/{}: flew {} runs into {} ({} did not complete); merge the shards with "
               "`gnclab compare merge OUT SHARD_DIR...`\n",
               shard.index + 1, shard.count, runs.size(), a.output.string(), failed);
    if (interrupted) return 128 + interrupt.signal();
    return failed ? exit_codes::run_stopped : exit_codes::ok;
  }
  const int code = write_outputs(a.output, plan, runs);
  if (interrupted) return 128 + interrupt.signal();  // as the shell reports it
  return code;
}

}  // namespace

Action add_compare_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("compare", "fly variants over the same seeds: statistics table, CSV, JSON, report");
  cmd->footer(fmt::format("{}\n\n{}", compare_description, compare_footer));
  auto a = std::make_shared<CompareArgs>();
  cmd->add_option("SCENARIO", a->scenarios, "the scenario files, one variant each (or their [[variant]] tables)");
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
  cmd->add_option("--shard", a->shard,
                  "fly only shard K of N of the plan's runs (run i of the plan's order goes to shard i mod N), "
                  "into DIR with a shard.json; `gnclab compare merge` joins the shards")
      ->type_name("K/N");
  cmd->add_flag("--resume", a->resume,
                "keep the runs an earlier compare into DIR flew with exactly this setup (same gnclab, "
                "scenario text, plugin libraries, dispersion and seed: the fingerprint in each "
                "metrics.json) and fly only the others, e.g. after Ctrl-C");
  CLI::Option* slurm = cmd->add_flag("--slurm", a->slurm,
                                     "submit the compare to Slurm as a job array of --shards shards into DIR/shards/<K> "
                                     "and a merge job into DIR after it (sbatch)");
  cmd->add_option("--shards", a->shards, "the number of shards with --slurm (default 8)")->type_name("N")->needs(slurm);
  cmd->add_option("--partition", a->partition, "the Slurm partition (with --slurm)")->type_name("P")->needs(slurm);
  cmd->add_option("--time", a->time_limit, "each array task's Slurm time limit (with --slurm)")
      ->type_name("HH:MM:SS")->needs(slurm);
  cmd->add_flag("--dry-run", a->dry_run, "with --slurm: print the job scripts, submit nothing")->needs(slurm);

  CLI::App* status_cmd = cmd->add_subcommand("status", "each shard's progress (done, failed, running) from its folder");
  auto status_dirs = std::make_shared<std::vector<fs::path>>();
  status_cmd->add_option("DIR", *status_dirs, "shard folders, or the -o folder of compare --slurm")->required();

  CLI::App* merge_cmd = cmd->add_subcommand("merge", "join the shards of one compare (--shard K/N) into its outputs");
  merge_cmd->footer(
      "Checks that the shard folders are of one plan (the plan fingerprint in each shard.json: the same\n"
      "gnclab, scenario texts, plugin libraries, dispersion and seeds), each given once, and that together\n"
      "they hold every run (naming the missing ones), then writes into OUT the runs.csv, summaries and\n"
      "report.html an unsharded compare of that plan writes. The runs stay in their shard folders.");
  auto m = std::make_shared<MergeArgs>();
  merge_cmd->add_option("OUT", m->output, "the merged outputs' folder")->required();
  merge_cmd->add_option("SHARD_DIR", m->shards, "the shards' folders")->required();
  return [a, m, merge_cmd, status_cmd, status_dirs] {
    if (merge_cmd->parsed()) return merge(*m);
    if (status_cmd->parsed()) return status(*status_dirs);
    return compare(*a);
  };
}

}  // namespace gnc::cli
