// libFuzzer target for the firmware application behind its link (host only: clang
// -fsanitize=fuzzer,address,undefined). The input is a stream of messages the host could send;
// each is [type][payload length][payload], wrapped in a valid frame (so the fuzzer spends no
// time finding CRCs) and handed to a booted Firmware flying the test plugins, which decodes it
// and flies whatever it accepts. Besides not crashing, reading out of bounds or overflowing:
// - each sensor frame gets exactly one motor frame, and every frame the board sends is one the
//   host accepts (the board never answers poison with poison);
// - the motors stay at the 1000 us stop pulse until a start command was accepted, and whenever
//   the board reports anything but flying or recovery.
// A committed corpus (fuzz_app_corpus/) starts it at a calibrated, started flight; the test
// runs a fixed number of inputs, so CI is deterministic; longer on demand:
//   build/tests/firmware/fuzz_app -max_total_time=3600 NEW_FOLDER tests/firmware/fuzz_app_corpus
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "app/firmware.hpp"
#include "core/link/crc16.hpp"
#include "test_plugins.hpp"

using namespace gnc;

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

// The board's side of the link: collects what the firmware sends and checks it as it comes.
class FuzzHal final : public firmware::Hal {
 public:
  link::BoardId board() const override { return link::BoardId::sitl; }
  std::size_t link_read(uint8_t*, std::size_t) override { return 0; }
  void link_write(const uint8_t* data, std::size_t size) override {
    for (std::size_t i = 0; i < size; ++i) {
      if (!reader_.push(data[i])) continue;
      const link::Frame& f = reader_.frame();
      check(decodes_as_sent(f));
      if (f.type != link::Type::motors) continue;
      ++motor_frames;
      const bool armed = last_motors_.state == flight::FirmwareState::flying ||
                         last_motors_.state == flight::FirmwareState::recovery;
      for (uint16_t p : last_motors_.pulse_us) check(p == 1000 || (started && armed));
    }
    check(reader_.rejected() == 0);
  }
  void write_motors(const float pulse_us[4]) override {
    for (int i = 0; i < 4; ++i) check(pulse_us[i] >= 1000.0f && pulse_us[i] <= 2000.0f);
  }
  void led(bool) override {}
  uint32_t instructions() override { return 0; }

  bool started = false;  // a start command was acknowledged
  uint32_t motor_frames = 0;

 private:
  bool decodes_as_sent(const link::Frame& f) {
    switch (f.type) {
      case link::Type::hello: { link::Hello m; return link::decode(f, m); }
      case link::Type::plugin_info: { link::PluginInfo m; return link::decode(f, m); }
      case link::Type::signal_info: { link::SignalInfo m; return link::decode(f, m); }
      case link::Type::motors: return link::decode(f, last_motors_);
      case link::Type::telemetry: { link::Telemetry m; return link::decode(f, m); }
      case link::Type::text: { link::Text m; return link::decode(f, m); }
      case link::Type::ack: {
        link::Ack m;
        if (!link::decode(f, m)) return false;
        if (m.command == link::Type::start && m.status == link::ack_status::accepted) started = true;
        return true;
      }
      default: return false;  // the board sends only board -> host messages
    }
  }
  link::FrameReader reader_;
  link::MotorFrame last_motors_;
};

const gnc_param_value gain_one[] = {{1.0, "", nullptr, 0, 0}};
alignas(16) unsigned char storage[3][256];
const firmware::StaticPlugin plugins[] = {
    {&test_plugins_entry, nullptr, "test_plugins", "test.hold", "guidance", link::Role::guidance, nullptr, 0,
     storage[0], 256, 16},
    {&test_plugins_entry, nullptr, "test_plugins", "test.baro", "navigation[0]", link::Role::navigation,
     nullptr, 0, storage[1], 256, 16},
    {&test_plugins_entry, nullptr, "test_plugins", "test.trim", "controller", link::Role::controller, gain_one,
     1, storage[2], 256, 16},
};

// The thesis quad (host/sim/vehicle.cpp thesis_quad) at 100 Hz, flying on truth feedback after
// 0.05 s (five ticks) of calibration, with the linear-range restriction on.
firmware::StaticImage image() {
  flight::FlightConfig config;
  config.rate_hz = 100;
  config.feedback_truth = true;
  config.calibration_s = 0.05f;
  config.supervisor.linear_range_restriction = true;
  const float max_N = 0.225f * 9.80665f;
  const gnc_vehicle vehicle{sizeof(gnc_vehicle), 0.588f,
                            {0.002390945f, 0, 0, 0, 0.003543197f, 0, 0, 0, 0.002317318f},
                            {0.081f, 0.081f, 0.081f, 0.081f}, {0.076f, 0.076f, 0.080f, 0.080f},
                            0.016f, 9.81f, {max_N, max_N, max_N, max_N}, 0.1f * max_N, 100.0f,
                            {GNC_SPIN_CCW, GNC_SPIN_CW, GNC_SPIN_CCW, GNC_SPIN_CW}};
  return {"fuzz image", 0xF022u, plugins, 3, 1, false, vehicle, config,
          flight::thesis_esc_profile};
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  static const firmware::StaticImage fuzz_image = image();
  FuzzHal hal;
  firmware::Firmware fw(hal, fuzz_image);
  check(fw.boot());
  for (std::size_t at = 0; at + 2 <= size;) {
    const uint8_t type = data[at];
    const std::size_t length = data[at + 1];
    at += 2;
    if (length > size - at) break;
    uint8_t raw[link::max_frame];
    raw[0] = link::protocol_version;
    raw[1] = type;
    std::memcpy(raw + 2, data + at, length);
    at += length;
    const uint16_t crc = link::crc16(raw, length + 2);
    raw[length + 2] = uint8_t(crc);
    raw[length + 3] = uint8_t(crc >> 8);
    uint8_t wire[link::max_wire];
    const std::size_t n = link::cobs_encode(raw, length + 4, wire, sizeof wire);
    check(n > 0);
    link::FrameReader reader;
    for (std::size_t i = 0; i < n; ++i) check(!reader.push(wire[i]));
    check(reader.push(0));
    const uint32_t before = hal.motor_frames;
    fw.handle(reader.frame());
    if (type == uint8_t(link::Type::sensors)) check(hal.motor_frames == before + 1);
  }
  return 0;
}
