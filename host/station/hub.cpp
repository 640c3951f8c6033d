#include "station/hub.hpp"

#include <algorithm>
#include <cmath>

namespace gnc::station {

using nlohmann::json;

Hub::Hub(BoardInfo info, std::size_t sample_capacity)
    : info_(std::move(info)), ring_(info_.channels.size(), sample_capacity) {}

void Hub::publish(const double* row) {
  std::lock_guard lock(mutex_);
  ring_.push(row);
}

void Hub::add_text(std::string level, std::string who, std::string text, double time_s) {
  std::lock_guard lock(mutex_);
  texts_.push_back({next_text_++, std::move(level), std::move(who), std::move(text), time_s});
  if (texts_.size() > kept_texts) texts_.pop_front();
}

Hub::Commands Hub::take_commands() {
  std::lock_guard lock(mutex_);
  Commands c = pending_;
  pending_ = {};
  return c;
}

bool Hub::wait_for_command(Clock::time_point until) {
  std::unique_lock lock(mutex_);
  return command_ready_.wait_until(lock, until, [this] {
    return pending_.start || pending_.stop || pending_.select_controller || pending_.telemetry_every_ticks;
  });
}

void Hub::request_start() {
  {
    std::lock_guard lock(mutex_);
    pending_.start = true;
  }
  command_ready_.notify_all();
}

void Hub::request_stop(const std::string& source) {
  {
    std::lock_guard lock(mutex_);
    if (!pending_.stop) pending_.stop_source = source;
    pending_.stop = true;
  }
  command_ready_.notify_all();
}

bool Hub::request_select_controller(unsigned plugin) {
  const bool controller = std::any_of(info_.plugins.begin(), info_.plugins.end(), [&](const PluginEntry& p) {
    return p.index == plugin && p.is_controller();
  });
  if (!controller) return false;
  {
    std::lock_guard lock(mutex_);
    pending_.select_controller = plugin;
  }
  command_ready_.notify_all();
  return true;
}

bool Hub::request_telemetry(uint32_t every_ticks) {
  if (info_.link == "lockstep" || every_ticks < 1 || every_ticks > max_telemetry_every_ticks) return false;
  {
    std::lock_guard lock(mutex_);
    pending_.telemetry_every_ticks = every_ticks;
  }
  command_ready_.notify_all();
  return true;
}

LinkCounters Hub::link_counters() const {
  std::lock_guard lock(mutex_);
  return link_;
}

LiveState Hub::live() const {
  std::lock_guard lock(mutex_);
  return live_;
}

json Hub::hello_json() const {
  json plugins = json::array(), signals = json::array(), channels = json::array();
  for (const PluginEntry& p : info_.plugins)
    plugins.push_back({{"index", p.index}, {"role", p.role}, {"slot", p.slot}, {"id", p.id}});
  for (const Channel& s : info_.signals) signals.push_back({{"name", s.name}, {"unit", s.unit}});
  for (const Channel& c : info_.channels) channels.push_back({{"name", c.name}, {"unit", c.unit}});
  json hello = {{"type", "hello"}, {"board", info_.board}, {"scenario", info_.scenario},
                {"image_id", fmt_hex(info_.image_id)}, {"plugins", plugins}, {"signals", signals},
                {"channels", channels}, {"rate", info_.rate}, {"duration_s", info_.duration_s},
                {"flight_rate_hz", info_.flight_rate_hz}, {"link", info_.link},
                {"link_bytes_per_s", info_.link_bytes_per_s}};
  hello["start_at_tick"] = info_.start_at_tick ? json(*info_.start_at_tick) : json(nullptr);
  return hello;
}

std::string Hub::fmt_hex(uint32_t value) {
  static const char digits[] = "0123456789abcdef";
  std::string s(8, '0');
  for (int i = 7; i >= 0; --i, value >>= 4) s[std::size_t(i)] = digits[value & 15];
  return s;
}

json Hub::status_json(RateMemo& previous, uint64_t points_dropped) const {
  const Clock::time_point now = Clock::now();
  std::lock_guard lock(mutex_);
  const double dt_s = std::chrono::duration<double>(now - previous.at).count();
  const bool first = previous.at == Clock::time_point{};
  const double frames_per_s = first || dt_s <= 0 ? 0 : double(link_.frames - previous.frames) / dt_s;
  const double bytes_per_s = first || dt_s <= 0 ? 0 : double(link_.bytes - previous.bytes) / dt_s;
  previous = {link_.frames, link_.bytes, now};
  const double since_last_s =
      link_.frames ? std::chrono::duration<double>(now - link_.last_frame).count() : -1;
  json status = {
      {"type", "status"}, {"tick", live_.tick}, {"time_s", live_.time_s}, {"mode", live_.mode},
      {"state", live_.state}, {"held", live_.held}, {"started", live_.started},
      {"stop_requested", live_.stop_requested}, {"stop_acknowledged", live_.stop_acknowledged},
      {"stop_source", live_.stop_source}, {"stop_sends", live_.stop_sends},
      {"ended", live_.ended}, {"end_summary", live_.end_summary}, {"pacing_late", live_.pacing_late},
      {"link_state", live_.link_state}, {"lost_after_s", live_.lost_after_s}, {"link_losses", live_.link_losses},
      {"reconnects", live_.reconnects},
      {"telemetry", {{"every_ticks", live_.telemetry_every_ticks}, {"missed", live_.telemetry_missed},
                     {"frame_bytes", live_.telemetry_frame_bytes}}},
      {"link", {{"frames", link_.frames}, {"bytes", link_.bytes}, {"frames_per_s", frames_per_s},
                {"bytes_per_s", bytes_per_s}, {"rejected", link_.rejected}, {"invalid", link_.invalid},
                {"acks", link_.acks}, {"ack_round_trip_ms", link_.last_ack_round_trip_ms},
                {"since_last_frame_s", since_last_s}, {"points_dropped", points_dropped}}}};
  status["stop_sent_before_tick"] =
      live_.stop_sent_before_tick ? json(*live_.stop_sent_before_tick) : json(nullptr);
  status["start_sent_before_tick"] =
      live_.start_sent_before_tick ? json(*live_.start_sent_before_tick) : json(nullptr);
  status["active_controller"] = live_.active_controller ? json(*live_.active_controller) : json(nullptr);
  return status;
}

SampleRing::Read Hub::samples(uint64_t from, std::size_t max_rows, std::vector<double>& out) const {
  std::lock_guard lock(mutex_);
  return ring_.read(from, max_rows, out);
}

uint64_t Hub::texts(uint64_t from, json& out) const {
  std::lock_guard lock(mutex_);
  for (const TextMessage& t : texts_)
    if (t.sequence >= from)
      out.push_back({{"level", t.level}, {"who", t.who}, {"text", t.text}, {"time_s", t.time_s}});
  return next_text_;
}

}  // namespace gnc::station
