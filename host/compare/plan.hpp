// What a compare runs: the variants, each a validated scenario, and the Monte Carlo seeds and
// dispersions they all share. Everything is loaded and validated here, before any run starts.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "compare/monte_carlo.hpp"
#include "plugins/registry.hpp"
#include "scenario/scenario.hpp"

namespace gnc::compare {

struct Variant {
  std::string name;
  std::string folder;            // `name` with anything but [A-Za-z0-9._-] as '_'
  scenario::Scenario scenario;   // before the per-seed draw and seed (monte_carlo.hpp)
  bool from_variant_table = false;  // a [[variant]] of its file, not a whole file
  std::string file_text;         // its scenario file's text, as read (the run fingerprint)
};

// Which runs keep their log (compare --keep-logs): every run's, only those that did not
// complete (the ones to look at in a large campaign), or none (no log is written at all).
enum class KeepLogs { all, failed, none };

struct Plan {
  std::vector<Variant> variants;  // in the order given
  MonteCarlo monte_carlo;
  KeepLogs keep_logs = KeepLogs::all;
};

// Loads each file: a file with [[variant]] tables gives one variant per table (its `name` and
// overrides, merge.hpp), a file without is one variant named by its `name`. The seeds are
// `seeds` when given (the command line), else the files' [monte_carlo] (which must agree),
// else the first file's simulation.seed alone. Plugin folders are added to `registry`.
// Throws gnc::Error: any scenario error (prefixed "variant '<name>': " for a [[variant]]),
// duplicate variant names, [monte_carlo] tables that disagree, a dispersion that does not fit.
Plan load_plan(const std::vector<std::filesystem::path>& files,
               const std::optional<std::vector<uint64_t>>& seeds, plugins::Registry& registry);

}  // namespace gnc::compare
