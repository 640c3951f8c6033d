// Motor mixing (digest section 3): wrench u = [T, tau_phi, tau_theta, tau_psi] = M [T1..T4] with
// rows [1 1 1 1], [L_x1 -L_x2 -L_x3 L_x4], [L_y1 L_y2 -L_y3 -L_y4], [c s1, c s2, c s3, c s4]:
// s_i the yaw sign of motor i's spin, +1 counter-clockwise seen from above, -1 clockwise (the
// reaction torque of its drag, see host/sim/vehicle.hpp): s_i = -gnc_vehicle.rotor_spin[i].
// The thesis's [c -c c -c] (its 4.22) is s = {+1, -1, +1, -1}. The mixer applies M^-1 to a command and optionally clips each motor
// to [idle, max].
#pragma once

#include "gnclab/plugin_api.h"

namespace gnc::flight {

class Mixer {
 public:
  // Precomputes M^-1 (in double, once). An invalid geometry (singular M) leaves ok() false.
  // The spins come from vehicle.rotor_spin (ABI 1.1).
  explicit Mixer(const gnc_vehicle& vehicle);
  bool ok() const { return ok_; }

  // Per-motor thrusts for a wrench, unclipped.
  void motors_from_wrench(const float wrench[4], float motor_thrust_N[4]) const;
  // The wrench the motors produce: M * thrusts.
  void wrench_from_motors(const float motor_thrust_N[4], float wrench[4]) const;
  // Clips each motor to [idle, max]; returns true when any motor was clipped.
  bool saturate(float motor_thrust_N[4]) const;

 private:
  float mix_[4][4];      // M
  float unmix_[4][4];    // M^-1
  float idle_N_;
  float max_N_[4];
  bool ok_ = false;
};

}  // namespace gnc::flight
