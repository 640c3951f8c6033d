// The firmware application on the host: boot over a static image, the link conversation
// (hello, plugin and signal lists, one motor frame per sensor frame), commands and boot errors.
#include <cstring>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <limits>
#include <string>
#include <vector>

#include "app/firmware.hpp"
#include "sim/vehicle.hpp"
#include "test_plugins.hpp"

using namespace gnc;

namespace {

// A board whose link is two byte queues; it counts 1000 instructions per call of the counter.
class FakeHal final : public firmware::Hal {
 public:
  link::BoardId board() const override { return link::BoardId::sitl; }
  std::size_t link_read(uint8_t*, std::size_t) override { return 0; }
  void link_write(const uint8_t* data, std::size_t size) override {
    for (std::size_t i = 0; i < size; ++i)
      if (reader.push(data[i]))
        frames.emplace_back(reader.frame().type,
                            std::vector<uint8_t>(reader.frame().payload,
                                                 reader.frame().payload + reader.frame().size));
  }
  void write_motors(const float pulse_us[4]) override { std::memcpy(motors, pulse_us, sizeof motors); }
  void led(bool) override {}
  uint32_t instructions() override { return counter += 1000; }

  template <class M>
  std::vector<M> sent() const {
    std::vector<M> out;
    for (const auto& [type, payload] : frames) {
      M m;
      if (link::decode(link::Frame{type, payload.data(), payload.size()}, m)) out.push_back(m);
    }
    return out;
  }
  link::FrameReader reader;
  std::vector<std::pair<link::Type, std::vector<uint8_t>>> frames;
  float motors[4]{};
  uint32_t counter = 0;
};

template <class M>
void deliver(firmware::Firmware& fw, const M& message) {
  uint8_t wire[link::max_wire];
  const std::size_t n = link::encode(message, wire, sizeof wire);
  link::FrameReader reader;
  for (std::size_t i = 0; i < n; ++i)
    if (reader.push(wire[i])) fw.handle(reader.frame());
}

const gnc_param_value gain_one[] = {{1.0, "", nullptr, 0, 0}};
const gnc_param_value gain_two[] = {{2.0, "", nullptr, 0, 0}};
alignas(16) unsigned char storage[5][256];

firmware::StaticImage image_with(const firmware::StaticPlugin* plugins, uint32_t count,
                                 bool recovery) {
  flight::FlightConfig config;
  config.rate_hz = 100;
  config.feedback_truth = false;
  config.calibration_s = 0.05f;  // five ticks
  return {"test image", 0xC0FFEEu, plugins, count, 1, recovery,
          sim::to_abi(sim::thesis_quad(), 100.0), config, flight::thesis_esc_profile};
}

const firmware::StaticPlugin plugins[] = {
    {&test_plugins_entry, nullptr, "test_plugins", "test.hold", "guidance", link::Role::guidance, nullptr, 0,
     storage[0], 256, 16},
    {&test_plugins_entry, nullptr, "test_plugins", "test.baro", "navigation[0]", link::Role::navigation,
     nullptr, 0, storage[1], 256, 16},
    {&test_plugins_entry, nullptr, "test_plugins", "test.trim", "controller", link::Role::controller, gain_one,
     1, storage[2], 256, 16},
    {&test_plugins_entry, nullptr, "test_plugins", "test.trim", "recovery_controller",
     link::Role::recovery_controller, gain_two, 1, storage[3], 256, 16},
};

link::SensorFrame sensors_at(uint32_t tick) {
  link::SensorFrame f;
  f.tick = tick;
  f.time_s = float(tick) / 100.0f;
  f.sensors.struct_size = sizeof(gnc_sensors);
  f.sensors.baro_alt_m = {0.25f, 1, 1, 0};
  return f;
}

}  // namespace

TEST_CASE("firmware app: boot announces the image with its plugins and debug signals") {
  const firmware::StaticImage image = image_with(plugins, 4, true);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  REQUIRE(fw.boot());
  const std::vector<link::Hello> hello = hal.sent<link::Hello>();
  REQUIRE(hello.size() == 1);
  CHECK(hello[0].image_id == 0xC0FFEEu);
  CHECK(hello[0].plugin_count == 4);
  CHECK(hello[0].estimated_fields == GNC_STATE_BIT(GNC_STATE_Z));
  CHECK(hello[0].active_controller == 2);
  CHECK(std::string(hello[0].scenario) == "test image");
  const std::vector<link::PluginInfo> info = hal.sent<link::PluginInfo>();
  REQUIRE(info.size() == 4);
  CHECK(std::string(info[3].slot) == "recovery_controller");
  CHECK(std::string(info[1].id) == "test.baro");
  const std::vector<link::SignalInfo> signals = hal.sent<link::SignalInfo>();
  REQUIRE(signals.size() == 1);
  CHECK(std::string(signals[0].name) == "navigation[0].height");  // the simulator's naming
  CHECK(std::string(signals[0].unit) == "m");
  for (float p : hal.motors) CHECK(p == 1000.0f);  // motors stopped from boot
}

TEST_CASE("firmware app: each sensor frame gets one motor frame and start arms the flight") {
  const firmware::StaticImage image = image_with(plugins, 4, true);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  REQUIRE(fw.boot());
  deliver(fw, link::Start{});
  REQUIRE(hal.sent<link::Ack>().size() == 1);
  for (uint32_t tick = 0; tick < 10; ++tick) deliver(fw, sensors_at(tick));
  const std::vector<link::MotorFrame> motors = hal.sent<link::MotorFrame>();
  REQUIRE(motors.size() == 10);
  CHECK(motors[4].mode == flight::Mode::calibrating);
  CHECK(motors[4].pulse_us[0] == 1000);
  CHECK(motors[5].mode == flight::Mode::flying);  // t = 0.05 s: calibrated, and started
  CHECK(motors[9].state == flight::FirmwareState::flying);
  CHECK(motors[9].motor_thrust_N[0] > 1.0f);  // hover trim over four motors
  CHECK(motors[9].pulse_us[0] > 1150);
  CHECK(motors[9].signal_count == 1);
  CHECK(motors[9].signals[0] == 0.0f);  // baro 0.25 m, minus the calibrated ground 0.25 m
  CHECK(motors[9].step_instructions == 1000);
  CHECK(motors[9].estimate.pos_I_m[2] == 0.0f);
}

TEST_CASE("firmware app: select_controller picks a compiled-in controller only before flight") {
  const firmware::StaticImage image = image_with(plugins, 4, true);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  REQUIRE(fw.boot());
  deliver(fw, link::SelectController{1});  // the estimator is not a controller
  deliver(fw, link::SelectController{3});  // the recovery controller, gain 2
  deliver(fw, link::Start{});
  for (uint32_t tick = 0; tick < 7; ++tick) deliver(fw, sensors_at(tick));
  CHECK(test_plugins::last_gain == 2.0f);
  deliver(fw, link::SelectController{2});  // in flight: refused
  const std::vector<link::Ack> acks = hal.sent<link::Ack>();
  REQUIRE(acks.size() == 4);
  CHECK(acks[0].status == link::ack_status::unknown_controller);
  CHECK(acks[1].status == link::ack_status::accepted);
  CHECK(acks[3].status == link::ack_status::not_now);
}

TEST_CASE("firmware app: identify repeats the hello and lists, at once before flight, one a tick in flight") {
  const firmware::StaticImage image = image_with(plugins, 4, true);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  REQUIRE(fw.boot());
  deliver(fw, link::Identify{});
  CHECK(hal.sent<link::Hello>().size() == 2);  // before flight: all at once
  CHECK(hal.sent<link::PluginInfo>().size() == 8);
  deliver(fw, link::SelectController{3});
  deliver(fw, link::Start{});
  for (uint32_t tick = 0; tick < 7; ++tick) deliver(fw, sensors_at(tick));
  deliver(fw, link::Identify{});
  CHECK(hal.sent<link::Hello>().size() == 2);  // in flight: nothing until the next tick
  const std::size_t motors_before = hal.sent<link::MotorFrame>().size();
  for (uint32_t tick = 7; tick < 13; ++tick) deliver(fw, sensors_at(tick));
  CHECK(hal.sent<link::MotorFrame>().size() == motors_before + 6);
  const std::vector<link::Hello> hello = hal.sent<link::Hello>();
  REQUIRE(hello.size() == 3);
  CHECK(hello[2].state == flight::FirmwareState::flying);  // a host joining mid-flight sees it
  CHECK(hello[2].active_controller == 3);
  CHECK(hello[2].rate_hz == 100.0f);
  CHECK(hello[2].image_id == hello[0].image_id);
  CHECK(hal.sent<link::PluginInfo>().size() == 12);  // 1 + 4 + 1 items over the next 6 ticks
  CHECK(hal.sent<link::SignalInfo>().size() == 3);
  // Each of those ticks sent its motor frame first, then one item.
  std::vector<link::Type> order;
  for (const auto& [type, payload] : hal.frames) order.push_back(type);
  CHECK(order[order.size() - 2] == link::Type::motors);
  CHECK(order.back() == link::Type::signal_info);
  const std::vector<link::Ack> acks = hal.sent<link::Ack>();
  REQUIRE(acks.size() == 4);
  CHECK(acks[3].command == link::Type::identify);
  CHECK(acks[3].status == link::ack_status::accepted);
}

TEST_CASE("firmware app: a stop command turns the motors off at once") {
  const firmware::StaticImage image = image_with(plugins, 4, true);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  REQUIRE(fw.boot());
  deliver(fw, link::Start{});
  for (uint32_t tick = 0; tick < 8; ++tick) deliver(fw, sensors_at(tick));
  CHECK(hal.motors[0] > 1000.0f);
  deliver(fw, link::Stop{});
  deliver(fw, sensors_at(8));
  CHECK(hal.sent<link::MotorFrame>().back().state == flight::FirmwareState::shutdown);
  for (float p : hal.motors) CHECK(p == 1000.0f);
}

TEST_CASE("firmware app: a plugin whose init fails stops the boot with its reason") {
  const firmware::StaticPlugin failing[] = {
      plugins[0], plugins[1],
      {&test_plugins_entry, nullptr, "test_plugins", "test.failing", "controller", link::Role::controller,
       nullptr, 0, storage[4], 256, 16}};
  const firmware::StaticImage image = image_with(failing, 3, false);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  CHECK(!fw.boot());
  const std::vector<link::Text> text = hal.sent<link::Text>();
  REQUIRE(text.size() == 1);
  CHECK(text[0].plugin == 2);
  CHECK(std::string(text[0].text) == "controller 'test.failing': init failed: gain must be > 0, got -2");
  CHECK(hal.sent<link::Hello>().empty());
  deliver(fw, sensors_at(0));
  CHECK(hal.sent<link::MotorFrame>().empty());  // nothing flies
}

// Boots an image whose controller is `controller` and returns the one message it sends.
std::string refused(const firmware::StaticPlugin& controller) {
  const firmware::StaticPlugin with[] = {plugins[0], plugins[1], controller};
  const firmware::StaticImage image = image_with(with, 3, false);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  CHECK(!fw.boot());
  CHECK(hal.sent<link::MotorFrame>().empty());
  REQUIRE(hal.sent<link::Text>().size() == 1);
  return hal.sent<link::Text>()[0].text;
}

TEST_CASE("firmware app: an image whose archives do not match its registry does not boot") {
  SUBCASE("the library does not provide the plugin") {
    CHECK(refused({&test_plugins_entry, nullptr, "test_plugins", "test.other", "controller", link::Role::controller,
                   gain_one, 1, storage[2], 256, 16}) ==
          "test.other: test_plugins's archive does not provide it; rebuild the archive and the image");
  }
  SUBCASE("the descriptor symbol is another plugin's") {
    CHECK(refused({nullptr, &gnc_plugin_descriptor_TestHold, "test_plugins", "test.trim", "controller",
                   link::Role::controller, gain_one, 1, storage[2], 256, 16}) ==
          "test.trim: test_plugins's archive gives another plugin in its place; rebuild the archive and the image");
  }
  SUBCASE("too little instance memory") {
    CHECK(refused({&test_plugins_entry, nullptr, "test_plugins", "test.trim", "controller", link::Role::controller,
                   gain_one, 1, storage[2], 2, 16})
              .starts_with("test.trim: needs "));
  }
  SUBCASE("built for a newer ABI minor than the image's") {
    static gnc_plugin_entry newer = test_plugins_entry;
    newer.abi_minor = GNC_ABI_MINOR + 1;
    CHECK(refused({&newer, nullptr, "test_plugins", "test.trim", "controller", link::Role::controller, gain_one, 1,
                   storage[2], 256, 16}) ==
          fmt::format("test.trim: test_plugins was built for plugin ABI 1.{0}, this image has 1.{1}; build the "
                      "image with a gnclab of ABI 1.{0} or later", GNC_ABI_MINOR + 1, GNC_ABI_MINOR));
  }
  SUBCASE("built with other struct layouts") {
    static gnc_plugin_entry other = test_plugins_entry;
    other.layout.state += 4;
    CHECK(refused({&other, nullptr, "test_plugins", "test.trim", "controller", link::Role::controller, gain_one, 1,
                   storage[2], 256, 16})
              .find("other struct layouts") != std::string::npos);
  }
}

TEST_CASE("firmware app: a plugin built at an older ABI minor boots (its structs are prefixes of the image's)") {
  static gnc_plugin_entry older = test_plugins_entry;
  older.abi_minor = 0;
  older.layout.vehicle -= 16;  // 1.0 had no rotor_spin
  older.layout.host -= 16;     // nor abi_minor and report_mission
  const firmware::StaticPlugin with[] = {
      plugins[0], plugins[1],
      {&older, nullptr, "test_plugins", "test.trim", "controller", link::Role::controller, gain_one, 1, storage[2], 256, 16}};
  const firmware::StaticImage image = image_with(with, 3, false);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  CHECK(fw.boot());
}

TEST_CASE("firmware app: the motor pulses follow the image's ESC profile ([vehicle.esc])") {
  // The same flight with the thesis's profile and with one whose motor 1 makes half the grams
  // per command: motor 1's pulse rises further above 1000 us for the same thrust.
  const auto pulse_with = [](const flight::EscProfile& esc) {
    firmware::StaticImage image = image_with(plugins, 4, true);
    image.esc = esc;
    FakeHal hal;
    firmware::Firmware fw(hal, image);
    REQUIRE(fw.boot());
    deliver(fw, link::Start{});
    for (uint32_t tick = 0; tick < 10; ++tick) deliver(fw, sensors_at(tick));
    const link::MotorFrame last = hal.sent<link::MotorFrame>().back();
    return std::pair{last.pulse_us[0], last.motor_thrust_N[0]};
  };
  flight::EscProfile weak_m1 = flight::thesis_esc_profile;
  weak_m1.grams_per_command[0] /= 2;
  const auto [thesis_us, thesis_N] = pulse_with(flight::thesis_esc_profile);
  const auto [weak_us, weak_N] = pulse_with(weak_m1);
  CHECK(weak_N == thesis_N);
  // command = (grams + a) / b: halving b doubles motor 1's command above idle's 1000 us base.
  CHECK(weak_us - 1000.0f == doctest::Approx(2 * (thesis_us - 1000.0f)).epsilon(0.02));
}

// ---- poison on the link ----------------------------------------------------------------------

namespace {

const float poison_nan = std::numeric_limits<float>::quiet_NaN();

link::SensorFrame with_time(uint32_t tick, float time_s) {
  link::SensorFrame f = sensors_at(tick);
  f.time_s = time_s;
  return f;
}

link::SensorFrame with_nan_accel(uint32_t tick) {
  link::SensorFrame f = sensors_at(tick);
  f.sensors.accel_B_m_s2.value[0] = poison_nan;
  return f;
}

bool motors_off(const link::MotorFrame& m) {
  for (uint16_t p : m.pulse_us)
    if (p != 1000) return false;
  return true;
}

}  // namespace

TEST_CASE("firmware app: a NaN-time sensor frame before flight gets the motors off and skips nothing") {
  // The reproduction of issue 17: one CRC-valid frame with time_s = NaN flew an image at once
  // (calibration skipped, motors spinning) and crashed one on truth feedback.
  for (bool truth_feedback : {false, true}) {
    CAPTURE(truth_feedback);
    firmware::StaticImage image = image_with(plugins, 4, true);
    image.flight.feedback_truth = truth_feedback;
    FakeHal hal;
    firmware::Firmware fw(hal, image);
    REQUIRE(fw.boot());
    deliver(fw, link::Start{});
    deliver(fw, with_time(0, poison_nan));
    std::vector<link::MotorFrame> motors = hal.sent<link::MotorFrame>();
    REQUIRE(motors.size() == 1);  // answered, as a missed sample
    CHECK(motors[0].tick == 0);
    CHECK(motors[0].mode == flight::Mode::calibrating);
    CHECK(motors_off(motors[0]));
    for (float p : hal.motors) CHECK(p == 1000.0f);
    CHECK(fw.state() == flight::FirmwareState::boot);  // nothing stepped
    // The flight that follows is the one without the poisoned frame: five calibration ticks.
    for (uint32_t tick = 0; tick < 7; ++tick) {
      link::SensorFrame f = sensors_at(tick);
      f.has_truth = truth_feedback;
      deliver(fw, f);
    }
    motors = hal.sent<link::MotorFrame>();
    REQUIRE(motors.size() == 8);
    CHECK(motors[5].mode == flight::Mode::calibrating);  // tick 4, t = 0.04 s
    CHECK(motors_off(motors[5]));
    CHECK(motors[6].mode == flight::Mode::flying);  // tick 5, t = 0.05 s: calibrated
    CHECK(!motors_off(motors[6]));
  }
}

TEST_CASE("firmware app: a sensor frame whose time jumps ahead or goes back is a missed sample") {
  const firmware::StaticImage image = image_with(plugins, 4, true);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  REQUIRE(fw.boot());
  deliver(fw, link::Start{});
  deliver(fw, with_time(0, 1000.0f));  // a first frame 1000 s after power-on would end calibration
  deliver(fw, sensors_at(0));
  deliver(fw, sensors_at(1));
  deliver(fw, with_time(2, 0.005f));  // before tick 1's 0.01 s
  deliver(fw, with_time(2, 0.01f + firmware::max_sample_gap_s + 0.01f));
  std::vector<link::MotorFrame> motors = hal.sent<link::MotorFrame>();
  REQUIRE(motors.size() == 5);
  for (const link::MotorFrame& m : motors) CHECK(motors_off(m));
  CHECK(fw.state() == flight::FirmwareState::calibrating);
  for (uint32_t tick = 2; tick < 6; ++tick) deliver(fw, sensors_at(tick));
  motors = hal.sent<link::MotorFrame>();
  CHECK(motors[7].mode == flight::Mode::calibrating);  // tick 4: only real samples count
  CHECK(motors[8].mode == flight::Mode::flying);       // tick 5, t = 0.05 s
}

TEST_CASE("firmware app: a malformed command frame is no command") {
  const firmware::StaticImage image = image_with(plugins, 4, true);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  REQUIRE(fw.boot());
  const uint8_t extra[1] = {1};
  fw.handle(link::Frame{link::Type::start, extra, 1});  // a start with a payload: not a start
  CHECK(hal.sent<link::Ack>().empty());
  for (uint32_t tick = 0; tick < 8; ++tick) deliver(fw, sensors_at(tick));
  CHECK(fw.state() == flight::FirmwareState::waiting_for_start);
  for (const link::MotorFrame& m : hal.sent<link::MotorFrame>()) CHECK(motors_off(m));
}

TEST_CASE("firmware app: in flight a rejected frame flies on stale readings; 10 in a row shut down") {
  const firmware::StaticImage image = image_with(plugins, 4, true);
  FakeHal hal;
  firmware::Firmware fw(hal, image);
  REQUIRE(fw.boot());
  deliver(fw, link::Start{});
  for (uint32_t tick = 0; tick < 10; ++tick) deliver(fw, sensors_at(tick));
  REQUIRE(fw.state() == flight::FirmwareState::flying);
  const float flight_time_s = test_plugins::last_time_s;  // tick 9: 0.09 s - 0.05 s calibration

  // Nine missed ticks: the flight goes on, one nominal period (1 / 100 Hz) apart.
  const uint32_t max_missed = flight::SupervisorConfig{}.max_missed_ticks;
  REQUIRE(max_missed == 10);
  for (uint32_t k = 0; k + 1 < max_missed; ++k) deliver(fw, with_nan_accel(10 + k));
  std::vector<link::MotorFrame> motors = hal.sent<link::MotorFrame>();
  REQUIRE(motors.size() == 19);
  for (uint32_t k = 10; k < 19; ++k) {
    CHECK(motors[k].tick == k);
    CHECK(motors[k].state == flight::FirmwareState::flying);
    CHECK(!motors_off(motors[k]));
  }
  CHECK(test_plugins::last_time_s == doctest::Approx(flight_time_s + 9 * 0.01f).epsilon(1e-5));

  // A good frame resets the count: nine more are still flown...
  deliver(fw, sensors_at(19));
  for (uint32_t k = 0; k + 1 < max_missed; ++k) deliver(fw, with_time(20 + k, poison_nan));
  CHECK(fw.state() == flight::FirmwareState::flying);
  // ...and the tenth in a row shuts the motors down, for good.
  deliver(fw, with_nan_accel(29));
  motors = hal.sent<link::MotorFrame>();
  REQUIRE(motors.size() == 30);
  CHECK(motors[29].mode == flight::Mode::shutdown);
  CHECK(motors[29].state == flight::FirmwareState::shutdown);
  CHECK(motors_off(motors[29]));
  for (float p : hal.motors) CHECK(p == 1000.0f);
  deliver(fw, sensors_at(30));
  CHECK(hal.sent<link::MotorFrame>().back().state == flight::FirmwareState::shutdown);
  CHECK(motors_off(hal.sent<link::MotorFrame>().back()));
}
