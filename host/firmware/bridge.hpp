// A board bridged to the ground: the SITL program or the Cortex-M4F image under QEMU flown in
// the simulator's loop in lockstep (lockstep.hpp), paced to the wall clock, whose link to a
// ground station (uplink.hpp: TCP or a pseudo-terminal) looks like a real board's: the station
// sees the board's hello, lists, telemetry, text and acks, and its start, stop,
// select_controller, configure_telemetry and identify reach the board; the sensor and motor
// frames stay between the simulator and the board. A station can so be tested, and used,
// against a board that flies on its own, as it would against one on a serial line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>

#include "firmware/image_build.hpp"
#include "firmware/uplink.hpp"
#include "run/flight_computer.hpp"

namespace gnc::firmware {

struct BridgeOptions {
  double rate = 1;     // simulated seconds per wall second
  // The line's speed in baud (8N1: baud / 10 bytes a second), 0: unlimited. Telemetry frames
  // beyond it (with a transmit buffer of `tx_buffer_bytes`) are dropped whole; the board's
  // answers (hello, lists, text, acks) always go, delaying the telemetry after them.
  uint32_t baud = 0;
  std::size_t tx_buffer_bytes = 1024;
};

// What went over the bridge, for the run's summary.
struct BridgeCounts {
  uint64_t frames_up = 0, frames_dropped = 0;  // board -> ground: passed on, dropped (line full, no one there)
  uint64_t commands = 0, refused = 0;          // ground -> board: passed on; sensor frames and others refused
};

class BridgedBoard : public run::FlightComputer {
 public:
  virtual BridgeCounts counts() const = 0;
};

// Starts `image` (built for `scenario`), waits for it to boot and bridges its link to `uplink`
// (which must outlive it). Throws gnc::Error as start_board does.
std::unique_ptr<BridgedBoard> start_bridge(const scenario::Scenario& scenario, const BuiltImage& image,
                                           const std::filesystem::path& log_folder, Uplink& uplink,
                                           const BridgeOptions& options);

}  // namespace gnc::firmware
