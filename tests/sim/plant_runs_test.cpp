// The plant's fidelity through whole runs (scenario, flight core, plugins, simulator): the
// integrator's order with drag and motor lag, rotor spin directions, quaternion attitude.
#include <Eigen/Geometry>
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "run/simulation.hpp"
#include "memory_log.hpp"
#include "scratch.hpp"
#include "sim/rotation.hpp"

namespace fs = std::filesystem;
using gnc::run::RunStatus;

namespace {

using gnc::test::MemoryLog;

fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path file = gnc::test::scratch_file(name + ".toml");
  std::ofstream(file) << text;
  return file;
}

// The built-in plugins, loaded once: a scenario points into the registry, which must outlive it.
gnc::plugins::Registry& registry() {
  static gnc::plugins::Registry r = [] {
    gnc::plugins::Registry built_in;
    built_in.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
    return built_in;
  }();
  return r;
}

gnc::scenario::Scenario load(const fs::path& file) { return gnc::scenario::load_scenario(file, registry()); }

gnc::run::RunResult fly(const fs::path& file, MemoryLog& log) {
  return gnc::run::simulate(load(file), &log);
}

std::string load_error(const std::string& name, const std::string& text) {
  try {
    load(write_scenario(name, text));
  } catch (const gnc::Error& e) {
    return e.what();
  }
  return "(no error)";
}

const char* const state_columns[] = {"x_m",    "y_m",    "z_m",    "phi_rad", "theta_rad", "psi_rad",
                                     "vx_m_s", "vy_m_s", "vz_m_s", "p_rad_s", "q_rad_s",   "r_rad_s"};

// The truth at the log's last row (the run's end).
std::vector<double> final_state(const MemoryLog& log) {
  std::vector<double> x;
  for (const char* c : state_columns) x.push_back(log.last(c));
  return x;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// Open loop in the void, unequal motor thrusts (the vehicle climbs, rolls, pitches and yaws),
// every sensor and the flight computer at 25 Hz: on the grid of every physics rate used below,
// so the only steps are the physics steps (no event splits one) and the held command is exact.
std::string open_loop_flight(double physics_rate_hz, const std::string& extra) {
  return fmt::format(R"(name = "convergence"
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 0.6
dynamics = "nonlinear"
ground = false
physics_rate_hz = {}
[actuators]
saturation = false
{}
[sensors.imu]
rate_hz = 25.0
[sensors.magnetometer]
rate_hz = 25.0
[sensors.barometer]
rate_hz = 25.0
[sensors.ultrasonic]
rate_hz = 25.0
[sensors.optical_flow]
rate_hz = 25.0
[flight_computer]
rate_hz = 25.0
calibration_s = 0.0
[guidance]
plugin = "gnclab.go_to_point"
position_m = [0.0, 0.0, 0.0]
[controller]
plugin = "gnclab.open_loop"
mode = "motors"
motors = [1.62, 1.38, 1.55, 1.47]
)",
                     physics_rate_hz, extra);
}

// The error of the run's end state at physics steps h, h/2, h/4, h/8 against a run at h/64.
std::vector<double> end_errors(const std::string& name, double coarse_rate_hz, const std::string& extra) {
  auto end_state = [&](double rate_hz) {
    MemoryLog log;
    const fs::path file = write_scenario(fmt::format("{}_{}", name, rate_hz), open_loop_flight(rate_hz, extra));
    REQUIRE(fly(file, log).status == RunStatus::completed);
    return final_state(log);
  };
  const std::vector<double> reference = end_state(64 * coarse_rate_hz);
  std::vector<double> errors;
  for (double rate_hz = coarse_rate_hz; rate_hz <= 8 * coarse_rate_hz; rate_hz *= 2)
    errors.push_back(max_difference(end_state(rate_hz), reference));
  return errors;
}

// 4th order: the error falls by 2^4 = 16 per halving of the step. The next-order term and the
// reference's own error (64^-4 of the coarsest, 1/256 of the finest checked) move the ratio by
// well under 2 at these steps; a 1st-order step (the wrench held at the step's start) gives 2.
void check_fourth_order(const std::vector<double>& errors) {
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    CAPTURE(i);
    CAPTURE(errors[i]);
    CAPTURE(errors[i + 1]);
    const double ratio = errors[i] / errors[i + 1];
    CHECK(ratio >= 14.0);
    CHECK(ratio <= 18.0);
  }
}

constexpr double thesis_c_m = 0.016, thesis_Izz = 0.002317318;

}  // namespace

TEST_CASE("plant: with motor lag on, the physics step converges at 4th order (error / 16 per halving)") {
  // 20 ms lag (Sim 3's) from rest to the commanded thrusts: the motors rise through the run.
  check_fourth_order(end_errors("lag", 250, "motor_time_constant_s = 0.02"));
}

TEST_CASE("plant: with drag in a wind, the physics step converges at 4th order (error / 16 per halving)") {
  // k / m = 10 / s, strong drag, so that its error stands above rounding at these steps.
  check_fourth_order(end_errors("drag", 125, R"([environment.wind]
steady_m_s = [1.0, -0.5, 0.0]
drag_coeff_N_s_m = 5.88)"));
}

TEST_CASE("plant: with both drag and motor lag on, still 4th order") {
  check_fourth_order(end_errors("drag_lag", 250, R"(motor_time_constant_s = 0.02
[environment.wind]
steady_m_s = [1.0, -0.5, 0.0]
drag_coeff_N_s_m = 5.88)"));
}

// Rotor spin, seen from above. A rotor turning clockwise seen from above spins about +z_B
// (z down); the air's drag torque on it, c T, opposes that spin, and the motor's torque keeping
// it turning is reacted by the airframe: c T about -z_B. So the airframe's yaw moment is
// -c T n_i, n_i = +z_B for a clockwise rotor and -z_B for a counter-clockwise one.
double reaction_yaw_moment_N_m(const std::vector<std::string>& spin_from_above, const double thrust_N[4]) {
  double tau = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d spin_axis_B =
        spin_from_above[i] == "cw" ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(0, 0, -1);
    tau += (-thesis_c_m * thrust_N[i] * spin_axis_B).z();
  }
  return tau;
}

TEST_CASE("plant: motors 1 + 3 spinning clockwise seen from above (the thesis's wording) yaw negative") {
  // The motors 1 + 3 verification case with the spins the thesis's text gives. RotorPy, given
  // the thesis quad with M1/M3 clockwise from above, yaws to psi(1 s) = -6.90 rad.
  std::ifstream in(fs::path(GNCLAB_SOURCE_DIR) / "scenarios/verification/motors_1_3.toml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string vehicle = "[vehicle]\n";
  REQUIRE(text.find(vehicle) != std::string::npos);
  text.replace(text.find(vehicle), vehicle.size(), "[vehicle]\nspin = [\"cw\", \"ccw\", \"cw\", \"ccw\"]\n");
  MemoryLog log;
  REQUIRE(fly(write_scenario("motors_1_3_cw", text), log).status == RunStatus::completed);
  const double thrust_N[4] = {1.0, 0.0, 1.0, 0.0};
  const double tau_N_m = reaction_yaw_moment_N_m({"cw", "ccw", "cw", "ccw"}, thrust_N);
  CHECK(tau_N_m == doctest::Approx(-2 * thesis_c_m).epsilon(1e-15));
  const double t = log.last("t_s");
  REQUIRE(t == doctest::Approx(1.0));
  // A constant moment about a principal axis: psi = tau / (2 Izz) t^2, exact for RK4 to rounding.
  CHECK(log.last("psi_rad") == doctest::Approx(0.5 * tau_N_m / thesis_Izz * t * t).epsilon(1e-9));
  CHECK(log.last("psi_rad") == doctest::Approx(-6.90).epsilon(0.001));
}

TEST_CASE("plant: a yaw step through the mixer turns as the rotors' reaction torques say, for either spin set") {
  // 1 mN m of yaw commanded: the mixer (told the spins) splits it over the motors; the plant's
  // yaw follows the reaction torque of the thrusts the motors actually made (the log's), and
  // that torque is the one commanded. With the spins swapped the motor pattern swaps too.
  for (const char* spin : {R"(["ccw", "cw", "ccw", "cw"])", R"(["cw", "ccw", "cw", "ccw"])"}) {
    CAPTURE(spin);
    MemoryLog log;
    const fs::path file = write_scenario("yaw_step", fmt::format(R"(name = "yaw step"
[vehicle]
preset = "thesis-quad"
arm_y_m = 0.078125
spin = {}
[simulation]
duration_s = 2.0
dynamics = "nonlinear"
attitude = "euler"
ground = false
[actuators]
saturation = false
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.go_to_point"
position_m = [0.0, 0.0, 0.0]
[controller]
plugin = "gnclab.open_loop"
mode = "wrench"
wrench = [5.76828, 0.0, 0.0, 0.001]
)", spin));
    REQUIRE(fly(file, log).status == RunStatus::completed);
    std::vector<std::string> spins;
    for (const char* s = spin; *s; ++s)
      if (*s == '"') {
        const char* e = s + 1;
        while (*e != '"') ++e;
        spins.emplace_back(s + 1, e);
        s = e;
      }
    REQUIRE(spins.size() == 4);
    const double thrust_N[4] = {log.last("motor1_N"), log.last("motor2_N"), log.last("motor3_N"),
                                log.last("motor4_N")};
    const double tau_N_m = reaction_yaw_moment_N_m(spins, thrust_N);
    // The float mixer's rounding (~1.5e-7 N per motor of ~1.44 N) leaves up to 4 * 0.016 m *
    // 1.5e-7 N = 1e-8 N m of the 1e-3 commanded.
    CHECK(tau_N_m == doctest::Approx(0.001).epsilon(1e-5));
    const double t = log.last("t_s");
    CHECK(log.last("psi_rad") == doctest::Approx(0.5 * tau_N_m / thesis_Izz * t * t).epsilon(1e-7));
    // The counter-clockwise pair (seen from above) carries the extra thrust.
    const int ccw_motor = spins[0] == "ccw" ? 0 : 1;
    CHECK(thrust_N[ccw_motor] > thrust_N[1 - ccw_motor]);
  }
}

TEST_CASE("scenario: a vehicle without a preset must state its motors' spin; a wrong spin names the element") {
  const std::string rest = R"(mass_kg = 0.5
inertia_kg_m2 = [0.003, 0.004, 0.005]
arm_x_m = 0.1
arm_y_m = 0.1
max_thrust_N = 3.0
[simulation]
duration_s = 1.0
[guidance]
plugin = "gnclab.go_to_point"
[controller]
plugin = "gnclab.open_loop"
)";
  const std::string missing = load_error("no_spin", "[vehicle]\n" + rest);
  CHECK(missing.find("no_spin.toml:1:1: vehicle.spin: missing required key; give each motor's "
                     "spin seen from above, M1..M4") != std::string::npos);
  const std::string wrong = load_error("bad_spin", "[vehicle]\nspin = [\"ccw\", \"cw\", \"ccww\", \"cw\"]\n" + rest);
  CAPTURE(wrong);
  CHECK(wrong.find("bad_spin.toml:2:22: vehicle.spin[2]: unknown value 'ccww' (did you mean 'ccw'?)") !=
        std::string::npos);
  const std::string short_list = load_error("short_spin", "[vehicle]\nspin = [\"ccw\", \"cw\"]\n" + rest);
  CHECK(short_list.find("short_spin.toml:2:8: vehicle.spin: expected 4 directions seen from above") !=
        std::string::npos);
  const gnc::scenario::Scenario stated =
      load(write_scenario("spin", "[vehicle]\nspin = [\"cw\", \"ccw\", \"cw\", \"ccw\"]\n" + rest));
  CHECK(stated.vehicle.yaw_sign(0) == -1.0);
  CHECK(stated.vehicle.yaw_sign(1) == 1.0);
}

TEST_CASE("scenario: attitude is the nonlinear model's choice; quaternion with the linear model is an error") {
  const std::string rest = R"([guidance]
plugin = "gnclab.go_to_point"
[controller]
plugin = "gnclab.open_loop"
)";
  const std::string text = "[vehicle]\npreset = \"thesis-quad\"\n[simulation]\nduration_s = 1.0\n";
  CHECK(load(write_scenario("default_attitude", text + rest)).simulation.attitude ==
        gnc::sim::Attitude::quaternion);
  CHECK(load(write_scenario("euler", text + "attitude = \"euler\"\n" + rest)).simulation.attitude ==
        gnc::sim::Attitude::euler);
  const std::string error =
      load_error("linear_quaternion", text + "dynamics = \"linear\"\nattitude = \"quaternion\"\n" + rest);
  CHECK(error.find("linear_quaternion.toml:6:12: simulation.attitude: the linear model integrates "
                   "Euler angles") != std::string::npos);
}

// A body with equal principal moments keeps a constant body rate without torque, and turns as
// R_IB(t) = R_IB(0) exp(t [omega]x): a closed form through every attitude, pitch +-90 deg
// included, which the Euler-angle kinematics cannot pass.
TEST_CASE("plant: quaternion attitude tumbles through pitch +-90 deg as the closed form, reported as Euler angles") {
  MemoryLog log;
  const fs::path file = write_scenario("tumble", R"(name = "isotropic tumble"
[vehicle]
mass_kg = 0.5
inertia_kg_m2 = [0.003, 0.003, 0.003]
arm_x_m = 0.1
arm_y_m = 0.1
max_thrust_N = 3.0
yaw_coeff_m = 0.01
spin = ["ccw", "cw", "ccw", "cw"]
[simulation]
duration_s = 6.0
dynamics = "nonlinear"
ground = false
[initial]
body_rates_rad_s = [0.6, 1.9, -0.6]
[actuators]
saturation = false
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.go_to_point"
position_m = [0.0, 0.0, 0.0]
[controller]
plugin = "gnclab.open_loop"
mode = "motors"
motors = [0.0, 0.0, 0.0, 0.0]
)");
  REQUIRE(fly(file, log).status == RunStatus::completed);
  const Eigen::Vector3d omega_B(0.6, 1.9, -0.6);
  double max_pitch_rad = 0, max_error = 0;
  for (std::size_t k = 0; k < log.size(); ++k) {
    const double t = log.at(k, "t_s");
    const Eigen::Matrix3d R_IB =
        gnc::sim::rotation_BI(log.at(k, "phi_rad"), log.at(k, "theta_rad"), log.at(k, "psi_rad")).transpose();
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(omega_B.norm() * t, omega_B.normalized()).toRotationMatrix();
    max_error = std::max(max_error, (R_IB - expected).cwiseAbs().maxCoeff());
    max_pitch_rad = std::max(max_pitch_rad, std::abs(log.at(k, "theta_rad")));
  }
  // Body x turns on a cone about omega at the angle omega makes with -z_I (|p| = |r|): it points
  // straight up once a turn, gimbal lock exactly; the 119 Hz log samples come within 1 deg.
  CHECK(max_pitch_rad > (90.0 - 1.0) * M_PI / 180);
  // RK4 at 1 kHz on a rotation of 2 rad/s: (h w)^4 = 1.6e-11 per unit time, 6 s.
  CHECK(max_error < 1e-9);
}

// lqr_full is designed at psi = 0 and turns the horizontal errors into the heading frame. The
// mission turned by 90 deg about the vertical (waypoints, initial heading and yaw reference) is
// then, seen from the vehicle, the same flight: its position errors are the psi = 0 flight's
// turned by 90 deg. Without the heading frame the yawed flight couples x into y and spirals.
TEST_CASE("lqr_full: a waypoint flight at psi = 90 deg has the errors of the same flight at psi = 0") {
  auto flight = [](const char* yaw_rad, const char* waypoints, const char* euler_deg) {
    return fmt::format(R"(name = "lqr_full heading"
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 30.0
dynamics = "nonlinear"
ground = true
[initial]
euler_deg = {}
[actuators]
saturation = true
motor_time_constant_s = 0.02
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.waypoint"
waypoints_m = {}
radius_m = 0.1
dwell_s = 2.0
yaw_rad = {}
[controller]
plugin = "gnclab.lqr_full"
)", euler_deg, waypoints, yaw_rad);
  };
  MemoryLog north, east;
  REQUIRE(fly(write_scenario("heading_0", flight("0.0", "[[0.0, 0.0, -1.0], [1.0, 0.0, -1.0], [1.0, 1.0, -1.0], [0.0, 0.0, -1.0]]",
                                                 "[0.0, 0.0, 0.0]")),
              north).status == RunStatus::completed);
  // (x, y) turned by +90 deg: (-y, x).
  REQUIRE(fly(write_scenario("heading_90", flight("1.5707963267948966",
                                                  "[[0.0, 0.0, -1.0], [0.0, 1.0, -1.0], [-1.0, 1.0, -1.0], [0.0, 0.0, -1.0]]",
                                                  "[0.0, 0.0, 90.0]")),
              east).status == RunStatus::completed);
  REQUIRE(north.size() == east.size());
  double max_difference_m = 0, max_error_m = 0;
  for (std::size_t k = 0; k < north.size(); ++k) {
    const double ex = north.at(k, "ref_x_m") - north.at(k, "x_m");
    const double ey = north.at(k, "ref_y_m") - north.at(k, "y_m");
    const double ez = north.at(k, "ref_z_m") - north.at(k, "z_m");
    const double turned_ex = east.at(k, "ref_y_m") - east.at(k, "y_m");    // = ex
    const double turned_ey = -(east.at(k, "ref_x_m") - east.at(k, "x_m"));  // = ey
    const double turned_ez = east.at(k, "ref_z_m") - east.at(k, "z_m");
    max_difference_m = std::max({max_difference_m, std::abs(turned_ex - ex), std::abs(turned_ey - ey),
                                 std::abs(turned_ez - ez)});
    max_error_m = std::max(max_error_m, std::hypot(ex, ey));
  }
  CHECK(north.last("guidance.waypoint_index") == 3.0);
  CHECK(max_error_m > 0.5);  // the flight does move: 1 m steps between waypoints
  // Equal to the float ABI's rounding (1e-7 relative on states of order 1, amplified little by a
  // stable loop), not to the centimetres a coupled loop would differ by.
  CHECK(max_difference_m < 1e-4);
}

TEST_CASE("faults: the faulty-ESC free flight on noisy estimates passes through recovery to shutdown") {
  MemoryLog log;
  const gnc::run::RunResult r =
      fly(fs::path(GNCLAB_SOURCE_DIR) / "scenarios/faults/faulty_esc_free_flight_estimates.toml", log);
  CAPTURE(r.message);
  REQUIRE(r.metrics.recovery_entered_s > 15.0);  // after the fault began
  CHECK(r.metrics.shutdown_s > r.metrics.recovery_entered_s);
  // The supervisor decides on the estimate: at each transition the estimated tilt has just
  // crossed its threshold (15 deg, then 20 deg), within a tick or two.
  double tilt_at_recovery = -1, tilt_at_shutdown = -1;
  for (std::size_t i = 1; i < log.size(); ++i) {
    const double tilt_deg =
        std::max(std::abs(log.at(i, "est_phi_rad")), std::abs(log.at(i, "est_theta_rad"))) * 180 / M_PI;
    if (log.at(i, "mode") == 2.0 && log.at(i - 1, "mode") == 1.0 && tilt_at_recovery < 0) tilt_at_recovery = tilt_deg;
    if (log.at(i, "mode") == 3.0 && log.at(i - 1, "mode") != 3.0) tilt_at_shutdown = tilt_deg;
  }
  CHECK(tilt_at_recovery >= 15.0);
  CHECK(tilt_at_recovery < 17.0);
  CHECK(tilt_at_shutdown >= 20.0);
  CHECK(tilt_at_shutdown < 22.0);
}
