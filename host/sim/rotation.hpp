// Frames and attitude kinematics (digest section 2). R_BI maps inertial vectors into the body
// frame: R_BI = Rx(phi) Ry(theta) Rz(psi); R_IB = R_BI^T.
#pragma once

#include <Eigen/Core>

namespace gnc::sim {

// sin and cos of the Euler angles [phi, theta, psi].
struct EulerTrig {
  double s[3], c[3];
};
EulerTrig euler_trig(double phi_rad, double theta_rad, double psi_rad);

// The trig of the angles a + d from that of a, by the angle-addition formulas: for the small
// increments of an integration step (|d| <= 0.05 rad, where the Taylor series of sin d and cos d
// to d^7 and d^8 are exact to 6e-18) three times cheaper than a sincos; larger d take the
// library's.
EulerTrig shifted(const EulerTrig& a, const double d[3]);

Eigen::Matrix3d rotation_BI(double phi_rad, double theta_rad, double psi_rad);
Eigen::Matrix3d rotation_BI(const EulerTrig& trig);

// Maps body rates [p q r] to Euler angle rates [phi_dot theta_dot psi_dot].
Eigen::Matrix3d euler_rates_from_body_rates(double phi_rad, double theta_rad);

// Wraps an angle to (-pi, pi].
double wrap_angle(double angle_rad);

}  // namespace gnc::sim
