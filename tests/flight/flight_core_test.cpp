// The flight core's tick: order of the chain, what each stage sees, and fault reporting.
#define GNC_PLUGIN_STATIC
#include <cmath>
#include <doctest/doctest.h>
#include <gnclab/plugin.hpp>
#include <memory>
#include <string>
#include <vector>

#include "core/flight_core.hpp"
#include "sim/vehicle.hpp"

namespace {

class HoldPoint {
 public:
  static constexpr gnc::Info info{"test.hold", gnc::Kind::guidance, "Hold", "1", "z ref -1"};
  gnc_status init(const gnc::Init&) { return GNC_OK; }
  void reset() {}
  gnc_status step(const gnc_context&, const gnc_state&, gnc_state& ref) {
    ref.pos_I_m[2] = -1.0f;
    return GNC_OK;
  }
};
GNC_PLUGIN(HoldPoint)

// Writes z from the barometer; the next estimator reads it back.
class BaroHeight {
 public:
  static constexpr gnc::Info info{"test.baro_height", gnc::Kind::estimator, "Baro", "1", "z"};
  static constexpr uint32_t writes = GNC_STATE_BIT(GNC_STATE_Z);
  gnc_status init(const gnc::Init&) { return GNC_OK; }
  void reset() {}
  gnc_status step(const gnc_context&, const gnc_sensors& s, gnc_state& est) {
    est.pos_I_m[2] = -s.baro_alt_m.value;
    return GNC_OK;
  }
};
GNC_PLUGIN(BaroHeight)

class CopyZToVz {
 public:
  static constexpr gnc::Info info{"test.copy", gnc::Kind::estimator, "Copy", "1", "vz = z"};
  static constexpr uint32_t writes = GNC_STATE_BIT(GNC_STATE_VZ);
  gnc_status init(const gnc::Init&) { return GNC_OK; }
  void reset() {}
  gnc_status step(const gnc_context&, const gnc_sensors&, gnc_state& est) {
    est.vel_I_m_s[2] = est.pos_I_m[2];
    return GNC_OK;
  }
};
GNC_PLUGIN(CopyZToVz)

// Thrust = 10 * (feedback z - reference z) + trim; records the dt it was given.
class Proportional {
 public:
  static constexpr gnc::Info info{"test.p", gnc::Kind::controller, "P", "1", "P on z"};
  static inline float last_dt = 0;
  gnc_status init(const gnc::Init& in) {
    trim_ = in.vehicle.mass_kg * in.vehicle.gravity_m_s2;
    return GNC_OK;
  }
  void reset() {}
  gnc_status step(const gnc_context& c, const gnc_state& s, const gnc_state& r, gnc_command& u) {
    last_dt = c.dt_s;
    u.thrust_N = trim_ + 10.0f * (s.pos_I_m[2] - r.pos_I_m[2]);
    return GNC_OK;
  }
  float trim_ = 0;
};
GNC_PLUGIN(Proportional)

class NanController {
 public:
  static constexpr gnc::Info info{"test.nan", gnc::Kind::controller, "NaN", "1", "NaN"};
  gnc_status init(const gnc::Init&) { return GNC_OK; }
  void reset() {}
  gnc_status step(const gnc_context&, const gnc_state&, const gnc_state&, gnc_command& u) {
    u.moment_B_N_m[1] = std::nanf("");
    return GNC_OK;
  }
};
GNC_PLUGIN(NanController)

// What a recording plugin saw, in order: a reset, or a step with its dt.
struct Event {
  bool reset = false;
  float dt_s = 0;
};

// Holds the altitude and records its resets and steps; Role only gives each its own record.
template <int Role>
class RecordingController {
 public:
  static constexpr gnc::Info info{Role == 0 ? "test.recording_main" : "test.recording_recovery",
                                  gnc::Kind::controller, "Recording", "1", "records dt, resets"};
  static inline std::vector<Event> events;
  gnc_status init(const gnc::Init&) { return GNC_OK; }
  void reset() { events.push_back({true, 0.0f}); }
  gnc_status step(const gnc_context& c, const gnc_state&, const gnc_state&, gnc_command& u) {
    events.push_back({false, c.dt_s});
    u.thrust_N = 5.768f;  // hover trim: 0.588 kg * 9.81
    return GNC_OK;
  }
};
using MainController = RecordingController<0>;
using RecoveryController = RecordingController<1>;
GNC_PLUGIN(MainController)
GNC_PLUGIN(RecoveryController)

class RecordingGuidance {
 public:
  static constexpr gnc::Info info{"test.recording_guidance", gnc::Kind::guidance, "Recording",
                                  "1", "records dt, resets"};
  static inline std::vector<Event> events;
  gnc_status init(const gnc::Init&) { return GNC_OK; }
  void reset() { events.push_back({true, 0.0f}); }
  gnc_status step(const gnc_context& c, const gnc_state&, gnc_state& ref) {
    events.push_back({false, c.dt_s});
    ref.pos_I_m[2] = -1.0f;
    return GNC_OK;
  }
};
GNC_PLUGIN(RecordingGuidance)

// A slot with instance memory from a vector (the firmware uses static storage instead).
struct Slot {
  explicit Slot(const gnc_plugin_descriptor& d, const gnc_vehicle& v)
      : memory(d.instance_size + d.instance_align) {
    void* p = memory.data();
    std::size_t space = memory.size();
    slot.descriptor = &d;
    slot.instance = std::align(d.instance_align, d.instance_size, p, space);
    static const gnc_host host{sizeof(gnc_host), nullptr,
                               [](void*, gnc_log_level, const char*) {},
                               [](void*, const char*, const char*) { return int32_t(-1); },
                               [](void*, int32_t, float) {}, GNC_ABI_MINOR,
                               [](void*, uint32_t, uint32_t, int32_t) {}};
    char error[128];
    REQUIRE(d.init(slot.instance, nullptr, &v, &host, error, sizeof error) == GNC_OK);
  }
  ~Slot() { slot.descriptor->fini(slot.instance); }
  std::vector<unsigned char> memory;
  gnc::flight::PluginSlot slot;
};

const gnc_vehicle vehicle = gnc::sim::to_abi(gnc::sim::thesis_quad(), 100.0);

gnc::flight::FlightConfig config_at(float rate_hz) {
  gnc::flight::FlightConfig c;
  c.rate_hz = rate_hz;
  return c;
}

}  // namespace

TEST_CASE("each estimator sees what earlier ones wrote this tick; estimate feedback reaches the controller") {
  Slot guidance(gnc_plugin_descriptor_HoldPoint, vehicle);
  Slot nav[] = {Slot(gnc_plugin_descriptor_BaroHeight, vehicle),
                Slot(gnc_plugin_descriptor_CopyZToVz, vehicle)};
  Slot controller(gnc_plugin_descriptor_Proportional, vehicle);
  gnc::flight::PluginSlot nav_slots[] = {nav[0].slot, nav[1].slot};
  gnc::flight::FlightConfig config;
  config.rate_hz = 100.0f;
  config.saturation = false;
  config.feedback_truth = false;
  gnc::flight::FlightCore core(vehicle, config, {&guidance.slot, nav_slots, 2, &controller.slot});
  gnc_sensors sensors{};
  sensors.baro_alt_m.value = 0.5f;  // 0.5 m up: z = -0.5
  gnc::flight::TickOutput out;
  const gnc::flight::TickResult r = core.step({0, 0.0f, &sensors, nullptr}, out);
  REQUIRE(r.fault == gnc::flight::Fault::none);
  CHECK(out.estimate.pos_I_m[2] == -0.5f);
  CHECK(out.estimate.vel_I_m_s[2] == -0.5f);  // CopyZToVz ran after BaroHeight
  CHECK(out.reference.pos_I_m[2] == -1.0f);
  // Estimate feedback: 0.5 m below the reference -> 5 N above trim (0.588 kg * 9.81).
  CHECK(out.command.thrust_N == doctest::Approx(5.76828 + 5.0).epsilon(1e-6));
  float sum = 0;
  for (float m : out.motor_thrust_N) sum += m;
  CHECK(sum == doctest::Approx(out.command.thrust_N).epsilon(1e-6));
}

TEST_CASE("dt is the nominal period on the first tick and the time since the last step after") {
  Slot guidance(gnc_plugin_descriptor_HoldPoint, vehicle);
  Slot controller(gnc_plugin_descriptor_Proportional, vehicle);
  gnc::flight::FlightCore core(vehicle, config_at(100.0f), {&guidance.slot, nullptr, 0, &controller.slot});
  gnc_sensors sensors{};
  gnc_state truth{};
  gnc::flight::TickOutput out;
  core.step({0, 0.0f, &sensors, &truth}, out);
  CHECK(Proportional::last_dt == doctest::Approx(0.01));
  core.step({1, 0.025f, &sensors, &truth}, out);
  CHECK(Proportional::last_dt == doctest::Approx(0.025));
}

TEST_CASE("a NaN from the controller is a fault naming that slot") {
  Slot guidance(gnc_plugin_descriptor_HoldPoint, vehicle);
  Slot controller(gnc_plugin_descriptor_NanController, vehicle);
  gnc::flight::FlightCore core(vehicle, config_at(100.0f), {&guidance.slot, nullptr, 0, &controller.slot});
  gnc_sensors sensors{};
  gnc_state truth{};
  gnc::flight::TickOutput out;
  const gnc::flight::TickResult r = core.step({0, 0.0f, &sensors, &truth}, out);
  CHECK(r.fault == gnc::flight::Fault::non_finite);
  CHECK(r.slot == &controller.slot);
}

TEST_CASE("calibration at rest removes the gyro bias, the accelerometer level error and the baro ground") {
  Slot guidance(gnc_plugin_descriptor_HoldPoint, vehicle);
  Slot nav[] = {Slot(gnc_plugin_descriptor_BaroHeight, vehicle)};
  Slot controller(gnc_plugin_descriptor_Proportional, vehicle);
  gnc::flight::PluginSlot nav_slots[] = {nav[0].slot};
  gnc::flight::FlightConfig config = config_at(100.0f);
  config.calibration_s = 1.0f;
  gnc::flight::FlightCore core(vehicle, config, {&guidance.slot, nav_slots, 1, &controller.slot});
  gnc_sensors s{};
  // At rest, but the sensors are off: gyro bias 0.01 rad/s, accelerometer tilted by an offset
  // of 0.2 m/s^2 on x, barometer reading 120 m (the field's altitude).
  s.gyro_B_rad_s = {{0.01f, -0.02f, 0.005f}, 1, 1, 0};
  s.accel_B_m_s2 = {{0.2f, 0.0f, -9.81f}, 1, 1, 0};
  s.baro_alt_m = {120.0f, 1, 1, 0};
  gnc_state truth{};
  gnc::flight::TickOutput out;
  for (uint32_t tick = 0; tick < 100; ++tick) {  // 0 .. 0.99 s: calibrating, motors off
    core.step({tick, float(tick) / 100.0f, &s, &truth}, out);
    CHECK(out.mode == gnc::flight::Mode::calibrating);
    CHECK(out.motor_thrust_N[0] == 0.0f);
  }
  core.step({100, 1.0f, &s, &truth}, out);  // flight starts at 1 s
  CHECK(out.mode == gnc::flight::Mode::flying);
  CHECK(core.calibration().gyro_bias_rad_s()[1] == doctest::Approx(-0.02f));
  CHECK(core.calibration().accel_offset_m_s2()[0] == doctest::Approx(0.2f));
  CHECK(std::abs(core.calibration().accel_offset_m_s2()[2]) < 1e-5f);
  CHECK(core.calibration().baro_ground_m() == doctest::Approx(120.0f));
  // The estimator saw the corrected barometer: 120 m of field altitude is height 0.
  CHECK(std::abs(out.estimate.pos_I_m[2]) < 1e-4f);
}

TEST_CASE("the supervisor: recovery at 15 deg, resume below 10 deg when calm, shutdown at 20 deg") {
  Slot guidance(gnc_plugin_descriptor_HoldPoint, vehicle);
  Slot controller(gnc_plugin_descriptor_Proportional, vehicle);
  gnc::flight::FlightConfig config = config_at(100.0f);
  config.supervisor.linear_range_restriction = true;
  gnc::flight::FlightCore core(vehicle, config, {&guidance.slot, nullptr, 0, &controller.slot});
  gnc_sensors s{};
  gnc_state truth{};
  truth.pos_I_m[0] = 0.4f;
  truth.pos_I_m[2] = -0.7f;
  gnc::flight::TickOutput out;
  const float deg = 3.14159265f / 180.0f;
  uint32_t tick = 0;
  auto step_at = [&](float roll_deg, float rate_rad_s) {
    truth.euler_rad[0] = roll_deg * deg;
    truth.omega_B_rad_s[0] = rate_rad_s;
    core.step({tick, float(tick) / 100.0f, &s, &truth}, out);
    ++tick;
    return out.mode;
  };
  CHECK(step_at(14.9f, 0.0f) == gnc::flight::Mode::flying);
  CHECK(step_at(15.0f, 0.0f) == gnc::flight::Mode::recovery);
  // Guidance overridden: level, holding where recovery began.
  CHECK(out.reference.pos_I_m[0] == 0.4f);
  CHECK(out.reference.pos_I_m[2] == -0.7f);
  CHECK(out.reference.euler_rad[0] == 0.0f);
  CHECK(step_at(9.0f, 2.0f) == gnc::flight::Mode::recovery);  // small, but still spinning
  CHECK(step_at(9.0f, 0.1f) == gnc::flight::Mode::flying);
  CHECK(out.reference.pos_I_m[2] == -1.0f);  // guidance again
  CHECK(step_at(20.1f, 0.0f) == gnc::flight::Mode::shutdown);  // 20 deg itself sits on float rounding
  for (float m : out.motor_thrust_N) CHECK(m == 0.0f);
  CHECK(step_at(0.0f, 0.0f) == gnc::flight::Mode::shutdown);  // final
}

TEST_CASE("without the linear-range restriction the supervisor never intervenes, but stop does") {
  Slot guidance(gnc_plugin_descriptor_HoldPoint, vehicle);
  Slot controller(gnc_plugin_descriptor_Proportional, vehicle);
  gnc::flight::FlightConfig config = config_at(100.0f);
  config.stop_at_s = 0.5f;
  gnc::flight::FlightCore core(vehicle, config, {&guidance.slot, nullptr, 0, &controller.slot});
  gnc_sensors s{};
  gnc_state truth{};
  truth.euler_rad[1] = 0.6f;  // 34 deg
  gnc::flight::TickOutput out;
  core.step({0, 0.0f, &s, &truth}, out);
  CHECK(out.mode == gnc::flight::Mode::flying);
  core.step({50, 0.5f, &s, &truth}, out);
  CHECK(out.mode == gnc::flight::Mode::shutdown);
}

namespace {

// Events the recording plugins saw: "s" a step at the nominal 10 ms, "r" a reset, "s<dt ms>"
// a step at another dt.
std::string trace(const std::vector<Event>& events) {
  std::string t;
  for (const Event& e : events) {
    if (!t.empty()) t += ' ';
    if (e.reset) {
      t += 'r';
    } else {
      t += 's';
      if (std::abs(e.dt_s - 0.01f) > 1e-6f) t += std::to_string(int(std::lround(e.dt_s * 1e3f)));
    }
  }
  return t;
}

// Flies ticks 0, 1 level; 2..9 in recovery (15 deg, then 9 deg still spinning); 10..12 level
// again; 13, 14 in recovery; 15 level. 100 Hz.
void fly_two_recoveries(gnc::flight::FlightCore& core) {
  gnc_sensors s{};
  gnc_state truth{};
  gnc::flight::TickOutput out;
  const float deg = 3.14159265f / 180.0f;
  const gnc::flight::Mode flying = gnc::flight::Mode::flying, recovery = gnc::flight::Mode::recovery;
  for (uint32_t tick = 0; tick <= 15; ++tick) {
    const bool tilted = (tick >= 2 && tick <= 9) || tick == 13 || tick == 14;
    truth.euler_rad[0] = tick == 2 || tick == 13 ? 16.0f * deg : tilted ? 9.0f * deg : 0.0f;
    truth.omega_B_rad_s[0] = tilted ? 2.0f : 0.0f;  // above resume_rate_deg_s: stays in recovery
    REQUIRE(core.step({tick, float(tick) / 100.0f, &s, &truth}, out).fault ==
            gnc::flight::Fault::none);
    CHECK(out.mode == (tilted ? recovery : flying));
  }
}

gnc::flight::FlightConfig recovering_at_100_hz() {
  gnc::flight::FlightConfig config = config_at(100.0f);
  config.supervisor.linear_range_restriction = true;
  return config;
}

}  // namespace

TEST_CASE("a controller taking over from the other slot is reset and steps at the nominal period; guidance carries on") {
  MainController::events.clear();
  RecoveryController::events.clear();
  RecordingGuidance::events.clear();
  Slot guidance(gnc_plugin_descriptor_RecordingGuidance, vehicle);
  Slot controller(gnc_plugin_descriptor_MainController, vehicle);
  Slot recovery(gnc_plugin_descriptor_RecoveryController, vehicle);
  gnc::flight::FlightCore core(vehicle, recovering_at_100_hz(),
                               {&guidance.slot, nullptr, 0, &controller.slot, &recovery.slot});
  fly_two_recoveries(core);
  // Main: ticks 0, 1; reset, then 10 ms at 10..12 (not the 90 ms since tick 1); again at 15.
  CHECK(trace(MainController::events) == "s s r s s s r s");
  // Recovery: each engagement (ticks 2..9, then 13, 14) starts with a reset and 10 ms.
  CHECK(trace(RecoveryController::events) == "r s s s s s s s s r s s");
  // Guidance is not reset and does not step in recovery: its dt spans each recovery (90 ms
  // from tick 1 to 10, 30 ms from 12 to 15), as a waypoint mission continues where it was.
  CHECK(trace(RecordingGuidance::events) == "s s s90 s s s30");
}

TEST_CASE("without a recovery controller the one controller flies on through recovery, never reset") {
  MainController::events.clear();
  Slot guidance(gnc_plugin_descriptor_HoldPoint, vehicle);
  Slot controller(gnc_plugin_descriptor_MainController, vehicle);
  gnc::flight::FlightCore core(vehicle, recovering_at_100_hz(),
                               {&guidance.slot, nullptr, 0, &controller.slot});
  fly_two_recoveries(core);
  CHECK(trace(MainController::events) == "s s s s s s s s s s s s s s s s");  // 16 ticks
}
