// One simulated flight of a scenario: the 6-DoF truth (host/sim) and the flight core
// (firmware/core) with the scenario's plugins, stepped at their exact event times.
#pragma once

#include <string>
#include <vector>

#include "run/csv_log.hpp"
#include "run/metrics.hpp"
#include "run/ulog_recorder.hpp"
#include "scenario/scenario.hpp"

namespace gnc::run {

struct FlightTrace;

enum class RunStatus { completed, crashed, plugin_failed, non_finite };
const char* status_name(RunStatus status);

struct RunResult {
  RunStatus status = RunStatus::completed;
  std::string message;  // why the run ended early; empty when completed
  double end_time_s = 0;
  uint32_t ticks = 0;
  Metrics metrics;
  std::vector<std::string> plugin_warnings;  // what plugins said, "<level>: <slot> '<id>': <text>"
};

// Flies `scenario`, writing one row per flight tick to `log` when it is not null. Throws
// gnc::Error when the run cannot start (a plugin's init fails); a run that starts always
// returns, with its status saying how it ended. A `trace` records each plugin call and tick
// (make_host_flight_computer), for a parent process to name a plugin that crashed or hung.
RunResult simulate(const scenario::Scenario& scenario, LogSink* log, FlightTrace* trace = nullptr);

class FlightComputer;
struct SignalTable;
// The log's columns, in order: time, tick, truth, estimate, reference, error, command, motors,
// sensors, flags, then each plugin debug signal in `signals`.
std::vector<Column> log_columns(const SignalTable& signals);

// The same with another flight computer (a firmware board in the loop) in place of the host's.
RunResult simulate(const scenario::Scenario& scenario, LogSink* log, FlightComputer& computer);

// The logs a run may write, each optional: the wide flight-tick table (CSV) and the ULog
// topics. simulate() begins and ends both.
struct RunLogs {
  LogSink* table = nullptr;
  UlogRecorder* ulog = nullptr;
};
RunResult simulate(const scenario::Scenario& scenario, const RunLogs& logs, FlightComputer& computer);
RunResult simulate(const scenario::Scenario& scenario, const RunLogs& logs, FlightTrace* trace = nullptr);

}  // namespace gnc::run
