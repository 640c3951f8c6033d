// The flight core: one flight-computer tick in the order of the thesis's flight loop,
// calibration at rest, then navigation chain -> guidance -> controller -> recovery supervisor
// -> mixer. Used unchanged by the simulator's flight computer and by the firmware. Plugin
// instances are created and initialised by the owner (host runner or static registry); the core
// steps them, and resets a controller taking over. No allocation, no exceptions.
//
// Each plugin's dt is the time since its own previous step, the nominal period 1 / rate_hz on
// its first. A controller taking over from the other controller slot (it did not fly the
// previous tick, the other one did: recovery_controller entering recovery, controller resuming
// after it) is reset first and steps as on its first tick, since its integrators and previous
// errors date from before the other one flew. Guidance is not reset, so a mission continues
// where it was; it does not step during recovery, so its first dt after recovery spans it.
// Without a recovery_controller the one controller flies on through recovery unchanged.
#pragma once

#include <cstdint>

#include "core/calibration.hpp"
#include "core/mixer.hpp"
#include "core/supervisor.hpp"
#include "gnclab/plugin_api.h"

namespace gnc::flight {

// An initialised plugin instance and its timing.
struct PluginSlot {
  const gnc_plugin_descriptor* descriptor = nullptr;
  void* instance = nullptr;
  float last_time_s = 0;
  bool stepped = false;  // false until the first step and on a takeover: dt is then nominal
};

struct FlightConfig {
  float rate_hz = 119;
  bool saturation = true;       // clip each motor to [idle, max]
  bool feedback_truth = true;   // guidance and controller see the truth, else the estimate
  float calibration_s = 0;      // sensor calibration at rest before flight; 0 = none
  float stop_at_s = -1;         // a stop command at this time (core time); < 0 = never
  SupervisorConfig supervisor;
};

struct TickInput {
  uint32_t tick = 0;
  float time_s = 0;                  // since the core started (power-on)
  const gnc_sensors* sensors = nullptr;
  const gnc_state* truth = nullptr;  // required when feedback_truth
  // No sensor sample arrived for this tick (a lost or rejected link frame): `sensors` holds the
  // last readings marked neither fresh nor valid, `truth` the last truth. The supervisor counts
  // these (SupervisorConfig::max_missed_ticks).
  bool sample_missed = false;
};

struct TickOutput {
  Mode mode = Mode::calibrating;
  gnc_state estimate{};
  gnc_state reference{};
  gnc_command command{};
  float motor_thrust_N[4]{};  // after the mixer (and saturation when on); 0 when not flying
  bool saturated = false;
};

enum class Fault : uint8_t { none, plugin_failed, non_finite };

struct TickResult {
  Fault fault = Fault::none;
  const PluginSlot* slot = nullptr;  // the plugin that failed or produced NaN/Inf
};

// Which plugin function is running, kept up to date by whoever calls one, so that its owner can
// name the plugin after the fact: a host that caught a C++ exception escaping a plugin, or the
// parent of a flight forked into a child (the trace then lives in shared memory) after the
// child crashed or hung. Plugins are numbered in FlightSlots order: guidance 0, navigation
// 1..n, controller n + 1, recovery_controller n + 2. Volatile: a post-mortem reader must see
// every store.
struct CallTrace {
  enum Call : int32_t { none = 0, init, step, reset, fini };
  volatile int32_t plugin = -1;  // -1: no plugin function is running
  volatile int32_t call = none;
  void enter(int32_t index, Call what) {
    plugin = index;
    call = what;
  }
  void leave() {
    call = none;
    plugin = -1;
  }
};

struct FlightSlots {
  PluginSlot* guidance = nullptr;
  PluginSlot* navigation = nullptr;  // navigation_count slots, in order
  uint32_t navigation_count = 0;
  PluginSlot* controller = nullptr;
  PluginSlot* recovery_controller = nullptr;  // optional: the controller flies recovery too
  CallTrace* trace = nullptr;  // optional: where the core records each plugin call it makes
};

class FlightCore {
 public:
  // The slots must outlive the core.
  FlightCore(const gnc_vehicle& vehicle, const FlightConfig& config, const FlightSlots& slots);
  FlightCore(const FlightCore&) = delete;  // it may point at its own trace
  FlightCore& operator=(const FlightCore&) = delete;

  const Mixer& mixer() const { return mixer_; }
  const Calibration& calibration() const { return calibration_; }
  Mode mode() const { return mode_; }
  const CallTrace& trace() const { return *slots_.trace; }
  // Plugins see time from the end of calibration: the moment flight starts.
  float flight_start_s() const { return config_.calibration_s; }

  // One tick. On a fault the outputs up to the faulty plugin are filled and the rest is
  // unspecified; the caller stops the flight.
  TickResult step(const TickInput& in, TickOutput& out);

 private:
  TickResult fly(const TickInput& in, const gnc_sensors& sensors, TickOutput& out);
  gnc_context context_for(PluginSlot& slot, float flight_time_s) const;
  int32_t index_of(const PluginSlot& slot) const;  // CallTrace numbering

  Mixer mixer_;
  FlightConfig config_;
  FlightSlots slots_;
  CallTrace own_trace_;  // slots_.trace when the owner gave none
  Calibration calibration_;
  Supervisor supervisor_;
  Mode mode_;
  uint32_t flight_tick_ = 0;
  uint32_t missed_ticks_ = 0;  // consecutive ticks with sample_missed
  gnc_state estimate_{};       // persists across ticks: estimators refine the previous estimate
  gnc_state hold_reference_{};  // where recovery began
  const PluginSlot* previous_controller_ = nullptr;  // the slot that flew most recently
};

}  // namespace gnc::flight
