#include "scenario/scenario_table.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <numbers>
#include <system_error>

#include "common/error.hpp"
#include "scenario/plugin_slot.hpp"
#include "scenario/toml_reader.hpp"
#include "scenario/vehicle_section.hpp"

namespace gnc::scenario {
namespace {

namespace fs = std::filesystem;

// Physical maxima (scenarios/README.md, "Bounds"): beyond what a vehicle of this class or its
// sensors do, and small enough that every run ends with a log of finite size (gnclab check
// prints a run's work and log size).
constexpr double max_physics_rate_hz = 100000;      // a 10 us RK4 step, 100 x the default
constexpr double max_flight_rate_hz = 10000;        // above the fastest autopilot rate loops (8 kHz)
constexpr double max_sensor_rate_hz = 100000;       // above the fastest MEMS IMU output (32 kHz)
constexpr double max_motor_noise_rate_hz = 100000;  // as the physics: each draw ends a step
constexpr double max_calibration_s = 600;           // ten minutes at rest
constexpr Range up_to(double max) { return Range{0, max, true}; }

Simulation read_simulation(const Section& section) {
  section.check_keys({"duration_s", "seed", "dynamics", "attitude", "physics_rate_hz", "ground",
                      "feedback", "noise", "crash_speed_m_s", "wall_time_limit_s"},
                     "unknown key");
  Simulation simulation;
  if (!section.find("duration_s"))
    section.missing("duration_s", "give the length of the run in seconds, e.g. duration_s = 60.0");
  simulation.duration_s = *section.number("duration_s", up_to(max_duration_s));
  simulation.seed = static_cast<uint64_t>(section.integer("seed", non_negative).value_or(0));
  if (auto dynamics = section.choice("dynamics", {"linear", "nonlinear"}))
    simulation.dynamics = *dynamics == "linear" ? sim::Model::linear : sim::Model::nonlinear;
  if (auto attitude = section.choice("attitude", {"quaternion", "euler"}))
    simulation.attitude = *attitude == "euler" ? sim::Attitude::euler : sim::Attitude::quaternion;
  if (simulation.dynamics == sim::Model::linear) {
    // The linear model is the thesis's Euler-angle linearisation: there is nothing to choose.
    if (const toml::node* at = section.find("attitude"); at && simulation.attitude != sim::Attitude::euler)
      section.reader().fail(at->source(), section.key_path("attitude"),
                            "the linear model integrates Euler angles; remove attitude or set "
                            "dynamics = \"nonlinear\"");
    simulation.attitude = sim::Attitude::euler;
  }
  simulation.physics_rate_hz = section.number("physics_rate_hz", up_to(max_physics_rate_hz))
                                   .value_or(simulation.physics_rate_hz);
  simulation.ground = section.boolean("ground").value_or(simulation.ground);
  if (auto feedback = section.choice("feedback", {"truth", "estimate"}))
    simulation.feedback = *feedback == "estimate" ? Feedback::estimate : Feedback::truth;
  simulation.crash_speed_m_s =
      section.number("crash_speed_m_s", positive).value_or(simulation.crash_speed_m_s);
  if (auto noise = section.choice("noise", {"ideal", "noisy"})) simulation.noisy = *noise == "noisy";
  simulation.wall_time_limit_s = section.number("wall_time_limit_s", Range{0, max_wall_time_limit_s, true});
  return simulation;
}

sim::State read_initial(const Section& section) {
  section.check_keys({"position_m", "euler_deg", "velocity_m_s", "body_rates_rad_s"},
                     "unknown key");
  sim::State state = sim::State::Zero();
  const auto put = [&](std::string_view key, int first, double scale) {
    if (auto values = section.array(key, 3, any_number))
      for (int i = 0; i < 3; ++i) state[first + i] = (*values)[i] * scale;
  };
  put("position_m", sim::X, 1);
  put("euler_deg", sim::PHI, std::numbers::pi / 180);  // written in degrees, stored in radians
  put("velocity_m_s", sim::VX, 1);
  put("body_rates_rad_s", sim::P, 1);
  return state;
}

void read_actuators(const Section& section, Actuators& actuators) {
  section.check_keys({"saturation", "motor_time_constant_s", "motor_noise", "motor_noise_std_N",
                      "motor_noise_rate_hz"},
                     "unknown key");
  actuators.saturation = section.boolean("saturation").value_or(actuators.saturation);
  actuators.motor_time_constant_s = section.number("motor_time_constant_s", non_negative)
                                        .value_or(actuators.motor_time_constant_s);
  if (auto noise = section.choice("motor_noise", {"ideal", "noisy"}))
    actuators.motor_noise.ideal = *noise == "ideal";
  if (auto v = section.number("motor_noise_std_N", non_negative)) actuators.motor_noise.thrust_std_N = *v;
  if (auto v = section.number("motor_noise_rate_hz", up_to(max_motor_noise_rate_hz)))
    actuators.motor_noise.rate_hz = *v;
}

// Reads an optional number into `target`.
void read_into(const Section& s, std::string_view key, Range range, double& target) {
  if (auto v = s.number(key, range)) target = *v;
}

void read_vector_into(const Section& s, std::string_view key, Range range, Eigen::Vector3d& target) {
  if (auto v = s.array(key, 3, range)) target = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
}

void read_inertial(const Section& s, const std::string& prefix, const std::string& unit,
                   sim::InertialSensorConfig& c) {
  read_into(s, prefix + "_noise_density_" + unit + "_rtHz", non_negative, c.noise_density);
  read_into(s, prefix + "_bias_sigma_" + unit, non_negative, c.turn_on_bias_sigma);
  read_vector_into(s, prefix + "_bias_" + unit, any_number, c.fixed_bias);
  read_into(s, prefix + "_bias_walk_" + unit + "_rts", non_negative, c.bias_random_walk);
  read_into(s, prefix + "_resolution_" + unit, non_negative, c.resolution);
  read_into(s, prefix + "_full_scale_" + unit, positive, c.full_scale);
}

std::vector<std::string> inertial_keys(const std::string& prefix, const std::string& unit) {
  return {prefix + "_noise_density_" + unit + "_rtHz", prefix + "_bias_sigma_" + unit,
          prefix + "_bias_" + unit, prefix + "_bias_walk_" + unit + "_rts",
          prefix + "_resolution_" + unit, prefix + "_full_scale_" + unit};
}

// [sensors]: one table per sensor with its rate, its own `noise` override of
// [simulation] noise, and its error-model parameters.
void read_sensors(const Section& section, SensorRates& rates, sim::SensorModels& models) {
  const std::vector<std::string> sensors = {"imu", "magnetometer", "barometer", "ultrasonic",
                                            "optical_flow"};
  section.check_keys(sensors, "unknown sensor");

  struct Sensor {
    const char* name;
    double SensorRates::*rate_hz;
    std::vector<std::string> keys;
    std::vector<bool*> ideal;
  };
  std::vector<std::string> imu_keys = inertial_keys("accel", "m_s2");
  const std::vector<std::string> gyro_keys = inertial_keys("gyro", "rad_s");
  imu_keys.insert(imu_keys.end(), gyro_keys.begin(), gyro_keys.end());
  const Sensor table[] = {
      {"imu", &SensorRates::imu_hz, imu_keys, {&models.accel.ideal, &models.gyro.ideal}},
      {"magnetometer", &SensorRates::mag_hz, {"noise_uT", "hard_iron_uT"}, {&models.mag.ideal}},
      {"barometer", &SensorRates::baro_hz, {"noise_m", "drift_m_rts"}, {&models.baro.ideal}},
      {"ultrasonic", &SensorRates::range_hz, {"noise_m"}, {&models.range.ideal}},
      {"optical_flow", &SensorRates::flow_hz, {"noise_base_m_s", "noise_per_height_1_s"},
       {&models.flow.ideal}},
  };
  for (const Sensor& sensor : table) {
    const std::optional<Section> s = section.subtable(sensor.name);
    if (!s) continue;
    std::vector<std::string> allowed = sensor.keys;
    allowed.insert(allowed.end(), {"rate_hz", "noise"});
    s->check_keys(allowed, "unknown key");
    rates.*sensor.rate_hz =
        s->number("rate_hz", up_to(max_sensor_rate_hz)).value_or(rates.*sensor.rate_hz);
    if (auto noise = s->choice("noise", {"ideal", "noisy"}))
      for (bool* ideal : sensor.ideal) *ideal = *noise == "ideal";
    const std::string name = sensor.name;
    if (name == "imu") {
      read_inertial(*s, "accel", "m_s2", models.accel);
      read_inertial(*s, "gyro", "rad_s", models.gyro);
    } else if (name == "magnetometer") {
      read_into(*s, "noise_uT", non_negative, models.mag.noise_rms_uT);
      read_vector_into(*s, "hard_iron_uT", any_number, models.mag.hard_iron_B_uT);
    } else if (name == "barometer") {
      read_into(*s, "noise_m", non_negative, models.baro.noise_m);
      read_into(*s, "drift_m_rts", non_negative, models.baro.drift_m_per_sqrt_s);
    } else if (name == "ultrasonic") {
      read_into(*s, "noise_m", non_negative, models.range.noise_m);
    } else {
      read_into(*s, "noise_base_m_s", non_negative, models.flow.noise_base_m_s);
      read_into(*s, "noise_per_height_1_s", non_negative, models.flow.noise_per_height_1_s);
    }
  }
}

Environment read_environment(const Section& section) {
  section.check_keys({"model", "air_density_kg_m3", "ground_altitude_msl_m", "mag_field_uT",
                      "mag_strength_uT", "mag_inclination_deg", "mag_declination_deg", "wind"},
                     "unknown key");
  Environment environment;
  if (auto model = section.choice("model", {"constant", "dynamic"}))
    environment.atmosphere.model =
        *model == "dynamic" ? sim::EnvironmentModel::dynamic : sim::EnvironmentModel::constant;
  read_into(section, "air_density_kg_m3", positive, environment.atmosphere.air_density_kg_m3);
  read_into(section, "ground_altitude_msl_m", Range{-400, 10000, false},
            environment.atmosphere.ground_altitude_msl_m);
  if (auto field = section.array("mag_field_uT", 3, any_number))
    std::copy(field->begin(), field->end(), environment.mag_field_I_uT.begin());
  // Or the field as a navigator gives it: strength, inclination (dip, down positive) and
  // declination (east of north).
  const bool by_angles = section.find("mag_strength_uT") || section.find("mag_inclination_deg") ||
                         section.find("mag_declination_deg");
  if (by_angles) {
    if (const toml::node* both = section.find("mag_field_uT"))
      section.reader().fail(both->source(), section.key_path("mag_field_uT"),
                            "give the field either as mag_field_uT or as mag_strength_uT, "
                            "mag_inclination_deg and mag_declination_deg, not both");
    const double strength = section.number("mag_strength_uT", positive).value_or(47.8);
    const double inclination = section.number("mag_inclination_deg", Range{-90, 90, false}).value_or(64.0);
    const double declination = section.number("mag_declination_deg", Range{-180, 180, false}).value_or(0.0);
    const double rad = std::numbers::pi / 180;
    const double horizontal = strength * std::cos(inclination * rad);
    environment.mag_field_I_uT = {horizontal * std::cos(declination * rad),
                                  horizontal * std::sin(declination * rad),
                                  strength * std::sin(inclination * rad)};
  }
  if (auto wind = section.subtable("wind")) {
    wind->check_keys({"steady_m_s", "turbulence_at_6m_m_s", "drag_coeff_N_s_m"}, "unknown key");
    read_vector_into(*wind, "steady_m_s", any_number, environment.wind.steady_I_m_s);
    read_into(*wind, "turbulence_at_6m_m_s", non_negative, environment.wind.turbulence_wind_at_6m_m_s);
    read_into(*wind, "drag_coeff_N_s_m", non_negative, environment.wind.drag_coeff_N_s_m);
    // Wind acts on the vehicle only through drag: without it the table would do nothing.
    const bool windy = environment.wind.steady_I_m_s != Eigen::Vector3d::Zero() ||
                       environment.wind.turbulence_wind_at_6m_m_s > 0;
    if (windy && environment.wind.drag_coeff_N_s_m == 0)
      section.reader().fail(wind->table().source(), wind->path(),
                            "wind moves the vehicle only through drag, and drag_coeff_N_s_m is 0; "
                            "set drag_coeff_N_s_m > 0 (e.g. 0.1 N s/m)");
  }
  return environment;
}

Supervisor read_supervisor(const Section& section) {
  section.check_keys({"linear_range_restriction", "recovery_deg", "resume_deg", "shutdown_deg",
                      "resume_rate_deg_s"},
                     "unknown key");
  Supervisor s;
  s.linear_range_restriction =
      section.boolean("linear_range_restriction").value_or(s.linear_range_restriction);
  const Range angle{0, 90, true};
  s.recovery_deg = section.number("recovery_deg", angle).value_or(s.recovery_deg);
  s.resume_deg = section.number("resume_deg", angle).value_or(s.resume_deg);
  s.shutdown_deg = section.number("shutdown_deg", angle).value_or(s.shutdown_deg);
  s.resume_rate_deg_s = section.number("resume_rate_deg_s", positive).value_or(s.resume_rate_deg_s);
  if (!(s.resume_deg < s.recovery_deg && s.recovery_deg < s.shutdown_deg))
    section.reader().fail(section.table().source(), section.path(),
                          fmt::format("expected resume_deg < recovery_deg < shutdown_deg, got "
                                      "{} < {} < {}; order the thresholds",
                                      s.resume_deg, s.recovery_deg, s.shutdown_deg));
  return s;
}

FlightComputer read_flight_computer(const Section& section, double duration_s) {
  section.check_keys({"rate_hz", "calibration_s", "stop_at_s", "supervisor"}, "unknown key");
  FlightComputer flight;
  flight.rate_hz = section.number("rate_hz", up_to(max_flight_rate_hz)).value_or(flight.rate_hz);
  flight.calibration_s =
      section.number("calibration_s", Range{0, max_calibration_s}).value_or(flight.calibration_s);
  if (const toml::node* node = section.find("stop_at_s"))
    flight.stop_at_s = section.reader().as_number(*node, section.key_path("stop_at_s"),
                                                  Range{0, duration_s, false});
  if (auto supervisor = section.subtable("supervisor"))
    flight.supervisor = read_supervisor(*supervisor);
  return flight;
}

// A run that ends while the flight computer calibrates never flies: its error metrics would all
// read 0 and a compare would rank it best. Reported at calibration_s where the scenario sets
// it, at duration_s where the default applies.
void check_calibration_fits(const Section& top, const Scenario& scenario) {
  const double calibration_s = scenario.flight.calibration_s, duration_s = scenario.simulation.duration_s;
  if (calibration_s < duration_s) return;
  const std::string what = fmt::format(
      "the flight computer calibrates for {} s and the run lasts {} s, so it would never fly; make "
      "simulation.duration_s longer than flight_computer.calibration_s",
      calibration_s, duration_s);
  const std::optional<Section> flight = top.subtable("flight_computer");
  if (const toml::node* node = flight ? flight->find("calibration_s") : nullptr)
    top.reader().fail(node->source(), flight->key_path("calibration_s"), what);
  const Section simulation = *top.subtable("simulation");
  top.reader().fail(simulation.find("duration_s")->source(), simulation.key_path("duration_s"),
                    fmt::format("{} (calibration_s is {} s unless [flight_computer] sets it)", what,
                                FlightComputer{}.calibration_s));
}

Output read_output(const Section& section) {
  section.check_keys({"log", "log_format", "log_decimation", "log_truth_every_step"}, "unknown key");
  Output output;
  output.log = section.boolean("log").value_or(output.log);
  if (auto format = section.choice("log_format", {"ulog", "csv"}))
    output.log_format = *format == "ulog" ? LogFormat::ulog : LogFormat::csv;
  output.log_truth_every_step = section.boolean("log_truth_every_step").value_or(output.log_truth_every_step);
  output.log_decimation = uint64_t(
      section.integer("log_decimation", Range{1}).value_or(int64_t(output.log_decimation)));
  return output;
}

// Each folder is relative to the scenario file, must exist, and is added to the registry.
std::vector<fs::path> read_plugin_folders(const Section& section, const fs::path& file,
                                          plugins::Registry& registry) {
  section.check_keys({"folders"}, "unknown key");
  std::vector<fs::path> folders;
  const toml::node* node = section.find("folders");
  if (!node) return folders;
  const Reader& reader = section.reader();
  const std::string key = section.key_path("folders");
  const auto* array = node->as_array();
  if (!array)
    reader.fail(node->source(), key,
                fmt::format("expected an array of folder paths, got {}", describe(*node)));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& element = *array->get(i);
    const std::string element_key = fmt::format("{}[{}]", key, i);
    const fs::path folder =
        (file.parent_path() / reader.as_string(element, element_key)).lexically_normal();
    std::error_code error;
    if (!fs::is_directory(folder, error))
      reader.fail(element.source(), element_key,
                  fmt::format("{} '{}'; create it or fix the path (relative to the scenario file)",
                              fs::exists(folder, error) ? "not a folder" : "no such folder",
                              folder.string()));
    registry.add_folder(folder);
    folders.push_back(folder);
  }
  return folders;
}

std::vector<PluginChoice> read_navigation(const Section& top, const plugins::Registry& registry) {
  std::vector<PluginChoice> chain;
  const toml::node* node = top.find("navigation");
  if (!node) return chain;
  const auto* array = node->as_array();
  if (!array || (!array->empty() && !array->is_array_of_tables()))
    top.reader().fail(node->source(), "navigation",
                      fmt::format("expected [[navigation]] tables (one per estimator, in order), "
                                  "got {}",
                                  describe(*node)));
  for (std::size_t i = 0; i < array->size(); ++i) {
    const Section element(top.reader(), *array->get(i)->as_table(),
                          fmt::format("navigation[{}]", i));
    chain.push_back(read_plugin_slot(element, GNC_KIND_ESTIMATOR, registry));
  }
  return chain;
}

// One [[fault]] entry: `type`, `start_s`, optional `duration_s`, and the keys of its type.
sim::Fault read_fault(const Section& section, double duration_s, double drag_coeff_N_s_m) {
  using sim::FaultKind;
  const std::vector<std::string> types = {"motor_loss", "thrust_degradation", "esc_oscillation",
                                          "sensor_dropout", "sensor_freeze", "gyro_bias_step",
                                          "wind_gust"};
  if (!section.find("type"))
    section.missing("type", fmt::format("say which fault: one of {}", fmt::join(types, ", ")));
  const std::string type = *section.choice("type", types);
  sim::Fault f;
  f.kind = FaultKind(std::find(types.begin(), types.end(), type) - types.begin());
  std::vector<std::string> keys = {"type", "start_s", "duration_s"};
  const bool motor_fault = f.kind == FaultKind::motor_loss ||
                           f.kind == FaultKind::thrust_degradation ||
                           f.kind == FaultKind::esc_oscillation;
  if (motor_fault) keys.push_back("motor");
  if (f.kind == FaultKind::thrust_degradation) keys.push_back("factor");
  if (f.kind == FaultKind::esc_oscillation)
    keys.insert(keys.end(), {"amplitude_N", "frequency_hz", "ramp_s"});
  if (f.kind == FaultKind::sensor_dropout || f.kind == FaultKind::sensor_freeze)
    keys.push_back("sensor");
  if (f.kind == FaultKind::gyro_bias_step) keys.push_back("bias_rad_s");
  if (f.kind == FaultKind::wind_gust) keys.push_back("velocity_m_s");
  section.check_keys(keys, fmt::format("not a key of a {} fault", type));

  const auto required = [&](std::string_view key, std::string_view what_to_do) {
    if (!section.find(key)) section.missing(key, what_to_do);
  };
  required("start_s", "give the time the fault begins, e.g. start_s = 10.0");
  const toml::node& start = *section.find("start_s");
  f.start_s = section.reader().as_number(start, section.key_path("start_s"), non_negative);
  if (f.start_s >= duration_s)
    section.reader().fail(start.source(), section.key_path("start_s"),
                          fmt::format("the fault would start at {} s, after the run ends at {} s; "
                                      "start it earlier or run longer",
                                      f.start_s, duration_s));
  if (auto d = section.number("duration_s", positive)) f.end_s = f.start_s + *d;
  if (motor_fault) {
    required("motor", "say which motor, 1 (front-left) to 4 (rear-left)");
    f.motor = int(*section.integer("motor", Range{1, 4, false})) - 1;
  }
  if (f.kind == FaultKind::thrust_degradation) {
    required("factor", "give the remaining fraction of thrust, e.g. factor = 0.7");
    f.factor = *section.number("factor", Range{0, 1, false});
  }
  if (f.kind == FaultKind::esc_oscillation) {
    required("amplitude_N", "give the oscillation amplitude in N");
    required("frequency_hz", "give the oscillation frequency in Hz");
    f.amplitude_N = *section.number("amplitude_N", positive);
    f.frequency_hz = *section.number("frequency_hz", positive);
    f.ramp_s = section.number("ramp_s", non_negative).value_or(0);
  }
  if (f.kind == FaultKind::sensor_dropout || f.kind == FaultKind::sensor_freeze) {
    required("sensor", "say which sensor: imu, magnetometer, barometer, ultrasonic, optical_flow");
    const std::vector<std::string> sensors = {"imu", "magnetometer", "barometer", "ultrasonic",
                                              "optical_flow"};
    const std::string sensor = *section.choice("sensor", sensors);
    f.sensor = sim::SensorId(std::find(sensors.begin(), sensors.end(), sensor) - sensors.begin());
  }
  const auto vector = [&](std::string_view key, std::string_view what_to_do) {
    required(key, what_to_do);
    const std::vector<double> v = *section.array(key, 3, any_number);
    f.vector = Eigen::Vector3d(v[0], v[1], v[2]);
  };
  if (f.kind == FaultKind::gyro_bias_step) vector("bias_rad_s", "give the bias per axis in rad/s");
  if (f.kind == FaultKind::wind_gust) {
    vector("velocity_m_s", "give the wind [north, east, down] in m/s");
    if (drag_coeff_N_s_m == 0)
      section.reader().fail(section.find("type")->source(), section.key_path("type"),
                            "a wind gust moves the vehicle only through drag, and [environment.wind] "
                            "drag_coeff_N_s_m is 0; set it > 0 (e.g. 0.1 N s/m)");
  }
  return f;
}

std::vector<sim::Fault> read_faults(const Section& top, double duration_s, double drag_coeff_N_s_m) {
  std::vector<sim::Fault> faults;
  const toml::node* node = top.find("fault");
  if (!node) return faults;
  const auto* array = node->as_array();
  if (!array || (!array->empty() && !array->is_array_of_tables()))
    top.reader().fail(node->source(), "fault",
                      fmt::format("expected [[fault]] tables, got {}", describe(*node)));
  for (std::size_t i = 0; i < array->size(); ++i)
    faults.push_back(read_fault(
        Section(top.reader(), *array->get(i)->as_table(), fmt::format("fault[{}]", i)), duration_s,
        drag_coeff_N_s_m));
  return faults;
}

const char* const state_field_names[GNC_STATE_COUNT] = {
    "x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "p", "q", "r"};

// Two estimators writing one state field is an error: the later would silently overwrite the
// earlier. Fields nobody writes are worth a warning when guidance and control fly on them.
std::vector<std::string> check_navigation_chain(const std::vector<PluginChoice>& chain,
                                                Feedback feedback) {
  uint32_t written = 0;
  std::vector<const PluginChoice*> writer(GNC_STATE_COUNT, nullptr);
  for (const PluginChoice& choice : chain) {
    const uint32_t writes = choice.plugin->descriptor->writes_state;
    for (int i = 0; i < GNC_STATE_COUNT; ++i) {
      if (!(writes & GNC_STATE_BIT(i))) continue;
      if (writer[i])
        throw Error(fmt::format(
            "{}: {}: '{}' writes state field {} that {} '{}' ({}) already writes; remove one "
            "of them or choose estimators that estimate different fields",
            choice.source.str(), choice.slot, choice.plugin->descriptor->id, state_field_names[i],
            writer[i]->slot, writer[i]->plugin->descriptor->id, writer[i]->source.str()));
      writer[i] = &choice;
    }
    written |= writes;
  }
  std::vector<std::string> warnings;
  if (feedback == Feedback::estimate && written != (1u << GNC_STATE_COUNT) - 1) {
    std::vector<std::string> missing;
    for (int i = 0; i < GNC_STATE_COUNT; ++i)
      if (!(written & GNC_STATE_BIT(i))) missing.emplace_back(state_field_names[i]);
    warnings.push_back(fmt::format(
        "feedback = \"estimate\" but no estimator in [[navigation]] writes {}: guidance and "
        "control see 0 there",
        fmt::join(missing, ", ")));
  }
  return warnings;
}

}  // namespace

Scenario scenario_from_table(const toml::table& table, const fs::path& file, std::string text,
                             plugins::Registry& registry) {
  const Reader reader(file.string());
  const Section top(reader, table, "");
  top.check_keys({"name", "description", "vehicle", "simulation", "initial", "actuators",
                  "sensors", "environment", "flight_computer", "plugins", "guidance",
                  "navigation", "controller", "recovery_controller", "fault", "output"},
                 "unknown top-level key");

  Scenario scenario;
  scenario.file = file;
  scenario.text = std::move(text);
  scenario.name = top.string("name").value_or(file.stem().string());
  scenario.description = top.string("description").value_or("");
  const Section vehicle_section = top.required_subtable(
      "vehicle", "add a [vehicle] table, e.g. with preset = \"thesis-quad\"");
  scenario.vehicle = read_vehicle(vehicle_section);
  if (auto esc = vehicle_section.subtable("esc")) scenario.esc = read_esc(*esc);
  scenario.simulation = read_simulation(
      top.required_subtable("simulation", "add a [simulation] table with duration_s"));
  if (auto section = top.subtable("initial")) scenario.initial_state = read_initial(*section);
  // [simulation] noise switches every sensor and the motors at once; their own tables override.
  const bool ideal = !scenario.simulation.noisy;
  sim::SensorModels& models = scenario.sensor_models;
  models.accel.ideal = models.gyro.ideal = models.mag.ideal = models.baro.ideal =
      models.range.ideal = models.flow.ideal = scenario.actuators.motor_noise.ideal = ideal;
  if (auto section = top.subtable("actuators")) read_actuators(*section, scenario.actuators);
  if (auto section = top.subtable("sensors"))
    read_sensors(*section, scenario.sensors, scenario.sensor_models);
  if (auto section = top.subtable("environment"))
    scenario.environment = read_environment(*section);
  if (auto section = top.subtable("flight_computer"))
    scenario.flight = read_flight_computer(*section, scenario.simulation.duration_s);
  if (auto section = top.subtable("output")) scenario.output = read_output(*section);

  // Folders first: the slots below may name plugins that only these folders provide.
  if (auto section = top.subtable("plugins"))
    scenario.plugin_folders = read_plugin_folders(*section, file, registry);
  scenario.guidance = read_plugin_slot(
      top.required_subtable("guidance", "add a [guidance] table with plugin = \"<id>\""),
      GNC_KIND_GUIDANCE, registry);
  scenario.navigation = read_navigation(top, registry);
  scenario.controller = read_plugin_slot(
      top.required_subtable("controller", "add a [controller] table with plugin = \"<id>\""),
      GNC_KIND_CONTROLLER, registry);
  if (auto section = top.subtable("recovery_controller"))
    scenario.recovery_controller = read_plugin_slot(*section, GNC_KIND_CONTROLLER, registry);
  scenario.faults =
      read_faults(top, scenario.simulation.duration_s, scenario.environment.wind.drag_coeff_N_s_m);
  check_calibration_fits(top, scenario);
  scenario.warnings = check_navigation_chain(scenario.navigation, scenario.simulation.feedback);
  return scenario;
}

}  // namespace gnc::scenario
