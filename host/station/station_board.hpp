// The board under the station: the SITL program, or the Cortex-M4F image under QEMU, in the
// simulator's loop in lockstep over the link (firmware/board_link.hpp), as gnclab firmware
// sitl|pil flies it (firmware/board_computer.hpp), with what a
// ground station adds: each tick paced to the wall clock, the start sent only when the page
// (or a scripted tick) says so, the emergency stop sent at once and repeated until the board
// acknowledges it, and every tick's numbers and the board's messages handed to the Hub.
//
// Why not firmware::start_board: that computer sends start as soon as the board boots; the
// process, the framing and the boot handshake are the same code (firmware::BoardLink).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>

#include "firmware/image_build.hpp"
#include "run/flight_computer.hpp"
#include "station/hub.hpp"

namespace gnc::station {

struct FlightOptions {
  double rate = 1;                       // simulated seconds per wall second
  std::optional<uint32_t> start_at_tick;  // scripted start, sent before this tick's sensor frame
  // Scripted controller choice ("recovery_controller"), sent once the board booted. Throws
  // gnc::Error at start() when the image has no controller in that slot.
  std::optional<std::string> controller_slot;
  std::size_t sample_capacity = 1 << 16;  // rows the page may lag behind
};

// What the station sent and when, for station.json and the tests.
struct StationEvents {
  std::optional<uint32_t> start_sent_before_tick;
  std::optional<uint32_t> stop_sent_before_tick;  // the first tick whose sensor frame followed it
  std::optional<double> stop_sent_at_s;           // the simulated time of the last tick before it
  std::string stop_source;
  uint32_t stop_sends = 0;
  bool stop_acknowledged = false;
  std::optional<uint32_t> stop_acknowledged_before_tick;
  std::optional<std::string> controller_slot;  // the controller the board flies with, when chosen and acked
};

class StationBoard : public run::FlightComputer {
 public:
  // Starts the image, waits for its hello and creates the Hub from it. Throws gnc::Error as
  // firmware::start_board does (cannot start, does not boot, another scenario's image).
  // `interrupted`: true once Ctrl-C was pressed (polled every few ms); the board then gets the
  // emergency stop.
  static std::unique_ptr<StationBoard> start(const scenario::Scenario& scenario,
                                             const firmware::BuiltImage& image,
                                             const std::filesystem::path& log_folder,
                                             const FlightOptions& options,
                                             std::function<bool()> interrupted);
  virtual Hub& hub() = 0;
  virtual StationEvents events() const = 0;
  // Sends the stop now (from the flight thread, after the flight ended: a last word to the board).
  virtual void stop_now(const std::string& source) = 0;
};

}  // namespace gnc::station
