// The simulator's side of a lockstep flight over a board's link, shared by gnclab firmware
// sitl|pil (board_computer.hpp) and the station: each flight tick, the simulator's sensor
// readings (and the truth, for truth feedback, from the end of calibration) go out as one
// sensor frame and the board's motor frame comes back with everything the tick logs. Also
// what names a board's plugins in messages: the scenario's choices in image order, and each
// plugin's last warning or error (a failure's reason is its plugin's last word).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "firmware/board_link.hpp"
#include "run/flight_computer.hpp"

namespace gnc::firmware {

class Lockstep {
 public:
  // A tick is answered at once unless the machine is stalled.
  static constexpr std::chrono::milliseconds tick_timeout{30'000};

  // Starts `image` (BoardLink); every text frame also goes to `handlers.on_text`.
  Lockstep(const scenario::Scenario& scenario, const BuiltImage& image,
           const std::filesystem::path& log_folder, LinkHandlers handlers);

  // Waits for the board to boot (BoardLink::boot); the signal table follows its signal list.
  const BoardIdentity& boot(const BuiltImage& image);

  // One flight tick: sends the tick's sensor frame, waits for its motor frame (any other frame
  // goes to `on_other(frame)`), fills `out` and the signal values; a fault with the plugin's
  // slot. Throws gnc::Error when the readings cannot travel the link, or the board's motor
  // frame is rejected or names no plugin for its fault.
  template <class OnOther>
  flight::TickResult tick(const flight::TickInput& in, flight::TickOutput& out, OnOther&& on_other) {
    send_sensors(in);
    for (;;) {
      const link::Frame& f = link_.next_frame(tick_timeout, "motor frame");
      if (f.type != link::Type::motors) {
        on_other(f);
        continue;
      }
      decode_motors(f, in.tick);
      if (motors_.tick == in.tick) return apply_motors(in.tick, out);
    }
  }
  const link::MotorFrame& motors() const { return motors_; }  // the last tick's

  std::string describe_fault(const flight::TickResult& fault) const;
  // "<slot> '<id>'" of plugin `index` of the image.
  std::string plugin_name(std::size_t index) const;
  const std::vector<const scenario::PluginChoice*>& choices() const { return choices_; }
  const run::SignalTable& signals() const { return signals_; }
  const BoardIdentity& identity() const { return identity_; }
  BoardLink& link() { return link_; }

 private:
  void send_sensors(const flight::TickInput& in);
  void decode_motors(const link::Frame& frame, uint32_t tick);
  flight::TickResult apply_motors(uint32_t tick, flight::TickOutput& out);

  const scenario::Scenario& scenario_;
  const bool feedback_truth_;
  const float calibration_s_;
  std::vector<const scenario::PluginChoice*> choices_;
  std::vector<flight::PluginSlot> slots_;  // stand-ins naming each plugin in fault reports
  std::vector<std::string> last_message_;
  run::SignalTable signals_;
  BoardIdentity identity_;
  link::MotorFrame motors_;
  BoardLink link_;  // last: its text handler uses the members above
};

}  // namespace gnc::firmware
