#include "firmware/telemetry_log.hpp"

#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <limits>

#include "common/version.hpp"
#include "log/topics.hpp"

namespace gnc::firmware {

namespace {

template <class Record>
void define(ulog::Writer& w) {
  using T = ulog::TopicOf<Record>;
  w.format(ulog::format_string(T::name, T::fields));
  for (const ulog::FieldSpec& f : T::fields)
    if (!f.unit.empty()) w.info(fmt::format("unit/{}/{}", T::name, f.name), f.unit);
}

template <class Record>
uint16_t subscribe(ulog::Writer& w) {
  return w.subscribe(ulog::TopicOf<Record>::name);
}

template <class Record>
Record state_record(uint64_t timestamp, double t_s, const gnc_state& s) {
  const float* v = s.pos_I_m;
  return Record{timestamp, t_s, v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8], v[9], v[10], v[11]};
}

}  // namespace

TelemetryLog::TelemetryLog(const std::filesystem::path& file, const link::Hello& hello, double rate_hz,
                           uint32_t every_ticks, const std::vector<std::string>& names,
                           const std::vector<std::string>& units)
    : writer_(file), rate_hz_(rate_hz), every_ticks_(every_ticks), debug_(ulog::debug_topics(names)),
      signals_(names.size()) {
  using namespace ulog;
  define<EstimateRecord>(writer_);
  define<ReferenceRecord>(writer_);
  define<CommandRecord>(writer_);
  define<FlightModeRecord>(writer_);
  define_debug_topics(writer_, debug_, names, units);
  writer_.info("sys_name", std::string_view("gnclab"));
  writer_.info("ver_sw", fmt::format("{} (git {})", gnc::version, gnc::git_revision));
  writer_.info("board/id", int32_t(hello.board));
  writer_.info("board/image_id", uint64_t(hello.image_id));
  writer_.info("scenario/name", std::string_view(hello.scenario));
  writer_.info("telemetry/every_ticks", int32_t(every_ticks));
  writer_.info("telemetry/rate_hz", rate_hz);
  estimate_id_ = subscribe<EstimateRecord>(writer_);
  reference_id_ = subscribe<ReferenceRecord>(writer_);
  command_id_ = subscribe<CommandRecord>(writer_);
  mode_id_ = subscribe<FlightModeRecord>(writer_);
  std::size_t widest = 0;
  for (const DebugTopic& d : debug_) {
    debug_ids_.push_back(writer_.subscribe(d.name));
    widest = std::max(widest, d.count);
  }
  debug_record_.resize(16 + 4 * widest);
}

void TelemetryLog::record(const link::Telemetry& t, std::size_t wire_bytes) {
  if (started_ && t.tick > last_tick_) {
    const uint32_t periods = (t.tick - last_tick_) / every_ticks_;
    if (periods > 1) counts_.missed += periods - 1;
  }
  started_ = true;
  last_tick_ = t.tick;
  ++counts_.frames;
  counts_.bytes += wire_bytes;

  const double t_s = double(t.tick) / rate_hz_;  // the flight clock's instant of the tick
  const uint64_t ts = ulog::timestamp_us(t_s);
  writer_.data(estimate_id_, state_record<ulog::EstimateRecord>(ts, t_s, t.estimate));
  writer_.data(reference_id_, state_record<ulog::ReferenceRecord>(ts, t_s, t.reference));
  const float* m = t.motor_thrust_N;
  writer_.data(command_id_, ulog::CommandRecord{ts, t_s, t.tick, t.wrench[0], t.wrench[1], t.wrench[2],
                                                t.wrench[3], m[0], m[1], m[2], m[3], uint8_t(t.saturated),
                                                uint8_t(t.mode), {}});
  // The signals sent are the mask's set bits, in index order.
  std::size_t k = 0;
  for (std::size_t s = 0; s < signals_.size(); ++s)
    signals_[s] = s < 64 && (t.signal_mask >> s & 1) ? t.signals[k++] : std::numeric_limits<float>::quiet_NaN();
  for (std::size_t d = 0; d < debug_.size(); ++d) {
    char* out = debug_record_.data();
    std::memcpy(out, &ts, 8);
    std::memcpy(out + 8, &t_s, 8);
    std::memcpy(out + 16, signals_.data() + debug_[d].first, 4 * debug_[d].count);
    writer_.data(debug_ids_[d], out, 16 + 4 * debug_[d].count);
  }
  if (int(t.mode) != last_mode_) {
    last_mode_ = int(t.mode);
    writer_.data(mode_id_, ulog::FlightModeRecord{ts, t_s, uint8_t(t.mode), {}});
  }
}

void TelemetryLog::finish() {
  writer_.info("telemetry/frames", counts_.frames);
  writer_.info("telemetry/missed", counts_.missed);
  writer_.finish();
}

}  // namespace gnc::firmware
