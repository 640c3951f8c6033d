// The motors as the simulator models them: an optional first-order lag from commanded to
// produced thrust, and the wrench the four rotors apply to the body (digest section 3).
#pragma once

#include <array>

#include "sim/dynamics.hpp"

namespace gnc::sim {

// Body wrench of the four motor thrusts: T = sum, tau = M rows 2-4 (double precision truth), the
// yaw row from each motor's spin (Vehicle::spin).
// Inline: the simulator calls it up to three times a step (the RK4 stages of lagging motors).
inline Wrench wrench_from_motors(const Vehicle& v, const std::array<double, 4>& t) {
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

// First-order motor lag, T_dot = (T_cmd - T) / tau, advanced exactly for a held command.
// A time constant of 0 makes the produced thrust follow the command at once.
class MotorLag {
 public:
  explicit MotorLag(double time_constant_s) : time_constant_s_(time_constant_s) {}
  bool lags() const { return time_constant_s_ > 0; }
  void reset(const std::array<double, 4>& thrust_N) { thrust_N_ = thrust_N; }
  const std::array<double, 4>& thrust_N() const { return thrust_N_; }
  void advance(const std::array<double, 4>& command_N, double dt_s);

  // The thrust dt_s / 2 and dt_s from now under the held command (exact, as advance), for the
  // RK4 stages of the step; one exp for both (e^-dt/tau = (e^-dt/2tau)^2). Only when lags().
  struct Stages {
    std::array<double, 4> middle_N, end_N;
  };
  Stages stages(const std::array<double, 4>& command_N, double dt_s) const;

 private:
  double time_constant_s_;
  std::array<double, 4> thrust_N_{};
};

}  // namespace gnc::sim
