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

}  // namespace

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
