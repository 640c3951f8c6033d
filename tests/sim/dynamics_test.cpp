#include "sim/dynamics.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>

#include "sim/rotation.hpp"

using namespace gnc::sim;

namespace {

constexpr double physics_dt_s = 1e-3;  // the simulator's default 1 kHz

Wrench wrench(double thrust_N, double tau_phi = 0, double tau_theta = 0, double tau_psi = 0) {
  return {thrust_N, Eigen::Vector3d(tau_phi, tau_theta, tau_psi)};
}

// Open loop from the origin at rest, nothing but the dynamics (the thesis's "endless void").
State fly_open_loop(Model model, const Vehicle& vehicle, const Wrench& u, double duration_s,
                    double dt_s = physics_dt_s, State x = State::Zero()) {
  const long steps = std::lround(duration_s / dt_s);
  for (long i = 0; i < steps; ++i) x = rk4_step(model, vehicle, x, u, dt_s);
  return x;
}

// Every component within rel_tol of the expected value; expected zeros must be exactly zero.
void check_state(const State& actual, const State& expected, double rel_tol) {
  for (int i = 0; i < 12; ++i) {
    CAPTURE(i);
    CAPTURE(actual[i]);
    CAPTURE(expected[i]);
    CHECK(std::abs(actual[i] - expected[i]) <= rel_tol * std::abs(expected[i]));
  }
}

}  // namespace

TEST_CASE("sim/dynamics: hover is an equilibrium of both models") {
  const Vehicle quad = thesis_quad();
  const Wrench trim = wrench(quad.hover_thrust_N());
  CHECK(state_derivative(Model::linear, quad, State::Zero(), trim) == State::Zero());
  // g - (m g)/m can be off by one ulp of g.
  CHECK(state_derivative(Model::nonlinear, quad, State::Zero(), trim).cwiseAbs().maxCoeff() <
        1e-14);
}

TEST_CASE("sim/dynamics: the linear model is the Jacobian of the nonlinear model at hover") {
  const Vehicle quad = thesis_quad();
  const Wrench trim = wrench(quad.hover_thrust_N());
  const State hover = State::Zero();
  // Central differences: truncation ~h^2 (1e-12), cancellation ~1e-16 * |f| / h (1e-9); the
  // entries are O(1) to O(1/Ixx = 418), so 1e-6 absolute catches any wrong term or sign.
  const double h = 1e-6, tolerance = 1e-6;
  for (int j = 0; j < 12; ++j) {
    State step = State::Zero();
    step[j] = h;
    const State column_fd = (state_derivative(Model::nonlinear, quad, hover + step, trim) -
                             state_derivative(Model::nonlinear, quad, hover - step, trim)) /
                            (2 * h);
    State unit = State::Zero();
    unit[j] = 1;
    const State column_linear = state_derivative(Model::linear, quad, unit, trim);
    CAPTURE(j);
    CHECK((column_fd - column_linear).cwiseAbs().maxCoeff() < tolerance);
  }
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d step = Eigen::Vector4d::Zero();
    step[k] = h;
    const auto perturbed = [&](double sign) {
      return wrench(trim.thrust_N + sign * step[0], sign * step[1], sign * step[2], sign * step[3]);
    };
    const State column_fd = (state_derivative(Model::nonlinear, quad, hover, perturbed(+1)) -
                             state_derivative(Model::nonlinear, quad, hover, perturbed(-1))) /
                            (2 * h);
    Eigen::Vector4d unit = Eigen::Vector4d::Zero();
    unit[k] = 1;
    const State column_linear = state_derivative(
        Model::linear, quad, hover,
        wrench(trim.thrust_N + unit[0], unit[1], unit[2], unit[3]));
    CAPTURE(k);
    CHECK((column_fd - column_linear).cwiseAbs().maxCoeff() < tolerance);
  }
}

TEST_CASE("sim/dynamics: thrust acts along minus body z and gravity along inertial z") {
  const Vehicle quad = thesis_quad();
  const double phi = 0.3, theta = -0.2, psi = 1.1, thrust_N = 7.0;
  State x = State::Zero();
  x[PHI] = phi;
  x[THETA] = theta;
  x[PSI] = psi;
  const Eigen::Vector3d accel_I = state_derivative(Model::nonlinear, quad, x, wrench(thrust_N))
                                      .segment<3>(VX);
  const Eigen::Vector3d expected =
      rotation_BI(phi, theta, psi).transpose() * Eigen::Vector3d(0, 0, -thrust_N / quad.mass_kg) +
      Eigen::Vector3d(0, 0, quad.gravity_m_s2);
  CHECK((accel_I - expected).cwiseAbs().maxCoeff() < 1e-13);  // a few ulps of 12 m/s^2
}

TEST_CASE("sim/dynamics: nose-down pitch flies forward and right roll flies right") {
  const Vehicle quad = thesis_quad();
  const Wrench trim = wrench(quad.hover_thrust_N());
  for (const Model model : {Model::linear, Model::nonlinear}) {
    State nose_down = State::Zero();
    nose_down[THETA] = -0.1;
    State right_roll = State::Zero();
    right_roll[PHI] = 0.1;
    CHECK(state_derivative(model, quad, nose_down, trim)[VX] > 0.9);  // ~ g * 0.1
    CHECK(state_derivative(model, quad, right_roll, trim)[VY] > 0.9);
  }
}

TEST_CASE("sim/dynamics: the nonlinear model's Euler kinematics use the body rates") {
  const Vehicle quad = thesis_quad();
  State x = State::Zero();
  x[PHI] = 0.5;
  x[THETA] = 0.4;
  x.segment<3>(P) << 0.3, -0.8, 1.2;
  const State dx = state_derivative(Model::nonlinear, quad, x, wrench(0));
  const Eigen::Vector3d expected = euler_rates_from_body_rates(x[PHI], x[THETA]) * x.segment<3>(P);
  CHECK((dx.segment<3>(PHI) - expected).cwiseAbs().maxCoeff() < 1e-14);  // O(1) values
}

TEST_CASE("sim/dynamics: gyroscopic coupling follows Euler's equations") {
  const Vehicle quad = thesis_quad();
  const Eigen::Matrix3d& inertia = quad.inertia_kg_m2;
  State x = State::Zero();
  const Eigen::Vector3d omega_B_rad_s(0.7, -1.3, 0.9);
  x.segment<3>(P) = omega_B_rad_s;
  const Eigen::Vector3d omega_dot = state_derivative(Model::nonlinear, quad, x, wrench(0))
                                        .segment<3>(P);
  // I omega_dot = tau - omega x (I omega), with tau = 0.
  const Eigen::Vector3d expected = -inertia.inverse() * omega_B_rad_s.cross(inertia * omega_B_rad_s);
  CHECK((omega_dot - expected).cwiseAbs().maxCoeff() < 1e-13);  // O(1) rad/s^2
  // Sign, by hand: pitch and yaw rate together spin up roll, because Iyy > Izz on this frame.
  x.segment<3>(P) << 0, 1, 1;
  const double p_dot = state_derivative(Model::nonlinear, quad, x, wrench(0))[P];
  CHECK(p_dot == doctest::Approx((0.003543197 - 0.002317318) / 0.002390945).epsilon(1e-12));
  CHECK(p_dot > 0);
  // The linear model has none.
  CHECK(state_derivative(Model::linear, quad, x, wrench(quad.hover_thrust_N()))[P] == 0.0);
}

TEST_CASE("sim/dynamics: products of inertia enter Euler's equations; a free tumble keeps H and energy") {
  Vehicle body = thesis_quad();
  body.inertia_kg_m2(0, 1) = body.inertia_kg_m2(1, 0) = 4e-4;  // positive definite still
  body.inertia_kg_m2(0, 2) = body.inertia_kg_m2(2, 0) = -2e-4;
  REQUIRE_FALSE(body.principal_axes());
  const Eigen::Matrix3d& inertia = body.inertia_kg_m2;
  State x = State::Zero();
  x.segment<3>(P) << 0.7, -1.3, 0.9;
  const Eigen::Vector3d omega0 = x.segment<3>(P);
  const Eigen::Vector3d tau(1e-3, -2e-3, 5e-4);
  const Eigen::Vector3d omega_dot = state_derivative(Model::nonlinear, body, x, wrench(0, tau.x(), tau.y(), tau.z()))
                                        .segment<3>(P);
  const Eigen::Vector3d expected = inertia.inverse() * (tau - omega0.cross(inertia * omega0));
  CHECK((omega_dot - expected).cwiseAbs().maxCoeff() < 1e-12);
  // The linear model's hover response to a moment: I^-1 tau, the coupling included.
  const Eigen::Vector3d linear_omega_dot =
      state_derivative(Model::linear, body, State::Zero(), wrench(body.hover_thrust_N(), tau.x(), tau.y(), tau.z()))
          .segment<3>(P);
  CHECK((linear_omega_dot - inertia.inverse() * tau).cwiseAbs().maxCoeff() < 1e-12);

  // Torque-free for 2 s: the inertial angular momentum R_IB I omega and the energy stay put
  // while omega itself wanders (it would not on a principal axis).
  auto momentum_I = [&](const State& s) {
    return Eigen::Vector3d(rotation_BI(s[PHI], s[THETA], s[PSI]).transpose() * (inertia * s.segment<3>(P)));
  };
  auto energy = [&](const State& s) { return 0.5 * s.segment<3>(P).dot(inertia * s.segment<3>(P)); };
  const State end = fly_open_loop(Model::nonlinear, body, wrench(0), 2.0, physics_dt_s, x);
  CHECK((momentum_I(end) - momentum_I(x)).norm() < 1e-9 * momentum_I(x).norm());
  CHECK(energy(end) == doctest::Approx(energy(x)).epsilon(1e-9));
  CHECK((end.segment<3>(P) - omega0).norm() > 0.1);
}

// Thesis chapter 6 open-loop verification, at 1 kHz. Every case below has a polynomial
// solution of degree <= 4, which RK4 integrates exactly, so only rounding separates the result
// from the closed form: 1e4 steps * 1e-16 relative each, hence a 1e-9 relative tolerance.
constexpr double closed_form_rel_tol = 1e-9;

TEST_CASE("sim/dynamics: linear model at trim stays exactly at rest") {
  const Vehicle quad = thesis_quad();
  const State x = fly_open_loop(Model::linear, quad, wrench(quad.hover_thrust_N()), 10.0);
  CHECK(x == State::Zero());
}

TEST_CASE("sim/dynamics: 5.8 N thrust step climbs at constant acceleration on both models") {
  const Vehicle quad = thesis_quad();
  const double thrust_N = 5.8, t_s = 10.0;
  const double climb_accel_m_s2 = (thrust_N - quad.mass_kg * quad.gravity_m_s2) / quad.mass_kg;
  State expected = State::Zero();
  expected[Z] = -0.5 * climb_accel_m_s2 * t_s * t_s;  // about 2.7 m up
  expected[VZ] = -climb_accel_m_s2 * t_s;
  for (const Model model : {Model::linear, Model::nonlinear}) {
    CAPTURE(static_cast<int>(model));
    check_state(fly_open_loop(model, quad, wrench(thrust_N), t_s), expected, closed_form_rel_tol);
  }
}

TEST_CASE("sim/dynamics: a moment step turns only its own axis on the linear model") {
  const Vehicle quad = thesis_quad();
  const double tau_N_m = 0.001, t_s = 2.0, g = quad.gravity_m_s2;
  for (int axis = 0; axis < 3; ++axis) {
    CAPTURE(axis);
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    moment[axis] = tau_N_m;
    const double alpha_rad_s2 = tau_N_m / quad.inertia_kg_m2(axis, axis);
    State expected = State::Zero();
    expected[PHI + axis] = 0.5 * alpha_rad_s2 * t_s * t_s;
    expected[P + axis] = alpha_rad_s2 * t_s;
    // The linear model still tilts the hover thrust: x_ddot = -g theta, y_ddot = g phi.
    const double lateral_m = g * alpha_rad_s2 * std::pow(t_s, 4) / 24;
    const double lateral_m_s = g * alpha_rad_s2 * std::pow(t_s, 3) / 6;
    if (axis == 0) {
      expected[Y] = lateral_m;
      expected[VY] = lateral_m_s;
    } else if (axis == 1) {
      expected[X] = -lateral_m;
      expected[VX] = -lateral_m_s;
    }
    const State x = fly_open_loop(Model::linear, quad, {quad.hover_thrust_N(), moment}, t_s);
    check_state(x, expected, closed_form_rel_tol);
  }
}

TEST_CASE("sim/dynamics: a moment step without thrust rotates and falls on the nonlinear model") {
  const Vehicle quad = thesis_quad();
  const double tau_N_m = 0.001, t_s = 2.0;  // ends below 0.9 rad: clear of gimbal lock
  for (int axis = 0; axis < 3; ++axis) {
    CAPTURE(axis);
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    moment[axis] = tau_N_m;
    const double alpha_rad_s2 = tau_N_m / quad.inertia_kg_m2(axis, axis);
    State expected = State::Zero();
    expected[PHI + axis] = 0.5 * alpha_rad_s2 * t_s * t_s;
    expected[P + axis] = alpha_rad_s2 * t_s;
    expected[Z] = 0.5 * quad.gravity_m_s2 * t_s * t_s;
    expected[VZ] = quad.gravity_m_s2 * t_s;
    const State x = fly_open_loop(Model::nonlinear, quad, {0.0, moment}, t_s);
    check_state(x, expected, closed_form_rel_tol);
  }
}

TEST_CASE("sim/dynamics: RK4 error shrinks 16-fold when the step halves") {
  const Vehicle quad = thesis_quad();
  State start = State::Zero();
  start.segment<3>(PHI) << 0.2, -0.1, 0.3;
  start.segment<3>(VX) << 1.0, -0.5, 0.2;
  start.segment<3>(P) << 1.5, -1.0, 2.0;  // tumbling on all axes: gyroscopic terms matter
  const Wrench u = wrench(6.5, 2e-4, -1e-4, 5e-5);
  const double t_s = 1.0;
  // dt = 1e-4 s is 1e4x more accurate than the coarsest step below: a clean reference.
  const State reference = fly_open_loop(Model::nonlinear, quad, u, t_s, 1e-4, start);
  const auto error_with = [&](double dt_s) {
    return (fly_open_loop(Model::nonlinear, quad, u, t_s, dt_s, start) - reference).norm();
  };
  const double error_coarse = error_with(0.02), error_mid = error_with(0.01),
               error_fine = error_with(0.005);
  CAPTURE(error_coarse);
  CAPTURE(error_mid);
  CAPTURE(error_fine);
  // 2^4 = 16 asymptotically; the next-order term shifts the ratio by O(dt), well inside 14-18.
  CHECK(error_coarse / error_mid == doctest::Approx(16).epsilon(2.0 / 16));
  CHECK(error_mid / error_fine == doctest::Approx(16).epsilon(2.0 / 16));
}

// rk4_step shifts the step's sin/cos through its stages instead of calling the library per stage;
// the textbook RK4 over state_derivative must agree to rounding, at small and at large angle
// increments (the latter take the library's sin/cos).
TEST_CASE("sim/dynamics: the RK4 step equals textbook RK4 on the derivative to rounding") {
  const Vehicle quad = thesis_quad();
  const auto textbook = [&](const State& x, const Wrench& u, double h) {
    const auto f = [&](const State& s) { return state_derivative(Model::nonlinear, quad, s, u); };
    const State k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
    return State(x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  };
  State x = State::Zero();
  x.segment<3>(PHI) << 0.4, -0.7, 2.9;
  x.segment<3>(VX) << 1.0, -0.5, 0.2;
  const Wrench u = wrench(6.5, 2e-3, -1e-3, 5e-4);
  for (double rate_rad_s : {0.5, 20.0, 300.0}) {  // increments 2.5e-4 .. 0.3 rad at h = 1 ms
    CAPTURE(rate_rad_s);
    x.segment<3>(P) << rate_rad_s, -0.6 * rate_rad_s, 0.8 * rate_rad_s;
    const State fast = rk4_step(Model::nonlinear, quad, x, u, physics_dt_s);
    const State plain = textbook(x, u, physics_dt_s);
    CHECK((fast - plain).cwiseAbs().maxCoeff() <= 1e-14 * (1 + x.cwiseAbs().maxCoeff() + rate_rad_s));
  }
}

// The carried trig replaces the sincos at each step's start: it must stay the trig of the
// state's angles (to rounding) over a long tumbling flight, and start afresh when the angles
// are changed between steps.
TEST_CASE("sim/dynamics: steps with a TrigCarry match steps without one to rounding") {
  const Vehicle quad = thesis_quad();
  State start = State::Zero();
  start.segment<3>(PHI) << 0.3, -0.2, 3.0;
  start.segment<3>(P) << 4.0, -3.0, 5.0;  // tumbling: every angle sweeps through many turns
  const Wrench u = wrench(6.5, 2e-4, -1e-4, 5e-5);
  State plain = start, carried = start;
  TrigCarry carry;
  for (int k = 0; k < 5000; ++k) {
    plain = rk4_step(Model::nonlinear, quad, plain, u, physics_dt_s);
    carried = rk4_step(Model::nonlinear, quad, carried, u, physics_dt_s, carry);
    if (k == 2500) plain[PHI] = carried[PHI] = 0.1;  // moved from outside, as the ground does
  }
  CHECK((carried - plain).cwiseAbs().maxCoeff() < 1e-11);
  const EulerTrig& trig = carry.of(carried);
  for (int i = 0; i < 3; ++i) {
    CHECK(trig.s[i] == doctest::Approx(std::sin(carried[PHI + i])).epsilon(1e-14).scale(1));
    CHECK(trig.c[i] == doctest::Approx(std::cos(carried[PHI + i])).epsilon(1e-14).scale(1));
  }
}
