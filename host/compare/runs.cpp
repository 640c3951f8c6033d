#include "compare/runs.hpp"

#include <algorithm>
#include <csignal>
#include <charconv>
#include <fmt/format.h>
#include <gnu/libc-version.h>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "common/error.hpp"
#include "common/json.hpp"
#include "common/text_file.hpp"
#include "common/content_hash.hpp"
#include "compare/fingerprint.hpp"
#include "run/log_files.hpp"

namespace gnc::compare {
namespace {

namespace fs = std::filesystem;

constexpr const char* record_version = "gnclab-compare-run/1";

// Messages travel as one line; a plugin's message may hold newlines.
std::string one_line(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

template <typename T>
bool parse_number(std::string_view text, T& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc{} && end == text.data() + text.size();
}

// The run's log as metrics.json records it, so that --resume keeps a run only with the very
// log it wrote: {"file", "bytes", "hash"} (common/content_hash.hpp), or null without a log.
json::Json log_record(const fs::path& log) {
  const std::optional<std::string> bytes = read_text_file(log);
  if (!bytes) return nullptr;
  return {{"file", log.filename().string()},
          {"bytes", bytes->size()},
          {"hash", fmt::format("{:016x}", content_hash(*bytes))}};
}

// The checksum metrics.json ends with: of its text without that member, so that --resume
// refuses a hand-edited or half-written file.
std::string integrity_of(const json::Json& doc_without_integrity) {
  return fmt::format("{:016x}", content_hash(json::dump(doc_without_integrity)));
}

fs::path log_file(const fs::path& folder, const scenario::Output& output) {
  return folder / (output.log_format == scenario::LogFormat::ulog ? "log.ulg" : "log.csv");
}

RunOutcome run_as_recorded(const RunOutcome& run, Outcome outcome) {
  RunOutcome copy = run;
  copy.outcome = outcome;
  return copy;
}

// Whether the plan keeps the log of a run that ended so (--keep-logs), when its scenario logs.
bool keeps_log(const Plan& plan, Outcome outcome) {
  return plan.keep_logs == KeepLogs::all || (plan.keep_logs == KeepLogs::failed && outcome != Outcome::completed);
}

// metrics.json's "log": the log's record, {"dropped": "--keep-logs failed"} for one removed by
// the plan, null for a run without one.
json::Json log_json(const Plan& plan, const RunOutcome& run, bool has_result) {
  const scenario::Output& output = plan.variants[run.variant].scenario.output;
  if (!has_result || !output.log) return nullptr;
  if (!keeps_log(plan, run.outcome)) return {{"dropped", "--keep-logs failed"}};
  return log_record(log_file(run.folder, output));
}

// The machine a run flew on, for telling results of different nodes apart (glibc's maths may
// round differently between CPUs and libm versions): the CPU model and the C library.
json::Json host_record() {
  static const json::Json record = [] {
    std::string cpu = "unknown";
    std::ifstream in("/proc/cpuinfo");
    for (std::string line; std::getline(in, line);)
      if (line.starts_with("model name")) {
        cpu = line.substr(line.find(':') + 2);
        break;
      }
    return json::Json{{"cpu", cpu}, {"libc", fmt::format("glibc {}", gnu_get_libc_version())}};
  }();
  return record;
}

// metrics.json of one run: the fields of `gnclab run`'s metrics.json plus the variant, the
// outcome, the seed's draw, the log's record and the file's checksum. `result` is null for a
// run that gave no result.
void write_metrics_json(const fs::path& file, const Plan& plan, const RunOutcome& run,
                        const run::RunResult* result) {
  const Variant& v = plan.variants[run.variant];
  json::Json draw_json = json::Json::object();
  for (const auto& [name, value] : draw_values(plan.monte_carlo.dispersion, draw(plan.monte_carlo.dispersion, run.seed)))
    draw_json[name] = json::number(value);
  json::Json doc = {
      {"schema_version", run::metrics_schema_version},
      {"variant", v.name},
      {"scenario", v.scenario.file.string()},
      {"name", v.scenario.name},
      {"seed", run.seed},
      {"fingerprint", run.fingerprint},
      {"outcome", outcome_name(run.outcome)},
      {"status", result ? json::Json(run::status_name(result->status)) : json::Json()},
      {"message", run.message},
      {"end_time_s", json::number(run.end_time_s)},
      {"ticks", run.ticks},
      {"draw", std::move(draw_json)},
      {"plugin_messages", result ? json::Json(result->plugin_warnings) : json::Json::array()},
      {"log", log_json(plan, run, result != nullptr)},
      {"host", host_record()},
      {"metrics", run::figures_json(run.figures)}};
  json::Json with_integrity = doc;
  with_integrity["integrity"] = integrity_of(doc);
  write_text_file(file, json::dump(with_integrity));
}

Outcome from_status(run::RunStatus status) {
  switch (status) {
    case run::RunStatus::completed: return Outcome::completed;
    case run::RunStatus::crashed: return Outcome::crashed;
    case run::RunStatus::plugin_failed: return Outcome::plugin_failed;
    case run::RunStatus::non_finite: return Outcome::non_finite;
  }
  return Outcome::error;
}

// In the child: flies one run and writes its folder.
std::string fly(const Plan& plan, RunOutcome run) {
  const scenario::Scenario sc =
      for_seed(plan.variants[run.variant].scenario, plan.monte_carlo.dispersion, run.seed);
  std::error_code error;
  fs::remove_all(run.folder, error);  // nothing stale from an earlier compare
  fs::create_directories(run.folder, error);
  if (error)
    throw Error(fmt::format("cannot create the run folder '{}': {}", run.folder.string(),
                            error.message()));
  run::RunResult result;
  {
    // A [[variant]] table's name, as gnclab run --variant writes it (a whole file: its scenario's).
    const Variant& v = plan.variants[run.variant];
    const run::RunLogFiles logs(sc, run.folder, sc.output.log, v.from_variant_table ? v.name : std::string());
    result = run::simulate(sc, logs.logs());
  }
  run.message = result.message;
  run.end_time_s = result.end_time_s;
  run.ticks = result.ticks;
  run.figures = run::figures(result.metrics);
  run.outcome = from_status(result.status);
  // --keep-logs failed: a completed run's log goes once its metrics are taken.
  if (plan.keep_logs == KeepLogs::failed && run.outcome == Outcome::completed && sc.output.log)
    fs::remove(log_file(run.folder, sc.output), error);
  write_metrics_json(run.folder / "metrics.json", plan, run, &result);
  return encode_result(result);
}

// In the parent: what a child's exit says about its run. True when the child reported the run
// itself (and wrote its metrics.json).
bool classify(RunOutcome& run, ChildExit&& exit, const Isolation& limits) {
  if (exit.how == ChildExit::How::stopped) {
    if (decode_result(exit.output)) {
      exit.how = ChildExit::How::exited;  // it had finished and sent its whole result
      exit.code = 0;
    } else {
      run.outcome = Outcome::interrupted;
      run.message = "stopped when the compare was interrupted; its log holds what it flew";
      return false;
    }
  }
  switch (exit.how) {
    case ChildExit::How::timed_out:
      run.outcome = Outcome::timed_out;
      run.message = fmt::format("no result after {:g} s; killed (raise --timeout if the run is "
                                "just slow)",
                                limits.timeout_s);
      return false;
    case ChildExit::How::signalled:
      // SIGKILL comes from outside (the OOM killer, kill -9; a timeout is classified above);
      // any other signal from the run itself (a segfault, an abort).
      run.outcome = exit.code == SIGKILL ? Outcome::killed : Outcome::signalled;
      run.message = fmt::format("the run's process was killed by {}", signal_description(exit.code));
      return false;
    case ChildExit::How::stopped:
    case ChildExit::How::exited: break;
  }
  run.outcome = Outcome::error;
  if (exit.code == 1) {
    run.message = one_line(exit.output);
    return false;
  }
  if (exit.code != 0) {
    run.message = fmt::format("the run's process exited with code {} before reporting a result "
                              "(a plugin called exit?)",
                              exit.code);
    return false;
  }
  const std::optional<DecodedResult> r = decode_result(exit.output);
  if (!r) {
    run.message = "the run's process sent an unreadable result";
    return false;
  }
  run.outcome = r->outcome;
  run.message = r->message;
  run.end_time_s = r->end_time_s;
  run.ticks = r->ticks;
  run.figures = r->figures;
  return true;
}

}  // namespace

const char* outcome_name(Outcome outcome) { return run::outcome_id(outcome).data(); }

namespace {

// One of the simulator's own outcomes (run::RunStatus's) by its name; nullopt for the others.
std::optional<Outcome> simulator_outcome(std::string_view name) {
  for (const Outcome o : {Outcome::completed, Outcome::crashed, Outcome::plugin_failed, Outcome::non_finite})
    if (name == outcome_name(o)) return o;
  return std::nullopt;
}

}  // namespace

std::string encode_result(const run::RunResult& result) {
  std::string text = fmt::format("{}\noutcome {}\nend_time_s {}\nticks {}\nmessage {}\n",
                                 record_version, outcome_name(from_status(result.status)),
                                 result.end_time_s, result.ticks, one_line(result.message));
  for (const run::Figure& f : run::figures(result.metrics))
    text += fmt::format("figure {} {} {}\n", f.name, f.value, f.unit);
  return text + "end\n";  // a record cut short is never mistaken for a complete one
}

std::optional<DecodedResult> decode_result(const std::string& record) {
  std::istringstream in(record);
  std::string line;
  const auto field = [&](std::string_view name) -> std::optional<std::string> {
    if (!std::getline(in, line) || !line.starts_with(name) || line.size() < name.size() + 1 ||
        line[name.size()] != ' ')
      return std::nullopt;
    return line.substr(name.size() + 1);
  };
  if (!std::getline(in, line) || line != record_version) return std::nullopt;
  DecodedResult r{};
  const auto outcome = field("outcome");
  const auto end_time = field("end_time_s");
  const auto ticks = field("ticks");
  const auto message = field("message");
  if (!outcome || !end_time || !parse_number(*end_time, r.end_time_s) || !ticks ||
      !parse_number(*ticks, r.ticks) || !message)
    return std::nullopt;
  const std::optional<Outcome> simulated = simulator_outcome(*outcome);
  if (!simulated) return std::nullopt;
  r.outcome = *simulated;
  r.message = *message;
  while (std::getline(in, line)) {
    if (line == "end") return r;
    // figure <name> <value> <unit, which may hold spaces or be empty>
    if (!line.starts_with("figure ")) return std::nullopt;
    const std::size_t name_end = line.find(' ', 7);
    if (name_end == std::string::npos) return std::nullopt;
    const std::size_t value_end = std::min(line.find(' ', name_end + 1), line.size());
    run::Figure f{line.substr(7, name_end - 7), 0, ""};
    if (!parse_number(std::string_view(line).substr(name_end + 1, value_end - name_end - 1), f.value))
      return std::nullopt;
    if (value_end < line.size()) f.unit = line.substr(value_end + 1);
    r.figures.push_back(std::move(f));
  }
  return std::nullopt;
}

namespace {

// A run's metrics.json as its compare wrote it: nullopt when it is missing, cut short, edited
// (its checksum) or of another schema. Numbers in shortest round-trip form: the same doubles.
struct Recorded {
  std::string fingerprint;
  Outcome outcome;
  std::string message;
  double end_time_s;
  uint32_t ticks;
  std::vector<run::Figure> figures;
  json::Json log;
};

std::optional<Recorded> read_recorded(const fs::path& file) {
  const std::optional<std::string> text = read_text_file(file);
  if (!text) return std::nullopt;
  json::Json doc;
  try {
    doc = json::parse(*text);
  } catch (const Error&) {
    return std::nullopt;  // cut short (a killed compare)
  }
  if (!doc.is_object()) return std::nullopt;
  // Only as written: a hand-edited metric, or a file of an older gnclab, is not a record.
  const auto integrity = doc.find("integrity");
  if (integrity == doc.end() || !integrity->is_string()) return std::nullopt;
  const std::string recorded = integrity->get<std::string>();
  doc.erase("integrity");
  if (integrity_of(doc) != recorded) return std::nullopt;
  const auto string_of = [&](const char* key) -> std::optional<std::string> {
    const auto it = doc.find(key);
    return it != doc.end() && it->is_string() ? std::optional(it->get<std::string>()) : std::nullopt;
  };
  const auto number_of = [&](const char* key) -> std::optional<double> {
    const auto it = doc.find(key);
    return it != doc.end() ? json::to_number(*it) : std::nullopt;
  };
  const std::optional<std::string> fingerprint = string_of("fingerprint"), outcome = string_of("outcome"),
                                   message = string_of("message");
  const std::optional<double> end_time = number_of("end_time_s"), ticks = number_of("ticks");
  const auto metrics = doc.find("metrics");
  std::optional<std::vector<run::Figure>> figures;
  if (metrics != doc.end()) figures = run::figures_from_json(*metrics);
  const std::optional<run::Outcome> named = outcome ? run::outcome_from_text(*outcome) : std::nullopt;
  if (!fingerprint || !named || !message || !end_time || !ticks || !(*ticks >= 0 && *ticks <= 4294967295.0) ||
      !figures || !doc.contains("schema_version") || doc["schema_version"] != run::metrics_schema_version)
    return std::nullopt;
  return Recorded{*fingerprint, *named, *message, *end_time, uint32_t(*ticks), std::move(*figures),
                  doc.contains("log") ? doc["log"] : json::Json()};
}

// An earlier compare's result for this very run, to keep instead of flying it (--resume).
bool keep_earlier(const Plan& plan, RunOutcome& run) {
  const std::optional<Recorded> r = read_recorded(run.folder / "metrics.json");
  if (!r || run.fingerprint.empty() || r->fingerprint != run.fingerprint) return false;
  // The simulator's own outcomes repeat; a signal, timeout or interrupt may not.
  if (!simulator_outcome(outcome_name(r->outcome))) return false;
  std::error_code error;
  const scenario::Output& output = plan.variants[run.variant].scenario.output;
  // The very log the run wrote: a log cut short or changed since is flown again.
  // A log the plan drops is not needed (and one it would keep is: fly it again to get it).
  if (output.log && r->log != log_json(plan, run_as_recorded(run, r->outcome), true)) return false;
  if (!output.log) fs::remove(log_file(run.folder, output), error);  // --no-log now
  run.outcome = r->outcome;
  run.message = one_line(r->message);  // as a fresh run's message reaches the parent
  run.end_time_s = r->end_time_s;
  run.ticks = r->ticks;
  run.figures = r->figures;
  run.kept = true;
  return true;
}

}  // namespace

std::vector<RunOutcome> plan_runs(const Plan& plan, const fs::path& output, Shard shard) {
  std::vector<RunOutcome> runs;
  std::size_t index = 0;
  for (std::size_t v = 0; v < plan.variants.size(); ++v)
    for (const uint64_t seed : plan.monte_carlo.seeds) {
      if (index++ % shard.count != shard.index) continue;
      RunOutcome r;
      r.variant = v;
      r.seed = seed;
      r.folder = output / plan.variants[v].folder / fmt::format("seed_{}", seed);
      r.fingerprint = run_fingerprint(plan.variants[v], plan.monte_carlo.dispersion, seed);
      runs.push_back(std::move(r));
    }
  return runs;
}

bool read_flown_run(RunOutcome& run) {
  const std::optional<Recorded> r = read_recorded(run.folder / "metrics.json");
  if (!r) return false;
  run.outcome = r->outcome;
  run.message = one_line(r->message);
  run.end_time_s = r->end_time_s;
  run.ticks = r->ticks;
  run.figures = r->figures;
  run.kept = true;
  return true;
}

std::vector<RunOutcome> run_plan(const Plan& plan, const fs::path& output, const Isolation& limits,
                                 Progress* progress, bool resume, Shard shard) {
  std::vector<RunOutcome> runs = plan_runs(plan, output, shard);
  std::vector<std::size_t> to_fly;  // indices into runs
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (resume && keep_earlier(plan, runs[i])) {
      if (progress) progress->run_kept();
    } else {
      to_fly.push_back(i);
    }
  }
  const std::size_t started = run_isolated(
      to_fly.size(), [&](std::size_t k) { return fly(plan, runs[to_fly[k]]); }, limits,
      [&](std::size_t k, ChildExit&& exit) {
        RunOutcome& r = runs[to_fly[k]];
        if (!classify(r, std::move(exit), limits)) {
          std::error_code error;
          fs::create_directories(r.folder, error);
          write_metrics_json(r.folder / "metrics.json", plan, r, nullptr);
        }
        if (progress)
          progress->run_finished(
              r.outcome == Outcome::completed
                  ? std::string()
                  : fmt::format("{} seed {}: {}: {}", plan.variants[r.variant].name, r.seed,
                                outcome_name(r.outcome), r.message));
      },
      [&] {
        if (progress) progress->refresh();
      });
  for (std::size_t k = started; k < to_fly.size(); ++k) {
    RunOutcome& r = runs[to_fly[k]];
    r.outcome = Outcome::interrupted;
    r.message = "not flown: the compare was interrupted";
    // Not an earlier compare's files in its place: the report would show them as this run's.
    std::error_code error;
    fs::remove_all(r.folder, error);
    fs::create_directories(r.folder, error);
    write_metrics_json(r.folder / "metrics.json", plan, r, nullptr);
  }
  if (progress) progress->finish();
  return runs;
}

}  // namespace gnc::compare
