#include "sim/actuators.hpp"

#include <cmath>

namespace gnc::sim {

Wrench wrench_from_motors(const Vehicle& v, const std::array<double, 4>& t) {
  Wrench w;
  w.thrust_N = t[0] + t[1] + t[2] + t[3];
  w.moment_B_N_m = {v.arm_x_m[0] * t[0] - v.arm_x_m[1] * t[1] - v.arm_x_m[2] * t[2] +
                        v.arm_x_m[3] * t[3],
                    v.arm_y_m[0] * t[0] + v.arm_y_m[1] * t[1] - v.arm_y_m[2] * t[2] -
                        v.arm_y_m[3] * t[3],
                    // each rotor's reaction torque (vehicle.hpp); with the thesis's spins exactly
                    // c (T1 - T2 + T3 - T4), its (4.22): s t is exact for s = +-1
                    v.yaw_coeff_m * (v.yaw_sign(0) * t[0] + v.yaw_sign(1) * t[1] +
                                     v.yaw_sign(2) * t[2] + v.yaw_sign(3) * t[3])};
  return w;
}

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

}  // namespace gnc::sim
