// Valid scenarios: what load_scenario returns for what is written.
#include <doctest/doctest.h>
#include <numbers>

#include "scenario/scenario.hpp"
#include "scenario_files.hpp"
#include "test_plugins.hpp"

using namespace gnc;
using namespace gnc::scenario;
using gnc::test::registry_with_test_plugins;
using gnc::test::scenario_folder;
using gnc::test::write_scenario;

namespace {

constexpr double degree = std::numbers::pi / 180;

// Every section and key, none left to its default.
constexpr std::string_view complete = R"(name = "Hover and waypoints"
description = "Every key written"

[vehicle]
preset = "thesis-quad"
mass_kg = 0.6                        # overrides the preset's 0.588
arm_y_m = 0.078                      # one number for all four motors
max_thrust_N = [2.0, 2.1, 2.2, 2.3]  # one per motor

[simulation]
duration_s = 30.0
seed = 7
dynamics = "linear"
physics_rate_hz = 2000               # an integer where a real is expected
ground = false
feedback = "truth"
crash_speed_m_s = 3.5

[initial]
position_m = [1.0, -2.0, -0.5]
euler_deg = [10.0, -5.0, 90.0]
velocity_m_s = [0.1, 0.2, 0.3]
body_rates_rad_s = [0.01, 0.02, 0.03]

[actuators]
saturation = false
motor_time_constant_s = 0.02
motor_noise_rate_hz = 500.0

[sensors.imu]
rate_hz = 238.0
[sensors.magnetometer]
rate_hz = 119
[sensors.barometer]
rate_hz = 75.0
[sensors.ultrasonic]
rate_hz = 20.0
[sensors.optical_flow]
rate_hz = 50.0

[environment]
mag_field_uT = [20.0, 1.0, 45.0]

[flight_computer]
rate_hz = 100.0

[plugins]
folders = ["my_plugins"]

[guidance]
plugin = "test.waypoint"
radius_m = 0.3
dwell_s = 1
laps = 3
cyclic = true
points_m = [[0, 0, -1], [1, 0, -1], [1, 1, -1]]

[[navigation]]
plugin = "test.lowpass"
field = "x"

[[navigation]]
plugin = "test.highpass"
tau_s = 0.2

[controller]
plugin = "test.pid"
gains_x = [0.1, 0.0, 0.0818]
label = "outer loop"
gain_matrix = [[1.5, 0.0], [-0.5, 2.0]]

[output]
log = false
log_decimation = 4
)";

// The smallest scenario: only what is required.
constexpr std::string_view minimal = R"([vehicle]
preset = "rolling-spider"
[simulation]
duration_s = 10.0
[guidance]
plugin = "test.waypoint"
[controller]
plugin = "test.pid"
)";

// The registry outlives each test: a PluginChoice points into it.
plugins::Registry registry = registry_with_test_plugins();

Scenario load(std::string_view text, const std::string& name = "case.toml") {
  return load_scenario(write_scenario(text, name), registry);
}

}  // namespace

TEST_CASE("scenario: a complete scenario loads with every field as written") {
  std::filesystem::create_directories(scenario_folder() / "my_plugins");
  const Scenario scenario = load(complete);

  CHECK(scenario.file == scenario_folder() / "case.toml");
  CHECK(scenario.text == complete);
  CHECK(scenario.name == "Hover and waypoints");
  CHECK(scenario.description == "Every key written");

  const sim::Vehicle& vehicle = scenario.vehicle;
  CHECK(vehicle.mass_kg == 0.6);
  CHECK(vehicle.inertia_kg_m2.diagonal() == Eigen::Vector3d(0.002390945, 0.003543197,
                                                            0.002317318));  // from the preset
  CHECK(vehicle.arm_x_m == std::array<double, 4>{0.081, 0.081, 0.081, 0.081});
  CHECK(vehicle.arm_y_m == std::array<double, 4>{0.078, 0.078, 0.078, 0.078});
  CHECK(vehicle.max_thrust_N == std::array<double, 4>{2.0, 2.1, 2.2, 2.3});
  CHECK(vehicle.yaw_coeff_m == sim::thesis_quad().yaw_coeff_m);

  CHECK(scenario.simulation.duration_s == 30.0);
  CHECK(scenario.simulation.seed == 7);
  CHECK(scenario.simulation.dynamics == sim::Model::linear);
  CHECK(scenario.simulation.physics_rate_hz == 2000.0);
  CHECK_FALSE(scenario.simulation.ground);
  CHECK(scenario.simulation.feedback == Feedback::truth);
  CHECK(scenario.simulation.crash_speed_m_s == 3.5);

  sim::State initial;
  initial << 1.0, -2.0, -0.5, 10 * degree, -5 * degree, 90 * degree, 0.1, 0.2, 0.3, 0.01, 0.02,
      0.03;
  CHECK(scenario.initial_state == initial);
  CHECK(scenario.initial_state[sim::PSI] == doctest::Approx(std::numbers::pi / 2));

  CHECK_FALSE(scenario.actuators.saturation);
  CHECK(scenario.actuators.motor_time_constant_s == 0.02);
  CHECK(scenario.actuators.motor_noise.rate_hz == 500.0);
  CHECK(scenario.sensors.imu_hz == 238.0);
  CHECK(scenario.sensors.mag_hz == 119.0);
  CHECK(scenario.sensors.baro_hz == 75.0);
  CHECK(scenario.sensors.range_hz == 20.0);
  CHECK(scenario.sensors.flow_hz == 50.0);
  CHECK(scenario.environment.mag_field_I_uT == std::array<double, 3>{20.0, 1.0, 45.0});
  CHECK(scenario.flight.rate_hz == 100.0);
  CHECK_FALSE(scenario.output.log);
  CHECK(scenario.output.log_decimation == 4);
  REQUIRE(scenario.plugin_folders.size() == 1);
  CHECK(scenario.plugin_folders[0] == scenario_folder() / "my_plugins");

  const PluginChoice& guidance = scenario.guidance;
  CHECK(std::string(guidance.plugin->descriptor->id) == "test.waypoint");
  CHECK(guidance.slot == "guidance");
  CHECK(guidance.source.line == 51);  // plugin = "test.waypoint"
  CHECK(guidance.source.column == 1);
  REQUIRE(guidance.params.size() == 5);
  CHECK(guidance.params[0].number == 0.3);
  CHECK(guidance.params[1].number == 1.0);
  CHECK(guidance.params[2].type == GNC_PARAM_INT);
  CHECK(guidance.params[2].number == 3.0);
  CHECK(guidance.params[3].number == 1.0);  // true
  CHECK(guidance.params[4].rows == 3);
  CHECK(guidance.params[4].cols == 3);
  CHECK(guidance.params[4].array == std::vector<double>{0, 0, -1, 1, 0, -1, 1, 1, -1});

  REQUIRE(scenario.navigation.size() == 2);
  CHECK(scenario.navigation[0].slot == "navigation[0]");
  CHECK(scenario.navigation[0].params[0].string == "x");
  CHECK(scenario.navigation[0].params[1].number == 0.05);  // default
  CHECK(scenario.navigation[1].slot == "navigation[1]");
  CHECK(scenario.navigation[1].params[0].string == "z");  // default
  CHECK(scenario.navigation[1].params[1].number == 0.2);

  const PluginChoice& controller = scenario.controller;
  CHECK(std::string(controller.plugin->descriptor->id) == "test.pid");
  CHECK(controller.params[0].array == std::vector<double>{0.1, 0.0, 0.0818});
  CHECK(controller.params[0].rows == 1);
  CHECK(controller.params[0].cols == 3);
  CHECK(controller.params[1].string == "outer loop");
  CHECK(controller.params[2].array == std::vector<double>{1.5, 0.0, -0.5, 2.0});
}

TEST_CASE("scenario: a minimal scenario takes every documented default") {
  const Scenario scenario = load(minimal, "hover_test.toml");
  CHECK(scenario.name == "hover_test");  // the file stem
  CHECK(scenario.description.empty());
  CHECK(scenario.simulation.duration_s == 10.0);
  CHECK(scenario.simulation.seed == 0);
  CHECK(scenario.simulation.dynamics == sim::Model::nonlinear);
  CHECK(scenario.simulation.physics_rate_hz == 1000.0);
  CHECK(scenario.simulation.ground);
  CHECK(scenario.simulation.crash_speed_m_s == 2.0);
  CHECK(scenario.initial_state == sim::State::Zero());
  CHECK(scenario.actuators.saturation);
  CHECK(scenario.actuators.motor_time_constant_s == 0.0);
  CHECK(scenario.actuators.motor_noise.rate_hz == 1000.0);
  // The thesis's sensor and flight-computer rates (digest section 5).
  CHECK(scenario.sensors.imu_hz == 119.0);
  CHECK(scenario.sensors.mag_hz == 119.0);
  CHECK(scenario.sensors.baro_hz == 89.5);
  CHECK(scenario.sensors.range_hz == 40.0);
  CHECK(scenario.sensors.flow_hz == 100.0);
  CHECK(scenario.flight.rate_hz == 119.0);
  CHECK(scenario.environment.mag_field_I_uT == std::array<double, 3>{21.0, 0.0, 43.0});
  CHECK(scenario.output.log);
  CHECK(scenario.output.log_decimation == 1);
  CHECK(scenario.plugin_folders.empty());
  CHECK(scenario.navigation.empty());
}

TEST_CASE("scenario: parameters not written take the spec defaults in spec order") {
  const Scenario scenario = load(minimal);
  const std::vector<ParamValue>& guidance = scenario.guidance.params;
  REQUIRE(guidance.size() == 5);
  CHECK(guidance[0].type == GNC_PARAM_REAL);
  CHECK(guidance[0].number == 0.1);
  CHECK(guidance[1].number == 2.0);
  CHECK(guidance[2].type == GNC_PARAM_INT);
  CHECK(guidance[2].number == 1.0);
  CHECK(guidance[3].type == GNC_PARAM_BOOL);
  CHECK(guidance[3].number == 0.0);
  CHECK(guidance[4].type == GNC_PARAM_MATRIX);
  CHECK(guidance[4].array == std::vector<double>{0, 0, -1});
  CHECK(guidance[4].rows == 1);
  CHECK(guidance[4].cols == 3);

  const std::vector<ParamValue>& controller = scenario.controller.params;
  REQUIRE(controller.size() == 3);
  CHECK(controller[0].type == GNC_PARAM_REAL_ARRAY);
  CHECK(controller[0].array == std::vector<double>{0.09, 0.0, 0.091});  // Rolling Spider X gains
  CHECK(controller[1].type == GNC_PARAM_STRING);
  CHECK(controller[1].string == "pid");
  CHECK(controller[2].array == std::vector<double>{1, 0, 0, 1});
  CHECK(controller[2].rows == 2);
  CHECK(controller[2].cols == 2);
}

TEST_CASE("scenario: the presets give the thesis digest's vehicles") {
  const sim::Vehicle quad = load(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 60.0
[guidance]
plugin = "test.waypoint"
[controller]
plugin = "test.pid"
)").vehicle;
  CHECK(quad.mass_kg == 0.588);
  CHECK(quad.inertia_kg_m2.diagonal() == Eigen::Vector3d(0.002390945, 0.003543197, 0.002317318));
  CHECK(quad.inertia_kg_m2(0, 1) == 0.0);
  CHECK(quad.arm_x_m == std::array<double, 4>{0.081, 0.081, 0.081, 0.081});
  CHECK(quad.arm_y_m == std::array<double, 4>{0.076, 0.076, 0.080, 0.080});
  CHECK(quad.hover_thrust_N() == doctest::Approx(5.768).epsilon(1e-4));  // 0.588 kg * 9.81

  const sim::Vehicle spider = load(minimal).vehicle;
  CHECK(spider.mass_kg == 0.0630);
  CHECK(spider.inertia_kg_m2.diagonal() == Eigen::Vector3d(0.00005829, 0.00007169, 0.0001));
  CHECK(spider.arm_x_m == std::array<double, 4>{0.0441, 0.0441, 0.0441, 0.0441});
  CHECK(spider.arm_y_m == std::array<double, 4>{0.0441, 0.0441, 0.0441, 0.0441});
}

TEST_CASE("scenario: a vehicle without a preset takes its keys, inertia diagonal or full") {
  const std::string keys = R"(mass_kg = 0.5
arm_x_m = 0.1
arm_y_m = [0.1, 0.1, 0.12, 0.12]
yaw_coeff_m = 0.012
gravity_m_s2 = 9.80665
max_thrust_N = 3.0
idle_thrust_N = 0.2
spin = ["ccw", "cw", "ccw", "cw"]
[simulation]
duration_s = 6.0
[guidance]
plugin = "test.waypoint"
[controller]
plugin = "test.pid"
)";
  SUBCASE("diagonal") {
    const sim::Vehicle vehicle =
        load("[vehicle]\ninertia_kg_m2 = [0.003, 0.004, 0.005]\n" + keys).vehicle;
    CHECK(vehicle.name == "custom");
    CHECK(vehicle.mass_kg == 0.5);
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    inertia.diagonal() << 0.003, 0.004, 0.005;
    CHECK(vehicle.inertia_kg_m2 == inertia);
    CHECK(vehicle.arm_x_m == std::array<double, 4>{0.1, 0.1, 0.1, 0.1});
    CHECK(vehicle.arm_y_m == std::array<double, 4>{0.1, 0.1, 0.12, 0.12});
    CHECK(vehicle.yaw_coeff_m == 0.012);
    CHECK(vehicle.gravity_m_s2 == 9.80665);
    CHECK(vehicle.max_thrust_N == std::array<double, 4>{3.0, 3.0, 3.0, 3.0});
    CHECK(vehicle.idle_thrust_N == 0.2);
  }
  SUBCASE("full, with products of inertia") {
    const sim::Vehicle vehicle = load(R"([vehicle]
inertia_kg_m2 = [[0.003, -0.0001, 0.0], [-0.0001, 0.004, 0.00002], [0.0, 0.00002, 0.005]]
)" + keys).vehicle;
    Eigen::Matrix3d inertia;
    inertia << 0.003, -0.0001, 0.0, -0.0001, 0.004, 0.00002, 0.0, 0.00002, 0.005;
    CHECK(vehicle.inertia_kg_m2 == inertia);
  }
}

TEST_CASE("scenario: estimate feedback warns about the state fields no estimator writes") {
  const Scenario scenario = load(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
feedback = "estimate"
[guidance]
plugin = "test.waypoint"
[[navigation]]
plugin = "test.lowpass"
[[navigation]]
plugin = "test.highpass"
[controller]
plugin = "test.pid"
[recovery_controller]
plugin = "test.pid"
label = "recovery"
[flight_computer]
calibration_s = 0.0
stop_at_s = 8.5
[flight_computer.supervisor]
linear_range_restriction = true
shutdown_deg = 25
)");
  CHECK(scenario.simulation.feedback == Feedback::estimate);
  REQUIRE(scenario.warnings.size() == 1);
  CHECK(scenario.warnings[0].find("writes x, y, phi, theta, psi, vx, vy, p, q, r:") != std::string::npos);
  REQUIRE(scenario.recovery_controller.has_value());
  CHECK(scenario.recovery_controller->params[1].string == "recovery");
  CHECK(scenario.flight.calibration_s == 0.0);
  CHECK(scenario.flight.stop_at_s == 8.5);
  CHECK(scenario.flight.supervisor.linear_range_restriction);
  CHECK(scenario.flight.supervisor.shutdown_deg == 25.0);
  CHECK(scenario.flight.supervisor.recovery_deg == 15.0);  // default
}
