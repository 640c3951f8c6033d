#include "core/supervisor.hpp"

#include <cmath>

namespace gnc::flight {

const char* mode_name(Mode mode) {
  switch (mode) {
    case Mode::calibrating: return "calibrating";
    case Mode::flying: return "flying";
    case Mode::recovery: return "recovery";
    case Mode::shutdown: return "shutdown";
  }
  return "?";
}

Mode Supervisor::next(Mode mode, const gnc_state& s, uint32_t missed_ticks) const {
  if (mode == Mode::shutdown || mode == Mode::calibrating) return mode;
  if (missed_ticks >= config_.max_missed_ticks) return Mode::shutdown;
  if (!config_.linear_range_restriction) return mode;
  const float tilt = std::fmax(std::fabs(s.euler_rad[0]), std::fabs(s.euler_rad[1]));
  if (tilt >= config_.shutdown_rad) return Mode::shutdown;
  if (mode == Mode::flying) return tilt >= config_.recovery_rad ? Mode::recovery : Mode::flying;
  const bool calm = std::fabs(s.omega_B_rad_s[0]) < config_.resume_rate_rad_s &&
                    std::fabs(s.omega_B_rad_s[1]) < config_.resume_rate_rad_s;
  return tilt <= config_.resume_rad && calm ? Mode::flying : Mode::recovery;
}

gnc_state Supervisor::hold_reference(const gnc_state& at_entry) {
  gnc_state r{};
  for (int i = 0; i < 3; ++i) r.pos_I_m[i] = at_entry.pos_I_m[i];
  r.euler_rad[2] = at_entry.euler_rad[2];  // level, keeping the heading
  return r;
}

}  // namespace gnc::flight
