// What a run will cost before it flies, from the scenario alone: `gnclab check` prints it, so a
// scenario with an hour at 100 kHz shows its size before it fills a disk.
#pragma once

#include <cstdint>
#include <string>

#include "run/plugin_instance.hpp"
#include "scenario/scenario.hpp"

namespace gnc::run {

struct RunEstimate {
  uint64_t physics_steps = 0;   // RK4 steps on the physics grid (event instants split a few more)
  uint64_t flight_ticks = 0;    // flight-computer ticks, t = 0 included
  uint64_t sensor_samples = 0;  // all sensors together
  uint64_t log_rows = 0;        // 0 when the scenario writes no log
  uint64_t log_columns = 0;
  uint64_t log_bytes = 0;       // about: the CSV's typical width per number (see the .cpp)
};

// For a run of the whole duration (a crash or a fault ends it earlier); `signals` are the
// debug signals the plugins declared (one log column each).
RunEstimate estimate_run(const scenario::Scenario& scenario, const SignalTable& signals);

// "60000 physics steps, 7141 flight ticks, 28055 sensor samples; log 7141 rows x 92 columns,
// about 7.4 MB" (Sim 3, whose log is 7.2 MB)
std::string describe(const RunEstimate& estimate);

}  // namespace gnc::run
