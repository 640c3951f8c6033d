// Angle helpers shared by the built-in plugins (float, header-only, firmware-safe).
#pragma once

#include <cmath>

namespace gnc::lib {

inline constexpr float pi = 3.14159265358979f;

// Wraps to (-pi, pi], the range of every Euler angle crossing the ABI, so that a yaw error
// from 179 deg to -179 deg is -2 deg, not 358 deg.
inline float wrap_pi(float angle_rad) {
  // remainder() returns an angle in [-pi, pi] as it is (quotient 0, the tie at +-pi going to
  // the even 0): most angles never pay for the libm call.
  const float wrapped =
      std::fabs(angle_rad) <= pi ? angle_rad : std::remainder(angle_rad, 2.0f * pi);  // [-pi, pi]
  return wrapped <= -pi ? wrapped + 2.0f * pi : wrapped;
}

}  // namespace gnc::lib
