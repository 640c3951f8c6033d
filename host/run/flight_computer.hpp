// What the simulator flies with. Each flight tick it hands the computer the held sensor
// readings and the truth and gets the motor commands back. The host computer runs the flight
// core in process with the scenario's loaded plugins; firmware boards (SITL, processor in the
// loop) implement the same interface.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/flight_core.hpp"
#include "run/plugin_instance.hpp"
#include "scenario/scenario.hpp"

namespace gnc::run {

class FlightComputer {
 public:
  virtual ~FlightComputer() = default;
  virtual flight::TickResult step(const flight::TickInput& in, flight::TickOutput& out) = 0;
  // One line naming the plugin, where it was chosen and what it said, for a faulty tick.
  virtual std::string describe_fault(const flight::TickResult& fault) const = 0;
  // Debug signals, logged every tick (names fixed after construction).
  virtual const SignalTable& signals() const = 0;
  // The state fields the navigation chain writes (GNC_STATE_BIT set).
  virtual uint32_t estimated_fields() const = 0;
  // What the plugins warned about so far, each "<slot> '<id>': <message>".
  virtual std::vector<std::string> warnings() const = 0;
  // What the plugins said through gnc_host.log, oldest first per plugin: the messages each
  // instance keeps (run/plugin_instance.hpp), for the log. message_count() is cheap to poll
  // every tick; messages() is for when it changed.
  struct PluginMessage {
    gnc_log_level level;
    float time_s;
    std::string who;  // "<slot> '<id>'"
    std::string text;
  };
  virtual std::size_t message_count() const { return 0; }
  virtual std::vector<PluginMessage> messages() const { return {}; }
  // The guidance's own mission outcome so far (ABI 1.1 report_mission); none reported by default.
  virtual MissionProgress mission() const { return {}; }
};

// Where a host flight is, for a post-mortem by whoever holds the trace: which plugin function
// runs (the core's CallTrace, init and fini included) and the latest flight tick's time. Kept in
// memory shared with a parent when the flight runs in a child process (gnclab run).
struct FlightTrace {
  flight::CallTrace call;
  volatile float time_s = -1;  // the latest tick's time since power-on; -1 before the first
  volatile uint32_t ticks = 0;  // flight ticks begun
};

// The scenario's plugin numbered `index` as CallTrace numbers them (guidance 0, navigation
// 1..n, controller n + 1, recovery_controller n + 2); null for any other index.
const scenario::PluginChoice* plugin_choice_at(const scenario::Scenario& scenario, int32_t index);

// The flight core's configuration from a scenario (rates, feedback, calibration, supervisor).
flight::FlightConfig flight_config(const scenario::Scenario& scenario);

// The flight core with the scenario's plugins, created and initialised here. Throws gnc::Error
// when a plugin's init fails or the vehicle's mixer is singular. A C++ exception escaping a
// plugin's step or reset ends the flight as that plugin's failure (Fault::plugin_failed), not
// the program. With a `trace`, every plugin call from init to fini is recorded in it.
std::unique_ptr<FlightComputer> make_host_flight_computer(const scenario::Scenario& scenario,
                                                          FlightTrace* trace = nullptr);

}  // namespace gnc::run
