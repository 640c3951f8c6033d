#include "run/simulation.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <memory>
#include <numbers>

#include "common/error.hpp"
#include "run/flight_computer.hpp"
#include "run/outcome.hpp"
#include "sim/actuators.hpp"
#include "sim/environment.hpp"
#include "sim/ground.hpp"
#include "sim/ideal_sensors.hpp"
#include "sim/rotation.hpp"
#include "sim/sample_clock.hpp"
#include "sim/sensor_suite.hpp"
#include "sim/wind.hpp"

namespace gnc::run {

// The words of run/outcome.hpp, whose first four outcomes are these statuses in this order.
const char* status_name(RunStatus status) { return outcome_label(Outcome(int(status))).data(); }

namespace {

gnc_state to_abi_state(const sim::State& x) {
  gnc_state s;
  for (int i = 0; i < 3; ++i) {
    s.pos_I_m[i] = float(x[sim::X + i]);
    s.euler_rad[i] = float(sim::wrap_angle(x[sim::PHI + i]));
    s.vel_I_m_s[i] = float(x[sim::VX + i]);
    s.omega_B_rad_s[i] = float(x[sim::P + i]);
  }
  return s;
}

}  // namespace

std::vector<Column> log_columns(const SignalTable& signals) {
  using enum Number;
  std::vector<Column> c = {{"t_s", float64}, {"tick", integer}};
  const char* state[] = {"x_m", "y_m", "z_m", "phi_rad", "theta_rad", "psi_rad",
                         "vx_m_s", "vy_m_s", "vz_m_s", "p_rad_s", "q_rad_s", "r_rad_s"};
  for (const char* s : state) c.push_back({s, float64});
  for (const char* s : state) c.push_back({fmt::format("est_{}", s), float32});
  for (const char* s : state) c.push_back({fmt::format("ref_{}", s), float32});
  // truth - estimate, angles wrapped (meaningful for the fields the navigation chain writes)
  for (const char* s : state) c.push_back({fmt::format("err_{}", s), float32});
  for (const char* s : {"cmd_thrust_N", "cmd_tau_phi_N_m", "cmd_tau_theta_N_m", "cmd_tau_psi_N_m",
                        "motor1_cmd_N", "motor2_cmd_N", "motor3_cmd_N", "motor4_cmd_N"})
    c.push_back({s, float32});
  for (const char* s : {"motor1_N", "motor2_N", "motor3_N", "motor4_N"}) c.push_back({s, float64});
  for (const char* s : {"accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2", "gyro_x_rad_s",
                        "gyro_y_rad_s", "gyro_z_rad_s", "mag_x_uT", "mag_y_uT", "mag_z_uT",
                        "baro_alt_m", "range_m", "flow_x_m_s", "flow_y_m_s"})
    c.push_back({s, float32});
  c.push_back({"flow_valid", integer});
  c.push_back({"saturated", integer});
  c.push_back({"on_ground", integer});
  c.push_back({"mode", integer});  // 0 calibrating, 1 flying, 2 recovery, 3 shutdown
  for (std::size_t i = 0; i < signals.names.size(); ++i)
    c.push_back({signals.units[i].empty() ? signals.names[i]
                                          : fmt::format("{}_{}", signals.names[i], signals.units[i]),
                 float32});
  return c;
}

namespace {

// Bit for bit, not ==: the same inputs give the same wrench, while == would pass -0 for +0.
bool same_bits(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  using Bits = std::array<std::uint64_t, 4>;
  return std::bit_cast<Bits>(a) == std::bit_cast<Bits>(b);
}

}  // namespace

RunResult simulate(const scenario::Scenario& sc, LogSink* log, FlightTrace* trace) {
  const std::unique_ptr<FlightComputer> computer = make_host_flight_computer(sc, trace);
  return simulate(sc, log, *computer);
}

RunResult simulate(const scenario::Scenario& sc, LogSink* log, FlightComputer& computer) {
  return simulate(sc, RunLogs{log, nullptr}, computer);
}

RunResult simulate(const scenario::Scenario& sc, const RunLogs& logs, FlightTrace* trace) {
  const std::unique_ptr<FlightComputer> computer = make_host_flight_computer(sc, trace);
  return simulate(sc, logs, *computer);
}

namespace {

// The ULog records of one instant: each copies what the simulator holds into its topic's
// packed struct (log/topics.hpp).
void record_sensors(UlogRecorder& u, double t, unsigned sampled, const gnc_sensors& s) {
  const uint64_t ts = ulog::timestamp_us(t);
  auto fresh = [&](sim::SensorId id) { return (sampled >> unsigned(id)) & 1u; };
  if (fresh(sim::SensorId::imu)) {
    const float* a = s.accel_B_m_s2.value;
    const float* g = s.gyro_B_rad_s.value;
    u.write(ulog::ImuRecord{ts, t, a[0], a[1], a[2], g[0], g[1], g[2], s.accel_B_m_s2.valid,
                            s.gyro_B_rad_s.valid, {}});
  }
  if (fresh(sim::SensorId::magnetometer)) {
    const float* m = s.mag_B_uT.value;
    u.write(ulog::MagnetometerRecord{ts, t, m[0], m[1], m[2], s.mag_B_uT.valid, {}});
  }
  if (fresh(sim::SensorId::barometer))
    u.write(ulog::BarometerRecord{ts, t, s.baro_alt_m.value, s.baro_alt_m.valid, {}});
  if (fresh(sim::SensorId::ultrasonic))
    u.write(ulog::UltrasonicRecord{ts, t, s.range_m.value, s.range_m.valid, {}});
  if (fresh(sim::SensorId::optical_flow))
    u.write(ulog::OpticalFlowRecord{ts, t, s.flow_B_m_s.value[0], s.flow_B_m_s.value[1], s.flow_B_m_s.valid, {}});
}

void record_tick(UlogRecorder& u, double t, uint32_t tick, const sim::State& x, bool on_ground,
                 const flight::TickOutput& out, const std::array<double, 4>& thrust_N,
                 const Eigen::Vector3d& wind_I_m_s) {
  const uint64_t ts = ulog::timestamp_us(t);
  u.write(ulog::TruthRecord{ts, t, x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9], x[10],
                            x[11], uint8_t(on_ground), {}});
  const float* e = out.estimate.pos_I_m;
  u.write(ulog::EstimateRecord{ts, t, e[0], e[1], e[2], e[3], e[4], e[5], e[6], e[7], e[8], e[9], e[10], e[11]});
  const float* r = out.reference.pos_I_m;
  u.write(ulog::ReferenceRecord{ts, t, r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8], r[9], r[10], r[11]});
  const float* m = out.command.moment_B_N_m;
  const float* motor = out.motor_thrust_N;
  u.write(ulog::CommandRecord{ts, t, tick, out.command.thrust_N, m[0], m[1], m[2], motor[0], motor[1],
                              motor[2], motor[3], uint8_t(out.saturated), uint8_t(out.mode), {}});
  u.write(ulog::MotorsRecord{ts, t, thrust_N[0], thrust_N[1], thrust_N[2], thrust_N[3]});
  u.write(ulog::WindRecord{ts, t, wind_I_m_s.x(), wind_I_m_s.y(), wind_I_m_s.z()});
}

}  // namespace

RunResult simulate(const scenario::Scenario& sc, const RunLogs& logs, FlightComputer& computer) {
  LogSink* const log = logs.table;
  UlogRecorder* const topics = logs.ulog;
  const sim::Vehicle& vehicle = sc.vehicle;  // the plant; the flight computer knows sc.known_vehicle()
  const bool plant_differs = sc.nominal_vehicle.has_value();
  const SignalTable& signals = computer.signals();

  const std::vector<Column> columns = log_columns(signals);
  std::vector<double> row(columns.size());
  const uint64_t log_decimation = sc.output.log_decimation;
  bool row_pending = false;  // this tick's row waits for the decimation (see below)
  if (log) log->begin(columns);
  if (topics) topics->begin(sc, computer);
  int last_mode = -1;                                     // flight_mode is logged on change
  std::vector<uint8_t> fault_active(sc.faults.size(), 0);  // and each fault when it turns on or off

  const sim::Model model = sc.simulation.dynamics;
  const sim::GroundLimits ground_limits{sc.simulation.crash_speed_m_s, sim::GroundLimits{}.crash_tilt_rad};
  const Eigen::Vector3d mag_field_I_uT(sc.environment.mag_field_I_uT.data());
  const double duration_s = sc.simulation.duration_s;

  sim::SampleClock physics(sc.simulation.physics_rate_hz), flight_clock(sc.flight.rate_hz);
  sim::SampleClock motor_noise_clock(sc.actuators.motor_noise.rate_hz);
  const uint64_t seed = sc.simulation.seed;
  const sim::EnvironmentConfig& atmosphere = sc.environment.atmosphere;
  sim::SensorSuite sensor_suite({sc.sensors.imu_hz, sc.sensors.mag_hz, sc.sensors.baro_hz,
                                 sc.sensors.range_hz, sc.sensors.flow_hz},
                                sc.sensor_models, atmosphere, seed, sc.faults);
  sim::MotorNoise motor_noise(sc.actuators.motor_noise, seed);
  std::array<double, 4> motor_noise_N{};  // process noise, redrawn on its own clock
  const bool motor_process_noise = !sc.actuators.motor_noise.ideal;
  // Rotor thrust and drag scale with the air's density, relative to the air the thrust map and
  // max_thrust_N describe (ISA sea level, 1.225 kg/m^3). Held at the flight rate, as the
  // airspeed: it changes by 1e-4 per metre of height.
  auto density_ratio_at = [&atmosphere](double height_m) {
    return sim::air_density_kg_m3(atmosphere, height_m) / sim::reference_air_density_kg_m3;
  };
  double density_ratio = density_ratio_at(-sc.initial_state[sim::Z]);
  // The thrust the airframe feels from the motors' own: faults, the air, process noise. Only a
  // spinning motor is noisy: one stopped (motors off, shut down, lost) gives no thrust at all.
  // Only a noisy motor is kept from pulling below zero: the ideal actuator of the verification
  // cases may command negative thrust deviations.
  const bool any_faults = !sc.faults.empty();
  auto felt_thrust_N = [&](double time_s, const std::array<double, 4>& motor_thrust_N) {
    // faulty_thrust returns the thrust as it is without faults; skipping the call keeps the
    // three evaluations of a lagging step cheap.
    std::array<double, 4> thrust = any_faults ? sim::faulty_thrust(sc.faults, time_s, motor_thrust_N)
                                              : motor_thrust_N;
    if (density_ratio != 1.0)
      for (double& f : thrust) f *= density_ratio;
    if (motor_process_noise)
      for (int i = 0; i < 4; ++i)
        if (thrust[i] > 0) thrust[i] = std::max(0.0, thrust[i] + motor_noise_N[i]);
    return thrust;
  };
  sim::Wind wind(sc.environment.wind, seed);
  Eigen::Vector3d wind_I_m_s = sc.environment.wind.steady_I_m_s;
  double airspeed_m_s = 0;  // held at the flight rate: the turbulence filters are tuned to it
  const gnc_sensors& sensors = sensor_suite.readings();

  sim::State x = sc.initial_state;
  sim::Integrator integrator(model, sc.simulation.attitude);
  sim::StepInput step_input{sim::Wrench{}};  // refilled every step; middle and end when lagging
  bool on_ground = sc.simulation.ground && x[sim::Z] >= 0;
  sim::MotorLag motors(sc.actuators.motor_time_constant_s);
  std::array<double, 4> motor_command_N{};
  flight::TickOutput out;
  MetricsAccumulator metrics(to_abi_state(x), vehicle, computer.estimated_fields());
  const double flight_period_s = 1.0 / sc.flight.rate_hz;

  RunResult result;
  double t = 0;
  double mission_completed_s = -1;  // the flight tick at which the guidance said "complete"
  auto stop = [&](RunStatus status, std::string message) {
    result.status = status;
    result.message = std::move(message);
  };

  const bool truth_every_step = topics && sc.output.log_truth_every_step;
  while (true) {
    if (truth_every_step)
      topics->write(ulog::StepTruthRecord{ulog::timestamp_us(t), t, x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7],
                                          x[8], x[9], x[10], x[11], uint8_t(on_ground), {}});
    // Process noise: drawn at each instant of its own clock (every step ends at one), held
    // until the next, so the integrator's step does not change the disturbance.
    if (motor_process_noise && motor_noise_clock.due(t)) {
      const std::array<double, 4> noisy = motor_noise.apply(motors.thrust_N());
      for (int i = 0; i < 4; ++i) motor_noise_N[i] = noisy[i] - motors.thrust_N()[i];
      motor_noise_clock.advance();
    }
    // What the airframe feels now: the motors' thrust with faults and process noise, the rotor
    // wrench, drag in the wind and, in the dynamic environment, gravity's change with height.
    const std::array<double, 4> motors_felt_N = motors.thrust_N();
    std::array<double, 4> thrust_N = felt_thrust_N(t, motors_felt_N);
    sim::Wrench u = sim::wrench_from_motors(vehicle, thrust_N);
    const double height_m = -x[sim::Z];
    const Eigen::Vector3d v_I = x.segment<3>(sim::VX);
    u.external_force_I_N =
        sim::drag_force_I_N(density_ratio * sc.environment.wind.drag_coeff_N_s_m, v_I, wind_I_m_s);
    const double local_g = atmosphere.model == sim::EnvironmentModel::dynamic
                               ? sim::gravity_m_s2(atmosphere, height_m)
                               : vehicle.gravity_m_s2;
    u.external_force_I_N.z() += vehicle.mass_kg * (local_g - vehicle.gravity_m_s2);

    // Sensors sample the truth at their own instants and hold the value until the next one.
    if (sensor_suite.due(t)) {
      const sim::EulerTrig& trig = integrator.trig(x);
      const Eigen::Vector3d accel_I =
          on_ground ? Eigen::Vector3d::Zero()
                    : Eigen::Vector3d(sim::state_derivative(model, vehicle, x, trig, u).segment<3>(sim::VX));
      const unsigned sampled =
          sensor_suite.sample(t, sim::ideal_sensors(x, trig, accel_I, local_g, mag_field_I_uT), height_m);
      if (topics) record_sensors(*topics, t, sampled, sensors);
    }

    if (flight_clock.due(t)) {
      const gnc_state truth = to_abi_state(x);
      const flight::TickInput in{uint32_t(flight_clock.index()), float(t), &sensors, &truth};
      const flight::TickResult tick = computer.step(in, out);
      if (tick.fault != flight::Fault::none) {
        stop(tick.fault == flight::Fault::plugin_failed ? RunStatus::plugin_failed
                                                        : RunStatus::non_finite,
             fmt::format("t = {:.4f} s: {}", t, computer.describe_fault(tick)));
        break;
      }
      for (int i = 0; i < 4; ++i) motor_command_N[i] = out.motor_thrust_N[i];
      // The flight core clipped at the motors' nominal strength; a dispersed motor delivers its own.
      if (plant_differs && sc.actuators.saturation)
        for (int i = 0; i < 4; ++i) motor_command_N[i] = std::min(motor_command_N[i], vehicle.max_thrust_N[i]);
      motors.advance(motor_command_N, 0.0);  // without lag the motors follow at once
      // Only this command can have moved the motors since the top of the loop (same t, same
      // noise): the rotor wrench held over the coming step, and logged below, follows it.
      if (!same_bits(motors.thrust_N(), motors_felt_N)) {
        thrust_N = felt_thrust_N(t, motors.thrust_N());
        const Eigen::Vector3d external_force_I_N = u.external_force_I_N;
        u = sim::wrench_from_motors(vehicle, thrust_N);
        u.external_force_I_N = external_force_I_N;
      }
      airspeed_m_s = (v_I - sc.environment.wind.steady_I_m_s).norm();
      density_ratio = density_ratio_at(height_m);
      if (out.mode != flight::Mode::calibrating)
        metrics.add(t, flight_period_s, truth, out.estimate, out.reference, out.command,
                    out.saturated, int(out.mode));
      if (mission_completed_s < 0 && computer.mission().complete) mission_completed_s = t;

      if (topics) {
        record_tick(*topics, t, uint32_t(flight_clock.index()), x, on_ground, out, thrust_N, wind_I_m_s);
        topics->signals(t, signals);
        if (int(out.mode) != last_mode) {
          last_mode = int(out.mode);
          topics->write(ulog::FlightModeRecord{ulog::timestamp_us(t), t, uint8_t(last_mode), {}});
        }
        for (std::size_t i = 0; i < fault_active.size(); ++i) {
          const uint8_t active = sc.faults[i].active(t);
          if (active == fault_active[i]) continue;
          fault_active[i] = active;
          topics->write(ulog::FaultRecord{ulog::timestamp_us(t), t, uint16_t(i), uint8_t(sc.faults[i].kind), active, {}});
        }
        topics->messages(computer);
      }
      if (log) {
        double* r = row.data();
        *r++ = t;
        *r++ = double(flight_clock.index());
        for (int i = 0; i < 12; ++i) *r++ = x[i];
        const float* est = out.estimate.pos_I_m;
        const float* ref = out.reference.pos_I_m;
        for (int i = 0; i < 12; ++i) *r++ = est[i];
        for (int i = 0; i < 12; ++i) *r++ = ref[i];
        const float* tru = truth.pos_I_m;
        for (int i = 0; i < 12; ++i)
          *r++ = i >= 3 && i < 6 ? sim::wrap_angle(double(tru[i]) - est[i]) : double(tru[i]) - est[i];
        *r++ = out.command.thrust_N;
        for (float m : out.command.moment_B_N_m) *r++ = m;
        for (float m : out.motor_thrust_N) *r++ = m;
        for (double m : thrust_N) *r++ = m;
        for (const gnc_reading3* s : {&sensors.accel_B_m_s2, &sensors.gyro_B_rad_s, &sensors.mag_B_uT})
          for (float v : s->value) *r++ = v;
        *r++ = sensors.baro_alt_m.value;
        *r++ = sensors.range_m.value;
        *r++ = sensors.flow_B_m_s.value[0];
        *r++ = sensors.flow_B_m_s.value[1];
        *r++ = sensors.flow_B_m_s.valid;
        *r++ = out.saturated;
        *r++ = on_ground;
        *r++ = double(int(out.mode));
        for (float v : signals.values) *r++ = v;
        // Decimated, the row is kept until a later tick's replaces it: the last tick flown is
        // written at the end, so a log ends where the flight did.
        row_pending = flight_clock.index() % log_decimation != 0;
        if (!row_pending) log->row(row.data());
      }
      sensor_suite.clear_fresh();
      flight_clock.advance();
      ++result.ticks;
    }

    if (t >= duration_s - sim::simultaneous_s) break;

    // Integrate to the next event, whichever clock it belongs to.
    bool physics_step = false;
    while (physics.next_s() <= t + sim::simultaneous_s) physics.advance(), physics_step = true;
    const double t_next = std::min({physics.next_s(), flight_clock.next_s(),
                                    sensor_suite.next_sample_s(),
                                    // ideal motors draw nothing: their clock ends no step
                                    motor_process_noise ? motor_noise_clock.next_s() : duration_s,
                                    duration_s});
    const double dt = t_next - t;

    // Everything above is held over the step (zero-order hold), the motors' thrust including
    // this tick's command when they have no lag; lagging motors (their exact response to the
    // held command) and drag (from each RK4 stage's velocity) act as they change within it.
    step_input.start = u;
    step_input.rotors_vary = false;
    step_input.drag_coeff_N_s_m = density_ratio * sc.environment.wind.drag_coeff_N_s_m;
    const bool lagging = motors.lags() && !same_bits(motors.thrust_N(), motor_command_N);
    sim::MotorLag::Stages lag;
    if (lagging) {
      lag = motors.stages(motor_command_N, dt);
      step_input.rotors_vary = true;
      step_input.middle = sim::wrench_from_motors(vehicle, felt_thrust_N(t, lag.middle_N));
      step_input.end = sim::wrench_from_motors(vehicle, felt_thrust_N(t, lag.end_N));
    }
    x = integrator.step(vehicle, x, step_input, dt);
    if (lagging) motors.reset(lag.end_N);
    else motors.advance(motor_command_N, dt);
    if (physics_step) {
      // The wind evolves on the physics grid, whatever other events fall between.
      wind_I_m_s = wind.step(1 / sc.simulation.physics_rate_hz, std::max(0.0, -x[sim::Z]), airspeed_m_s) +
                   sim::gust_wind_m_s(sc.faults, t);
    }
    t = t_next;
    if (sc.simulation.ground) {
      const sim::GroundContact contact = sim::apply_ground(x, on_ground, ground_limits);
      on_ground = contact.on_ground;
      if (contact.crashed) {
        stop(RunStatus::crashed,
             fmt::format("t = {:.4f} s: crashed into the ground at {:.2f} m/s, {:.1f} deg tilt", t,
                         contact.impact_speed_m_s, contact.impact_tilt_rad * 180 / std::numbers::pi));
        break;
      }
    }
    if (!x.allFinite()) {
      stop(RunStatus::non_finite,
           fmt::format("t = {:.4f} s: the simulated state became NaN or Inf (the controller's "
                       "last command drove it there)", t));
      break;
    }
  }
  if (log) {
    if (row_pending) log->row(row.data());
    log->end();
  }
  if (topics) {
    topics->messages(computer);
    topics->end(status_name(result.status), t, result.ticks);
  }
  result.end_time_s = t;
  result.metrics = metrics.finish(t, result.status == RunStatus::crashed);
  const MissionProgress mission = computer.mission();
  result.metrics.mission_reported = mission.reported;
  result.metrics.goals_reached = mission.reached;
  result.metrics.goal_count = mission.total;
  result.metrics.mission_completed_s = mission_completed_s;
  result.plugin_warnings = computer.warnings();
  if (result.metrics.flying_ticks == 0) {  // said, not reported as a perfect flight of zeros
    const std::string what = "no flying tick: the run ended before the calibration did; its flight metrics are empty";
    result.plugin_warnings.push_back(what);
    if (result.message.empty()) result.message = what;
  }
  return result;
}

}  // namespace gnc::run
