#include "sim/actuators.hpp"

#include <cmath>

namespace gnc::sim {

void MotorLag::advance(const std::array<double, 4>& command_N, double dt_s) {
  if (time_constant_s_ <= 0) {
    thrust_N_ = command_N;
    return;
  }
  // The flight tick's zero step (the motors taking a new command) moves a lagging motor
  // nowhere: exp(-0) = 1 says so too, at the price of a libm call.
  if (dt_s == 0) return;
  const double blend = 1.0 - std::exp(-dt_s / time_constant_s_);
  for (int i = 0; i < 4; ++i) thrust_N_[i] += blend * (command_N[i] - thrust_N_[i]);
}

MotorLag::Stages MotorLag::stages(const std::array<double, 4>& command_N, double dt_s) const {
  const double decay_half = std::exp(-0.5 * dt_s / time_constant_s_);
  const double blend_half = 1.0 - decay_half, blend_full = 1.0 - decay_half * decay_half;
  Stages s;
  for (int i = 0; i < 4; ++i) {
    const double gap_N = command_N[i] - thrust_N_[i];
    s.middle_N[i] = thrust_N_[i] + blend_half * gap_N;
    s.end_N[i] = thrust_N_[i] + blend_full * gap_N;
  }
  return s;
}

}  // namespace gnc::sim
