// The firmware application, the same on every board: boots the static registry, announces
// itself on the link, then serves it. Each sensor frame is one flight tick (the board is driven
// in lockstep by whoever sends them: the simulator for SITL and processor-in-the-loop); the
// reply is the tick's motor frame. Commands (start, stop, select controller, telemetry) are
// acknowledged. Lives in static memory; nothing is allocated after boot.
//
// A sensor frame the link rejects (core/link/messages.hpp: a NaN, a value out of range, a bad
// length), whose time does not move forward by at most `max_sample_gap_s`, or that lacks the
// truth a truth-feedback image needs, is a missed sample, never a command. Before flight
// (boot, calibrating, waiting for start) it is answered with the motors off and changes
// nothing: calibration counts only real samples, and nothing arms. In flight the tick runs one
// nominal period after the last, on the last readings marked neither fresh nor valid; after
// SupervisorConfig::max_missed_ticks of them in a row the supervisor shuts the motors down.
#pragma once

#include <cstdint>

#include "app/hal.hpp"
#include "app/registry.hpp"
#include "app/static_image.hpp"
#include "core/esc.hpp"
#include "core/flight_core.hpp"
#include "core/link/messages.hpp"
#include "core/state_machine.hpp"

namespace gnc::firmware {

// The longest step between two sensor frames' times (and the latest first frame) accepted: a
// frame further ahead would skip calibration or hand the plugins a huge dt.
inline constexpr float max_sample_gap_s = 1.0f;

class Firmware {
 public:
  Firmware(Hal& hal, const StaticImage& image);

  // Initialises the plugins and sends hello, plugin_info and signal_info. False when a plugin
  // failed to initialise (the reason went out as a text frame); the board then only answers
  // with that reason.
  bool boot();
  // Serves the link until it closes.
  void run();
  // Handles one received frame (run() calls it; tests call it directly).
  void handle(const link::Frame& frame);

  flight::FirmwareState state() const { return machine_.state(); }
  // Sends a note from the board (level info) to the host, e.g. what boot used.
  void note(const char* text) { on_message(this, link::no_plugin, GNC_LOG_INFO, text); }

 private:
  static void on_message(void* context, uint8_t plugin, gnc_log_level level, const char* text);
  void send_hello();
  // Item `index` of the identity: 0 the hello, then each plugin's info, then each signal's.
  void send_identity_item(uint32_t index);
  uint32_t identity_items() const;
  bool flyable(const link::SensorFrame& frame);
  void missed_sample();
  void fly(const link::SensorFrame& frame, bool sample_missed);
  void send_motors(uint32_t tick, const flight::TickResult& result, const flight::EscOutput& esc,
                   uint32_t cost, float time_s);
  void acknowledge(link::Type type, uint8_t status);
  void send_telemetry(const link::MotorFrame& frame, float time_s);
  template <class Message>
  void send(const Message& message);

  Hal& hal_;
  const StaticImage& image_;
  Registry registry_;
  flight::PluginSlot active_controller_{};  // the controller that flies (select_controller)
  uint8_t active_index_ = 0;
  flight::FlightCore core_;
  flight::FlightStateMachine machine_;
  bool booted_ = false;
  uint16_t telemetry_every_ = 0;
  uint64_t telemetry_mask_ = 0;
  uint32_t ticks_ = 0;
  // An identify in flight is answered one item a tick: the whole list at once (up to ~6 KB)
  // would hold a polled UART, and the flight loop with it, for half a second.
  bool identify_pending_ = false;
  uint32_t identify_next_ = 0;
  link::FrameReader reader_;
  // Kept across ticks, as the simulator keeps its own: what the core leaves unwritten on a
  // tick (the reference after a shutdown) reads as it was, so both logs agree.
  flight::TickOutput out_;
  link::SensorFrame sensor_frame_;  // large messages live here, not on the stack
  link::SensorFrame held_;          // the last flown sample: what a missed one holds
  bool have_sample_ = false;        // a sensor frame was accepted since boot
  link::MotorFrame motor_frame_;
  link::Telemetry telemetry_;
  uint8_t wire_[link::max_wire];
};

}  // namespace gnc::firmware
