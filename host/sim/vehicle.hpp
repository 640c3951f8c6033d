// The physical vehicle the simulator flies (immutable once loaded). Double precision: this is the
// simulator's truth; plugins receive the float gnc_vehicle made from it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>

#include "gnclab/plugin_api.h"

namespace gnc::sim {

// A rotor's direction of rotation seen from above (from -z, looking down the z-down axis).
enum class Spin { cw, ccw };

// The yaw torque a rotor's drag puts on the airframe is the reaction to its spin: a rotor
// turning clockwise seen from above (angular velocity along +z_B) drags the airframe
// counter-clockwise seen from above, a negative yaw moment in the z-down body frame. So
// tau_psi = c * sum_i sign_i T_i with sign -1 for cw, +1 for ccw.
constexpr double yaw_sign(Spin spin) { return spin == Spin::ccw ? 1.0 : -1.0; }

// The spins for which the thesis's equation (4.22), tau_psi = c (T1 - T2 + T3 - T4), is the
// physics: M1 and M3 counter-clockwise seen from above, M2 and M4 clockwise. The thesis's text
// says "M1 and M3 clockwise": true seen from below, and opposite to its equation seen from above.
inline constexpr std::array<Spin, 4> thesis_equation_spin = {Spin::ccw, Spin::cw, Spin::ccw, Spin::cw};

struct Vehicle {
  std::string name;
  double mass_kg = 0;
  Eigen::Matrix3d inertia_kg_m2 = Eigen::Matrix3d::Zero();  // body axes
  std::array<double, 4> arm_x_m{};       // L_xi: distance of motor i from the body x axis
  std::array<double, 4> arm_y_m{};       // L_yi: distance of motor i from the body y axis
  double yaw_coeff_m = 0;                // c: rotor drag torque = c * thrust
  double gravity_m_s2 = 9.81;
  std::array<double, 4> max_thrust_N{};  // per-motor saturation
  double idle_thrust_N = 0;              // per-motor floor while armed
  std::array<Spin, 4> spin = thesis_equation_spin;  // per motor, seen from above

  double yaw_sign(int motor) const { return sim::yaw_sign(spin[motor]); }

  double hover_thrust_N() const { return mass_kg * gravity_m_s2; }
  // No products of inertia: the body axes are principal axes.
  bool principal_axes() const {
    const Eigen::Matrix3d& I = inertia_kg_m2;
    return I(0, 1) == 0 && I(0, 2) == 0 && I(1, 0) == 0 && I(1, 2) == 0 && I(2, 0) == 0 && I(2, 1) == 0;
  }
};

// Presets from the thesis digest (section 4), with the choices the digest leaves open
// documented at their definition.
Vehicle thesis_quad();
Vehicle rolling_spider();

// The float view handed to plugins.
gnc_vehicle to_abi(const Vehicle& vehicle, double flight_rate_hz);

}  // namespace gnc::sim
