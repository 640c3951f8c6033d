// A board as the page shows it: its hello as BoardInfo, and its numbers as sample rows.
//
// What one sample row on the page holds, in order (page.js and the tests name the channels so):
// time_s, tick, mode, state, truth (12), estimate (12), reference (12), command (4), motor
// thrusts (4), ESC pulses (4), then each debug signal. A lockstep board's row has the truth; a
// free-running board's (its telemetry) has NaN there and for the signals it did not send.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/link/messages.hpp"
#include "firmware/board_link.hpp"
#include "station/hub.hpp"

namespace gnc::station {

std::vector<Channel> sample_channels(const std::vector<Channel>& signals);

// The board's hello and lists as the page shows them (board, scenario, image, plugins, signals,
// channels, flight rate); the caller adds the flight's settings.
BoardInfo board_info(const firmware::BoardIdentity& id, std::string board_name);
const char* role_name(link::Role role);
// The plugin index of the controller in `slot` ("controller", "recovery_controller"): what
// --controller SLOT selects. Throws gnc::Error naming the board's controller slots when none is
// there.
unsigned controller_index(const BoardInfo& info, const std::string& slot);
// A board's text for a terminal: control characters (an escape sequence from a hostile or
// broken board) shown as '?'. (The page shows text as text: no need there.)
std::string printable(std::string_view board_text);
const char* level_name(int level);  // a text frame's level: "info", "warning", "error"

// A free-running board's telemetry frame as a row of sample_channels(`signal_count` signals).
void telemetry_row(const link::Telemetry& t, double rate_hz, std::size_t signal_count, double* row);

// The 12 numbers of a state, in the channels' order; advances `row`.
void put_state(double*& row, const gnc_state& s);

}  // namespace gnc::station
