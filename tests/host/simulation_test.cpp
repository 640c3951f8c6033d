// Whole runs through the runner: scenario files, loaded plugins, the flight core and the
// simulator together.
#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.hpp"
#include "run/simulation.hpp"
#include "memory_log.hpp"
#include "scratch.hpp"
#include "sim/rotation.hpp"

namespace fs = std::filesystem;
using gnc::run::RunStatus;

namespace {

using gnc::test::MemoryLog;

gnc::plugins::Registry registry_with(const std::vector<fs::path>& extra = {}) {
  gnc::plugins::Registry r;
  r.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  for (const fs::path& f : extra) r.add_folder(f);
  return r;
}

fs::path scenario_path(const std::string& relative) {
  return fs::path(GNCLAB_SOURCE_DIR) / "scenarios" / relative;
}

using gnc::test::scratch_file;

// A scenario written to a temporary file (for cases the shipped scenarios do not cover).
fs::path write_scenario(const std::string& name, const std::string& text) {
  const fs::path file = scratch_file(name + ".toml");
  std::ofstream(file) << text;
  return file;
}

gnc::run::RunResult fly(const fs::path& file, MemoryLog* log,
                        gnc::plugins::Registry registry = registry_with()) {
  const gnc::scenario::Scenario sc = gnc::scenario::load_scenario(file, registry);
  return gnc::run::simulate(sc, log);
}

constexpr double m = 0.588, g = 9.81;
constexpr double Iyy = 0.003543197;

// The command crosses the float ABI and the float mixer (as on the board). Each motor thrust
// (~1.4 N) is then exact to ~1.5e-7 N, so a wrench meant to be pure leaves a residual moment of
// up to ~2 * 0.08 m * 1.5e-7 N, bounded here by 3e-8 N m. Open loop, that residual turns the
// vehicle by 0.5 (r/I) t^2 and, through x_ddot = -g theta, moves it by g (r/I) t^4 / 24.
constexpr double residual_moment_N_m = 3e-8;
double residual_angle_rad(double t) { return 0.5 * residual_moment_N_m / Iyy * t * t; }
double residual_drift_m(double t) { return g * residual_moment_N_m / Iyy * t * t * t * t / 24; }

}  // namespace

TEST_CASE("thrust step 5.8 N climbs as 0.5 (T - m g)/m t^2 on both models") {
  for (const char* file : {"verification/thrust_step_linear.toml", "verification/thrust_step_nonlinear.toml"}) {
    CAPTURE(file);
    MemoryLog log;
    const gnc::run::RunResult r = fly(scenario_path(file), &log);
    REQUIRE(r.status == RunStatus::completed);
    const double t = log.last("t_s");
    CHECK(t == doctest::Approx(10.0).epsilon(1e-12));
    const double expected_height_m = 0.5 * (5.8 - m * g) / m * t * t;  // 2.697 m
    // The 5.8 N command crosses the float ABI and the float mixer: ~1e-6 N, 3e-5 relative.
    CHECK(-log.last("z_m") == doctest::Approx(expected_height_m).epsilon(1e-4));
    for (const char* angle : {"phi_rad", "theta_rad"})
      CHECK(std::abs(log.last(angle)) < residual_angle_rad(t));
    for (const char* position : {"x_m", "y_m"})
      CHECK(std::abs(log.last(position)) < residual_drift_m(t));  // 3.5 cm after 10 s
  }
}

TEST_CASE("thinner air: the same 6.5 N command lifts as rho / 1.225 of it, and in the dynamic ISA too") {
  auto height_after_10s_m = [](const std::string& environment) {
    const fs::path file = write_scenario("thin_air", R"(
[vehicle]
preset = "thesis-quad"
arm_y_m = 0.078125
[simulation]
duration_s = 10.0
dynamics = "nonlinear"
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
wrench = [6.5, 0.0, 0.0, 0.0]
[environment]
)" + environment);
    MemoryLog log;
    REQUIRE(fly(file, &log).status == RunStatus::completed);
    // The log shows the thrust felt; at the first tick the vehicle is still at 0 m.
    return std::pair{-log.last("z_m"), log.at(1, "motor1_N") / log.at(1, "motor1_cmd_N")};
  };
  const auto [sea_level_m, sea_level_ratio] = height_after_10s_m("");
  CHECK(sea_level_ratio == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(sea_level_m == doctest::Approx(0.5 * (6.5 - m * g) / m * 100).epsilon(1e-4));
  const auto [thin_m, thin_ratio] = height_after_10s_m("air_density_kg_m3 = 1.1\n");
  CHECK(thin_ratio == doctest::Approx(1.1 / 1.225).epsilon(1e-6));
  CHECK(thin_m == doctest::Approx(0.5 * (6.5 * 1.1 / 1.225 - m * g) / m * 100).epsilon(1e-4));
  // 1000 m above sea level in the ISA: rho = 1.1117 kg/m^3 (ISO 2533), gravity 3 mm/s^2 less.
  const auto [high_m, high_ratio] =
      height_after_10s_m("model = \"dynamic\"\nground_altitude_msl_m = 1000.0\n");
  CHECK(high_ratio == doctest::Approx(1.1117 / 1.225).epsilon(2e-4));
  CHECK(high_m < sea_level_m - 2.0);
}

TEST_CASE("equilibrium on the linear model: nothing moves") {
  MemoryLog log;
  REQUIRE(fly(scenario_path("verification/equilibrium_linear.toml"), &log).status == RunStatus::completed);
  // Trim crosses the float ABI: |T - m g| <= 5e-7 N, so z moves at most 0.5 * 5e-7/0.588 * 100 m.
  CHECK(std::abs(log.last("z_m")) < 5e-5);
  const double t = log.last("t_s");
  for (const char* c : {"phi_rad", "theta_rad", "psi_rad"}) CHECK(std::abs(log.last(c)) < residual_angle_rad(t));
  for (const char* c : {"x_m", "y_m"}) CHECK(std::abs(log.last(c)) < residual_drift_m(t));
}

TEST_CASE("moment steps on the linear model: pure rotation, angle = 0.5 tau / I t^2") {
  const struct { const char* file; const char* angle; double inertia; } cases[] = {
      {"verification/roll_step_linear.toml", "phi_rad", 0.002390945},
      {"verification/pitch_step_linear.toml", "theta_rad", 0.003543197},
      {"verification/yaw_step_linear.toml", "psi_rad", 0.002317318}};
  for (const auto& c : cases) {
    CAPTURE(c.file);
    MemoryLog log;
    REQUIRE(fly(scenario_path(c.file), &log).status == RunStatus::completed);
    const double t = log.last("t_s");
    // Logged angles are wrapped (roll reaches 5.2 rad in 5 s): check the body rate, which the
    // linear model integrates exactly as rate = tau / I * t, and the angle before it wraps.
    const char* rate = std::string(c.angle) == "phi_rad" ? "p_rad_s"
                       : std::string(c.angle) == "theta_rad" ? "q_rad_s" : "r_rad_s";
    CHECK(log.last(rate) == doctest::Approx(0.001 / c.inertia * t).epsilon(1e-4));
    const std::size_t one_second = 119;  // tick 119 at exactly 1 s
    CHECK(log.at(one_second, c.angle) == doctest::Approx(0.5 * 0.001 / c.inertia).epsilon(1e-4));
    for (const char* other : {"phi_rad", "theta_rad", "psi_rad"})
      if (std::string(other) != c.angle) CHECK(std::abs(log.last(other)) < residual_angle_rad(t));
    CHECK(std::abs(log.last("z_m")) < 5e-5);  // trim thrust: no height change
  }
}

TEST_CASE("moment step on the nonlinear model without thrust: rotates and falls under gravity") {
  MemoryLog log;
  REQUIRE(fly(scenario_path("verification/roll_step_nonlinear.toml"), &log).status == RunStatus::completed);
  const double t = log.last("t_s");
  CHECK(log.last("z_m") == doctest::Approx(0.5 * g * t * t).epsilon(1e-9));
  CHECK(log.last("p_rad_s") == doctest::Approx(0.001 / 0.002390945 * t).epsilon(1e-4));
}

TEST_CASE("per-motor cases through the actuator block") {
  SUBCASE("motors 2 + 3 roll the vehicle left (negative roll), nothing else turns") {
    MemoryLog log;
    REQUIRE(fly(scenario_path("verification/motors_2_3.toml"), &log).status == RunStatus::completed);
    const double t = log.last("t_s");
    CHECK(log.last("p_rad_s") == doctest::Approx(-2 * 0.081 / 0.002390945 * t).epsilon(1e-9));
    CHECK(std::abs(log.last("q_rad_s")) < 1e-12);
    CHECK(std::abs(log.last("r_rad_s")) < 1e-12);
  }
  SUBCASE("motors 1 + 2 pitch the nose up") {
    MemoryLog log;
    const gnc::run::RunResult r = fly(scenario_path("verification/motors_1_2.toml"), &log);
    REQUIRE(r.status == RunStatus::completed);
    const double t = log.last("t_s");
    CHECK(log.last("q_rad_s") == doctest::Approx(2 * 0.078125 / Iyy * t).epsilon(1e-9));
    // Motor thrusts commanded directly still count as a moment in the metrics.
    CHECK(r.metrics.moment_rms_N_m == doctest::Approx(2 * 0.078125).epsilon(1e-9));
    CHECK(std::abs(log.last("p_rad_s")) < 1e-12);
    CHECK(std::abs(log.last("r_rad_s")) < 1e-12);
  }
  SUBCASE("motors 1 + 3 yaw positive") {
    MemoryLog log;
    REQUIRE(fly(scenario_path("verification/motors_1_3.toml"), &log).status == RunStatus::completed);
    const double t = log.last("t_s");
    CHECK(log.last("r_rad_s") == doctest::Approx(2 * 0.016 / 0.002317318 * t).epsilon(1e-9));
    CHECK(std::abs(log.last("p_rad_s")) < 1e-12);
    CHECK(std::abs(log.last("q_rad_s")) < 1e-12);
  }
  SUBCASE("all four equal: pure thrust, 4 N against 5.77 N of weight: falls without turning") {
    MemoryLog log;
    REQUIRE(fly(scenario_path("verification/motors_all_four.toml"), &log).status == RunStatus::completed);
    const double t = log.last("t_s");
    for (const char* rate : {"p_rad_s", "q_rad_s", "r_rad_s"}) CHECK(std::abs(log.last(rate)) < 1e-12);
    CHECK(log.last("z_m") == doctest::Approx(0.5 * (g - 4.0 / m) * t * t).epsilon(1e-9));
  }
}

TEST_CASE("the flight computer runs at its exact times: 119 Hz is not rounded to 1 kHz ticks") {
  MemoryLog log;
  REQUIRE(fly(scenario_path("verification/thrust_step_nonlinear.toml"), &log).status == RunStatus::completed);
  REQUIRE(log.size() == 1191);  // ticks at j / 119 s for j = 0 .. 1190 within 10 s
  for (std::size_t j : {1u, 7u, 118u, 500u, 1190u})
    CHECK(log.at(j, "t_s") == double(j) / 119.0);
}

TEST_CASE("Rolling Spider validation flight reaches and holds its set points, then lands") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(scenario_path("validation/rolling_spider.toml"), &log);
  REQUIRE(r.status == RunStatus::completed);
  const double rate = 200.0;
  auto row_at = [&](double t) { return std::size_t(t * rate); };
  // Hover at 0.7 m before the y step (14 s: settled, 1 s before the step): within 5 cm.
  CHECK(std::abs(-log.at(row_at(14.0), "z_m") - 0.7) < 0.05);
  CHECK(std::abs(log.at(row_at(14.0), "y_m")) < 0.05);
  // +1 m in y, held from 15 s: within 5 cm of 1 m by 30 s and still at 35 s; height kept.
  for (double t : {30.0, 34.9}) {
    CHECK(std::abs(log.at(row_at(t), "y_m") - 1.0) < 0.05);
    CHECK(std::abs(-log.at(row_at(t), "z_m") - 0.7) < 0.05);
  }
  // Landed after 35 s: on the ground at the end, softly (no crash).
  CHECK(log.last("on_ground") == 1.0);
  CHECK_FALSE(r.metrics.crashed);
  CHECK(r.metrics.max_tilt_deg < 15.0);
}

TEST_CASE("the demo takes off and flies every waypoint in order") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(scenario_path("demo/hover_waypoints.toml"), &log);
  REQUIRE(r.status == RunStatus::completed);
  REQUIRE(log.has("guidance.waypoint_index"));
  CHECK(log.last("guidance.waypoint_index") == 3.0);  // the last of four
  CHECK(std::abs(log.last("x_m")) < 0.1);
  CHECK(std::abs(log.last("y_m")) < 0.1);
  CHECK(std::abs(log.last("z_m") + 1.0) < 0.1);
  CHECK(r.metrics.max_tilt_deg < 15.0);  // never reaches the thesis's recovery threshold
}

TEST_CASE("the same scenario and seed give a bit-identical log") {
  std::string text[2];
  for (int i = 0; i < 2; ++i) {
    const fs::path file = scratch_file("determinism_" + std::to_string(i) + ".csv");
    {
      gnc::run::CsvLog log(file);
      gnc::plugins::Registry registry = registry_with();
      const auto sc = gnc::scenario::load_scenario(scenario_path("demo/hover_waypoints.toml"), registry);
      REQUIRE(gnc::run::simulate(sc, &log).status == RunStatus::completed);
    }
    std::ifstream in(file, std::ios::binary);
    text[i] = std::string(std::istreambuf_iterator<char>(in), {});
  }
  CHECK(text[0].size() > 100000);
  CHECK(text[0] == text[1]);
}

TEST_CASE("a decimated log keeps every N-th tick's row as the full log has it, and the last") {
  gnc::plugins::Registry registry = registry_with();
  gnc::scenario::Scenario sc = gnc::scenario::load_scenario(scenario_path("demo/hover_waypoints.toml"), registry);
  MemoryLog full, decimated;
  REQUIRE(gnc::run::simulate(sc, &full).status == RunStatus::completed);
  sc.output.log_decimation = 7;
  REQUIRE(gnc::run::simulate(sc, &decimated).status == RunStatus::completed);
  const std::size_t ticks = full.size();
  REQUIRE(ticks == 7141);  // 60 s at 119 Hz, both ends: 7140 is a multiple of 7, so no extra row
  REQUIRE(decimated.size() == 1021);
  for (std::size_t i = 0; i < decimated.size(); ++i) {
    CHECK(decimated.at(i, "tick") == double(7 * i));
    CHECK(decimated.at(i, "z_m") == full.at(7 * i, "z_m"));
    CHECK(decimated.at(i, "est_theta_rad") == full.at(7 * i, "est_theta_rad"));
  }
}

namespace {
// 3 s from rest on the ground, flown by one of the misbehaving test controllers.
fs::path faulty_controller_scenario(const std::string& name, const std::string& controller,
                                    const std::string& params = "") {
  return write_scenario(name, fmt::format(R"(
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 3.0
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.go_to_point"
[controller]
plugin = "{}"
{}
)", controller, params));
}
}  // namespace

TEST_CASE("a plugin producing NaN stops the run, naming the plugin and the time") {
  const fs::path file = faulty_controller_scenario("nan", "test.nan_after_1s");
  MemoryLog log;
  const gnc::run::RunResult r =
      fly(file, &log, registry_with({fs::path(GNCLAB_FIXTURES_DIR) / "faulty"}));
  CHECK(r.status == RunStatus::non_finite);
  CHECK(r.message.find("test.nan_after_1s") != std::string::npos);
  CHECK(r.message.find("t = 1.00") != std::string::npos);  // first tick at or after 1 s: 119/119
  CHECK(r.end_time_s == doctest::Approx(1.0));
  CHECK(log.size() == 119);  // the rows before the fault are kept

  // Decimated, the last tick flown before the fault still ends the log.
  gnc::plugins::Registry registry = registry_with({fs::path(GNCLAB_FIXTURES_DIR) / "faulty"});
  gnc::scenario::Scenario sc = gnc::scenario::load_scenario(file, registry);
  sc.output.log_decimation = 50;
  MemoryLog decimated;
  CHECK(gnc::run::simulate(sc, &decimated).status == RunStatus::non_finite);
  REQUIRE(decimated.size() == 4);  // ticks 0, 50, 100 and 118
  CHECK(decimated.at(2, "tick") == 100);
  CHECK(decimated.last("tick") == 118);
  CHECK(decimated.last("z_m") == log.last("z_m"));
}

TEST_CASE("a plugin that fails in step stops the run with its own message") {
  const fs::path file = faulty_controller_scenario("step_fails", "test.step_fails");
  const gnc::run::RunResult r =
      fly(file, nullptr, registry_with({fs::path(GNCLAB_FIXTURES_DIR) / "faulty"}));
  CHECK(r.status == RunStatus::plugin_failed);
  CHECK(r.message.find("actuator model diverged at tick 60") != std::string::npos);  // 60/119 >= 0.5 s
}

TEST_CASE("a step status the ABI does not define (42) is a failure, not a success") {
  const fs::path file = faulty_controller_scenario("status_42", "test.status_42");
  const gnc::run::RunResult r =
      fly(file, nullptr, registry_with({fs::path(GNCLAB_FIXTURES_DIR) / "faulty"}));
  CHECK(r.status == RunStatus::plugin_failed);
  CHECK(r.message.find("test.status_42") != std::string::npos);
  CHECK(r.end_time_s == doctest::Approx(60.0 / 119));  // the first tick at or after 0.5 s
}

TEST_CASE("debug signals are scoped to the plugin that declared them; bad declarations are refused") {
  // The controller sets handle 1 (it declared one signal, handle 0) and -1 every tick: before,
  // handles were global and 1 could overwrite another plugin's signal.
  const fs::path file = write_scenario("signal_mistakes", R"(
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 1.0
[initial]
position_m = [0.0, 0.0, -1.0]
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.waypoint"
waypoints_m = [[0.0, 0.0, -1.0], [1.0, 0.0, -1.0]]
[controller]
plugin = "test.signal_mistakes"
)");
  MemoryLog log;
  const gnc::run::RunResult r = fly(file, &log, registry_with({fs::path(GNCLAB_FIXTURES_DIR) / "faulty"}));
  REQUIRE(r.status == RunStatus::completed);
  REQUIRE(log.has("guidance.waypoint_index"));
  REQUIRE(log.has("controller.thrust_N"));
  CHECK(!log.has("controller.late"));
  for (std::size_t i = 0; i < log.size(); ++i) {
    CHECK(log.at(i, "guidance.waypoint_index") == 0);  // never the controller's 999
    CHECK(log.at(i, "controller.thrust_N") == doctest::Approx(0.588 * 9.81));
  }
  const auto said = [&](const std::string& text) {
    return std::any_of(r.plugin_warnings.begin(), r.plugin_warnings.end(),
                       [&](const std::string& w) { return w.find(text) != std::string::npos; });
  };
  CHECK(said("warning: controller 'test.signal_mistakes': declare_signal refused: the name 'a,b' must match"));
  CHECK(said("declare_signal refused: signals are declared in init only"));
  CHECK(said("set_signal with a handle it did not declare (1 first), "));
}

TEST_CASE("an estimator changes only the state fields it declares in writes_state") {
  const auto scenario = [](const std::string& name, const std::string& extra) {
    return write_scenario(name, R"(
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 2.0
feedback = "truth"
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.go_to_point"
position_m = [0.0, 0.0, -1.0]
[[navigation]]
plugin = "gnclab.altitude_kf"
)" + extra + R"(
[controller]
plugin = "gnclab.pid_cascaded"
)");
  };
  MemoryLog alone, with_undeclared;
  const auto registry = [] { return registry_with({fs::path(GNCLAB_FIXTURES_DIR) / "faulty"}); };
  REQUIRE(fly(scenario("kf_alone", ""), &alone, registry()).status == RunStatus::completed);
  REQUIRE(fly(scenario("kf_then_undeclared", "[[navigation]]\nplugin = \"test.writes_undeclared\"\n"),
              &with_undeclared, registry()).status == RunStatus::completed);
  REQUIRE(alone.size() == with_undeclared.size());
  for (std::size_t i = 0; i < alone.size(); ++i) {
    CHECK(with_undeclared.at(i, "est_z_m") == alone.at(i, "est_z_m"));  // altitude_kf's, not 6.1
    CHECK(with_undeclared.at(i, "est_phi_rad") == 0);                   // its declared field
  }
}

TEST_CASE("a plugin whose init fails: the run does not start, its message is shown") {
  const fs::path file = faulty_controller_scenario("init_fails", "test.init_fails", "gain = -2.0");
  try {
    fly(file, nullptr, registry_with({fs::path(GNCLAB_FIXTURES_DIR) / "faulty"}));
    FAIL("init failure not reported");
  } catch (const gnc::Error& e) {
    const std::string what = e.what();
    CHECK(what.find("test.init_fails") != std::string::npos);
    CHECK(what.find("gain must be > 0, got -2") != std::string::npos);
    CHECK(what.find(".toml:") != std::string::npos);
  }
}

namespace {
// A hover at 1 m with the linear-range restriction on, starting airborne from a given tilt.
std::string hover_from_tilt(double roll_deg, const std::string& extra = "") {
  return fmt::format(R"(
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 12.0
[initial]
position_m = [0.0, 0.0, -1.0]
euler_deg = [{}, 0.0, 0.0]
[flight_computer]
calibration_s = 0.0
[flight_computer.supervisor]
linear_range_restriction = true
[guidance]
plugin = "gnclab.go_to_point"
[controller]
plugin = "gnclab.pid_cascaded"
{})",
                     roll_deg, extra);
}
}  // namespace

TEST_CASE("supervisor: an initial tilt of 16 deg triggers recovery, then normal flight resumes") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(write_scenario("tilt16", hover_from_tilt(16.0)), &log);
  REQUIRE(r.status == RunStatus::completed);
  CHECK(log.at(0, "mode") == 2.0);  // recovery from the first tick
  CHECK(r.metrics.recovery_count == 1);
  CHECK(r.metrics.recovery_entered_s == 0.0);
  CHECK(r.metrics.recovery_time_s > 0.0);
  CHECK(r.metrics.recovery_time_s < 2.0);  // the attitude loop levels it within a second or so
  CHECK(log.last("mode") == 1.0);
  CHECK(r.metrics.shutdown_s == -1.0);
  CHECK(std::abs(log.last("z_m") + 1.0) < 0.1);  // held its altitude
}

TEST_CASE("supervisor: an initial tilt of 25 deg shuts the motors down at once") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(write_scenario("tilt25", hover_from_tilt(25.0)), &log);
  CHECK(log.at(0, "mode") == 3.0);
  CHECK(r.metrics.shutdown_s == 0.0);
  for (const char* m : {"motor1_cmd_N", "motor2_cmd_N", "motor3_cmd_N", "motor4_cmd_N"})
    CHECK(log.at(1, m) == 0.0);
  CHECK(r.status == RunStatus::crashed);  // it falls 1 m onto the ground, motors off
}

TEST_CASE("supervisor: losing a motor in flight ends in shutdown") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(write_scenario("motor_loss", hover_from_tilt(0.0, R"(
[[fault]]
type = "motor_loss"
motor = 3
start_s = 4.0
)")),
                                    &log);
  CHECK(r.metrics.shutdown_s > 4.0);
  CHECK(r.metrics.shutdown_s < 5.0);  // a lost motor tips it past 20 deg within a second
  CHECK(r.metrics.max_tilt_deg >= 20.0);
}

TEST_CASE("supervisor: the faulty-ESC free flight passes through recovery to shutdown") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(scenario_path("faults/faulty_esc_free_flight.toml"), &log);
  CAPTURE(r.message);
  REQUIRE(r.metrics.recovery_entered_s > 15.0);  // after the fault began
  CHECK(r.metrics.shutdown_s > r.metrics.recovery_entered_s);
  // Recovery engaged at 15 deg, shutdown at 20 deg: find the tilt at both transitions.
  double tilt_at_recovery = -1, tilt_at_shutdown = -1;
  for (std::size_t i = 1; i < log.size(); ++i) {
    const double roll = log.at(i, "phi_rad"), pitch = log.at(i, "theta_rad");
    const double tilt_deg = std::max(std::abs(roll), std::abs(pitch)) * 180 / 3.141592653589793;
    if (log.at(i, "mode") == 2.0 && log.at(i - 1, "mode") == 1.0 && tilt_at_recovery < 0) tilt_at_recovery = tilt_deg;
    if (log.at(i, "mode") == 3.0 && log.at(i - 1, "mode") != 3.0) tilt_at_shutdown = tilt_deg;
  }
  CHECK(tilt_at_recovery >= 15.0);
  CHECK(tilt_at_recovery < 17.0);  // caught within a tick or two of crossing
  CHECK(tilt_at_shutdown >= 20.0);
  CHECK(tilt_at_shutdown < 22.0);
}

TEST_CASE("the log's motor thrust is what the airframe feels from that tick on: the same tick's command") {
  MemoryLog log;  // Sim 1: no motor lag, no noise, no saturation reached
  REQUIRE(fly(scenario_path("representative/sim1_pitch_pulses.toml"), &log).status == RunStatus::completed);
  int moving_ticks = 0;
  for (std::size_t i = 1; i < log.size(); ++i)
    for (const char* m : {"motor1", "motor2", "motor3", "motor4"}) {
      const std::string felt = std::string(m) + "_N", cmd = std::string(m) + "_cmd_N";
      CHECK(log.at(i, felt) == doctest::Approx(log.at(i, cmd)).epsilon(1e-6));
      moving_ticks += log.at(i, cmd) != log.at(i - 1, cmd);
    }
  CHECK(moving_ticks > 1000);  // the commands do change from tick to tick
}

TEST_CASE("noisy motors that are off give no thrust: the vehicle sits still through calibration") {
  MemoryLog log;  // stage 3: sensor and motor process noise, 5 s calibration on the ground
  REQUIRE(fly(scenario_path("fidelity/stage3.toml"), &log).status == RunStatus::completed);
  std::size_t calibrating = 0;
  for (; log.at(calibrating, "mode") == 0; ++calibrating) {
    for (const char* m : {"motor1_N", "motor2_N", "motor3_N", "motor4_N"}) CHECK(log.at(calibrating, m) == 0.0);
    for (const char* x : {"x_m", "y_m", "z_m", "psi_rad", "r_rad_s"}) CHECK(log.at(calibrating, x) == 0.0);
  }
  CHECK(calibrating == 595);  // 5 s at 119 Hz
  // In flight the same motors are noisy: their thrust is not the command.
  CHECK(log.at(calibrating + 200, "motor1_N") != log.at(calibrating + 200, "motor1_cmd_N"));
}

TEST_CASE("motor process noise disturbs the same whatever the integrator's step (physics_rate_hz)") {
  auto roll_std_deg = [](double physics_rate_hz) {
    const fs::path file = write_scenario(fmt::format("motor_noise_{}", physics_rate_hz), fmt::format(R"(
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 20.0
physics_rate_hz = {}
seed = 5
[initial]
position_m = [0.0, 0.0, -1.0]
[actuators]
motor_noise = "noisy"
motor_noise_std_N = 0.2
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.go_to_point"
position_m = [0.0, 0.0, -1.0]
[controller]
plugin = "gnclab.pid_cascaded"
)", physics_rate_hz));
    MemoryLog log;
    REQUIRE(fly(file, &log).status == RunStatus::completed);
    double sum = 0, sum_sq = 0;
    const std::size_t first = 5 * 119;
    for (std::size_t i = first; i < log.size(); ++i) {
      const double phi_deg = log.at(i, "phi_rad") * 180 / 3.141592653589793;
      sum += phi_deg, sum_sq += phi_deg * phi_deg;
    }
    const double n = double(log.size() - first);
    return std::sqrt(sum_sq / n - (sum / n) * (sum / n));
  };
  const double at_250 = roll_std_deg(250), at_1k = roll_std_deg(1000), at_4k = roll_std_deg(4000);
  CHECK(at_1k > 0.3);  // the noise does disturb the hover
  // The same draws at the same instants: the integrator's step leaves only its own error.
  CHECK(at_250 == doctest::Approx(at_1k).epsilon(0.01));
  CHECK(at_4k == doctest::Approx(at_1k).epsilon(0.01));
}

TEST_CASE("Sim 1: pitch follows the +-5 deg pulses and height stays within 1 m +- 2 cm") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(scenario_path("representative/sim1_pitch_pulses.toml"), &log);
  REQUIRE(r.status == RunStatus::completed);
  const double rate = 119.0, deg = 3.141592653589793 / 180;
  auto theta_deg_at = [&](double t) { return log.at(std::size_t(std::ceil(t * rate)), "theta_rad") / deg; };
  // Each pulse lasts 2 s; the pitch loop (w_n ~ 3.9 rad/s, zeta ~ 0.3) is within 1 deg of it
  // after 1.5 s, and back near level 1.5 s after it ends.
  CHECK(std::abs(theta_deg_at(19.9)) < 0.05);
  CHECK(std::abs(theta_deg_at(21.5) - 5.0) < 1.0);
  CHECK(std::abs(theta_deg_at(28.5) + 5.0) < 1.0);
  CHECK(std::abs(theta_deg_at(23.5)) < 1.0);
  CHECK(std::abs(theta_deg_at(30.5)) < 1.0);
  // Height: the linear model decouples it from pitch, so 1 m holds to within float noise; the
  // band stated for the thesis's figure is 2 cm.
  double worst_height_error_m = 0;
  for (std::size_t i = 0; i < log.size(); ++i)
    worst_height_error_m = std::max(worst_height_error_m, std::abs(log.at(i, "z_m") + 1.0));
  CHECK(worst_height_error_m < 0.02);
  // Open loop in x: the pulses push the vehicle forward and back: -g theta integrated.
  CHECK(std::abs(log.last("x_m")) > 0.5);
}

TEST_CASE("noisy sensors and estimate feedback: the 60 s waypoint flight holds its bounds") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(scenario_path("fidelity/stage4.toml"), &log);
  REQUIRE(r.status == RunStatus::completed);
  // Ends hovering at the last waypoint (0, 0, 1 m up), as the truth-fed demo does, to 15 cm.
  CHECK(std::abs(log.last("x_m")) < 0.15);
  CHECK(std::abs(log.last("y_m")) < 0.15);
  CHECK(std::abs(log.last("z_m") + 1.0) < 0.15);
  CHECK(r.metrics.max_tilt_deg < 15.0);
  CHECK(log.last("guidance.waypoint_index") == 3.0);
  // Estimation RMSE over the flight (measured ~0.2 deg, 1.2 cm): stated bounds with margin for
  // other seeds.
  const auto& rms = r.metrics.estimation_rms_error;
  const double deg = 180 / 3.141592653589793;
  CHECK(rms[GNC_STATE_PHI] * deg < 1.0);
  CHECK(rms[GNC_STATE_THETA] * deg < 1.0);
  CHECK(rms[GNC_STATE_Z] < 0.05);
  CHECK(r.metrics.estimated_fields == (1u << 12) - 1);  // the chain estimates all 12 states
}

TEST_CASE("reproducibility: one seed gives identical logs, another seed a different one") {
  auto log_text = [](uint64_t seed) {
    gnc::plugins::Registry registry = registry_with();
    gnc::scenario::Scenario sc = gnc::scenario::load_scenario(scenario_path("fidelity/stage3.toml"), registry);
    sc.simulation.seed = seed;
    sc.simulation.duration_s = 10.0;
    const fs::path file = scratch_file("seed_" + std::to_string(seed) + ".csv");
    {
      gnc::run::CsvLog log(file);
      REQUIRE(gnc::run::simulate(sc, &log).status == RunStatus::completed);
    }
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string a = log_text(7), b = log_text(7), c = log_text(8);
  CHECK(a == b);
  CHECK(a != c);
}

TEST_CASE("Sim 2: inner LQR on noisy estimates holds height and follows the pitch pulses") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(scenario_path("representative/sim2_inner_lqr.toml"), &log);
  REQUIRE(r.status == RunStatus::completed);
  const double rate = 119.0, deg = 3.141592653589793 / 180, flight_start_s = 5.0;
  auto at = [&](double flight_time_s, const char* column) {
    return log.at(std::size_t(std::ceil((flight_start_s + flight_time_s) * rate)), column);
  };
  // After the climb (settled by 15 s into the flight), height within 15 cm of 1 m throughout.
  double worst_height_m = 0, worst_roll_deg = 0;
  for (std::size_t i = std::size_t((flight_start_s + 15) * rate); i < log.size(); ++i) {
    worst_height_m = std::max(worst_height_m, std::abs(log.at(i, "z_m") + 1.0));
    worst_roll_deg = std::max(worst_roll_deg, std::abs(log.at(i, "phi_rad")) / deg);
  }
  CHECK(worst_height_m < 0.15);
  CHECK(worst_roll_deg < 2.0);
  // The pulses (+5 deg at 20-22 s, -5 deg at 27-29 s of flight): the controller tracks the
  // estimate to 1.5 deg late in each pulse and between them. The truth is off by the estimate's
  // error: while the vehicle accelerates the accelerometer senses only thrust, so its tilt reads
  // level and pulls the estimate (measured: up to 2.3 deg); the truth is held to 3 deg.
  for (const auto& [t, ref_deg] : {std::pair{21.5, 5.0}, {25.0, 0.0}, {28.5, -5.0}, {40.0, 0.0}}) {
    CAPTURE(t);
    CHECK(std::abs(at(t, "est_theta_rad") / deg - ref_deg) < 1.5);
    CHECK(std::abs(at(t, "theta_rad") / deg - ref_deg) < 3.0);
  }
  CHECK(r.metrics.estimation_rms_error[GNC_STATE_Z] < 0.05);
}

TEST_CASE("Sim 3: full LQR reaches every waypoint in order with no shutdown and brief saturation at most") {
  MemoryLog log;
  const gnc::run::RunResult r = fly(scenario_path("representative/sim3_full_lqr_waypoints.toml"), &log);
  REQUIRE(r.status == RunStatus::completed);
  // Waypoint order: the published index only ever steps up by one, and reaches the last (3).
  double index = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const double next = log.at(i, "guidance.waypoint_index");
    CHECK((next == index || next == index + 1));
    index = next;
  }
  CHECK(index == 3.0);
  // The dwell rule held each waypoint: the vehicle ends inside the last one's 10 cm radius.
  const double dx = log.last("x_m"), dy = log.last("y_m"), dz = log.last("z_m") + 1.0;
  CHECK(std::sqrt(dx * dx + dy * dy + dz * dz) < 0.1);
  CHECK(r.metrics.shutdown_s == -1.0);
  CHECK(r.metrics.time_saturated_s < 0.5);
}

TEST_CASE("full LQR flies the Sim 3 waypoints at any heading: 90, 180 and -115 deg of yaw") {
  // K is designed at psi = 0; the controller turns the horizontal errors into the heading frame.
  for (const std::string yaw_rad : {"1.5707963", "3.14", "-2.0"}) {
    CAPTURE(yaw_rad);
    const fs::path file = write_scenario("lqr_full_yawed", fmt::format(R"(
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 45.0
dynamics = "nonlinear"
ground = true
[actuators]
saturation = true
motor_time_constant_s = 0.02
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.waypoint"
waypoints_m = [[0.0, 0.0, -1.0], [1.0, 0.0, -1.0], [1.0, 1.0, -1.0], [0.0, 0.0, -1.0]]
radius_m = 0.1
dwell_s = 2.0
yaw_rad = {}
[controller]
plugin = "gnclab.lqr_full"
)", yaw_rad));
    MemoryLog log;
    const gnc::run::RunResult r = fly(file, &log);
    REQUIRE(r.status == RunStatus::completed);
    CHECK(log.last("guidance.waypoint_index") == 3.0);
    const double dx = log.last("x_m"), dy = log.last("y_m"), dz = log.last("z_m") + 1.0;
    CHECK(std::sqrt(dx * dx + dy * dy + dz * dz) < 0.1);
    CHECK(std::abs(gnc::sim::wrap_angle(log.last("psi_rad") - std::stod(yaw_rad))) < 0.01);
    CHECK(r.metrics.max_tilt_deg < 15.0);
  }
}

namespace {
// A 20 s hover at 1 m under the cascaded PID, with the wind, drag or faults `extra` adds.
std::string hover_in_wind(const std::string& extra) {
  return R"(
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 20.0
[initial]
position_m = [0.0, 0.0, -1.0]
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.go_to_point"
[controller]
plugin = "gnclab.pid_cascaded"
)" + extra;
}
}  // namespace

TEST_CASE("wind: holding station in a steady wind leans into it by asin(k v / m g)") {
  MemoryLog log;
  REQUIRE(fly(write_scenario("steady_wind", hover_in_wind(R"(
[environment.wind]
steady_m_s = [2.0, 0.0, 0.0]
drag_coeff_N_s_m = 0.1
)")),
              &log)
              .status == RunStatus::completed);
  // Balance of the drag k (v_wind - v) = 0.2 N north with the thrust's horizontal part: the
  // nose comes up (theta > 0 tilts the thrust south) by asin(0.2 / (m g)) = 1.99 deg.
  const double expected_rad = std::asin(0.1 * 2.0 / (m * g));
  CHECK(log.last("theta_rad") == doctest::Approx(expected_rad).epsilon(0.02));
  CHECK(std::abs(log.last("phi_rad")) < 1e-4);
  CHECK(std::abs(log.last("vx_m_s")) < 1e-3);
}

TEST_CASE("wind: a gust fault pushes the vehicle downwind while it blows, and only then") {
  const auto fly_with = [](const std::string& name, const std::string& gust) {
    MemoryLog log;
    REQUIRE(fly(write_scenario(name, hover_in_wind("[environment.wind]\ndrag_coeff_N_s_m = 0.1\n" + gust)),
                &log)
                .status == RunStatus::completed);
    double before = 0, during = 0;  // the largest |x| before the gust and up to 3 s after it
    for (std::size_t i = 0; i < log.size(); ++i) {
      const double t = log.at(i, "t_s"), x = std::abs(log.at(i, "x_m"));
      if (t < 5.0) before = std::max(before, x);
      else if (t < 9.0) during = std::max(during, x);
    }
    return std::pair{before, during};
  };
  const auto [calm_before, calm_during] = fly_with("calm", "");
  const auto [gust_before, gust_during] = fly_with("gust", R"(
[[fault]]
type = "wind_gust"
start_s = 5.0
duration_s = 1.0
velocity_m_s = [3.0, 0.0, 0.0]
)");
  CHECK(gust_before == calm_before);  // nothing before it starts
  CHECK(calm_during < 1e-4);  // float rounding of the mixer leaves micrometres
  CHECK(gust_during > 0.01);  // 0.3 N for 1 s on 0.588 kg, resisted by the controller
}
