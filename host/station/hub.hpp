// What the flight loop and the web server share, behind one mutex held only to copy bounded
// data: the board's hello, the live state and link health, the latest samples (SampleRing), the
// board's text messages, and the page's commands (start, emergency stop, the controller to fly
// with) on their way to the
// flight loop. The flight loop never waits on the server: it only takes the mutex for a copy.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "station/sample_ring.hpp"

namespace gnc::station {

struct PluginEntry {
  unsigned index = 0;
  std::string role, slot, id;
  bool is_controller() const { return role == "controller" || role == "recovery_controller"; }
};
struct Channel {
  std::string name, unit;
};

// The board as it introduced itself, and the flight's settings: fixed once the board booted.
struct BoardInfo {
  std::string board, scenario;
  uint32_t image_id = 0;
  std::vector<PluginEntry> plugins;
  std::vector<Channel> signals;   // the plugins' declared debug signals
  std::vector<Channel> channels;  // every number of a sample row: time, tick, ..., the signals
  double rate = 1, duration_s = 0, flight_rate_hz = 0;
  std::optional<uint32_t> start_at_tick;
  // How the station reaches the board: "lockstep" (SITL or PIL in the simulator's loop, rate
  // and duration known), or a free-running board's link ("serial /dev/ttyACM0 at 115200 baud",
  // "tcp 127.0.0.1:5760"); its telemetry's decimation can then be changed from the page.
  std::string link = "lockstep";
  double link_bytes_per_s = 0;  // the line's capacity, when known (a serial port's baud / 10)
};

struct LinkCounters {
  uint64_t frames = 0, bytes = 0;
  uint64_t rejected = 0;  // not COBS, too long, wrong version or CRC (FrameReader::rejected)
  uint64_t invalid = 0;   // a checked frame whose contents did not decode (limits, NaN, length)
  uint64_t acks = 0;
  double last_ack_round_trip_ms = -1;  // the latest command's send -> ack, wall time
  std::chrono::steady_clock::time_point last_frame{};  // when the latest frame arrived
};

struct LiveState {
  uint32_t tick = 0;
  double time_s = 0;
  std::string mode = "calibrating", state = "boot";
  bool held = false;     // the flight waits for start (lockstep: simulated time stands still)
  bool started = false;  // start sent
  std::optional<uint32_t> start_sent_before_tick;
  bool stop_requested = false, stop_acknowledged = false;
  std::string stop_source;  // "page", "Ctrl-C"
  std::optional<uint32_t> stop_sent_before_tick;
  uint32_t stop_sends = 0;
  std::optional<unsigned> active_controller;  // the plugin index the board flies with, once known
  bool ended = false;
  std::string end_summary;
  uint64_t pacing_late = 0;
  // A free-running board's link: "connecting", "alive", "lost" (no frame for lost_after_s).
  std::string link_state = "alive";
  double lost_after_s = 0;
  uint64_t link_losses = 0, reconnects = 0;
  uint32_t telemetry_every_ticks = 1;  // the board sends one frame per this many ticks
  uint64_t telemetry_missed = 0;       // frames the board sent (by their ticks) that never arrived
  std::size_t telemetry_frame_bytes = 0;  // at most, on the wire
};

struct TextMessage {
  uint64_t sequence = 0;
  std::string level, who, text;
  double time_s = 0;
};

class Hub {
 public:
  using Clock = std::chrono::steady_clock;
  Hub(BoardInfo info, std::size_t sample_capacity);

  const BoardInfo& info() const { return info_; }

  // ---- [flight thread] ----
  void publish(const double* row);  // one row of info().channels.size() numbers
  template <class Update>
  void update(Update&& change) {  // change(LiveState&, LinkCounters&) under the lock
    std::lock_guard lock(mutex_);
    change(live_, link_);
  }
  void add_text(std::string level, std::string who, std::string text, double time_s);
  // The commands the page sent since the last call.
  struct Commands {
    bool start = false, stop = false;
    std::string stop_source;
    std::optional<unsigned> select_controller;  // a plugin index (PluginEntry::index)
    std::optional<uint32_t> telemetry_every_ticks;  // a free-running board's decimation, >= 1
  };
  Commands take_commands();
  // Waits until a command is pending or `until`, whichever comes first; true when one is.
  bool wait_for_command(Clock::time_point until);

  // ---- [any thread] ----
  void request_start();
  void request_stop(const std::string& source);
  // Before flight only (the board refuses it after start); `plugin` must be a controller's or
  // the recovery controller's index: false, and nothing requested, otherwise.
  bool request_select_controller(unsigned plugin);
  // A free-running board only (info().link != "lockstep"), 1..max_telemetry_every_ticks; false
  // and nothing requested otherwise.
  bool request_telemetry(uint32_t every_ticks);
  static constexpr uint32_t max_telemetry_every_ticks = 1000;
  LiveState live() const;
  LinkCounters link_counters() const;

  // ---- [server thread] ----
  nlohmann::json hello_json() const;
  // State and link health; frames/s over the time since the previous call with the same
  // `previous` (the caller keeps one per page).
  struct RateMemo {
    uint64_t frames = 0, bytes = 0;
    Clock::time_point at{};
  };
  nlohmann::json status_json(RateMemo& previous, uint64_t points_dropped) const;
  // Samples from `from` on (at most `max_rows`), as {"first": seq, "rows": [[...], ...]}.
  SampleRing::Read samples(uint64_t from, std::size_t max_rows, std::vector<double>& out) const;
  // Text messages with a sequence >= `from`, oldest first; returns the next `from`.
  uint64_t texts(uint64_t from, nlohmann::json& out) const;

  static constexpr std::size_t kept_texts = 500;
  static std::string fmt_hex(uint32_t value);  // 8 lowercase hex digits

 private:
  const BoardInfo info_;
  mutable std::mutex mutex_;
  std::condition_variable command_ready_;
  SampleRing ring_;
  LiveState live_;
  LinkCounters link_;
  std::deque<TextMessage> texts_;
  uint64_t next_text_ = 0;
  Commands pending_;
};

}  // namespace gnc::station
