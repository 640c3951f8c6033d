#include "run/ulog_recorder.hpp"

#include <algorithm>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <optional>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/content_hash.hpp"
#include "common/version.hpp"
#include "log/debug_topics.hpp"
#include "sim/random.hpp"

namespace gnc::run {

UlogRecorder::UlogRecorder(const std::filesystem::path& file, uint64_t decimation, std::string variant)
    : writer_(file), decimation_(std::max<uint64_t>(decimation, 1)), variant_(std::move(variant)) {}

template <class Record>
void UlogRecorder::define(uint64_t decimation) {
  using T = ulog::TopicOf<Record>;
  writer_.format(ulog::format_string(T::name, T::fields));
  std::get<Channel<Record>>(channels_).decimation = decimation;
}

template <class Record>
void UlogRecorder::subscribe() {
  std::get<Channel<Record>>(channels_).id = writer_.subscribe(ulog::TopicOf<Record>::name);
}

namespace {

const char* model_name(sim::Model m) { return m == sim::Model::linear ? "linear" : "nonlinear"; }

template <class Record>
void units(ulog::Writer& w) {
  using T = ulog::TopicOf<Record>;
  for (const ulog::FieldSpec& f : T::fields)
    if (!f.unit.empty()) w.info(fmt::format("unit/{}/{}", T::name, f.name), f.unit);
}

// content_hash of a library file's bytes, read through a mapping of the file: no copy, and
// its pages are in the page cache already (the library is loaded). Reading it into a string
// cost Sim 3's run a millisecond (its LQR library is 0.6 MB). nullopt when it cannot be read.
std::optional<uint64_t> library_hash(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  struct stat status {};
  std::optional<uint64_t> hash;
  if (::fstat(fd, &status) == 0 && status.st_size == 0) hash = content_hash({});
  else if (status.st_size > 0) {
    const std::size_t size = std::size_t(status.st_size);
    void* bytes = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (bytes != MAP_FAILED) {
      hash = content_hash(std::string_view(static_cast<const char*>(bytes), size));
      ::munmap(bytes, size);
    }
  }
  ::close(fd);
  return hash;
}

// Each library's hash, computed once per log (Sim 3's three estimators share one library).
using LibraryHashes = std::vector<std::pair<std::filesystem::path, std::optional<uint64_t>>>;

void plugin_info(ulog::Writer& w, const scenario::PluginChoice& c, LibraryHashes& hashes) {
  const std::string slot = ulog::topic_name(c.slot);
  const gnc_plugin_descriptor& d = *c.plugin->descriptor;
  w.info(fmt::format("plugin/{}/id", slot), std::string_view(d.id));
  w.info(fmt::format("plugin/{}/version", slot), std::string_view(d.version));
  w.info(fmt::format("plugin/{}/library", slot), c.plugin->file.string());
  auto known = std::find_if(hashes.begin(), hashes.end(), [&](const auto& h) { return h.first == c.plugin->file; });
  if (known == hashes.end()) known = hashes.insert(hashes.end(), {c.plugin->file, library_hash(c.plugin->file)});
  if (const std::optional<uint64_t> hash = known->second)
    w.info(fmt::format("plugin/{}/hash", slot), fmt::format("{:016x}", *hash));
  for (uint32_t i = 0; i < d.param_count && i < c.params.size(); ++i) {
    const gnc_param_spec& spec = d.params[i];
    const scenario::ParamValue& v = c.params[i];
    const std::string name = fmt::format("{}/{}", slot, spec.name);
    switch (v.type) {
      case GNC_PARAM_REAL:
        w.parameter(name, float(v.number));
        w.info("param/" + name, v.number);
        break;
      case GNC_PARAM_INT:
      case GNC_PARAM_BOOL:
        w.parameter(name, int32_t(v.number));
        w.info("param/" + name, v.number);
        break;
      case GNC_PARAM_STRING: w.info("param/" + name, std::string_view(v.string)); break;
      case GNC_PARAM_REAL_ARRAY:
      case GNC_PARAM_MATRIX: w.info("param/" + name, std::span<const double>(v.array)); break;
    }
  }
}

}  // namespace

void UlogRecorder::begin(const scenario::Scenario& sc, const FlightComputer& computer) {
  using namespace ulog;
  define<TruthRecord>(decimation_);
  define<EstimateRecord>(decimation_);
  define<ReferenceRecord>(decimation_);
  define<CommandRecord>(decimation_);
  define<MotorsRecord>(decimation_);
  define<ImuRecord>(decimation_);
  define<MagnetometerRecord>(decimation_);
  define<BarometerRecord>(decimation_);
  define<UltrasonicRecord>(decimation_);
  define<OpticalFlowRecord>(decimation_);
  define<FlightModeRecord>(1);
  define<FaultRecord>(1);
  define<WindRecord>(decimation_);
  define<StepTruthRecord>(decimation_);

  // One debug topic per plugin instance: its signals are consecutive, named "<slot>.<signal>".
  const SignalTable& table = computer.signals();
  const std::vector<ulog::DebugTopic> debug_topics = ulog::debug_topics(table.names);
  ulog::define_debug_topics(writer_, debug_topics, table.names, table.units);
  for (const ulog::DebugTopic& t : debug_topics) {
    debug_.push_back({0, t.first, t.count});
    debug_record_.resize(std::max(debug_record_.size(), 16 + 4 * t.count));
  }

  writer_.info("sys_name", std::string_view("gnclab"));
  writer_.info("ver_sw", fmt::format("{} (git {})", gnc::version, gnc::git_revision));
  writer_.info("scenario/name", sc.name);
  writer_.info("scenario/file", sc.file.string());
  writer_.info("scenario/hash", fmt::format("{:016x}", sim::source_id(sc.text)));
  writer_.info("seed", sc.simulation.seed);
  if (!variant_.empty()) writer_.info("variant", variant_);
  writer_.info("sim/duration_s", sc.simulation.duration_s);
  writer_.info("sim/dynamics", std::string_view(model_name(sc.simulation.dynamics)));
  writer_.info("sim/physics_rate_hz", sc.simulation.physics_rate_hz);
  writer_.info("sim/feedback",
               std::string_view(sc.simulation.feedback == scenario::Feedback::truth ? "truth" : "estimate"));
  writer_.info("sim/ground", int32_t(sc.simulation.ground));
  writer_.info("sim/flight_rate_hz", sc.flight.rate_hz);
  writer_.info("sim/imu_hz", sc.sensors.imu_hz);
  writer_.info("sim/mag_hz", sc.sensors.mag_hz);
  writer_.info("sim/baro_hz", sc.sensors.baro_hz);
  writer_.info("sim/range_hz", sc.sensors.range_hz);
  writer_.info("sim/flow_hz", sc.sensors.flow_hz);
  writer_.info("log/decimation", decimation_);
  units<TruthRecord>(writer_);
  units<EstimateRecord>(writer_);
  units<ReferenceRecord>(writer_);
  units<CommandRecord>(writer_);
  units<MotorsRecord>(writer_);
  units<ImuRecord>(writer_);
  units<MagnetometerRecord>(writer_);
  units<BarometerRecord>(writer_);
  units<UltrasonicRecord>(writer_);
  units<OpticalFlowRecord>(writer_);
  units<WindRecord>(writer_);
  if (sc.output.log_truth_every_step) units<StepTruthRecord>(writer_);
  LibraryHashes hashes;
  plugin_info(writer_, sc.guidance, hashes);
  for (const scenario::PluginChoice& n : sc.navigation) plugin_info(writer_, n, hashes);
  plugin_info(writer_, sc.controller, hashes);
  if (sc.recovery_controller) plugin_info(writer_, *sc.recovery_controller, hashes);

  subscribe<TruthRecord>();
  subscribe<EstimateRecord>();
  subscribe<ReferenceRecord>();
  subscribe<CommandRecord>();
  subscribe<MotorsRecord>();
  subscribe<ImuRecord>();
  subscribe<MagnetometerRecord>();
  subscribe<BarometerRecord>();
  subscribe<UltrasonicRecord>();
  subscribe<OpticalFlowRecord>();
  subscribe<FlightModeRecord>();
  subscribe<FaultRecord>();
  subscribe<WindRecord>();
  if (sc.output.log_truth_every_step) subscribe<StepTruthRecord>();
  for (std::size_t k = 0; k < debug_.size(); ++k) debug_[k].id = writer_.subscribe(debug_topics[k].name);
  messages(computer);
}

void UlogRecorder::signals(double t_s, const SignalTable& table) {
  const uint64_t timestamp = ulog::timestamp_us(t_s);
  for (DebugTopic& d : debug_) {
    if (--d.until_next != 0) continue;
    d.until_next = decimation_;
    char* out = debug_record_.data();
    std::memcpy(out, &timestamp, 8);
    std::memcpy(out + 8, &t_s, 8);
    std::memcpy(out + 16, table.values.data() + d.first, 4 * d.count);
    writer_.data(d.id, out, 16 + 4 * d.count);
  }
}

void UlogRecorder::messages(const FlightComputer& computer) {
  const std::size_t count = computer.message_count();
  if (count == messages_seen_) return;
  messages_seen_ = count;
  write_messages(computer.messages());
}

void UlogRecorder::write_messages(const std::vector<FlightComputer::PluginMessage>& all) {
  // Per plugin, the ones beyond those already written (each keeps its messages in order).
  std::vector<std::pair<std::string, std::size_t>> seen;
  for (const FlightComputer::PluginMessage& m : all) {
    auto s = std::find_if(seen.begin(), seen.end(), [&](const auto& p) { return p.first == m.who; });
    if (s == seen.end()) s = seen.insert(seen.end(), {m.who, 0});
    const std::size_t index = s->second++;
    auto w = std::find_if(written_.begin(), written_.end(), [&](const auto& p) { return p.first == m.who; });
    if (w == written_.end()) w = written_.insert(written_.end(), {m.who, 0});
    if (index < w->second) continue;
    ++w->second;
    const ulog::Level level = m.level >= GNC_LOG_ERROR     ? ulog::Level::error
                              : m.level >= GNC_LOG_WARNING ? ulog::Level::warning
                                                           : ulog::Level::info;
    writer_.logged(level, ulog::timestamp_us(m.time_s), fmt::format("{}: {}", m.who, m.text));
  }
}

void UlogRecorder::end(const std::string& status, double end_time_s, uint32_t ticks) {
  writer_.info("run/status", status);
  writer_.info("run/end_time_s", end_time_s);
  writer_.info("run/ticks", int32_t(ticks));
  writer_.finish();
}

}  // namespace gnc::run
