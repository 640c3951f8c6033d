#include "station/events_file.hpp"

#include <nlohmann/json.hpp>

#include "common/text_file.hpp"

namespace gnc::station {

using nlohmann::json;

namespace {
template <class T>
json or_null(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}
}  // namespace

void write_events_file(const std::filesystem::path& file, const StationEvents& events,
                       const LiveState& live, const LinkCounters& link, const BoardInfo& info) {
  const json j = {
      {"schema_version", 1},
      {"board", info.board},
      {"rate", info.rate},
      {"scripted_start_at_tick", or_null(info.start_at_tick)},
      {"start_sent_before_tick", or_null(events.start_sent_before_tick)},
      {"stop",
       {{"source", events.stop_source},
        {"sent_before_tick", or_null(events.stop_sent_before_tick)},
        {"sent_after_time_s", or_null(events.stop_sent_at_s)},
        {"sends", events.stop_sends},
        {"acknowledged", events.stop_acknowledged},
        {"acknowledged_before_tick", or_null(events.stop_acknowledged_before_tick)}}},
      {"controller", or_null(events.controller_slot)},
      {"pacing_late", live.pacing_late},
      {"last_tick", live.tick},
      {"last_state", live.state},
      {"link",
       {{"to", info.link},
        {"frames", link.frames},
        {"bytes", link.bytes},
        {"rejected", link.rejected},
        {"invalid", link.invalid},
        {"acks", link.acks},
        {"losses", live.link_losses},
        {"reconnects", live.reconnects},
        {"telemetry_every_ticks", live.telemetry_every_ticks},
        {"telemetry_missed", live.telemetry_missed}}}};
  write_text_file(file, j.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
}

}  // namespace gnc::station
