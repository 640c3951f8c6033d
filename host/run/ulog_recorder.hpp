// The run log as ULog (log.ulg): the topics of log/topics.hpp at their own instants, one debug
// topic per plugin instance, the plugins' messages, and info and parameters describing the run.
// The simulator fills each record and hands it here; recording is a counter test and a copy
// into the writer's buffer (no allocation).
//
// Info entries: sys_name "gnclab", ver_sw (version and git revision), scenario/name, /file,
// /hash (FNV-1a 64 of its text), seed, variant (a compare's, when the run is one), the
// simulator's settings (sim/...), each plugin (plugin/<slot>/id, /version, /library, /hash:
// FNV-1a 64 over the library file's 8-byte words), each parameter's exact value (param/<slot>/<name>:
// double, string or double array), units per field (unit/<topic>/<field>), for debug topics
// the slot they belong to (slot/<topic>); at the end run/status, run/end_time_s, run/ticks.
// Parameters: each real, int or bool plugin parameter as `<slot>/<name>` (float or int32).
// Decimation: every N-th record of each topic, counted per topic from its first; the events
// (flight_mode, fault) and messages are never decimated. truth_every_step is subscribed (and
// written by the simulator) only with [output] log_truth_every_step.
#pragma once

#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "log/topics.hpp"
#include "log/ulog_writer.hpp"
#include "run/flight_computer.hpp"
#include "scenario/scenario.hpp"

namespace gnc::run {

class UlogRecorder {
 public:
  // Opens `file` (as `<file>.partial` until end()). Throws gnc::Error when it cannot.
  // `variant`: the compare variant the run flies, "" for none.
  UlogRecorder(const std::filesystem::path& file, uint64_t decimation, std::string variant = {});

  // The definitions and subscriptions, and the messages plugins said during init.
  void begin(const scenario::Scenario& scenario, const FlightComputer& computer);

  template <class Record>
  void write(const Record& record) {
    Channel<Record>& c = std::get<Channel<Record>>(channels_);
    if (--c.until_next != 0) return;
    c.until_next = c.decimation;
    writer_.data(c.id, record);
  }
  // The plugins' debug signals now, one record per plugin instance that declared any.
  void signals(double t_s, const SignalTable& table);
  // The messages plugins said since the last call (cheap when there are none).
  void messages(const FlightComputer& computer);
  // The run's outcome as info entries; renames the file to its final name.
  void end(const std::string& status, double end_time_s, uint32_t ticks);

  uint64_t size() const { return writer_.size(); }

 private:
  // Decimation counts down (a division per record cost more than the record's copy): the first
  // record is written, then every decimation-th.
  template <class Record>
  struct Channel {
    uint16_t id = 0;
    uint64_t until_next = 1;  // records until the next one written, this one included
    uint64_t decimation = 1;
  };
  struct DebugTopic {
    uint16_t id;
    std::size_t first, count;  // signals in the SignalTable
    uint64_t until_next = 1;
  };
  template <class Record>
  void define(uint64_t decimation);
  template <class Record>
  void subscribe();
  void write_messages(const std::vector<FlightComputer::PluginMessage>& all);

  ulog::Writer writer_;
  uint64_t decimation_;
  std::string variant_;
  std::tuple<Channel<ulog::TruthRecord>, Channel<ulog::EstimateRecord>, Channel<ulog::ReferenceRecord>,
             Channel<ulog::CommandRecord>, Channel<ulog::MotorsRecord>, Channel<ulog::ImuRecord>,
             Channel<ulog::MagnetometerRecord>, Channel<ulog::BarometerRecord>,
             Channel<ulog::UltrasonicRecord>, Channel<ulog::OpticalFlowRecord>,
             Channel<ulog::FlightModeRecord>, Channel<ulog::FaultRecord>, Channel<ulog::WindRecord>,
             Channel<ulog::StepTruthRecord>>
      channels_;
  std::vector<DebugTopic> debug_;
  std::vector<char> debug_record_;  // sized at begin() for the largest debug topic
  std::size_t messages_seen_ = 0;    // computer.message_count() at the last look
  std::vector<std::pair<std::string, std::size_t>> written_;  // messages written per plugin
};

}  // namespace gnc::run
