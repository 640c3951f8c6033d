// How a run ended: the one vocabulary of `gnclab run`, `gnclab compare`, their CSV, JSON and
// Markdown files and the HTML report. Every place that names an outcome takes its words from
// this table: `id` where a machine reads it (CSV values, JSON), `label` where a person does
// (the printed tables, Markdown, HTML). Header-only, so the report uses it without the simulator.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace gnc::run {

// The first four are the simulator's own (a run that flew and stopped by itself); the rest are
// what `gnclab compare` saw of a run's process that gave no result.
enum class Outcome { completed, crashed, plugin_failed, non_finite, error, timed_out, signalled, killed, interrupted };
inline constexpr std::size_t outcome_count = 9;

struct OutcomeWords {
  std::string_view id, label, meaning;
};
inline constexpr std::array<OutcomeWords, outcome_count> outcome_words = {{
    {"completed", "completed", "flew the whole duration"},
    {"crashed", "crashed", "the vehicle hit the ground"},
    {"plugin_failed", "plugin failed", "a plugin reported a failure"},
    {"non_finite", "non-finite", "NaN or Inf in the state or a command"},
    {"error", "error", "the run could not start or report (init error, exit code, unreadable result)"},
    {"timeout", "timeout", "no result within --timeout; killed"},
    {"signal", "signal", "the run's process died of a signal (a segfault in a plugin)"},
    {"killed", "killed", "the run's process was killed from outside (SIGKILL: the OOM killer, kill -9)"},
    {"interrupted", "interrupted", "the compare was interrupted: stopped, or never started"},
}};

constexpr const OutcomeWords& words(Outcome outcome) { return outcome_words[std::size_t(outcome)]; }
constexpr std::string_view outcome_id(Outcome outcome) { return words(outcome).id; }
constexpr std::string_view outcome_label(Outcome outcome) { return words(outcome).label; }

// The outcome an id or a label names; nullopt for any other text.
constexpr std::optional<Outcome> outcome_from_text(std::string_view text) {
  for (std::size_t i = 0; i < outcome_count; ++i)
    if (text == outcome_words[i].id || text == outcome_words[i].label) return Outcome(i);
  return std::nullopt;
}

}  // namespace gnc::run
