// The motors as the simulator models them: an optional first-order lag from commanded to
// produced thrust, and the wrench the four rotors apply to the body (digest section 3).
#pragma once

#include <array>

#include "sim/dynamics.hpp"

namespace gnc::sim {

// Body wrench of the four motor thrusts: T = sum, tau = M rows 2-4 (double precision truth), the
// yaw row from each motor's spin (Vehicle::spin).
Wrench wrench_from_motors(const Vehicle& vehicle, const std::array<double, 4>& thrust_N);

// First-order motor lag, T_dot = (T_cmd - T) / tau, advanced exactly for a held command.
// A time constant of 0 makes the produced thrust follow the command at once.
class MotorLag {
 public:
  explicit MotorLag(double time_constant_s) : time_constant_s_(time_constant_s) {}
  void reset(const std::array<double, 4>& thrust_N) { thrust_N_ = thrust_N; }
  const std::array<double, 4>& thrust_N() const { return thrust_N_; }
  void advance(const std::array<double, 4>& command_N, double dt_s);

 private:
  double time_constant_s_;
  std::array<double, 4> thrust_N_{};
};

}  // namespace gnc::sim
