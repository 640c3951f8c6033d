// gnclab compare benchmark: runs per second for Monte Carlo runs of the demo, each in its own
// process with its log and metrics.json written (as `gnclab compare` does), at one job and at
// two, and the scaling between them. Figures, not assertions.
//   bench_compare [--runs N] [--rounds R] [--no-log] [--keep]
// (default 1000 runs at each job count, in 5 rounds; --no-log: metrics.json only, to tell the
// simulation from the writing; --keep leaves the last pass's run folders)
//
// These machines change speed by tens of percent from one second to the next, so the jobs-1 and
// jobs-2 passes alternate in rounds and their times are summed: both see the same drift. The
// same runs flown by 1 and by 2 threads of this process (no processes, no isolation) give the
// scaling the machine itself allows, the ceiling for compare's.
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <string>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

#include "compare/monte_carlo.hpp"
#include "compare/plan.hpp"
#include "compare/runs.hpp"
#include "compare/summary.hpp"
#include "run/csv_log.hpp"
#include "run/simulation.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// CPU seconds (user + system) of every child reaped so far: with the wall time it shows how many
// cores the runs actually had, which a shared machine may not give.
double children_cpu_s() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  const auto seconds = [](const timeval& t) { return double(t.tv_sec) + double(t.tv_usec) * 1e-6; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Flies the plan's first variant over `seeds` in `threads` threads of this process.
double fly_in_threads(const gnc::compare::Plan& plan, const std::vector<uint64_t>& seeds,
                      unsigned threads, const fs::path& folder) {
  fs::create_directories(folder);
  const auto start = Clock::now();
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      for (std::size_t i = t; i < seeds.size(); i += threads) {
        const gnc::scenario::Scenario sc = gnc::compare::for_seed(
            plan.variants.front().scenario, plan.monte_carlo.dispersion, seeds[i]);
        std::unique_ptr<gnc::run::CsvLog> log;
        if (sc.output.log) log = std::make_unique<gnc::run::CsvLog>(folder / fmt::format("{}.csv", i));
        gnc::run::simulate(sc, log.get());
      }
    });
  for (std::thread& t : pool) t.join();
  return seconds_since(start);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t runs = 1000, rounds = 5;
  bool keep = false, log = true;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--runs") == 0 && i + 1 < argc) runs = std::stoul(argv[++i]);
    else if (std::strcmp(argv[i], "--rounds") == 0 && i + 1 < argc) rounds = std::stoul(argv[++i]);
    else if (std::strcmp(argv[i], "--keep") == 0) keep = true;
    else if (std::strcmp(argv[i], "--no-log") == 0) log = false;
    else return fmt::print(stderr, "usage: bench_compare [--runs N] [--rounds R] [--no-log] [--keep]\n"), 2;
  }
  rounds = std::max<std::size_t>(1, std::min(rounds, runs));

  gnc::plugins::Registry registry;
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  std::vector<uint64_t> seeds;
  for (std::size_t s = 1; s <= runs; ++s) seeds.push_back(s);
  // The demo as one variant with the thesis-controllers dispersions; each round flies its share
  // of the seeds at one job, then the same seeds at two.
  gnc::compare::Plan plan = gnc::compare::load_plan(
      {fs::path(GNCLAB_SOURCE_DIR) / "scenarios/demo/hover_waypoints.toml"}, seeds, registry);
  plan.monte_carlo.dispersion = {0.10, 0, 0.05, {0.05, 0.05, 0}};
  plan.variants.front().scenario.output.log = log;
  const double flown_s = plan.variants.front().scenario.simulation.duration_s;

  const fs::path out = fs::temp_directory_path() / fmt::format("gnclab_bench_compare_{}", ::getpid());
  fmt::print("{} Monte Carlo runs of the demo ({} s each) at each of --jobs 1 and 2, {} written to "
             "{}, in {} alternating rounds\n",
             runs, flown_s, log ? "logs" : "metrics.json only", out.string(), rounds);
  double wall_s[3] = {}, cpu_s[3] = {}, thread_wall_s[3] = {}, shards_wall_s = 0, merge_s = 0;
  std::size_t completed[3] = {};
  for (std::size_t r = 0; r < rounds; ++r) {
    gnc::compare::Plan round = plan;
    round.monte_carlo.seeds.assign(seeds.begin() + std::ptrdiff_t(r * runs / rounds),
                                   seeds.begin() + std::ptrdiff_t((r + 1) * runs / rounds));
    // The machine's own scaling, on a tenth of the round's runs.
    const std::vector<uint64_t> sample(round.monte_carlo.seeds.begin(),
                                       round.monte_carlo.seeds.begin() +
                                           std::ptrdiff_t(std::max<std::size_t>(2, round.monte_carlo.seeds.size() / 10)));
    for (unsigned threads : {1u, 2u}) {
      fs::remove_all(out);
      thread_wall_s[threads] += fly_in_threads(round, sample, threads, out / "threads");
    }
    for (unsigned jobs : {1u, 2u}) {
      fs::remove_all(out);  // each pass writes its own logs, from an empty folder
      const auto start = Clock::now();
      const double cpu_start_s = children_cpu_s();
      const auto outcomes = gnc::compare::run_plan(round, out, {jobs, 120, {}}, nullptr);
      wall_s[jobs] += seconds_since(start);
      cpu_s[jobs] += children_cpu_s() - cpu_start_s;
      for (const auto& o : outcomes) completed[jobs] += o.outcome == gnc::compare::Outcome::completed;
    }
    // The same runs as two shards at --jobs 1 each, side by side (two processes, as two
    // `compare --shard K/2` would be), then the merge's reading and summarising of every run.
    fs::remove_all(out);
    const auto start = Clock::now();
    pid_t shard_pids[2];
    for (std::size_t k = 0; k < 2; ++k)
      if ((shard_pids[k] = ::fork()) == 0) {
        gnc::compare::run_plan(round, out / fmt::format("shard{}", k + 1), {1, 120, {}}, nullptr, false, {k, 2});
        ::_exit(0);
      }
    for (const pid_t pid : shard_pids) ::waitpid(pid, nullptr, 0);
    shards_wall_s += seconds_since(start);
    const auto merge_start = Clock::now();
    std::vector<gnc::compare::RunOutcome> merged;
    for (std::size_t k = 0; k < 2; ++k)
      for (gnc::compare::RunOutcome& run : gnc::compare::plan_runs(round, out / fmt::format("shard{}", k + 1), {k, 2}))
        if (gnc::compare::read_flown_run(run)) merged.push_back(std::move(run));
    const gnc::compare::Summary summary = gnc::compare::summarize({round.variants.front().name}, merged);
    gnc::compare::write_summary_files(out, summary, round, merged);
    merge_s += seconds_since(merge_start);
  }
  for (unsigned jobs : {1u, 2u})
    fmt::print("  --jobs {}: {:7.2f} s  {:6.1f} runs/s  ({} of {} completed; {:.1f} ms CPU per run, "
               "{:.2f} cores busy)\n",
               jobs, wall_s[jobs], double(runs) / wall_s[jobs], completed[jobs], runs,
               cpu_s[jobs] / double(runs) * 1e3, cpu_s[jobs] / wall_s[jobs]);
  const double machine = thread_wall_s[1] / thread_wall_s[2];
  const double scaling = wall_s[1] / wall_s[2];
  fmt::print("  scaling 1 -> 2 jobs: {:.2f}x (target >= 1.8x)\n", scaling);
  fmt::print("  the machine's own scaling, the same runs in 1 and 2 threads of one process: {:.2f}x "
             "(compare reaches {:.0f} % of it)\n",
             machine, 100 * scaling / machine);
  fmt::print("  {} x {} s runs at 2 jobs: {:.1f} s (target <= 60 s for 1000 x 60 s)\n", runs,
             flown_s, wall_s[2]);
  fmt::print("  two shards at --jobs 1 each, side by side: {:.2f} s against {:.2f} s unsharded at --jobs 2 "
             "({:+.1f} %)\n", shards_wall_s, wall_s[2], 100 * (shards_wall_s / wall_s[2] - 1));
  fmt::print("  merge (read every run's metrics.json, summarise, write the tables): {:.3f} s for {} runs, "
             "{:.0f} us per run ({:.1f} % of the runs' time at --jobs 2; `--runs 10000` for 10,000 runs)\n",
             merge_s, runs, merge_s / double(runs) * 1e6, 100 * merge_s / wall_s[2]);
  if (!keep) fs::remove_all(out);
  return 0;
}
