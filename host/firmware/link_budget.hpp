// How much telemetry a board's link carries. A UART at `baud` with 8N1 framing moves baud / 10
// bytes a second; a telemetry frame a flight tick may need more (the nano33ble's 115200-baud
// header UART carries 11.5 KB/s, and one frame of ~190 B with a few signals at 119 Hz is 22 KB/s).
// The board then sends one frame every `every_ticks` ticks: the smallest decimation whose
// frames take at most `share` of the link, the rest left for text, acks and commands.
#pragma once

#include <cstddef>
#include <cstdint>

namespace gnc::firmware {

// The nano33ble's link: the header UART (firmware/boards/nano33ble/board.cpp).
inline constexpr uint32_t nano33ble_baud = 115200;

struct TelemetryBudget {
  uint32_t every_ticks = 1;          // one frame per this many flight ticks
  std::size_t frame_bytes = 0;       // a frame on the wire, at most (link::telemetry_max_wire)
  double link_bytes_per_s = 0;       // what the link carries
  double telemetry_bytes_per_s = 0;  // what the frames take at that decimation
  double share() const { return telemetry_bytes_per_s / link_bytes_per_s; }
};

// For frames with `signals` debug signals at `rate_hz` flight ticks a second. `share` in (0, 1].
TelemetryBudget telemetry_budget(uint32_t baud, double rate_hz, uint32_t signals, double share = 0.75);

}  // namespace gnc::firmware
