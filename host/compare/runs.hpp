// The runs of a compare: every variant over every seed, each flown in its own child process
// (isolated.hpp), which writes the run's folder and sends its result back to the parent.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "compare/isolated.hpp"
#include "compare/plan.hpp"
#include "compare/progress.hpp"
#include "run/outcome.hpp"
#include "run/simulation.hpp"

namespace gnc::compare {

// How a run ended, in the one vocabulary of run/outcome.hpp.
using Outcome = run::Outcome;
const char* outcome_name(Outcome outcome);  // its id: "completed", ..., "signal", "interrupted"

struct RunOutcome {
  std::size_t variant = 0;  // index into Plan::variants
  uint64_t seed = 0;
  std::filesystem::path folder;  // <output>/<variant folder>/seed_<seed>
  Outcome outcome = Outcome::completed;
  std::string message;           // why it ended early; empty when completed
  double end_time_s = 0;
  uint32_t ticks = 0;
  std::vector<run::Figure> figures;  // empty when the child gave no result
  std::string fingerprint;           // fingerprint.hpp; in metrics.json
  bool kept = false;                 // taken from an earlier compare's folder (resume)
};

// Flies every variant over every seed and returns the outcomes sorted by variant, then seed
// (in the plan's orders), whatever the jobs or completion order. Each child writes
// <output>/<variant folder>/seed_<seed>/ (log.csv unless [output] log = false, metrics.json);
// for a child that gave no result the parent writes a metrics.json with the cause.
// When limits.stop_requested turns true, the runs under way are stopped and the rest are not
// started: all of them `interrupted`. With `resume`, a run whose folder holds the metrics.json
// of the same run (same fingerprint, an outcome of the simulator's own, its log.csv when the
// scenario logs) is kept as it is, not flown again. `progress` may be null.
// A deterministic share of a plan's runs (compare --shard K/N): run i of the plan's order
// (variants, then seeds) belongs to shard i mod N. {0, 1} is the whole plan.
struct Shard {
  std::size_t index = 0, count = 1;  // 0-based
};

// The plan's runs (of one shard), in the plan's order, their folders under `output`.
std::vector<RunOutcome> plan_runs(const Plan& plan, const std::filesystem::path& output, Shard shard = {});

std::vector<RunOutcome> run_plan(const Plan& plan, const std::filesystem::path& output,
                                 const Isolation& limits, Progress* progress, bool resume = false,
                                 Shard shard = {});

// Fills `run` from the metrics.json in its folder as a compare wrote it (any outcome, the
// checksum checked): false when it is missing, cut short or edited (compare merge).
bool read_flown_run(RunOutcome& run);

// The record a child sends its parent: versioned text lines, numbers in shortest round-trip
// form, so the parent gets the exact doubles. decode_result returns std::nullopt for a record
// it cannot read.
std::string encode_result(const run::RunResult& result);
struct DecodedResult {
  Outcome outcome;  // one of the first four
  std::string message;
  double end_time_s;
  uint32_t ticks;
  std::vector<run::Figure> figures;
};
std::optional<DecodedResult> decode_result(const std::string& record);

}  // namespace gnc::compare
