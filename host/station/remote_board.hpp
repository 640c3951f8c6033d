// A board that flies on its own under the station: a real board on a serial port, or one
// bridged to TCP (firmware/bridge.hpp). The station does not fly it: it asks the board what it
// is (link::Identify), sets its telemetry's decimation within the line's budget, records every
// telemetry frame into log.ulg (firmware/telemetry_log.hpp: the simulator's topics), plots it,
// and passes the page's start, controller choice, telemetry rate and emergency stop on. The
// stop goes out at once and again every stop_resend_interval until the board acknowledges it.
//
// The link is watched: "lost" after a stated number of telemetry periods without a frame
// (LinkWatch), alive again with the next frame; a link that closes (the device or the peer
// went away) is reopened every reconnect_interval. The same board coming back goes on into the
// same recording (the gap counted as missed frames); a board that restarted (its ticks went
// back) is recorded anew into restart-<n>/log.ulg (up to 100); another board (another image)
// ends the station with an error.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "firmware/byte_stream.hpp"
#include "firmware/telemetry_log.hpp"
#include "station/hub.hpp"
#include "station/station_board.hpp"

namespace gnc::station {

inline constexpr std::chrono::milliseconds stop_resend_interval{100};
inline constexpr std::chrono::milliseconds reconnect_interval{500};
inline constexpr std::chrono::milliseconds identify_timeout{2000};

struct RemoteOptions {
  // Opens the link; throws firmware::LinkClosed while the board is not there (retried), or
  // gnc::Error for what the user must fix (no such device, in use: not retried).
  std::function<std::unique_ptr<firmware::ByteStream>()> open;
  std::string link;              // what it is, for the page and messages
  double link_bytes_per_s = 0;   // the line's capacity for the telemetry budget (a UART: baud / 10)
  std::optional<uint32_t> telemetry_every_ticks;  // else the smallest within 75 % of the line
  std::optional<uint32_t> start_at_tick;  // scripted start: once the board's telemetry reaches it
  std::optional<std::string> controller_slot;  // scripted controller choice, before start
  bool exit_when_done = false;   // end when the board reports its flight over (shutdown)
  uint32_t lost_after_frames = 20;
  std::size_t sample_capacity = 1 << 16;
};

struct RemoteResult {
  StationEvents events;
  firmware::TelemetryCounts telemetry;  // of the last recording
  std::vector<std::filesystem::path> recordings;
  uint64_t link_losses = 0, reconnects = 0;
  bool board_shut_down = false;  // its last telemetry said shutdown
  bool interrupted = false;      // ended by Ctrl-C / SIGTERM
};

class RemoteBoard {
 public:
  // Connects (retrying until the board answers or `interrupted`), identifies the board and
  // starts recording into <out>/log.ulg. Throws gnc::Error when interrupted first, or the link
  // cannot be opened for a reason retrying will not fix.
  RemoteBoard(RemoteOptions options, std::filesystem::path out, std::function<bool()> interrupted);
  ~RemoteBoard();

  Hub& hub();
  // Until Ctrl-C (the stop sent, and acknowledged or 1 s passed) or, with exit_when_done, the
  // board's shutdown. Finishes the recording (also when it throws gnc::Error: another board
  // answered).
  RemoteResult run();

 private:
  void loop();
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace gnc::station
