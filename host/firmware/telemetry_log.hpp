// A board's telemetry (link::Telemetry, sent every N flight ticks) recorded as the simulator's
// log topics (log/topics.hpp), so one reader, report and exporter serve both: each frame gives
// one record of estimate, reference and command, one of each plugin's debug topic (signals
// not sent are NaN), and a flight_mode record when the mode changes. A record's time is its
// tick's instant, tick / rate_hz, as the simulator's flight clock has it (sim/sample_clock.hpp).
// The file is `<file>.partial` until finish(), as gnclab run's log.
//
// Info entries: sys_name, ver_sw, board/id, board/image_id, scenario/name, telemetry/every_ticks,
// telemetry/rate_hz; at finish, telemetry/frames (received) and telemetry/missed (the frames of
// the ticks between the first and the last received that never arrived).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/link/messages.hpp"
#include "log/debug_topics.hpp"
#include "log/ulog_writer.hpp"

namespace gnc::firmware {

struct TelemetryCounts {
  uint64_t frames = 0;  // received and recorded
  uint64_t missed = 0;  // expected between the first and the last received, not received
  uint64_t bytes = 0;   // of the frames received, on the wire
};

class TelemetryLog {
 public:
  // `signal_names` and `signal_units`: the board's signals in index order ("<slot>.<signal>",
  // from its signal_info frames). Throws gnc::Error when the file cannot be created.
  TelemetryLog(const std::filesystem::path& file, const link::Hello& hello, double rate_hz,
               uint32_t every_ticks, const std::vector<std::string>& signal_names,
               const std::vector<std::string>& signal_units);

  // One frame as it arrived (`wire_bytes` long on the wire).
  void record(const link::Telemetry& telemetry, std::size_t wire_bytes);
  // The board sends every `every_ticks` ticks from now on (the missed count follows it).
  void set_every_ticks(uint32_t every_ticks) { every_ticks_ = every_ticks; }
  // The counts as info entries; renames the file to its final name.
  void finish();

  const TelemetryCounts& counts() const { return counts_; }

 private:
  ulog::Writer writer_;
  double rate_hz_;
  uint32_t every_ticks_;
  std::vector<ulog::DebugTopic> debug_;
  uint16_t estimate_id_ = 0, reference_id_ = 0, command_id_ = 0, mode_id_ = 0;
  std::vector<uint16_t> debug_ids_;
  std::vector<char> debug_record_;
  std::vector<float> signals_;  // this frame's value of every signal, NaN when not sent
  int last_mode_ = -1;
  bool started_ = false;
  uint32_t last_tick_ = 0;
  TelemetryCounts counts_;
};

}  // namespace gnc::firmware
