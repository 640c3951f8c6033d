// The recovery supervisor of the thesis's flight code (digest section 7), outside any plugin.
// With the linear-range restriction on: at `recovery` tilt (roll or pitch, 15 deg) guidance is
// overridden (level attitude, hold position and altitude) and the recovery controller flies;
// back within `resume` (10 deg, the small-angle region) with body rates below `resume_rate`,
// normal flight resumes; at `shutdown` (20 deg) the vehicle is lost and the motors stop. A stop
// command shuts down at any time, restriction or not.
//
// Sensor loss, restriction or not: a board whose sensor frames stop arriving (or arrive
// rejected: core/link/messages.hpp) flies on held readings marked stale; after
// `max_missed_ticks` consecutive missed flight ticks (10: 84 ms at the thesis's 119 Hz, about
// the time the open-loop-unstable attitude needs to diverge past the 15 deg recovery bound from
// hover) the motors are shut down. The simulator's own flight computer never misses a tick.
#pragma once

#include <cstdint>

#include "gnclab/plugin_api.h"

namespace gnc::flight {

enum class Mode : uint8_t { calibrating = 0, flying = 1, recovery = 2, shutdown = 3 };
const char* mode_name(Mode mode);

struct SupervisorConfig {
  bool linear_range_restriction = false;
  float recovery_rad = 0.2617994f;   // 15 deg
  float resume_rad = 0.1745329f;     // 10 deg
  float shutdown_rad = 0.3490659f;   // 20 deg
  float resume_rate_rad_s = 0.5235988f;  // 30 deg/s
  uint32_t max_missed_ticks = 10;        // consecutive flight ticks without a sensor sample
};

class Supervisor {
 public:
  explicit Supervisor(const SupervisorConfig& config) : config_(config) {}

  // The mode after seeing `state` while in `mode` (flying or recovery), when the last
  // `missed_ticks` consecutive ticks had no sensor sample. Shutdown is final.
  Mode next(Mode mode, const gnc_state& state, uint32_t missed_ticks = 0) const;
  // The reference that replaces guidance in recovery: level, hold where recovery began.
  static gnc_state hold_reference(const gnc_state& at_entry);

 private:
  SupervisorConfig config_;
};

}  // namespace gnc::flight
