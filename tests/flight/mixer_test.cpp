// The mixer (firmware/core) against the rotor wrench of the simulator (host/sim): the two
// implement the same matrix M of digest section 3, one inverted, one forward.
#include <doctest/doctest.h>

#include "core/mixer.hpp"
#include "sim/actuators.hpp"
#include "sim/vehicle.hpp"

using gnc::flight::Mixer;

namespace {
const gnc::sim::Vehicle quad = gnc::sim::thesis_quad();
const gnc_vehicle abi = gnc::sim::to_abi(quad, 119.0);
// The presets' spins (ccw, cw, ccw, cw seen from above): the thesis's [c -c c -c] yaw row.
// Float mixer on wrenches of order 1 N / 0.01 N m: float rounding is ~1e-7 relative.
constexpr double tol_N = 1e-5, tol_N_m = 1e-7;

gnc::sim::Wrench sim_wrench(float t1, float t2, float t3, float t4) {
  return gnc::sim::wrench_from_motors(quad, {t1, t2, t3, t4});
}
}  // namespace

TEST_CASE("mixer round trip: motors_from_wrench then wrench_from_motors returns the wrench") {
  const Mixer mixer(abi);
  REQUIRE(mixer.ok());
  const float wrench[4] = {6.1f, 0.012f, -0.02f, 0.003f};
  float motors[4], back[4];
  mixer.motors_from_wrench(wrench, motors);
  mixer.wrench_from_motors(motors, back);
  CHECK(back[0] == doctest::Approx(wrench[0]).epsilon(1e-6));
  for (int i = 1; i < 4; ++i) CHECK(std::abs(back[i] - wrench[i]) < tol_N_m);
}

TEST_CASE("command through the mixer equals the command fed straight into the dynamics") {
  // The simulator's rotor model (double) applied to the mixer's motor thrusts gives back the
  // commanded wrench: the actuator block is transparent when nothing saturates.
  const Mixer mixer(abi);
  const float wrench[4] = {5.768f, 0.001f, -0.002f, 0.0005f};
  float m[4];
  mixer.motors_from_wrench(wrench, m);
  const gnc::sim::Wrench w = sim_wrench(m[0], m[1], m[2], m[3]);
  CHECK(std::abs(w.thrust_N - wrench[0]) < tol_N);
  for (int i = 0; i < 3; ++i) CHECK(std::abs(w.moment_B_N_m[i] - wrench[i + 1]) < tol_N_m);
}

TEST_CASE("hover trim splits over the motors by the arm geometry and sums to m g") {
  const Mixer mixer(abi);
  const float hover[4] = {float(quad.hover_thrust_N()), 0, 0, 0};
  float m[4];
  mixer.motors_from_wrench(hover, m);
  CHECK(m[0] + m[1] + m[2] + m[3] == doctest::Approx(5.76828).epsilon(1e-6));  // 0.588 * 9.81
  // L_y front 76 mm, rear 80 mm: zero pitching moment needs the rear motors slightly lighter.
  CHECK(m[2] < m[1]);
  CHECK(m[3] < m[0]);
}

TEST_CASE("per-motor verification cases (thesis chapter 6) give the expected wrench signs") {
  const float t = 1.0f;
  SUBCASE("all four equal: pure thrust") {
    const gnc::sim::Wrench w = sim_wrench(t, t, t, t);
    CHECK(w.thrust_N == doctest::Approx(4.0));
    CHECK(std::abs(w.moment_B_N_m[0]) < 1e-12);  // L_x equal on both sides
    // L_y front 76 mm vs rear 80 mm: (0.076 + 0.076 - 0.080 - 0.080) * 1 N = -0.008 N m.
    CHECK(w.moment_B_N_m[1] == doctest::Approx(-0.008));
    CHECK(std::abs(w.moment_B_N_m[2]) < 1e-12);
  }
  SUBCASE("motors 2 + 3 (right side): negative rolling moment only") {
    const gnc::sim::Wrench w = sim_wrench(0, t, t, 0);
    CHECK(w.moment_B_N_m[0] == doctest::Approx(-2 * 0.081));
    CHECK(std::abs(w.moment_B_N_m[2]) < 1e-12);  // M2 and M3 spin opposite ways: cancel
  }
  SUBCASE("motors 1 + 2 (front): positive pitching moment only") {
    const gnc::sim::Wrench w = sim_wrench(t, t, 0, 0);
    CHECK(w.moment_B_N_m[1] == doctest::Approx(2 * 0.076));
    CHECK(std::abs(w.moment_B_N_m[0]) < 1e-12);
    CHECK(std::abs(w.moment_B_N_m[2]) < 1e-12);
  }
  SUBCASE("motors 1 + 3 (the preset's counter-clockwise pair seen from above): positive yawing moment only") {
    const gnc::sim::Wrench w = sim_wrench(t, 0, t, 0);
    CHECK(w.moment_B_N_m[2] == doctest::Approx(2 * quad.yaw_coeff_m));
    CHECK(std::abs(w.moment_B_N_m[0]) < 1e-12);  // L_x equal
    // M1 front (76 mm) and M3 rear (80 mm): 0.076 - 0.080 = -0.004 N m of pitch remains.
    CHECK(w.moment_B_N_m[1] == doctest::Approx(-0.004));
  }
}

TEST_CASE("saturation clips each motor to [idle, max] and reports it") {
  const Mixer mixer(abi);
  float m[4] = {-1.0f, 0.5f, 100.0f, abi.idle_thrust_N};
  CHECK(mixer.saturate(m));
  CHECK(m[0] == abi.idle_thrust_N);
  CHECK(m[1] == 0.5f);
  CHECK(m[2] == abi.max_thrust_N[2]);
  float inside[4] = {1.0f, 1.0f, 1.0f, 1.0f};
  CHECK_FALSE(mixer.saturate(inside));
}

TEST_CASE("a geometry without arms is reported as a singular mixer") {
  gnc_vehicle bad = abi;
  for (float& l : bad.arm_x_m) l = 0;
  CHECK_FALSE(Mixer(bad).ok());
}

TEST_CASE("the mixer takes each motor's yaw sign from the vehicle's spins: it inverts the plant for either set") {
  // The thesis's wording (M1 and M3 clockwise seen from above) flips every yaw sign; the mixer
  // told so puts a positive yaw command on M2 and M4, and the plant with the same spins turns
  // the commanded way. A mixer assuming the other spins would yaw the airframe backwards.
  gnc::sim::Vehicle flipped = quad;
  flipped.spin = {gnc::sim::Spin::cw, gnc::sim::Spin::ccw, gnc::sim::Spin::cw, gnc::sim::Spin::ccw};
  const Mixer mixer(gnc::sim::to_abi(flipped, 119.0));  // rotor_spin carries the spins
  const Mixer assuming_preset(abi);
  const float wrench[4] = {5.768f, 0.0f, 0.0f, 0.002f};
  float m[4], wrong[4];
  mixer.motors_from_wrench(wrench, m);
  assuming_preset.motors_from_wrench(wrench, wrong);
  CHECK(m[1] > m[0]);  // the counter-clockwise pair (M2, M4 here) carries the yaw
  const gnc::sim::Wrench w = gnc::sim::wrench_from_motors(flipped, {m[0], m[1], m[2], m[3]});
  CHECK(std::abs(w.moment_B_N_m[2] - wrench[3]) < tol_N_m);
  const gnc::sim::Wrench backwards = gnc::sim::wrench_from_motors(flipped, {wrong[0], wrong[1], wrong[2], wrong[3]});
  CHECK(std::abs(backwards.moment_B_N_m[2] + wrench[3]) < tol_N_m);
}
