// Bad input: every mistake ends in one gnc::Error line, "<file>:<line>:<column>: <key>: <what>",
// pointing at the value for a bad value, at the key for an unknown key, and at the enclosing
// table for a missing key.
#include <doctest/doctest.h>

#include "common/error.hpp"
#include "scenario/scenario.hpp"
#include "scenario_files.hpp"
#include "test_plugins.hpp"

using gnc::test::case_file;
using gnc::test::load_error;
using gnc::test::scenario_folder;

namespace {

// `message` is exactly "<case file>:<rest>".
void check_message(const std::string& message, const std::string& rest) {
  CHECK(message == case_file() + ":" + rest);
}

}  // namespace

TEST_CASE("scenario: malformed TOML reports toml++'s description at its line and column") {
  const std::string message = load_error(R"([vehicle]
preset = "thesis-quad"
[simulation
duration_s = 10.0
)");
  CHECK(message.starts_with(case_file() + ":3:12: invalid TOML: "));
  CHECK(message.find("table header") != std::string::npos);
  CHECK(message.find('\n') == std::string::npos);
}

TEST_CASE("scenario: an unknown top-level key is an error with the closest key") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[guidance]
plugin = "test.waypoint"
[controler]
plugin = "test.pid"
)"),
                "7:2: controler: unknown top-level key (did you mean 'controller'?)");
}

TEST_CASE("scenario: an unknown key in a section is an error at the key, with the closest key") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duraton_s = 10.0
)"),
                "4:1: simulation.duraton_s: unknown key (did you mean 'duration_s'?)");
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[sensors.barometr]
rate_hz = 50.0
)"),
                "5:10: sensors.barometr: unknown sensor (did you mean 'barometer'?)");
}

TEST_CASE("scenario: a value of the wrong type is an error at the value") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
ground = "yes"
)"),
                "5:10: simulation.ground: expected true or false, got 'yes'");
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
mass_kg = "heavy"
)"),
                "3:11: vehicle.mass_kg: expected a number > 0, got 'heavy'");
}

TEST_CASE("scenario: a missing required section points at the top of the file") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[guidance]
plugin = "test.waypoint"
)"),
                "1:1: [controller]: missing required section; add a [controller] table with "
                "plugin = \"<id>\"");
}

TEST_CASE("scenario: a missing required key points at its section") {
  check_message(load_error(R"(name = "no duration"
[vehicle]
preset = "thesis-quad"
[simulation]
seed = 3
)"),
                "4:1: simulation.duration_s: missing required key; give the length of the run "
                "in seconds, e.g. duration_s = 60.0");
  check_message(load_error(R"([vehicle]
mass_kg = 0.5
)"),
                "1:1: vehicle.inertia_kg_m2: missing required key; give inertia_kg_m2 or start "
                "from a preset (preset = \"thesis-quad\" or \"rolling-spider\")");
}

TEST_CASE("scenario: a duration that is not > 0 is an error at the value") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = -1
)"),
                "4:14: simulation.duration_s: expected a number in (0, 3600], got -1");
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 0.0
)"),
                "4:14: simulation.duration_s: expected a number in (0, 3600], got 0.0");
}

TEST_CASE("scenario: a rate that is not > 0 is an error at the value") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[sensors.barometer]
rate_hz = 0.0
)"),
                "6:11: sensors.barometer.rate_hz: expected a number in (0, 100000], got 0.0");
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[flight_computer]
rate_hz = -119
)"),
                "6:11: flight_computer.rate_hz: expected a number in (0, 10000], got -119");
}

TEST_CASE("scenario: feedback must be truth or estimate") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
feedback = "estimates"
)"),
                "5:12: simulation.feedback: unknown value 'estimates' (did you mean 'estimate'?)");
}

TEST_CASE("scenario: two estimators writing one state field is an error naming both") {
  const std::string message = load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[guidance]
plugin = "test.waypoint"
[[navigation]]
plugin = "test.lowpass"
[[navigation]]
plugin = "test.lowpass"
[controller]
plugin = "test.pid"
)");
  CAPTURE(message);
  CHECK(message.find(":10:1: navigation[1]: 'test.lowpass' writes state field z that "
                     "navigation[0] 'test.lowpass'") != std::string::npos);
  CHECK(message.find(":8:1)") != std::string::npos);  // where the first one was chosen
}

TEST_CASE("scenario: supervisor thresholds out of order and a stop after the end are errors") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[flight_computer.supervisor]
recovery_deg = 25
)"),
                "5:1: flight_computer.supervisor: expected resume_deg < recovery_deg < "
                "shutdown_deg, got 10 < 25 < 20; order the thresholds");
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[flight_computer]
stop_at_s = 12.0
)"),
                "6:13: flight_computer.stop_at_s: expected a number in [0, 10], got 12.0");
}

TEST_CASE("scenario: a vehicle array of the wrong length or a non-physical inertia is an error") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
arm_x_m = [0.081, 0.081, 0.081]
)"),
                "3:11: vehicle.arm_x_m: expected 4 numbers, got an array of 3 values");
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
inertia_kg_m2 = [[0.003, 0.001, 0], [0, 0.004, 0], [0, 0, 0.005]]
)"),
                "3:17: vehicle.inertia_kg_m2: expected a symmetric matrix (element [i][j] equal "
                "to [j][i]); check the products of inertia");
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
inertia_kg_m2 = [[0.003, 0.004, 0], [0.004, 0.003, 0], [0, 0, 0.005]]
)"),
                "3:17: vehicle.inertia_kg_m2: expected a positive definite matrix (no physical "
                "body has this inertia); check the signs and sizes of the products of inertia");
}

TEST_CASE("scenario: an unknown plugin id is an error naming the closest id of the slot's kind") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[guidance]
plugin = "test.waypont"
)"),
                "6:10: guidance.plugin: unknown guidance plugin 'test.waypont' (did you mean "
                "'test.waypoint'?) (searched no plugin folder)");  // the test registry is static
}

TEST_CASE("scenario: a plugin of the wrong kind in a slot says its kind and lists the right ones") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[guidance]
plugin = "test.waypoint"
[controller]
plugin = "test.waypoint"
)"),
                "8:10: controller.plugin: 'test.waypoint' is a guidance plugin, not a controller "
                "plugin (controller plugins: test.pid)");
}

TEST_CASE("scenario: an unknown parameter is an error at the key with the closest parameter") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[guidance]
plugin = "test.waypoint"
[controller]
plugin = "test.pid"
gains_xx = [0.09, 0.0, 0.091]
)"),
                "9:1: controller.gains_xx: unknown parameter of test.pid (did you mean "
                "'gains_x'?)");
}

TEST_CASE("scenario: a parameter of the wrong type or out of its range is an error at the value") {
  const std::string head = R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[controller]
plugin = "test.pid"
[guidance]
plugin = "test.waypoint"
)";
  check_message(load_error(head + "radius_m = 12.5\n"),
                "9:12: guidance.radius_m: expected a number in [0, 10], got 12.5");
  check_message(load_error(head + "laps = 2.5\n"),
                "9:8: guidance.laps: expected an integer in [1, 100], got 2.5");
  check_message(load_error(head + "cyclic = 1\n"),
                "9:10: guidance.cyclic: expected true or false, got 1");
  check_message(load_error(head + "dwell_s = nan\n"),
                "9:11: guidance.dwell_s: expected a number >= 0, got nan");
  check_message(load_error(head + "points_m = [[0, 0, -1], [0, 0, -200]]\n"),
                "9:32: guidance.points_m[1][2]: expected a number in [-100, 100], got -200");
  check_message(load_error(head + "[[navigation]]\nplugin = \"test.lowpass\"\nfield = \"w\"\n"),
                "11:9: navigation[0].field: unknown value 'w' (did you mean 'x'?)");
}

TEST_CASE("scenario: an array parameter of the wrong length or shape is an error at the value") {
  const std::string head = R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[guidance]
plugin = "test.waypoint"
[controller]
plugin = "test.pid"
)";
  check_message(load_error(head + "gains_x = [0.09, 0.0]\n"),
                "9:11: controller.gains_x: expected 3 numbers, got an array of 2 values");
  check_message(load_error(head + "gain_matrix = [[1, 0, 0], [0, 1, 0]]\n"),
                "9:15: controller.gain_matrix: expected a 2x2 matrix, got 2x3");
  check_message(load_error(head + "gain_matrix = [[1, 0], [0]]\n"),
                "9:24: controller.gain_matrix[1]: expected 2 numbers, got an array of 1 value");
  check_message(load_error(head + "gain_matrix = [1, 0, 0, 1]\n"),
                "9:15: controller.gain_matrix: expected a 2x2 matrix (an array of arrays of "
                "numbers), got an array of 4 values");
}

TEST_CASE("scenario: [[navigation]] must be an array of tables") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[guidance]
plugin = "test.waypoint"
[navigation]
plugin = "test.lowpass"
)"),
                "7:1: navigation: expected [[navigation]] tables (one per estimator, in order), "
                "got a table");
}

TEST_CASE("scenario: a plugin folder that does not exist is an error at its name") {
  check_message(load_error(R"([vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 10.0
[plugins]
folders = ["no_such_folder"]
)"),
                "6:12: plugins.folders[0]: no such folder '" +
                    (scenario_folder() / "no_such_folder").string() +
                    "'; create it or fix the path (relative to the scenario file)");
}

TEST_CASE("scenario: a scenario file that does not exist is an error without a position") {
  gnc::plugins::Registry registry = gnc::test::registry_with_test_plugins();
  const std::filesystem::path missing = scenario_folder() / "missing.toml";
  CHECK_THROWS_WITH_AS(gnc::scenario::load_scenario(missing, registry),
                       (missing.string() + ": no such scenario file; check the path").c_str(),
                       gnc::Error);
}
