#include "sim/dynamics.hpp"

#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstring>
#include <utility>

#include "sim/actuators.hpp"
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

// ---- The Integrator: drag and motor lag inside the step, quaternion attitude ----

namespace {

// Steps an Integrator with a constant input (the rotors held, no drag).
State fly_integrator(Integrator& integrator, const Vehicle& vehicle, const Wrench& u, double duration_s,
                     double dt_s, State x = State::Zero()) {
  const long steps = std::lround(duration_s / dt_s);
  for (long i = 0; i < steps; ++i) x = integrator.step(vehicle, x, StepInput{u}, dt_s);
  return x;
}

// The inertial angular momentum R_IB I omega of a state (its attitude from the Euler angles).
Eigen::Vector3d momentum_I(const Vehicle& body, const State& s) {
  return rotation_BI(s[PHI], s[THETA], s[PSI]).transpose() * (body.inertia_kg_m2 * s.segment<3>(P));
}

Vehicle tumbling_body() {
  Vehicle body = thesis_quad();
  body.inertia_kg_m2(0, 1) = body.inertia_kg_m2(1, 0) = 4e-4;
  body.inertia_kg_m2(0, 2) = body.inertia_kg_m2(2, 0) = -2e-4;
  return body;
}

State tumbling_start() {
  State x = State::Zero();
  x.segment<3>(P) << 0.7, -1.3, 0.9;
  return x;
}

double momentum_drift(const Vehicle& body, Attitude attitude, double dt_s) {
  Integrator integrator(Model::nonlinear, attitude);
  const State start = tumbling_start();
  const State end = fly_integrator(integrator, body, wrench(0), 10.0, dt_s, start);
  return (momentum_I(body, end) - momentum_I(body, start)).norm() / momentum_I(body, start).norm();
}

}  // namespace

TEST_CASE("sim/dynamics: the Integrator with Euler attitude and a held input is rk4_step bit for bit") {
  const Vehicle quad = thesis_quad();
  State start = State::Zero();
  start.segment<3>(PHI) << 0.3, -0.2, 3.0;
  start.segment<3>(P) << 4.0, -3.0, 5.0;
  const Wrench u = wrench(6.5, 2e-4, -1e-4, 5e-5);
  for (const Model model : {Model::linear, Model::nonlinear}) {
    CAPTURE(static_cast<int>(model));
    State plain = start, stepped = start;
    TrigCarry carry;
    Integrator integrator(model, Attitude::euler);
    for (int k = 0; k < 2000; ++k) {
      plain = model == Model::linear ? rk4_step(model, quad, plain, u, physics_dt_s)
                                     : rk4_step(model, quad, plain, u, physics_dt_s, carry);
      stepped = integrator.step(quad, stepped, StepInput{u}, physics_dt_s);
    }
    CHECK(std::memcmp(plain.data(), stepped.data(), sizeof(double) * 12) == 0);
  }
}

TEST_CASE("sim/dynamics: quaternion attitude keeps a free tumble's momentum (4th order in the step) and energy") {
  const Vehicle body = tumbling_body();
  // 10 s at 1 kHz, the thesis rate: no worse than the Euler-angle integrator (1.3e-8).
  const double euler_drift = momentum_drift(body, Attitude::euler, physics_dt_s);
  const double quaternion_drift = momentum_drift(body, Attitude::quaternion, physics_dt_s);
  CAPTURE(euler_drift);
  CAPTURE(quaternion_drift);
  CHECK(quaternion_drift <= 1.3e-8);
  CHECK(quaternion_drift <= euler_drift);
  // The drift is RK4's truncation: 2^4 = 16 less per halving of the step. Coarse steps
  // (20 to 5 ms, |omega| h up to 0.035 rad) keep it above rounding.
  const double d20 = momentum_drift(body, Attitude::quaternion, 0.02);
  const double d10 = momentum_drift(body, Attitude::quaternion, 0.01);
  const double d5 = momentum_drift(body, Attitude::quaternion, 0.005);
  CAPTURE(d20);
  CAPTURE(d10);
  CAPTURE(d5);
  CHECK(d20 / d10 == doctest::Approx(16).epsilon(2.0 / 16));
  CHECK(d10 / d5 == doctest::Approx(16).epsilon(2.0 / 16));
  // The energy depends on omega alone (Euler's equations): 1e4 RK4 steps of (|omega| h)^5.
  Integrator integrator(Model::nonlinear, Attitude::quaternion);
  const State start = tumbling_start();
  const State end = fly_integrator(integrator, body, wrench(0), 10.0, physics_dt_s, start);
  auto energy = [&](const State& s) { return 0.5 * s.segment<3>(P).dot(body.inertia_kg_m2 * s.segment<3>(P)); };
  CHECK(std::abs(energy(end) - energy(start)) <= 1e-12 * energy(start));
}

TEST_CASE("sim/dynamics: a scripted 360 deg pitch loop flies through 90 deg as the closed form") {
  // +tau for 1 s then -tau for 1 s with tau = 2 pi Iyy: theta turns by a t^2 / 2, a = 2 pi
  // rad/s^2, then decelerates to rest a full turn later. No thrust, no gravity's effect on the
  // attitude. The reported Euler angles must describe R_IB = Ry(theta(t)) all the way round.
  const Vehicle quad = thesis_quad();
  const double a = 2 * M_PI, tau = a * quad.inertia_kg_m2(1, 1);
  auto theta_closed = [&](double t) {
    return t <= 1 ? 0.5 * a * t * t : M_PI + a * (t - 1) - 0.5 * a * (t - 1) * (t - 1);
  };
  Integrator integrator(Model::nonlinear, Attitude::quaternion);
  State x = State::Zero();
  double max_error = 0, max_pitch = 0;
  bool past_vertical = false;
  for (int k = 1; k <= 2000; ++k) {
    x = integrator.step(quad, x, StepInput{wrench(0, 0, k <= 1000 ? tau : -tau, 0)}, physics_dt_s);
    REQUIRE(x.allFinite());
    const Eigen::Matrix3d R_IB = rotation_BI(x[PHI], x[THETA], x[PSI]).transpose();
    const Eigen::Matrix3d expected =
        Eigen::AngleAxisd(theta_closed(k * physics_dt_s), Eigen::Vector3d::UnitY()).toRotationMatrix();
    max_error = std::max(max_error, (R_IB - expected).cwiseAbs().maxCoeff());
    max_pitch = std::max(max_pitch, x[THETA]);
    past_vertical |= theta_closed(k * physics_dt_s) > M_PI / 2 && std::cos(x[PHI]) < 0;
  }
  // RK4 on q_dot = q omega(t) / 2 with omega linear in t: truncation ~1e-13 over the loop.
  CHECK(max_error < 1e-10);
  // Reached the vertical: the nearest step lands within half a step's turn (4.4 rad/s * 0.5 ms).
  CHECK(std::abs(max_pitch - M_PI / 2) < 2.3e-3);
  CHECK(past_vertical);  // and went over it: theta back below 90 deg, roll and yaw turned by pi
  CHECK(std::abs(x[P + 1]) < 1e-9);  // at rest again
}

TEST_CASE("sim/dynamics: quaternion and Euler attitude fly the same away from gimbal lock") {
  const Vehicle quad = thesis_quad();
  State start = State::Zero();
  start.segment<3>(PHI) << 0.3, -0.2, 3.0;
  start.segment<3>(VX) << 1.0, -0.5, 0.2;
  start.segment<3>(P) << 1.0, -0.8, 1.5;
  const Wrench u = wrench(6.5, 2e-4, -1e-4, 5e-5);
  Integrator euler(Model::nonlinear, Attitude::euler), quaternion(Model::nonlinear, Attitude::quaternion);
  const State a = fly_integrator(euler, quad, u, 1.0, physics_dt_s, start);
  const State b = fly_integrator(quaternion, quad, u, 1.0, physics_dt_s, start);
  REQUIRE(std::abs(a[THETA]) < 1.2);  // stayed clear of 90 deg
  // Two 4th-order integrations of the same motion in different coordinates: (|omega| h)^4
  // truncation each, ~1e-11 here.
  CHECK((a - b).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("sim/dynamics: motor lag inside the step follows the closed form of a lagging climb") {
  // Level, four motors lagging (tau 20 ms) from 1.2 N each to 1.6 N each: the thrust is
  // T(t) = Tc + (T0 - Tc) e^(-t/tau), and vz_dot = g - T(t)/m integrates in closed form.
  Vehicle quad = thesis_quad();
  quad.arm_y_m.fill(0.078125);  // symmetric (the mask's): equal thrusts make no pitching moment
  const double tau_s = 0.02, t0_N = 4 * 1.2, tc_N = 4 * 1.6, m = quad.mass_kg, g = quad.gravity_m_s2;
  MotorLag motors(tau_s);
  motors.reset({1.2, 1.2, 1.2, 1.2});
  const std::array<double, 4> command{1.6, 1.6, 1.6, 1.6};
  for (const Attitude attitude : {Attitude::euler, Attitude::quaternion}) {
    CAPTURE(static_cast<int>(attitude));
    motors.reset({1.2, 1.2, 1.2, 1.2});
    Integrator integrator(Model::nonlinear, attitude);
    State x = State::Zero();
    for (int k = 0; k < 200; ++k) {
      StepInput in{wrench_from_motors(quad, motors.thrust_N())};
      const MotorLag::Stages stages = motors.stages(command, physics_dt_s);
      in.rotors_vary = true;
      in.middle = wrench_from_motors(quad, stages.middle_N);
      in.end = wrench_from_motors(quad, stages.end_N);
      x = integrator.step(quad, x, in, physics_dt_s);
      motors.reset(stages.end_N);
    }
    const double t = 0.2, decay = std::exp(-t / tau_s);
    const double vz = g * t - (tc_N * t + (t0_N - tc_N) * tau_s * (1 - decay)) / m;
    const double z = 0.5 * g * t * t -
                     (0.5 * tc_N * t * t + (t0_N - tc_N) * tau_s * (t - tau_s * (1 - decay))) / m;
    // RK4 on e^(-t/tau) at h/tau = 0.05: (h/tau)^4 / 120 relative per unit, ~1e-9 of 1 m/s.
    // The lag frozen at each step's start instead was off by 4e-4 m/s.
    CHECK(x[VZ] == doctest::Approx(vz).epsilon(1e-9));
    CHECK(x[Z] == doctest::Approx(z).epsilon(1e-9));
  }
}

TEST_CASE("sim/dynamics: drag inside the step follows the closed form of a velocity relaxing to the wind") {
  // Level at hover thrust, drag -k (v - w): v(t) = w + (v0 - w) e^(-k t / m) horizontally.
  const Vehicle quad = thesis_quad();
  const double k = 0.5, m = quad.mass_kg;
  const Eigen::Vector3d wind(2.0, -1.0, 0.0);
  const std::pair<Model, Attitude> integrations[] = {{Model::linear, Attitude::euler},
                                                      {Model::nonlinear, Attitude::euler},
                                                      {Model::nonlinear, Attitude::quaternion}};
  for (const auto& [model, attitude] : integrations) {
    CAPTURE(static_cast<int>(model));
    CAPTURE(static_cast<int>(attitude));
    Integrator integrator(model, attitude);
    State x = State::Zero();
    for (int s = 0; s < 3000; ++s) {
      StepInput in{wrench(quad.hover_thrust_N())};
      in.start.external_force_I_N = -k * (x.segment<3>(VX) - wind);
      in.drag_coeff_N_s_m = k;
      x = integrator.step(quad, x, in, physics_dt_s);
    }
    const double t = 3.0, decay = std::exp(-k * t / m);
    for (int i = 0; i < 2; ++i) {
      CHECK(x[VX + i] == doctest::Approx(wind[i] * (1 - decay)).epsilon(1e-11));
      CHECK(x[X + i] == doctest::Approx(wind[i] * (t - m / k * (1 - decay))).epsilon(1e-11));
    }
  }
}
