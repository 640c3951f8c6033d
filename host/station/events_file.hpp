// station.json beside a station run's log: what the station sent and when (the start, the
// emergency stop: the flight tick it preceded, how often it went out, whether the board
// acknowledged it), the link's counters and the pacing. Format: schema_version 1 (the "link"
// object added: how the station reached the board, its frames, errors, losses, reconnections
// and the telemetry's decimation and missed frames).
#pragma once

#include <filesystem>

#include "station/hub.hpp"
#include "station/station_board.hpp"

namespace gnc::station {

// Throws gnc::Error when the file cannot be written.
void write_events_file(const std::filesystem::path& file, const StationEvents& events,
                       const LiveState& live, const LinkCounters& link, const BoardInfo& info);

}  // namespace gnc::station
