#include "sim/rotation.hpp"

#include <cmath>
#include <numbers>

namespace gnc::sim {

EulerTrig euler_trig(double phi_rad, double theta_rad, double psi_rad) {
  return {{std::sin(phi_rad), std::sin(theta_rad), std::sin(psi_rad)},
          {std::cos(phi_rad), std::cos(theta_rad), std::cos(psi_rad)}};
}

namespace {

// Where the Taylor series below are exact to 6e-18 (rotation.hpp).
constexpr double small_step_rad = 0.05;

// Horner form with the reciprocals folded in: multiplications, no divisions.
double sin_small(double d) {
  const double d2 = d * d;
  return d * (1 - d2 * (1.0 / 6) * (1 - d2 * (1.0 / 20) * (1 - d2 * (1.0 / 42))));
}
double cos_small(double d) {
  const double d2 = d * d;
  return 1 - d2 * 0.5 * (1 - d2 * (1.0 / 12) * (1 - d2 * (1.0 / 30) * (1 - d2 * (1.0 / 56))));
}

}  // namespace

EulerTrig shifted(const EulerTrig& a, const double d[3]) {
  double sd[3], cd[3];
  if (std::abs(d[0]) <= small_step_rad && std::abs(d[1]) <= small_step_rad &&
      std::abs(d[2]) <= small_step_rad) {
    // An integration step's increments: one test for the three, and no branch in the loop, so
    // the angles run side by side in SIMD lanes.
    for (int i = 0; i < 3; ++i) {
      sd[i] = sin_small(d[i]);
      cd[i] = cos_small(d[i]);
    }
  } else {
    for (int i = 0; i < 3; ++i) {
      const bool small = std::abs(d[i]) <= small_step_rad;
      sd[i] = small ? sin_small(d[i]) : std::sin(d[i]);
      cd[i] = small ? cos_small(d[i]) : std::cos(d[i]);
    }
  }
  EulerTrig t;
  for (int i = 0; i < 3; ++i) {
    t.s[i] = a.s[i] * cd[i] + a.c[i] * sd[i];
    t.c[i] = a.c[i] * cd[i] - a.s[i] * sd[i];
  }
  return t;
}

Eigen::Matrix3d rotation_BI(double phi_rad, double theta_rad, double psi_rad) {
  return rotation_BI(euler_trig(phi_rad, theta_rad, psi_rad));
}

// Rx(phi) Ry(theta) Rz(psi) multiplied out by hand: no matrix products.
Eigen::Matrix3d rotation_BI(const EulerTrig& trig) {
  const double sphi = trig.s[0], cphi = trig.c[0];
  const double stheta = trig.s[1], ctheta = trig.c[1];
  const double spsi = trig.s[2], cpsi = trig.c[2];
  Eigen::Matrix3d R_BI;
  R_BI << ctheta * cpsi, ctheta * spsi, -stheta,
          sphi * stheta * cpsi - cphi * spsi, sphi * stheta * spsi + cphi * cpsi, sphi * ctheta,
          cphi * stheta * cpsi + sphi * spsi, cphi * stheta * spsi - sphi * cpsi, cphi * ctheta;
  return R_BI;
}

// Singular at theta = +-pi/2 (gimbal lock of the yaw-pitch-roll sequence).
Eigen::Matrix3d euler_rates_from_body_rates(double phi_rad, double theta_rad) {
  const double sphi = std::sin(phi_rad), cphi = std::cos(phi_rad);
  const double ctheta = std::cos(theta_rad), ttheta = std::tan(theta_rad);
  Eigen::Matrix3d E;
  E << 1.0, sphi * ttheta, cphi * ttheta,
       0.0, cphi, -sphi,
       0.0, sphi / ctheta, cphi / ctheta;
  return E;
}

double wrap_angle(double angle_rad) {
  constexpr double pi = std::numbers::pi;
  // remainder() is exact and lands in [-pi, pi]; only -pi itself needs moving to the open end.
  // It returns an angle already in [-pi, pi] as it is (quotient 0, the tie at +-pi going to the
  // even 0), so those skip the libm call.
  const double wrapped =
      std::abs(angle_rad) <= pi ? angle_rad : std::remainder(angle_rad, 2.0 * pi);
  return wrapped <= -pi ? wrapped + 2.0 * pi : wrapped;
}

}  // namespace gnc::sim
