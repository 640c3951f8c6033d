// A parsed, validated scenario: everything one run needs, immutable after loading.
// The TOML format is documented in scenarios/README.md.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/esc.hpp"
#include "gnclab/plugin_api.h"
#include "plugins/registry.hpp"
#include "sim/dynamics.hpp"
#include "sim/environment.hpp"
#include "sim/faults.hpp"
#include "sim/sensor_suite.hpp"
#include "sim/wind.hpp"
#include "sim/vehicle.hpp"

namespace gnc::scenario {

// The longest run (scenarios/README.md, "Bounds"): an hour, longer than any battery of this
// class lasts; the flight core's float time still resolves 0.24 ms there, 3 % of the 8.4 ms
// flight period. Also the bound of `gnclab firmware sitl|pil --duration`.
constexpr double max_duration_s = 3600;
constexpr double max_wall_time_limit_s = 1e6;  // about 11.6 days

// Where something was written in a scenario file.
struct Source {
  std::string file;
  int line = 0, column = 0;
  std::string str() const;  // "file:line:column"
};

// One parameter's resolved value (the scenario's value, or the spec's default).
struct ParamValue {
  gnc_param_type type = GNC_PARAM_REAL;
  double number = 0;            // REAL, INT, BOOL
  std::string string;           // STRING
  std::vector<double> array;    // REAL_ARRAY, MATRIX, row-major
  uint32_t rows = 0, cols = 0;
};

// A plugin chosen for a slot, with one value per parameter spec, in spec order.
struct PluginChoice {
  const plugins::Plugin* plugin = nullptr;
  std::vector<ParamValue> params;
  Source source;                // where `plugin = "..."` was written
  std::string slot;             // "guidance", "navigation[2]", "controller"
};

enum class Feedback { truth, estimate };

struct Simulation {
  double duration_s = 60;
  uint64_t seed = 0;
  sim::Model dynamics = sim::Model::nonlinear;
  sim::Attitude attitude = sim::Attitude::quaternion;  // the nonlinear model's (the linear is Euler)
  double physics_rate_hz = 1000;
  bool ground = true;
  Feedback feedback = Feedback::truth;
  bool noisy = false;  // every sensor and the motors noisy (each may override), else ideal
  double crash_speed_m_s = 2.0;
  // Wall time after which the run's process is stopped as hung (gnclab run, compare); none
  // given: compare's default, and no limit for gnclab run. --timeout overrides it.
  std::optional<double> wall_time_limit_s;
};

// A sensor or noise model switched to its ideal (noise-free) form.
template <class Config>
Config ideal(Config c) {
  c.ideal = true;
  return c;
}

struct Actuators {
  bool saturation = true;            // clip each motor to [idle, max]
  double motor_time_constant_s = 0;  // first-order lag; 0 = none
  sim::MotorNoiseConfig motor_noise = ideal(sim::MotorNoiseConfig{});  // process noise per motor
};


// Sample rates of the sensors (thesis: IMU 119 Hz, baro 89.5 Hz, ultrasonic 40 Hz,
// optical flow 100 Hz).
struct SensorRates {
  double imu_hz = 119, mag_hz = 119, baro_hz = 89.5, range_hz = 40, flow_hz = 100;
};

// The recovery supervisor (digest section 7); angles are roll or pitch magnitudes.
struct Supervisor {
  bool linear_range_restriction = false;
  double recovery_deg = 15, resume_deg = 10, shutdown_deg = 20;
  double resume_rate_deg_s = 30;  // body rates below this (and tilt below resume) to resume
};

struct FlightComputer {
  double rate_hz = 119;
  double calibration_s = 5;         // sensor calibration at rest before flight (thesis: 5 s)
  std::optional<double> stop_at_s;  // a stop command at this simulation time
  Supervisor supervisor;
};

struct Environment {
  std::array<double, 3> mag_field_I_uT{21.0, 0.0, 43.0};  // north, east, down
  sim::EnvironmentConfig atmosphere;                      // constant or dynamic (ISA)
  sim::WindConfig wind;                                   // off by default
};

enum class LogFormat { ulog, csv };

struct Output {
  bool log = true;  // write the log
  // log.csv (one row per flight tick) or log.ulg (each topic at its own instants)
  LogFormat log_format = LogFormat::ulog;
  // CSV: a row every N-th flight-computer tick (and the last one flown); ULog: every N-th
  // record of each topic (events and messages all)
  uint64_t log_decimation = 1;
  // ULog: the truth at every integrator step too (topic truth_every_step), not only per tick
  bool log_truth_every_step = false;
};

struct Scenario {
  std::filesystem::path file;
  std::string text;               // the file as read, for reports
  std::string name, description;
  sim::Vehicle vehicle;
  // The ESCs' thrust profiles ([vehicle.esc]): used by the firmware only (the simulator's motors
  // take thrust directly). Default: the thesis quad's bench fits.
  flight::EscProfile esc = flight::thesis_esc_profile;
  Simulation simulation;
  Actuators actuators;
  SensorRates sensors;
  sim::SensorModels sensor_models = sim::ideal_sensor_models();
  FlightComputer flight;
  Environment environment;
  sim::State initial_state = sim::State::Zero();
  std::vector<std::filesystem::path> plugin_folders;  // resolved relative to the file
  PluginChoice guidance;
  std::vector<PluginChoice> navigation;               // in order
  PluginChoice controller;
  std::optional<PluginChoice> recovery_controller;  // flies recovery; else the controller does
  std::vector<sim::Fault> faults;                   // [[fault]] entries
  Output output;
  std::vector<std::string> warnings;  // not errors, but worth telling (printed by the CLI)

  // `vehicle` is the airframe the simulator flies. The flight computer and its plugins are
  // told the nominal one: the same, except in a Monte Carlo run with dispersions, where the
  // plant is perturbed and the controller still knows only the nominal values.
  std::optional<sim::Vehicle> nominal_vehicle;
  const sim::Vehicle& known_vehicle() const { return nominal_vehicle ? *nominal_vehicle : vehicle; }
};

// Parses and validates `file`. Plugin folders the scenario names are added to `registry`
// before the plugin slots are checked. Throws gnc::Error with a message naming
// file:line:column, the key, what was expected and the closest valid name.
Scenario load_scenario(const std::filesystem::path& file, plugins::Registry& registry);

}  // namespace gnc::scenario
