// Absolute attitude from the accelerometer and magnetometer, and the complementary blend with
// the gyro integral (digest section 6), in our conventions (digest section 2). Float,
// header-only, firmware-safe.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>

#include "lib/angle.hpp"

namespace gnc::lib::nav {

// Below this specific force (0.1 g) the accelerometer no longer sees gravity's direction:
// free fall, or a throttle cut. The filters then run on the gyro alone.
inline constexpr float free_fall_m_s2 = 0.981f;

// At rest f_B = R_BI [0, 0, -g] = -g [-sin theta, sin phi cos theta, cos phi cos theta], so
// roll = atan2(-f_y, -f_z): the digest's atan(a_y / a_z) over all four quadrants. Undefined
// when f_y and f_z vanish (free fall, or pitched +-90 deg).
inline std::optional<float> accel_roll(const Eigen::Vector3f& specific_force_B_m_s2) {
  const float fy = specific_force_B_m_s2.y(), fz = specific_force_B_m_s2.z();
  if (std::sqrt(fy * fy + fz * fz) < free_fall_m_s2) return std::nullopt;
  return std::atan2(-fy, -fz);
}

// pitch = atan2(f_x, sqrt(f_y^2 + f_z^2)). The digest's atan(-a_x / sqrt(a_y^2 + a_z^2)) has
// the opposite sign because its accelerometer reads +g level where ours reads the specific
// force (-g on z).
inline std::optional<float> accel_pitch(const Eigen::Vector3f& specific_force_B_m_s2) {
  const float f = specific_force_B_m_s2.norm();
  if (f < free_fall_m_s2) return std::nullopt;
  const float fx = specific_force_B_m_s2.x(), fy = specific_force_B_m_s2.y();
  const float fz = specific_force_B_m_s2.z();
  return std::atan2(fx, std::sqrt(fy * fy + fz * fz));
}

// Tilt-compensated heading: m_h = Ry(theta)^T Rx(phi)^T m_B = Rz(psi) m_I. With the field
// m_I = B [cos d, sin d, .] (d: declination, from inertial x towards y) m_h = B [cos(psi - d),
// -sin(psi - d), .], so psi = atan2(-m_h_y, m_h_x) + d (the digest's atan2(-My, Mx)). The
// field is normalised first; undefined without a horizontal component (zero field, or at a
// magnetic pole).
inline std::optional<float> mag_heading(const Eigen::Vector3f& mag_B, float phi_rad,
                                        float theta_rad, float declination_rad) {
  constexpr float min_horizontal = 1e-2f;  // of the unit field: ~0.6 deg from vertical
  const float norm = mag_B.norm();
  if (!(norm > 0.0f)) return std::nullopt;
  const Eigen::Vector3f m = mag_B / norm;
  const float sphi = std::sin(phi_rad), cphi = std::cos(phi_rad);
  const float stheta = std::sin(theta_rad), ctheta = std::cos(theta_rad);
  const float east = m.z() * sphi - m.y() * cphi;  // -m_h_y
  const float north = m.x() * ctheta + (m.y() * sphi + m.z() * cphi) * stheta;
  if (std::sqrt(north * north + east * east) < min_horizontal) return std::nullopt;
  return wrap_pi(std::atan2(east, north) + declination_rad);
}

// angle = a (angle + rate dt) + (1 - a) angle_abs, written on the wrapped difference so that a
// yaw of 179 deg blended with 181 deg (= -179 deg) moves through 180 deg, not through 0.
inline float complementary_blend(float predicted_rad, float absolute_rad, float a) {
  return wrap_pi(predicted_rad + (1.0f - a) * wrap_pi(absolute_rad - predicted_rad));
}

// The a of a cut-off omega_c: backward Euler on the continuous complementary filter
// angle' = rate + omega_c (angle_abs - angle) over the interval dt a correction covers gives
// exactly the blend above with a = 1 / (1 + omega_c dt), the low-pass a = tau / (tau + dt)
// with tau = 1 / omega_c. dt is the time since the previous absolute sample, not the flight
// tick, when the absolute sensor is slower than the flight loop.
inline float alpha_from_cutoff(float omega_c_rad_s, float dt_s) {
  return 1.0f / (1.0f + omega_c_rad_s * dt_s);
}

}  // namespace gnc::lib::nav
