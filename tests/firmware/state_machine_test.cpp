// The firmware state machine around the flight core: boot, calibrate, wait for start, fly,
// stop at any time.
#include <doctest/doctest.h>
#include <memory>
#include <vector>

#include "core/state_machine.hpp"
#include "sim/vehicle.hpp"
#include "test_plugins.hpp"

using namespace gnc::flight;

namespace {

const gnc_vehicle vehicle = gnc::sim::to_abi(gnc::sim::thesis_quad(), 100.0);

struct Instance {
  Instance(const gnc_plugin_descriptor& d, const gnc_param_value* params)
      : memory(new unsigned char[d.instance_size + d.instance_align]) {
    void* p = memory.get();
    std::size_t space = d.instance_size + d.instance_align;
    slot.descriptor = &d;
    slot.instance = std::align(d.instance_align, d.instance_size, p, space);
    static const gnc_host host{sizeof(gnc_host), nullptr, [](void*, gnc_log_level, const char*) {},
                               [](void*, const char*, const char*) { return int32_t(-1); },
                               [](void*, int32_t, float) {}, GNC_ABI_MINOR,
                               [](void*, uint32_t, uint32_t, int32_t) {}};
    char error[64];
    REQUIRE(d.init(slot.instance, params, &vehicle, &host, error, sizeof error) == GNC_OK);
  }
  ~Instance() { slot.descriptor->fini(slot.instance); }
  std::unique_ptr<unsigned char[]> memory;
  PluginSlot slot;
};

// 100 Hz, 1 s of calibration.
struct Rig {
  Rig() : core(vehicle, config(), {&guidance.slot, nullptr, 0, &controller.slot}), machine(core, 1.0f) {}
  static FlightConfig config() {
    FlightConfig c;
    c.rate_hz = 100;
    c.calibration_s = 1.0f;
    return c;
  }
  TickOutput tick(uint32_t i) {
    TickOutput out;
    const TickResult r = machine.step({i, float(i) / 100.0f, &sensors, &truth}, out);
    CHECK(r.fault == Fault::none);
    return out;
  }
  const gnc_param_value gain{1.0, "", nullptr, 0, 0};
  Instance guidance{gnc_plugin_descriptor_TestHold, nullptr};
  Instance controller{gnc_plugin_descriptor_TestTrim, &gain};
  gnc_sensors sensors{};
  gnc_state truth{};
  FlightCore core;
  FlightStateMachine machine;
};

}  // namespace

TEST_CASE("firmware state machine: calibrates then waits for start with the motors off then flies from flight time 0") {
  Rig rig;
  CHECK(rig.machine.state() == FirmwareState::boot);
  for (uint32_t i = 0; i < 100; ++i) {
    const TickOutput out = rig.tick(i);
    CHECK(rig.machine.state() == FirmwareState::calibrating);
    CHECK(out.motor_thrust_N[0] == 0.0f);
  }
  for (uint32_t i = 100; i < 150; ++i) {  // calibrated at 1 s, no start yet
    const TickOutput out = rig.tick(i);
    CHECK(rig.machine.state() == FirmwareState::waiting_for_start);
    CHECK(out.mode == Mode::calibrating);
    CHECK(out.motor_thrust_N[0] == 0.0f);
  }
  rig.machine.start();
  const TickOutput out = rig.tick(150);
  CHECK(rig.machine.state() == FirmwareState::flying);
  CHECK(out.mode == Mode::flying);
  CHECK(out.motor_thrust_N[0] > 0.0f);
  // Half a second of waiting is not flight time: the controller's clock starts at 0.
  CHECK(test_plugins::last_time_s == doctest::Approx(0.0f).epsilon(1e-6));
  rig.tick(151);
  CHECK(test_plugins::last_time_s == doctest::Approx(0.01f).epsilon(1e-4));
}

TEST_CASE("firmware state machine: a start during calibration flies on the first calibrated tick") {
  Rig rig;
  rig.machine.start();
  for (uint32_t i = 0; i < 100; ++i) rig.tick(i);
  const TickOutput out = rig.tick(100);  // t = 1 s: the simulator's computer flies now too
  CHECK(rig.machine.state() == FirmwareState::flying);
  CHECK(out.mode == Mode::flying);
  CHECK(test_plugins::last_time_s == 0.0f);
}

TEST_CASE("firmware state machine: stop shuts the motors down from any state for good") {
  for (uint32_t stop_at : {10u, 120u, 130u}) {
    Rig rig;
    rig.machine.start();
    for (uint32_t i = 0; i < stop_at; ++i) rig.tick(i);
    rig.machine.stop();
    for (uint32_t i = stop_at; i < 200; ++i) {
      const TickOutput out = rig.tick(i);
      CHECK(rig.machine.state() == FirmwareState::shutdown);
      CHECK(out.mode == Mode::shutdown);
      CHECK(out.motor_thrust_N[0] == 0.0f);
    }
    rig.machine.start();  // a start after a stop does not restart the motors
    rig.tick(200);
    CHECK(rig.machine.state() == FirmwareState::shutdown);
  }
}
