#include "station/board_view.hpp"

#include <fmt/format.h>

#include "common/error.hpp"
#include <limits>
#include <string_view>

namespace gnc::station {

std::vector<Channel> sample_channels(const std::vector<Channel>& signals) {
  std::vector<Channel> c = {{"time_s", "s"}, {"tick", ""}, {"mode", ""}, {"state", ""}};
  const char* state[] = {"x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "p", "q", "r"};
  const char* unit[] = {"m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"};
  for (const char* group : {"truth", "estimate", "reference"})
    for (int i = 0; i < 12; ++i) c.push_back({fmt::format("{}.{}", group, state[i]), unit[i]});
  for (const char* w : {"command.thrust_N", "command.tau_phi_N_m", "command.tau_theta_N_m", "command.tau_psi_N_m"})
    c.push_back({w, std::string_view(w).ends_with("_N") ? "N" : "N m"});
  for (int i = 1; i <= 4; ++i) c.push_back({fmt::format("motor{}.thrust_N", i), "N"});
  for (int i = 1; i <= 4; ++i) c.push_back({fmt::format("motor{}.pulse_us", i), "us"});
  for (const Channel& s : signals) c.push_back({"signal." + s.name, s.unit});
  return c;
}

const char* role_name(link::Role role) {
  switch (role) {
    case link::Role::guidance: return "guidance";
    case link::Role::navigation: return "navigation";
    case link::Role::controller: return "controller";
    case link::Role::recovery_controller: return "recovery_controller";
  }
  return "unknown";
}

std::string printable(std::string_view text) {
  std::string out(text);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return out;
}

unsigned controller_index(const BoardInfo& info, const std::string& slot) {
  std::string slots;
  for (const PluginEntry& p : info.plugins) {
    if (!p.is_controller()) continue;
    if (p.slot == slot) return p.index;
    slots += fmt::format("{}'{}'", slots.empty() ? "" : " and ", p.slot);
  }
  throw Error(fmt::format("--controller '{}': the image has no controller in that slot; its controllers are in {}",
                          slot, slots));
}

const char* level_name(int level) {
  return level >= GNC_LOG_ERROR ? "error" : level >= GNC_LOG_WARNING ? "warning" : "info";
}

BoardInfo board_info(const firmware::BoardIdentity& id, std::string board_name) {
  BoardInfo info;
  info.board = std::move(board_name);
  info.scenario = id.hello.scenario;
  info.image_id = id.hello.image_id;
  for (const link::PluginInfo& p : id.plugins) info.plugins.push_back({p.index, role_name(p.role), p.slot, p.id});
  for (std::size_t s = 0; s < id.signal_names.size(); ++s) info.signals.push_back({id.signal_names[s], id.signal_units[s]});
  info.channels = sample_channels(info.signals);
  info.flight_rate_hz = id.hello.rate_hz;
  return info;
}

void put_state(double*& r, const gnc_state& s) {
  for (float v : s.pos_I_m) *r++ = v;
  for (float v : s.euler_rad) *r++ = v;
  for (float v : s.vel_I_m_s) *r++ = v;
  for (float v : s.omega_B_rad_s) *r++ = v;
}

void telemetry_row(const link::Telemetry& t, double rate_hz, std::size_t signal_count, double* r) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  *r++ = double(t.tick) / rate_hz;  // the tick's instant, as the recording has it
  *r++ = t.tick;
  *r++ = double(int(t.mode));
  *r++ = double(int(t.state));
  for (int i = 0; i < 12; ++i) *r++ = nan;  // the truth: a free-running board has none
  put_state(r, t.estimate);
  put_state(r, t.reference);
  for (float v : t.wrench) *r++ = v;
  for (float v : t.motor_thrust_N) *r++ = v;
  for (uint16_t v : t.pulse_us) *r++ = v;
  std::size_t k = 0;
  for (std::size_t s = 0; s < signal_count; ++s) *r++ = s < 64 && (t.signal_mask >> s & 1) ? t.signals[k++] : nan;
}

}  // namespace gnc::station
