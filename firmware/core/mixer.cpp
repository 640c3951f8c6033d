#include "core/mixer.hpp"

#include <Eigen/LU>
#include <cmath>

namespace gnc::flight {

Mixer::Mixer(const gnc_vehicle& v) : idle_N_(v.idle_thrust_N) {
  Eigen::Matrix4d m;
  const double c = double(v.yaw_coeff_m);
  double yaw_sign[4];  // the drag torque opposes the spin: a clockwise rotor yaws the airframe -
  for (int i = 0; i < 4; ++i) yaw_sign[i] = -double(v.rotor_spin[i]);
  const float* lx = v.arm_x_m;
  const float* ly = v.arm_y_m;
  m << 1, 1, 1, 1,
      lx[0], -lx[1], -lx[2], lx[3],
      ly[0], ly[1], -ly[2], -ly[3],
      c * yaw_sign[0], c * yaw_sign[1], c * yaw_sign[2], c * yaw_sign[3];
  Eigen::FullPivLU<Eigen::Matrix4d> lu(m);
  ok_ = lu.isInvertible();
  const Eigen::Matrix4d inverse = ok_ ? Eigen::Matrix4d(lu.inverse()) : Eigen::Matrix4d::Zero();
  for (int r = 0; r < 4; ++r) {
    max_N_[r] = v.max_thrust_N[r];
    for (int col = 0; col < 4; ++col) {
      mix_[r][col] = float(m(r, col));
      unmix_[r][col] = float(inverse(r, col));
    }
  }
}

void Mixer::motors_from_wrench(const float wrench[4], float motor_thrust_N[4]) const {
  for (int i = 0; i < 4; ++i)
    motor_thrust_N[i] = unmix_[i][0] * wrench[0] + unmix_[i][1] * wrench[1] +
                        unmix_[i][2] * wrench[2] + unmix_[i][3] * wrench[3];
}

void Mixer::wrench_from_motors(const float motor_thrust_N[4], float wrench[4]) const {
  for (int i = 0; i < 4; ++i)
    wrench[i] = mix_[i][0] * motor_thrust_N[0] + mix_[i][1] * motor_thrust_N[1] +
                mix_[i][2] * motor_thrust_N[2] + mix_[i][3] * motor_thrust_N[3];
}

bool Mixer::saturate(float motor_thrust_N[4]) const {
  bool clipped = false;
  for (int i = 0; i < 4; ++i) {
    const float limited = std::fmin(std::fmax(motor_thrust_N[i], idle_N_), max_N_[i]);
    clipped |= limited != motor_thrust_N[i];
    motor_thrust_N[i] = limited;
  }
  return clipped;
}

}  // namespace gnc::flight
