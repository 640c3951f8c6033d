#include "sim/dynamics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>

namespace gnc::sim {

EulerTrig euler_trig(const State& x) { return euler_trig(x[PHI], x[THETA], x[PSI]); }

namespace {

// omega_dot = I^-1 (tau - omega x I omega). Out of line: the principal-axes path, the one every
// shipped vehicle takes, stays as lean as before.
[[gnu::noinline]] Eigen::Vector3d body_rates_dot_general(const Eigen::Matrix3d& inertia_kg_m2,
                                                         const Eigen::Vector3d& omega_B_rad_s,
                                                         const Eigen::Vector3d& moment_B_N_m) {
  const Eigen::Vector3d H_B = inertia_kg_m2 * omega_B_rad_s;
  return inertia_kg_m2.llt().solve(moment_B_N_m - omega_B_rad_s.cross(H_B));
}

// Digest section 3; with products of inertia (a full matrix in the scenario) Euler's equations
// in their general form, omega_dot = I^-1 (tau - omega x I omega), which on principal axes
// (the thesis's model and both presets) is the digest's per-axis form. `PrincipalAxes` is the
// vehicle's, dispatched once per step: the principal-axes code is the digest's, nothing more.
template <bool PrincipalAxes>
State nonlinear_derivative(const Vehicle& vehicle, const State& x, const EulerTrig& trig,
                           const Wrench& u) {
  const double sphi = trig.s[0], cphi = trig.c[0];
  const double stheta = trig.s[1], ctheta = trig.c[1];
  const double spsi = trig.s[2], cpsi = trig.c[2];
  const double thrust_per_mass_m_s2 = u.thrust_N / vehicle.mass_kg;
  const double Ixx = vehicle.inertia_kg_m2(0, 0);
  const double Iyy = vehicle.inertia_kg_m2(1, 1);
  const double Izz = vehicle.inertia_kg_m2(2, 2);
  const double p = x[P], q = x[Q], r = x[R];

  State dx;
  dx.segment<3>(X) = x.segment<3>(VX);
  dx[PHI] = p + (q * sphi + r * cphi) * stheta / ctheta;
  dx[THETA] = q * cphi - r * sphi;
  dx[PSI] = (q * sphi + r * cphi) / ctheta;
  dx[VX] = -thrust_per_mass_m_s2 * (sphi * spsi + cphi * cpsi * stheta);
  dx[VY] = -thrust_per_mass_m_s2 * (cphi * spsi * stheta - cpsi * sphi);
  dx[VZ] = vehicle.gravity_m_s2 - thrust_per_mass_m_s2 * cphi * ctheta;
  dx.segment<3>(VX) += u.external_force_I_N / vehicle.mass_kg;
  if constexpr (PrincipalAxes) {
    dx[P] = (u.moment_B_N_m[0] + (Iyy - Izz) * q * r) / Ixx;
    dx[Q] = (u.moment_B_N_m[1] + (Izz - Ixx) * p * r) / Iyy;
    dx[R] = (u.moment_B_N_m[2] + (Ixx - Iyy) * p * q) / Izz;
  } else {
    dx.segment<3>(P) = body_rates_dot_general(vehicle.inertia_kg_m2, x.segment<3>(P), u.moment_B_N_m);
  }
  return dx;
}

// At hover omega = 0: no gyroscopic term, omega_dot = I^-1 tau. Constant over a step (the
// wrench is held), so worked out once per step, not per stage.
Eigen::Vector3d hover_body_rates_dot(const Vehicle& vehicle, const Eigen::Vector3d& moment_B_N_m) {
  if (vehicle.principal_axes()) return moment_B_N_m.cwiseQuotient(vehicle.inertia_kg_m2.diagonal());
  return vehicle.inertia_kg_m2.llt().solve(moment_B_N_m);
}

// Hover linearisation (digest section 3): the state is the deviation from trim, thrust enters as
// its deviation from m g, more thrust accelerates up (negative z_ddot). `body_rates_dot` is
// hover_body_rates_dot of u's moment.
State linear_derivative(const Vehicle& vehicle, const State& x, const Wrench& u,
                        const Eigen::Vector3d& body_rates_dot) {
  const double g = vehicle.gravity_m_s2;
  State dx;
  dx.segment<3>(X) = x.segment<3>(VX);
  dx.segment<3>(PHI) = x.segment<3>(P);
  dx[VX] = -g * x[THETA];
  dx[VY] = g * x[PHI];
  dx[VZ] = -(u.thrust_N - vehicle.hover_thrust_N()) / vehicle.mass_kg;
  dx.segment<3>(VX) += u.external_force_I_N / vehicle.mass_kg;  // already a deviation: 0 at trim
  dx.segment<3>(P) = body_rates_dot;
  return dx;
}

template <class Derivative>
State rk4(const Derivative& f, const State& x, double dt_s) {
  const State k1 = f(x);
  const State k2 = f(x + 0.5 * dt_s * k1);
  const State k3 = f(x + 0.5 * dt_s * k2);
  const State k4 = f(x + dt_s * k3);
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// The nonlinear stages share the trig of the step's start: each stage's angles are the start's
// plus a small increment (see shifted()).
template <bool PrincipalAxes>
State rk4_nonlinear(const Vehicle& vehicle, const State& x, const EulerTrig& trig,
                    const Wrench& u, double dt_s) {
  auto stage = [&](double h, const State& k) {
    const Eigen::Vector3d d = h * k.segment<3>(PHI);
    return nonlinear_derivative<PrincipalAxes>(vehicle, x + h * k, shifted(trig, d.data()), u);
  };
  const State k1 = nonlinear_derivative<PrincipalAxes>(vehicle, x, trig, u);
  const State k2 = stage(0.5 * dt_s, k1);
  const State k3 = stage(0.5 * dt_s, k2);
  const State k4 = stage(dt_s, k3);
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

State rk4_nonlinear_of(const Vehicle& vehicle, const State& x, const EulerTrig& trig,
                       const Wrench& u, double dt_s) {
  return vehicle.principal_axes() ? rk4_nonlinear<true>(vehicle, x, trig, u, dt_s)
                                  : rk4_nonlinear<false>(vehicle, x, trig, u, dt_s);
}

// The wrench at an RK4 stage of velocity v_I: the rotors' at the stage's instant, the start's
// external force with drag's change from the step's starting velocity (drag is linear in v).
Wrench stage_wrench(const StepInput& in, const Wrench& rotors, const Eigen::Vector3d& v_start_I,
                    const Eigen::Vector3d& v_I) {
  Wrench w{rotors.thrust_N, rotors.moment_B_N_m, in.start.external_force_I_N};
  if (in.drag_coeff_N_s_m > 0) w.external_force_I_N -= in.drag_coeff_N_s_m * (v_I - v_start_I);
  return w;
}

const Wrench& middle_rotors(const StepInput& in) { return in.rotors_vary ? in.middle : in.start; }
const Wrench& end_rotors(const StepInput& in) { return in.rotors_vary ? in.end : in.start; }

// RK4 with the wrench of each stage (stage_wrench), Euler attitude.
template <bool PrincipalAxes>
State rk4_nonlinear_varying(const Vehicle& vehicle, const State& x, const EulerTrig& trig,
                            const StepInput& in, double dt_s) {
  const Eigen::Vector3d v0 = x.segment<3>(VX);
  auto stage = [&](double h, const State& k, const Wrench& rotors) {
    const State s = x + h * k;
    const Eigen::Vector3d d = h * k.segment<3>(PHI);
    return nonlinear_derivative<PrincipalAxes>(vehicle, s, shifted(trig, d.data()),
                                               stage_wrench(in, rotors, v0, s.segment<3>(VX)));
  };
  const State k1 = nonlinear_derivative<PrincipalAxes>(vehicle, x, trig, in.start);
  const State k2 = stage(0.5 * dt_s, k1, middle_rotors(in));
  const State k3 = stage(0.5 * dt_s, k2, middle_rotors(in));
  const State k4 = stage(dt_s, k3, end_rotors(in));
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

State rk4_linear_varying(const Vehicle& vehicle, const State& x, const StepInput& in, double dt_s) {
  const Eigen::Vector3d v0 = x.segment<3>(VX);
  auto f = [&](const State& s, const Wrench& rotors) {
    const Wrench w = stage_wrench(in, rotors, v0, s.segment<3>(VX));
    return linear_derivative(vehicle, s, w, hover_body_rates_dot(vehicle, w.moment_B_N_m));
  };
  const State k1 = f(x, in.start);
  const State k2 = f(x + 0.5 * dt_s * k1, middle_rotors(in));
  const State k3 = f(x + 0.5 * dt_s * k2, middle_rotors(in));
  const State k4 = f(x + dt_s * k3, end_rotors(in));
  return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// The quaternion model's state: [p_I v_I q_IB(w x y z) omega_B].
using QuaternionState = Eigen::Matrix<double, 13, 1>;
enum QuaternionIndex { QP = 0, QV = 3, QW = 6, QX, QY, QZ, QOMEGA = 10 };

// Digest section 3 with the attitude as q_IB: q_dot = q (x) (0, omega_B) / 2, and the thrust
// along -z_B, R_IB's third column. The formulas hold for any q, not only a unit one (the RK4
// stages leave the unit sphere by O(dt^2); the step's result is renormalised): R_IB's third
// column is written in q's components homogeneously (|q|^2 times the rotation's), a smooth
// extension off the sphere, so the step stays 4th order.
// The vehicle's constants the quaternion derivative uses, with the reciprocals worked out once
// per step: multiplications in the stages, not a dozen divisions.
struct BodyConstants {
  explicit BodyConstants(const Vehicle& v)
      : inertia_kg_m2(v.inertia_kg_m2), gravity_m_s2(v.gravity_m_s2), inv_mass_1_kg(1 / v.mass_kg),
        inv_inertia_diagonal(v.inertia_kg_m2.diagonal().cwiseInverse()) {}
  const Eigen::Matrix3d& inertia_kg_m2;
  double gravity_m_s2, inv_mass_1_kg;
  Eigen::Vector3d inv_inertia_diagonal;  // 1/Ixx, 1/Iyy, 1/Izz (principal axes only)
};

template <bool PrincipalAxes>
QuaternionState quaternion_derivative(const BodyConstants& body, const QuaternionState& y,
                                      const Wrench& u) {
  const double w = y[QW], qx = y[QX], qy = y[QY], qz = y[QZ];
  const double p = y[QOMEGA], q = y[QOMEGA + 1], r = y[QOMEGA + 2];
  const double thrust_per_mass_m_s2 = u.thrust_N * body.inv_mass_1_kg;
  QuaternionState dy;
  dy.segment<3>(QP) = y.segment<3>(QV);
  dy[QV] = -thrust_per_mass_m_s2 * 2 * (qx * qz + w * qy);
  dy[QV + 1] = -thrust_per_mass_m_s2 * 2 * (qy * qz - w * qx);
  dy[QV + 2] = body.gravity_m_s2 - thrust_per_mass_m_s2 * (w * w - qx * qx - qy * qy + qz * qz);
  dy.segment<3>(QV) += u.external_force_I_N * body.inv_mass_1_kg;
  dy[QW] = -0.5 * (qx * p + qy * q + qz * r);
  dy[QX] = 0.5 * (w * p + qy * r - qz * q);
  dy[QY] = 0.5 * (w * q + qz * p - qx * r);
  dy[QZ] = 0.5 * (w * r + qx * q - qy * p);
  if constexpr (PrincipalAxes) {
    const double Ixx = body.inertia_kg_m2(0, 0);
    const double Iyy = body.inertia_kg_m2(1, 1);
    const double Izz = body.inertia_kg_m2(2, 2);
    dy[QOMEGA] = (u.moment_B_N_m[0] + (Iyy - Izz) * q * r) * body.inv_inertia_diagonal[0];
    dy[QOMEGA + 1] = (u.moment_B_N_m[1] + (Izz - Ixx) * p * r) * body.inv_inertia_diagonal[1];
    dy[QOMEGA + 2] = (u.moment_B_N_m[2] + (Ixx - Iyy) * p * q) * body.inv_inertia_diagonal[2];
  } else {
    dy.segment<3>(QOMEGA) =
        body_rates_dot_general(body.inertia_kg_m2, y.segment<3>(QOMEGA), u.moment_B_N_m);
  }
  return dy;
}

template <bool PrincipalAxes>
QuaternionState rk4_quaternion(const Vehicle& vehicle, const QuaternionState& y,
                               const StepInput& in, double dt_s) {
  const BodyConstants body(vehicle);
  const Eigen::Vector3d v0 = y.segment<3>(QV);
  auto stage = [&](double h, const QuaternionState& k, const Wrench& rotors) {
    const QuaternionState s = y + h * k;
    return quaternion_derivative<PrincipalAxes>(body, s,
                                                stage_wrench(in, rotors, v0, s.segment<3>(QV)));
  };
  const QuaternionState k1 = quaternion_derivative<PrincipalAxes>(body, y, in.start);
  const QuaternionState k2 = stage(0.5 * dt_s, k1, middle_rotors(in));
  const QuaternionState k3 = stage(0.5 * dt_s, k2, middle_rotors(in));
  const QuaternionState k4 = stage(dt_s, k3, end_rotors(in));
  return y + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// atan2(y, x) for the small angles of one step's change (|y| <= 0.05 x: the series to t^11 is
// exact to 1e-18), the library's otherwise (a flip of an Euler angle by pi near gimbal lock).
double step_atan2(double y, double x) {
  if (x > 0 && std::abs(y) <= 0.05 * x) {
    const double t = y / x, t2 = t * t;
    return t * (1 - t2 * (1.0 / 3 - t2 * (1.0 / 5 - t2 * (1.0 / 7 - t2 * (1.0 / 9 - t2 * (1.0 / 11))))));
  }
  return std::atan2(y, x);
}

// The change of an angle a with trig (s0, c0) to the angle whose (sin, cos) are (k sy, k cy),
// k >= 0: atan2 of the difference's sin and cos, in (-pi, pi].
double angle_change(double s0, double c0, double sy, double cy) {
  return step_atan2(sy * c0 - cy * s0, cy * c0 + sy * s0);
}

}  // namespace

Eigen::Quaterniond quaternion_IB(double phi_rad, double theta_rad, double psi_rad) {
  return Eigen::AngleAxisd(psi_rad, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(phi_rad, Eigen::Vector3d::UnitX());
}

State Integrator::step(const Vehicle& vehicle, const State& x, const StepInput& in, double dt_s) {
  const bool varies = in.rotors_vary || in.drag_coeff_N_s_m > 0;
  if (model_ == Model::linear)
    return varies ? rk4_linear_varying(vehicle, x, in, dt_s) : rk4_step(model_, vehicle, x, in.start, dt_s);
  if (attitude_ == Attitude::quaternion) return quaternion_step(vehicle, x, in, dt_s);
  if (!varies) return rk4_step(model_, vehicle, x, in.start, dt_s, trig_);
  const EulerTrig& trig = trig_.of(x);
  const State x_new = vehicle.principal_axes() ? rk4_nonlinear_varying<true>(vehicle, x, trig, in, dt_s)
                                               : rk4_nonlinear_varying<false>(vehicle, x, trig, in, dt_s);
  trig_.advance(x_new);
  return x_new;
}

// The state's Euler angles are reported from q: each angle's change over the step from the
// carried trig of its previous value (angle_change), so an angle keeps counting turns as the
// Euler model's does (yaw is not wrapped; the ABI and the error columns wrap) and no inverse
// trig is called on a step that turns by less than 0.05 rad. theta stays in [-pi/2, pi/2]: past
// the vertical, phi and psi turn by pi instead.
State Integrator::quaternion_step(const Vehicle& vehicle, const State& x, const StepInput& in,
                                  double dt_s) {
  const bool carried =
      x[PHI] == q_angles_[0] && x[THETA] == q_angles_[1] && x[PSI] == q_angles_[2];
  if (!carried) q_IB_ = quaternion_IB(x[PHI], x[THETA], x[PSI]);
  QuaternionState y;
  y.segment<3>(QP) = x.segment<3>(X);
  y.segment<3>(QV) = x.segment<3>(VX);
  y[QW] = q_IB_.w(), y[QX] = q_IB_.x(), y[QY] = q_IB_.y(), y[QZ] = q_IB_.z();
  y.segment<3>(QOMEGA) = x.segment<3>(P);
  QuaternionState y_new = vehicle.principal_axes() ? rk4_quaternion<true>(vehicle, y, in, dt_s)
                                                   : rk4_quaternion<false>(vehicle, y, in, dt_s);
  y_new.segment<4>(QW) /= y_new.segment<4>(QW).norm();
  const double w = y_new[QW], qx = y_new[QX], qy = y_new[QY], qz = y_new[QZ];
  q_IB_ = Eigen::Quaterniond(w, qx, qy, qz);

  // R_BI = Rx(phi) Ry(theta) Rz(psi): (R_BI)_12, _22 = cos(theta) (sin, cos)(phi);
  // _01, _00 = cos(theta) (sin, cos)(psi); _02 = -sin(theta); written in q_IB.
  const double phi_s = 2 * (qy * qz + qx * w), phi_c = 1 - 2 * (qx * qx + qy * qy);
  const double psi_s = 2 * (qx * qy + qz * w), psi_c = 1 - 2 * (qy * qy + qz * qz);
  const double theta_s = 2 * (qy * w - qx * qz), theta_c = std::sqrt(phi_s * phi_s + phi_c * phi_c);
  const EulerTrig& t0 = trig_.of(x);
  State x_new;
  x_new.segment<3>(X) = y_new.segment<3>(QP);
  x_new.segment<3>(VX) = y_new.segment<3>(QV);
  x_new.segment<3>(P) = y_new.segment<3>(QOMEGA);
  x_new[PHI] = x[PHI] + angle_change(t0.s[0], t0.c[0], phi_s, phi_c);
  x_new[THETA] = x[THETA] + angle_change(t0.s[1], t0.c[1], theta_s, theta_c);
  x_new[PSI] = x[PSI] + angle_change(t0.s[2], t0.c[2], psi_s, psi_c);
  // The new angles' trig is q's pairs over cos(theta); within 3 deg of the vertical that
  // division loses digits (and at it divides by 0), and the angle-addition carry takes over.
  if (theta_c > 0.05) {
    const double inv_theta_c = 1 / theta_c;
    trig_.set(x_new, EulerTrig{{phi_s * inv_theta_c, theta_s, psi_s * inv_theta_c},
                               {phi_c * inv_theta_c, theta_c, psi_c * inv_theta_c}});
  } else {
    trig_.advance(x_new);
  }
  for (int i = 0; i < 3; ++i) q_angles_[i] = x_new[PHI + i];
  return x_new;
}

State state_derivative(Model model, const Vehicle& vehicle, const State& x, const Wrench& u) {
  return state_derivative(model, vehicle, x, euler_trig(x), u);
}

State state_derivative(Model model, const Vehicle& vehicle, const State& x,
                       const EulerTrig& trig, const Wrench& u) {
  return model == Model::linear
             ? linear_derivative(vehicle, x, u, hover_body_rates_dot(vehicle, u.moment_B_N_m))
             : vehicle.principal_axes() ? nonlinear_derivative<true>(vehicle, x, trig, u)
                                        : nonlinear_derivative<false>(vehicle, x, trig, u);
}

const EulerTrig& TrigCarry::of(const State& x) {
  const bool carried = x[PHI] == angles_[0] && x[THETA] == angles_[1] && x[PSI] == angles_[2];
  if (!carried || steps_ >= refresh_steps) {
    trig_ = euler_trig(x);
    for (int i = 0; i < 3; ++i) angles_[i] = x[PHI + i];
    steps_ = 0;
  }
  return trig_;
}

void TrigCarry::advance(const State& x_new) {
  // x_new's angles minus the carried ones: exact (Sterbenz) for the close values of one step.
  const double d[3] = {x_new[PHI] - angles_[0], x_new[THETA] - angles_[1], x_new[PSI] - angles_[2]};
  trig_ = shifted(trig_, d);
  for (int i = 0; i < 3; ++i) angles_[i] = x_new[PHI + i];
  ++steps_;
}

void TrigCarry::set(const State& x_new, const EulerTrig& trig) {
  trig_ = trig;
  for (int i = 0; i < 3; ++i) angles_[i] = x_new[PHI + i];
  steps_ = 0;  // fresh, not carried: nothing has built up
}

// The model is dispatched once per step, not per stage, so each stage inlines its derivative.
State rk4_step(Model model, const Vehicle& vehicle, const State& x, const Wrench& u, double dt_s) {
  if (model == Model::linear) {
    const Eigen::Vector3d body_rates_dot = hover_body_rates_dot(vehicle, u.moment_B_N_m);
    return rk4([&](const State& s) { return linear_derivative(vehicle, s, u, body_rates_dot); },
               x, dt_s);
  }
  return rk4_nonlinear_of(vehicle, x, euler_trig(x), u, dt_s);
}

State rk4_step(Model model, const Vehicle& vehicle, const State& x, const Wrench& u, double dt_s,
               TrigCarry& carry) {
  if (model == Model::linear) return rk4_step(model, vehicle, x, u, dt_s);
  const State x_new = rk4_nonlinear_of(vehicle, x, carry.of(x), u, dt_s);
  carry.advance(x_new);
  return x_new;
}

}  // namespace gnc::sim
