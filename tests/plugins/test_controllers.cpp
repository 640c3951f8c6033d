// pid_inner, pid_cascaded and open_loop through their C descriptors.
#include <algorithm>
#include <cmath>

#include "harness.hpp"

using namespace gnc::test;
using doctest::Approx;

namespace {

constexpr double hover_N = 0.588 * 9.81;  // thesis quad trim m g
constexpr float dt_s = Instance::nominal_dt_s;

}  // namespace

// ---- pid_inner ------------------------------------------------------------------------------

TEST_CASE("plugins/pid_inner: at the set point with zero rates thrust is m g and moments 0") {
  Instance c(gnc_plugin_descriptor_PidInner);
  REQUIRE(c.ok());
  const gnc_state at = hover_at(-1.0f);
  for (int k = 0; k < 50; ++k) {
    const gnc_command u = c.control(float(k) * dt_s, at, at);
    CHECK(u.mode == GNC_COMMAND_WRENCH);
    CHECK(u.thrust_N == Approx(hover_N));
    CHECK(u.moment_B_N_m[0] == 0.0f);
    CHECK(u.moment_B_N_m[1] == 0.0f);
    CHECK(u.moment_B_N_m[2] == 0.0f);
  }
}

TEST_CASE("plugins/pid_inner: a positive roll error gives a positive rolling moment") {
  Instance c(gnc_plugin_descriptor_PidInner);
  gnc_state reference = hover_at(-1.0f);
  reference.euler_rad[0] = 0.1f;
  const gnc_command u = c.control(0.0f, hover_at(-1.0f), reference);
  // kp e + ki e dt with the Sim 1 roll gains 0.065 / 0.005; no rate, no derivative.
  CHECK(u.moment_B_N_m[0] == Approx(0.065 * 0.1 + 0.005 * 0.1 * dt_s));
  CHECK(u.moment_B_N_m[1] == 0.0f);
  CHECK(u.thrust_N == Approx(hover_N));
}

TEST_CASE("plugins/pid_inner: body rates damp through the measured derivative") {
  Instance c(gnc_plugin_descriptor_PidInner);
  gnc_state state = hover_at(-1.0f);
  state.omega_B_rad_s[0] = 1.0f;
  state.omega_B_rad_s[1] = 1.0f;
  state.omega_B_rad_s[2] = 1.0f;
  const gnc_command u = c.control(0.0f, state, hover_at(-1.0f));
  CHECK(u.moment_B_N_m[0] == Approx(-0.01));    // -kd_roll * p
  CHECK(u.moment_B_N_m[1] == Approx(-0.0085));  // -kd_pitch * q
  CHECK(u.moment_B_N_m[2] == Approx(-0.0015));  // -kd_yaw * r
}

TEST_CASE("plugins/pid_inner: being below the reference height increases thrust") {
  Instance c(gnc_plugin_descriptor_PidInner);
  // Reference 1 m up (z = -1), vehicle only 0.5 m up (z = -0.5): 0.5 m short.
  const gnc_command low = c.control(0.0f, hover_at(-0.5f), hover_at(-1.0f));
  CHECK(low.thrust_N == Approx(hover_N + 0.5 * 0.5));  // + kp_height * 0.5 m
  // Climbing at 1 m/s (z_dot = -1) damps with kd_height: h_dot = -z_dot = +1.
  gnc_state climbing = hover_at(-1.0f);
  climbing.vel_I_m_s[2] = -1.0f;
  CHECK(c.control(dt_s, climbing, hover_at(-1.0f)).thrust_N == Approx(hover_N - 0.35));
  // Too high: less thrust.
  CHECK(c.control(2 * dt_s, hover_at(-1.5f), hover_at(-1.0f)).thrust_N < hover_N);
}

TEST_CASE("plugins/pid_inner: the yaw error wraps through +-180 deg") {
  Instance c(gnc_plugin_descriptor_PidInner);
  gnc_state reference = hover_at(-1.0f), state = hover_at(-1.0f);
  reference.euler_rad[2] = 179.0f * deg;
  state.euler_rad[2] = -179.0f * deg;
  // 179 - (-179) = 358 deg, i.e. -2 deg the short way: a small negative moment, kp_yaw 0.005.
  const float tau_psi = c.control(0.0f, state, reference).moment_B_N_m[2];
  CHECK(tau_psi < 0.0f);
  CHECK(tau_psi == Approx(0.005 * -2.0 * deg).epsilon(1e-3));
}

TEST_CASE("plugins/pid_inner: tilt compensation divides thrust by cos(phi) cos(theta), capped") {
  ParamValues p(gnc_plugin_descriptor_PidInner);
  p.set("tilt_compensation", 1.0);
  Instance c(gnc_plugin_descriptor_PidInner, p);
  gnc_state tilted = hover_at(-1.0f);
  tilted.euler_rad[0] = 0.3f;
  tilted.euler_rad[1] = 0.2f;
  CHECK(c.control(0.0f, tilted, tilted).thrust_N ==
        Approx(hover_N / (std::cos(0.3) * std::cos(0.2))));
  tilted.euler_rad[0] = 1.3f;  // cos(1.3) cos(0.2) = 0.26: capped at 0.5
  CHECK(c.control(dt_s, tilted, tilted).thrust_N == Approx(hover_N / 0.5));
  // Off by default.
  Instance plain(gnc_plugin_descriptor_PidInner);
  CHECK(plain.control(0.0f, tilted, tilted).thrust_N == Approx(hover_N));
}

TEST_CASE("plugins/pid_inner: thrust saturates at the motors' total without winding up") {
  ParamValues p(gnc_plugin_descriptor_PidInner);
  p.set("gains_height", {0.5, 1.0, 0.0});
  Instance c(gnc_plugin_descriptor_PidInner, p);
  const double max_total_N = 4 * 0.225 * 9.81;  // four 225 gf motors
  float t = 0.0f;
  for (int k = 0; k < 500; ++k, t += dt_s)  // 10 m short for 4.2 s: P alone saturates
    CHECK(c.control(t, hover_at(0.0f), hover_at(-10.0f)).thrust_N == Approx(max_total_N));
  // Back at the set point the thrust is the trim at once: the integral did not grow (it would
  // have reached its 1 N limit otherwise).
  CHECK(c.control(t, hover_at(-10.0f), hover_at(-10.0f)).thrust_N == Approx(hover_N));
}

TEST_CASE("plugins/pid_inner: derivative = error kicks on a set-point step, measurement not") {
  gnc_state reference = hover_at(-1.0f);
  const gnc_state state = hover_at(-1.0f);
  ParamValues on_error(gnc_plugin_descriptor_PidInner);
  on_error.set("derivative", "error");
  Instance e(gnc_plugin_descriptor_PidInner, on_error);
  Instance m(gnc_plugin_descriptor_PidInner);
  e.control(0.0f, state, reference);
  m.control(0.0f, state, reference);
  reference.euler_rad[0] = 0.1f;  // roll reference steps by 0.1 rad
  const float proportional_and_integral = 0.065f * 0.1f + 0.005f * 0.1f * dt_s;
  CHECK(m.control(dt_s, state, reference).moment_B_N_m[0] == Approx(proportional_and_integral));
  CHECK(e.control(dt_s, state, reference).moment_B_N_m[0] ==
        Approx(proportional_and_integral + 0.01 * 0.1 / dt_s));  // + kd * de / dt
}

TEST_CASE("plugins/pid_inner: reset restores the behaviour right after init") {
  Instance c(gnc_plugin_descriptor_PidInner);
  gnc_state reference = hover_at(-1.0f);
  reference.euler_rad[0] = 0.1f;
  const float first = c.control(0.0f, hover_at(-1.0f), reference).moment_B_N_m[0];
  float t = dt_s, later = 0.0f;
  for (int k = 0; k < 500; ++k, t += dt_s)
    later = c.control(t, hover_at(-1.0f), reference).moment_B_N_m[0];
  CHECK(later > first + 1e-4f);  // the roll integral grew: 0.005 * 0.1 * 4.2 s = 2.1e-3
  c.reset();
  CHECK(c.control(0.0f, hover_at(-1.0f), reference).moment_B_N_m[0] == first);
}

TEST_CASE("plugins/pid_inner: a step with dt <= 0 does not integrate") {
  Instance c(gnc_plugin_descriptor_PidInner);
  gnc_state reference = hover_at(-1.0f);
  reference.euler_rad[0] = 0.1f;
  for (int k = 0; k < 10; ++k)
    CHECK(c.control(0.0f, hover_at(-1.0f), reference, 0.0f).moment_B_N_m[0] == Approx(0.0065));
  CHECK(c.control(0.0f, hover_at(-1.0f), reference, -1.0f).moment_B_N_m[0] == Approx(0.0065));
}

TEST_CASE("plugins/pid_inner: a vehicle without weight fails init with a message") {
  gnc_vehicle massless = thesis_quad();
  massless.mass_kg = 0.0f;
  Instance c(gnc_plugin_descriptor_PidInner, ParamValues(gnc_plugin_descriptor_PidInner),
             massless);
  CHECK(c.init_status == GNC_FAILED);
  CHECK(c.error.find("hover") != std::string::npos);
}

// ---- pid_cascaded ---------------------------------------------------------------------------

TEST_CASE("plugins/pid_cascaded: a +x error asks nose down: a negative pitching moment") {
  Instance c(gnc_plugin_descriptor_PidCascaded);
  REQUIRE(c.ok());
  gnc_state reference = hover_at(-1.0f);
  reference.pos_I_m[0] = 1.0f;
  const gnc_command u = c.control(0.0f, hover_at(-1.0f), reference);
  // theta_ref = -kp_x * 1 m = -0.1 rad; tau_theta = 0.055 * -0.1 (+ the tiny integral).
  CHECK(u.moment_B_N_m[1] == Approx(0.055 * -0.1 + 0.003 * -0.1 * dt_s));
  CHECK(u.moment_B_N_m[0] == 0.0f);
  CHECK(u.thrust_N == Approx(hover_N));
}

TEST_CASE("plugins/pid_cascaded: a +y error asks a positive roll: a positive rolling moment") {
  Instance c(gnc_plugin_descriptor_PidCascaded);
  gnc_state reference = hover_at(-1.0f);
  reference.pos_I_m[1] = 1.0f;
  const gnc_command u = c.control(0.0f, hover_at(-1.0f), reference);
  CHECK(u.moment_B_N_m[0] == Approx(0.065 * 0.1 + 0.005 * 0.1 * dt_s));  // phi_ref = +0.1 rad
  CHECK(u.moment_B_N_m[1] == 0.0f);
}

TEST_CASE("plugins/pid_cascaded: velocity toward the set point brakes (derivative on velocity)") {
  Instance c(gnc_plugin_descriptor_PidCascaded);
  gnc_state state = hover_at(-1.0f);
  state.vel_I_m_s[0] = 1.0f;  // at the set point, moving +x at 1 m/s
  // u_x = -kd_x * 1 = -0.12 rad, so theta_ref = +0.12 (nose up): a positive pitching moment.
  CHECK(c.control(0.0f, state, hover_at(-1.0f)).moment_B_N_m[1] ==
        Approx(0.055 * 0.12 + 0.003 * 0.12 * dt_s));
}

TEST_CASE("plugins/pid_cascaded: the tilt references are clamped to max_tilt_rad") {
  gnc_state reference = hover_at(-1.0f);
  reference.pos_I_m[0] = 100.0f;  // unclamped: theta_ref = -10 rad
  reference.pos_I_m[1] = -100.0f;
  Instance c(gnc_plugin_descriptor_PidCascaded);
  const gnc_command u = c.control(0.0f, hover_at(-1.0f), reference);
  CHECK(u.moment_B_N_m[1] == Approx(0.055 * -0.26 + 0.003 * -0.26 * dt_s));
  CHECK(u.moment_B_N_m[0] == Approx(0.065 * -0.26 + 0.005 * -0.26 * dt_s));
  ParamValues p(gnc_plugin_descriptor_PidCascaded);
  p.set("max_tilt_rad", 0.1);
  Instance tight(gnc_plugin_descriptor_PidCascaded, p);
  CHECK(tight.control(0.0f, hover_at(-1.0f), reference).moment_B_N_m[1] ==
        Approx(0.055 * -0.1 + 0.003 * -0.1 * dt_s));
}

TEST_CASE("plugins/pid_cascaded: the position error is taken in the yaw-aligned frame") {
  Instance c(gnc_plugin_descriptor_PidCascaded);
  gnc_state state = hover_at(-1.0f), reference = hover_at(-1.0f);
  state.euler_rad[2] = reference.euler_rad[2] = 90.0f * deg;  // nose along +y inertial
  reference.pos_I_m[0] = 1.0f;  // +x inertial is to the vehicle's left: roll left
  const gnc_command u = c.control(0.0f, state, reference);
  CHECK(u.moment_B_N_m[0] == Approx(0.065 * -0.1 + 0.005 * -0.1 * dt_s));
  CHECK(std::abs(u.moment_B_N_m[1]) < 1e-8f);  // cos(90 deg) in float: ~4e-8 of 5.5e-3
  CHECK(std::abs(u.moment_B_N_m[2]) < 1e-9f);
}

TEST_CASE("plugins/pid_cascaded: reset restores the behaviour right after init") {
  ParamValues p(gnc_plugin_descriptor_PidCascaded);
  p.set("gains_x", {0.1, 0.05, 0.12});
  Instance c(gnc_plugin_descriptor_PidCascaded, p);
  gnc_state reference = hover_at(-1.0f);
  reference.pos_I_m[0] = 0.5f;
  const gnc_command first = c.control(0.0f, hover_at(-1.0f), reference);
  float t = dt_s;
  for (int k = 0; k < 300; ++k, t += dt_s) c.control(t, hover_at(-1.0f), reference);
  CHECK(c.control(t, hover_at(-1.0f), reference).moment_B_N_m[1] < first.moment_B_N_m[1] - 1e-4f);
  c.reset();
  const gnc_command again = c.control(0.0f, hover_at(-1.0f), reference);
  CHECK(std::memcmp(&again, &first, sizeof first) == 0);
}

// Closed loop on the linearised hover model (fly_linear_hover in harness.hpp).
namespace {

struct StepResponse {
  float rise_90_s = -1.0f;        // first time the axis reaches 90 % of the step
  float worst_error_after = 0.0f; // largest |error| after `settle_from_s`
  float max_tilt_rad = 0.0f;
};

StepResponse fly_step(Instance& controller, const gnc_vehicle& v, int axis, float step_m,
                      float z_m, float duration_s, float settle_from_s) {
  gnc_state reference = hover_at(z_m);
  reference.pos_I_m[axis] = step_m;
  StepResponse r;
  const auto observe = [&](double t, const gnc_state& s) {
    const float error = std::abs(s.pos_I_m[axis] - step_m);
    if (r.rise_90_s < 0.0f && s.pos_I_m[axis] >= 0.9f * step_m) r.rise_90_s = float(t);
    if (t >= settle_from_s) r.worst_error_after = std::max(r.worst_error_after, error);
    r.max_tilt_rad =
        std::max({r.max_tilt_rad, std::abs(s.euler_rad[0]), std::abs(s.euler_rad[1])});
  };
  fly_linear_hover(controller, v, hover_at(z_m), reference, duration_s, observe);
  return r;
}

}  // namespace

TEST_CASE("plugins/pid_cascaded: the default gains fly the thesis quad 1 m in x or y in 2-5 s") {
  for (int axis : {0, 1}) {
    INFO("axis " << axis);
    Instance c(gnc_plugin_descriptor_PidCascaded);
    const StepResponse r = fly_step(c, thesis_quad(), axis, 1.0f, -1.0f, 15.0f, 6.0f);
    // Designed: 90 % in ~2.2 s, 11 % overshoot, within 5 % after ~4.9 s, ~7 deg of tilt.
    CHECK(r.rise_90_s > 1.5f);
    CHECK(r.rise_90_s < 3.0f);
    CHECK(r.worst_error_after < 0.05f);
    CHECK(r.max_tilt_rad < 10.0f * deg);  // inside the thesis's 10 deg small-angle region
  }
}

TEST_CASE("plugins/pid_cascaded: the Rolling Spider's digest gains settle 1 m steps in x and y") {
  ParamValues p(gnc_plugin_descriptor_PidCascaded);
  p.set("gains_x", {0.09, 0.0, 0.091})
      .set("gains_y", {0.1, 0.0, 0.0818})
      .set("gains_roll", {0.0034, 0.0, 0.00053414})
      .set("gains_pitch", {0.0045, 0.0, 0.00070695})
      .set("gains_yaw", {0.0004, 0.0, 0.00012})
      .set("gains_height", {0.8862, 0.0, 0.25035});
  for (int axis : {0, 1}) {
    INFO("axis " << axis);
    Instance c(gnc_plugin_descriptor_PidCascaded, p, rolling_spider());
    REQUIRE(c.ok());
    // Validation case: hover at 0.7 m, step 1 m (y; x checked alike) and hold for 20 s.
    const StepResponse r = fly_step(c, rolling_spider(), axis, 1.0f, -0.7f, 20.0f, 10.0f);
    // Expected: w_n ~ 1 rad/s, zeta ~ 0.4-0.45: 90 % in ~2 s, settled within 5 % by ~8 s.
    CHECK(r.rise_90_s > 1.0f);
    CHECK(r.rise_90_s < 3.0f);
    CHECK(r.worst_error_after < 0.05f);
    CHECK(r.max_tilt_rad < 10.0f * deg);
  }
}

// ---- open_loop ------------------------------------------------------------------------------

TEST_CASE("plugins/open_loop: the wrench applies for start_s <= t < end_s, zero outside") {
  ParamValues p(gnc_plugin_descriptor_OpenLoop);
  p.set("wrench", {5.8, 0.001, 0.0, 0.0}).set("start_s", 1.0).set("end_s", 2.0);
  Instance c(gnc_plugin_descriptor_OpenLoop, p);
  REQUIRE(c.ok());
  const gnc_state s = hover_at(0.0f);
  for (float t : {0.0f, 0.999f, 2.0f, 5.0f}) {
    INFO("t = " << t);
    const gnc_command u = c.control(t, s, s);
    CHECK(u.mode == GNC_COMMAND_WRENCH);
    CHECK(u.thrust_N == 0.0f);
    CHECK(u.moment_B_N_m[0] == 0.0f);
  }
  for (float t : {1.0f, 1.5f, 1.999f}) {
    INFO("t = " << t);
    const gnc_command u = c.control(t, s, s);
    CHECK(u.mode == GNC_COMMAND_WRENCH);
    CHECK(u.thrust_N == 5.8f);  // absolute: no trim added
    CHECK(u.moment_B_N_m[0] == 0.001f);
    CHECK(u.moment_B_N_m[1] == 0.0f);
    CHECK(u.moment_B_N_m[2] == 0.0f);
    for (float m : u.motor_thrust_N) CHECK(m == 0.0f);
  }
}

TEST_CASE("plugins/open_loop: motors mode sends the motor thrusts (motors 2 + 3: a roll)") {
  ParamValues p(gnc_plugin_descriptor_OpenLoop);
  p.set("mode", "motors").set("motors", {0.0, 1.5, 1.5, 0.0});
  Instance c(gnc_plugin_descriptor_OpenLoop, p);
  const gnc_command u = c.control(0.0f, hover_at(0.0f), hover_at(0.0f));
  CHECK(u.mode == GNC_COMMAND_MOTORS);
  CHECK(u.motor_thrust_N[0] == 0.0f);
  CHECK(u.motor_thrust_N[1] == 1.5f);
  CHECK(u.motor_thrust_N[2] == 1.5f);
  CHECK(u.motor_thrust_N[3] == 0.0f);
  CHECK(u.thrust_N == 0.0f);
}

TEST_CASE("plugins/open_loop: reset repeats the run after init") {
  ParamValues p(gnc_plugin_descriptor_OpenLoop);
  p.set("wrench", {5.8, 0.0, 0.0, 0.0}).set("end_s", 1.0);
  Instance c(gnc_plugin_descriptor_OpenLoop, p);
  const gnc_state s = hover_at(0.0f);
  const float before = c.control(0.5f, s, s).thrust_N;
  c.control(2.0f, s, s);
  c.reset();
  CHECK(c.control(0.5f, s, s).thrust_N == before);
  CHECK(before == 5.8f);
}

TEST_CASE("plugins/open_loop: defaults command nothing and an empty window fails init") {
  Instance zero(gnc_plugin_descriptor_OpenLoop);
  const gnc_command u = zero.control(0.0f, hover_at(0.0f), hover_at(0.0f));
  CHECK(u.thrust_N == 0.0f);
  ParamValues p(gnc_plugin_descriptor_OpenLoop);
  p.set("start_s", 3.0).set("end_s", 3.0);
  Instance empty(gnc_plugin_descriptor_OpenLoop, p);
  CHECK(empty.init_status == GNC_FAILED);
  CHECK(empty.error.find("end_s") != std::string::npos);
}
