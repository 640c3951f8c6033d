#include <filesystem>
#include <fmt/format.h>
#include <fmt/std.h>
#include <complex>
#include <algorithm>
#include <memory>
#include <csignal>
#include <optional>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/folder_lock.hpp"
#include "common/json.hpp"
#include "common/text_file.hpp"
#include "compare/interrupt.hpp"
#include "compare/isolated.hpp"
#include "compare/monte_carlo.hpp"
#include "compare/plan.hpp"
#include "run/flight_computer.hpp"
#include "run/log_files.hpp"
#include "run/outcome.hpp"
#include "run/run_estimate.hpp"
#include "run/simulation.hpp"
#include "lib/lqr/parameters.hpp"
#include "scenario/scenario.hpp"
#include "sim/vehicle.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

constexpr const char* run_description = R"(Flies SCENARIO and prints its metrics. Writes into DIR (default: out/<scenario name>, and
out/<scenario name>/<variant>/seed_<n> for a variant):
  log.ulg        ([output] log_format = "ulog") ULog: truth, estimate, reference, command,
                 motors, wind at each flight tick, each sensor at its own sample instants,
                 flight-mode and fault events, plugin debug signals and messages, the run's
                 info and parameters (read it with gnclab log info / export)
  log.csv        ([output] log_format = "csv") one row per flight-computer tick: time, truth,
                 estimate, reference, command, motor thrusts, sensor readings, debug signals
  metrics.json   the metrics, the run's status and why it ended early (if it did))";
constexpr const char* run_footer = R"(With --variant and --seed, the very run `gnclab compare` flies for that variant and seed, its
dispersion draw included (the logs are identical). Without --variant, a scenario with variants
is refused.
The flight runs in a child process: a plugin that crashes it (a segfault, an abort) or hangs
it (--timeout) is named in the message and in metrics.json (status "signal" or "timeout"), with
the flight time; the log keeps what was flown.
Exit code 0 when the flight ran to the end, 3 when it ended early (crash, plugin failure,
NaN, a plugin that crashed or hung), 1 for bad input, 2 for a bad command line, 128 + the
signal when interrupted (130 for Ctrl-C; metrics.json says "interrupted").)";

constexpr const char* check_description = R"(Loads and validates SCENARIO and the plugins it selects (their parameters included, and
their init run) without flying it; every [[variant]] of a compare scenario too. Prints a
one-line summary per variant; exit code 0 when valid, 1 with the first error otherwise.)";

plugins::Registry default_registry() {
  plugins::Registry registry;
  // A library that cannot be used is named once and disables nothing else.
  registry.on_skip([](const plugins::SkippedLibrary& s) {
    fmt::print(stderr, "gnclab: warning: skipped {}\n", s.reason);
  });
  const std::vector<fs::path> folders = plugins::default_plugin_folders();
  for (std::size_t i = 0; i < folders.size(); ++i) {
    try {
      registry.add_folder(folders[i]);
    } catch (const Error& e) {
      throw Error(fmt::format("{}: {}", i == 0 ? "built-in plugins" : "GNC_PLUGIN_PATH", e.what()));
    }
  }
  return registry;
}

void print_scenario_warnings(const scenario::Scenario& sc) {
  for (const std::string& w : sc.warnings) fmt::print(stderr, "gnclab: warning: {}: {}\n", sc.file.string(), w);
}

void write_metrics_json(const fs::path& file, const scenario::Scenario& sc,
                        const run::RunResult& result, std::string_view flown_by) {
  const json::Json doc = {{"schema_version", run::metrics_schema_version},
                          {"flown_by", flown_by},
                          {"scenario", sc.file.string()},
                          {"name", sc.name},
                          {"seed", sc.simulation.seed},
                          {"outcome", run::outcome_id(run::Outcome(int(result.status)))},
                          {"status", run::status_name(result.status)},
                          {"message", result.message},
                          {"end_time_s", json::number(result.end_time_s)},
                          {"ticks", result.ticks},
                          {"plugin_messages", result.plugin_warnings},
                          {"metrics", run::figures_json(run::figures(result.metrics))}};
  write_text_file(file, json::dump(doc));
}

OneRun select_run(const fs::path& file, const std::optional<std::string>& variant,
                  std::optional<uint64_t> seed_given, plugins::Registry& registry) {
  std::optional<std::vector<uint64_t>> seeds;
  if (seed_given) seeds = std::vector<uint64_t>{*seed_given};
  const compare::Plan plan = compare::load_plan({file}, seeds, registry);
  const bool has_variants = plan.variants.front().from_variant_table;
  std::string names;
  for (const compare::Variant& v : plan.variants) names += fmt::format("{}'{}'", names.empty() ? "" : ", ", v.name);
  const compare::Variant* chosen = &plan.variants.front();
  if (variant) {
    const auto found = std::find_if(plan.variants.begin(), plan.variants.end(),
                                    [&](const compare::Variant& v) { return v.name == *variant; });
    if (!has_variants || found == plan.variants.end())
      throw Error(fmt::format("{}: no variant '{}'{}", file.string(), *variant,
                              has_variants ? fmt::format("; its variants: {}", names)
                                           : "; it has no [[variant]] tables"));
    chosen = &*found;
  } else if (has_variants) {
    throw Error(fmt::format("{} has variants ({}): fly one with --variant NAME, or all with "
                            "gnclab compare",
                            file.string(), names));
  }
  const uint64_t seed = plan.monte_carlo.seeds.front();
  return {compare::for_seed(chosen->scenario, plan.monte_carlo.dispersion, seed),
          has_variants ? fs::path(chosen->folder) / fmt::format("seed_{}", seed) : fs::path(),
          has_variants ? chosen->name : std::string()};
}

namespace {

struct RunArgs {
  fs::path scenario;
  fs::path output;
  std::optional<std::string> variant;
  std::optional<uint64_t> seed;
  bool no_log = false;
  std::optional<double> timeout_s;
};

void print_metrics(const run::RunResult& result) {
  const std::vector<run::Figure> figs = run::figures(result.metrics);
  std::size_t width = 0;
  for (const run::Figure& f : figs) width = std::max(width, f.name.size());
  for (const run::Figure& f : figs) {
    if (run::never_happened(f)) fmt::print("  {:<{}}  {:>12}\n", f.name, width, "never");
    else fmt::print("  {:<{}}  {:>12.6g} {}\n", f.name, width, f.value, f.unit);
  }
}

// "No limit", as a duration the steady clock's nanoseconds can hold (31 years).
constexpr double no_wall_time_limit_s = 1e9;

// Why the flight's process ended without a result, from the trace it left: which plugin was
// running (slot, id, library, where chosen), in which call, and when.
std::string describe_lost_flight(const scenario::Scenario& sc, const run::FlightTrace& trace,
                                 const std::string& how) {
  constexpr const char* calls[] = {"", "init", "step", "reset", "fini"};
  const int32_t call = trace.call.call;
  const std::string when = trace.time_s >= 0 ? fmt::format("at t = {:.4f} s", float(trace.time_s))
                                             : std::string("before the first flight tick");
  if (const scenario::PluginChoice* p = run::plugin_choice_at(sc, trace.call.plugin); p && call > 0 && call <= 4)
    return fmt::format("{} '{}' ({}, chosen at {}) {} in its {} {}", p->slot, p->plugin->descriptor->id,
                       p->plugin->file.string(), p->source.str(), how, calls[call], when);
  return fmt::format("the flight's process {} {}, outside any plugin call", how, when);
}

int run(const RunArgs& a) {
  plugins::Registry registry = default_registry();
  const OneRun one = select_run(a.scenario, a.variant, a.seed, registry);
  const scenario::Scenario& sc = one.scenario;
  print_scenario_warnings(sc);

  const fs::path out_dir = !a.output.empty() ? a.output
                                             : fs::path("out") / a.scenario.stem() / one.variant_folder;
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir))
    throw Error(fmt::format("cannot create the output folder '{}': {}; choose another with -o",
                            out_dir.string(), ec ? ec.message() : "not a folder"));
  const FolderLock lock(out_dir);  // one writer per folder
  // The scenario as flown, beside its outputs: what gnclab report shows (never a path it names).
  write_text_file(out_dir / "scenario.toml", sc.text);
  // Nothing from an earlier run stays beside this one's outputs.
  for (const char* name : {"metrics.json", "log.csv", "log.ulg", "log.ulg.partial"}) fs::remove(out_dir / name, ec);

  // The flight runs in a child process, as each of compare's runs does: a plugin that crashes,
  // aborts or hangs ends that process, and this one names it and still writes metrics.json.
  // The child writes the log (log.ulg.partial until it ends, then log.ulg); a child that dies
  // leaves log.ulg.partial, every complete message in it.
  const compare::Shared<run::FlightTrace> trace;
  auto fly = [&](std::size_t) -> std::string {
    run::RunResult result;
    {
      const run::RunLogFiles logs(sc, out_dir, sc.output.log && !a.no_log, one.variant);
      result = run::simulate(sc, logs.logs(), trace.get());
    }
    for (const std::string& m : result.plugin_warnings) fmt::print(stderr, "gnclab: {}\n", m);
    write_metrics_json(out_dir / "metrics.json", sc, result, "simulator");
    fmt::print("{}{}: {} after {:.3f} s ({} flight ticks)\n", sc.name,
               a.seed || !one.variant_folder.empty() ? fmt::format(" (seed {})", sc.simulation.seed) : "",
               run::status_name(result.status), result.end_time_s, result.ticks);
    print_metrics(result);
    fmt::print("wrote {}\n", out_dir.string());
    if (result.status == run::RunStatus::completed) return "ok";
    fmt::print(stderr, "gnclab: the flight ended early: {}\n", result.message);
    return "stopped";
  };
  const std::optional<double> limit_s = a.timeout_s ? a.timeout_s : sc.simulation.wall_time_limit_s;
  const compare::InterruptRequests interrupt;
  compare::ChildExit exit;
  compare::run_isolated(1, fly,
                        {1, limit_s.value_or(no_wall_time_limit_s),
                         [&] { return interrupt.signal() != 0; }},
                        [&](std::size_t, compare::ChildExit&& e) { exit = std::move(e); });

  if (exit.how == compare::ChildExit::How::exited && exit.code == 0)
    return exit.output == "ok" ? exit_codes::ok : exit_codes::run_stopped;
  if (exit.how == compare::ChildExit::How::exited && exit.code == 1) throw Error(exit.output);

  run::Outcome outcome = run::Outcome::error;
  std::string how;
  switch (exit.how) {
    case compare::ChildExit::How::timed_out:
      outcome = run::Outcome::timed_out;
      how = fmt::format("hung (no result after {:g} s of wall time; raise --timeout or [simulation] "
                        "wall_time_limit_s if the run is just slow)",
                        *limit_s);
      break;
    case compare::ChildExit::How::signalled:
      outcome = exit.code == SIGKILL ? run::Outcome::killed : run::Outcome::signalled;
      how = fmt::format("crashed with {}", compare::signal_description(exit.code));
      if (exit.code == SIGKILL) how = "was killed from outside (SIGKILL: the OOM killer, kill -9)";
      break;
    case compare::ChildExit::How::stopped:
      outcome = run::Outcome::interrupted;
      how = fmt::format("was stopped by {}", compare::signal_description(interrupt.signal()));
      break;
    case compare::ChildExit::How::exited:
      how = fmt::format("exited with code {} (a plugin called exit?)", exit.code);
      break;
  }
  // The log the child left: what it flew up to then (none when the log is off, or a child
  // killed before its first write).
  std::string log_kept;
  for (const char* name : {"log.ulg.partial", "log.ulg", "log.csv"})
    if (log_kept.empty() && sc.output.log && !a.no_log && fs::exists(out_dir / name))
      log_kept = fmt::format("; {} holds the flight up to then", name);
  const std::string message = describe_lost_flight(sc, *trace, how) + log_kept;
  const json::Json doc = {{"schema_version", run::metrics_schema_version},
                          {"flown_by", "simulator"},
                          {"scenario", sc.file.string()},
                          {"name", sc.name},
                          {"seed", sc.simulation.seed},
                          {"outcome", run::outcome_id(outcome)},
                          {"status", run::outcome_label(outcome)},
                          {"message", message},
                          {"end_time_s", json::number(std::max(0.0f, float(trace->time_s)))},
                          {"ticks", uint32_t(trace->ticks)},
                          {"plugin_messages", json::Json::array()},
                          {"metrics", json::Json::object()}};
  write_text_file(out_dir / "metrics.json", json::dump(doc));
  fmt::print(stderr, "gnclab: the flight ended early: {}\nwrote {}\n", message, out_dir.string());
  if (outcome == run::Outcome::interrupted) return 128 + interrupt.signal();  // as the shell reports it
  return exit_codes::run_stopped;
}


// K and the closed-loop eigenvalues of an LQR controller slot, as the plugin computes them.
void print_lqr_design(const scenario::PluginChoice& choice, const gnc_vehicle& vehicle) {
  const std::string id = choice.plugin->descriptor->id;
  if (id != "gnclab.lqr_inner" && id != "gnclab.lqr_full") return;
  const gnc_plugin_descriptor& d = *choice.plugin->descriptor;
  std::vector<gnc_param_value> values;
  for (const scenario::ParamValue& p : choice.params)
    values.push_back({p.number, p.string.c_str(), p.array.empty() ? nullptr : p.array.data(),
                      p.rows, p.cols});
  const gnc::Params params(d.params, d.param_count, values.data());
  const lqr::LqrDesign design = lqr::design_from_params(
      id == "gnclab.lqr_full" ? lqr::Model::full : lqr::Model::inner, params, vehicle);
  if (!design.error.empty())
    throw Error(fmt::format("{}: {} '{}': {}", choice.source.str(), choice.slot, id, design.error));
  const char* const full_states[] = {"x", "y", "z", "phi", "theta", "psi",
                                     "vx", "vy", "vz", "p", "q", "r"};
  const char* const inner_states[] = {"z", "phi", "theta", "psi", "vz", "p", "q", "r"};
  const char* const* states = id == "gnclab.lqr_full" ? full_states : inner_states;
  fmt::print("\n{} ({}): u = hover trim + K (reference - state)\n{:>10}", choice.slot, id, "K");
  for (Eigen::Index c = 0; c < design.K.cols(); ++c) fmt::print("{:>10}", states[c]);
  const char* const inputs[] = {"T", "tau_phi", "tau_theta", "tau_psi"};
  for (Eigen::Index r = 0; r < design.K.rows(); ++r) {
    fmt::print("\n{:>10}", inputs[r]);
    for (Eigen::Index c = 0; c < design.K.cols(); ++c) fmt::print("{:>10.4f}", design.K(r, c));
  }
  fmt::print("\nclosed-loop eigenvalues ({}):\n", design.stabilising ? "stable" : "NOT stable");
  for (const std::complex<double>& e : design.closed_loop_eigenvalues)
    fmt::print("  {:+.5f} {:+.5f}i\n", e.real(), e.imag());
}


int check(const fs::path& scenario_file, bool design) {
  const RunArgs a{scenario_file, {}, {}, {}, false, {}};
  plugins::Registry registry = default_registry();
  const compare::Plan plan = compare::load_plan({a.scenario}, std::nullopt, registry);
  for (const compare::Variant& variant : plan.variants) {
    const scenario::Scenario& sc = variant.scenario;
    const std::string what = variant.from_variant_table
                                 ? fmt::format("{} variant '{}'", a.scenario.string(), variant.name)
                                 : a.scenario.string();
    print_scenario_warnings(sc);
    // Initialising the plugins is part of checking: an init failure (an LQR design that does
    // not exist, a bad schedule row) is the scenario's error too.
    std::unique_ptr<run::FlightComputer> computer;
    try {
      computer = run::make_host_flight_computer(sc);
    } catch (const Error& e) {
      if (!variant.from_variant_table) throw;
      throw Error(fmt::format("variant '{}': {}", variant.name, e.what()));
    }
    for (const std::string& w : computer->warnings()) fmt::print(stderr, "gnclab: {}\n", w);
    std::string chain;
    for (const scenario::PluginChoice& n : sc.navigation)
      chain += fmt::format("{}{}", chain.empty() ? "" : " -> ", n.plugin->descriptor->id);
    fmt::print("{}: valid: {} s, {} dynamics, guidance {}, navigation [{}], controller {}\n", what,
               sc.simulation.duration_s,
               sc.simulation.dynamics == sim::Model::linear ? "linear" : "nonlinear",
               sc.guidance.plugin->descriptor->id, chain, sc.controller.plugin->descriptor->id);
    fmt::print("  a run: {}\n", run::describe(run::estimate_run(sc, computer->signals())));
    if (design) {
      const gnc_vehicle vehicle = sim::to_abi(sc.known_vehicle(), sc.flight.rate_hz);
      print_lqr_design(sc.controller, vehicle);
      if (sc.recovery_controller) print_lqr_design(*sc.recovery_controller, vehicle);
    }
  }
  if (plan.monte_carlo.seeds.size() > 1 || plan.monte_carlo.dispersion.any())
    fmt::print("{}: Monte Carlo over {} seeds{}\n", a.scenario.string(), plan.monte_carlo.seeds.size(),
               plan.monte_carlo.dispersion.any() ? " with dispersions" : "");
  return exit_codes::ok;
}

}  // namespace

Action add_run_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("run", "fly a scenario: log, metrics table and metrics.json");
  cmd->footer(fmt::format("{}\n\n{}", run_description, run_footer));
  auto a = std::make_shared<RunArgs>();
  cmd->add_option("SCENARIO", a->scenario, "the scenario file (.toml)")->required();
  cmd->add_option("-o,--output", a->output, "output folder")->type_name("DIR");
  cmd->add_option("--variant", a->variant, "fly one [[variant]] of a compare scenario")->type_name("NAME");
  cmd->add_option("--seed", a->seed, "fly seed N instead of simulation.seed (or the first [monte_carlo] seed)")
      ->type_name("N")
      ->check(non_negative_integer);
  cmd->add_flag("--no-log", a->no_log, "no log (as [output] log = false): metrics only");
  cmd->add_option("--timeout", a->timeout_s,
                  "seconds of wall time after which the flight is stopped as hung (default: "
                  "[simulation] wall_time_limit_s, else none)")
      ->type_name("SECONDS")
      ->check(seconds_up_to(scenario::max_wall_time_limit_s));
  return [a] { return run(*a); };
}

Action add_check_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("check", "validate a scenario (and the plugins it selects) without flying");
  cmd->footer(check_description);
  auto scenario_file = std::make_shared<fs::path>();
  auto design = std::make_shared<bool>(false);
  cmd->add_option("SCENARIO", *scenario_file, "the scenario file (.toml)")->required();
  cmd->add_flag("--design", *design,
                "also print the design of the scenario's LQR controllers (gnclab.lqr_inner, gnclab.lqr_full): "
                "the gain K, computed from its Q and R exactly as the plugin does at init, and the "
                "closed-loop eigenvalues of the hover model");
  return [scenario_file, design] { return check(*scenario_file, *design); };
}

}  // namespace gnc::cli
