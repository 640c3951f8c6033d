#include "sim/rotation.hpp"

#include <cmath>
#include <numbers>

namespace gnc::sim {

EulerTrig euler_trig(double phi_rad, double theta_rad, double psi_rad) {
  return {{std::sin(phi_rad), std::sin(theta_rad), std::sin(psi_rad)},
          {std::cos(phi_rad), std::cos(theta_rad), std::cos(psi_rad)}};
}

EulerTrig shifted(const EulerTrig& a, const double d[3]) {
  EulerTrig t;
  for (int i = 0; i < 3; ++i) {
    double sd, cd;
    if (std::abs(d[i]) <= 0.05) {
      const double d2 = d[i] * d[i];
      // Horner form with the reciprocals folded in: multiplications, no divisions.
      sd = d[i] * (1 - d2 * (1.0 / 6) * (1 - d2 * (1.0 / 20) * (1 - d2 * (1.0 / 42))));
      cd = 1 - d2 * 0.5 * (1 - d2 * (1.0 / 12) * (1 - d2 * (1.0 / 30) * (1 - d2 * (1.0 / 56))));
    } else {
      sd = std::sin(d[i]);
      cd = std::cos(d[i]);
    }
    t.s[i] = a.s[i] * cd + a.c[i] * sd;
    t.c[i] = a.c[i] * cd - a.s[i] * sd;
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
