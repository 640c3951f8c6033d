// The link protocol: framing, CRC, every message's round trip, and rejection of damaged input.
#include <algorithm>
#include <cstring>
#include <doctest/doctest.h>
#include <limits>
#include <string>
#include <vector>

#include "core/link/cobs.hpp"
#include "core/link/crc16.hpp"
#include "core/link/messages.hpp"

using namespace gnc;

namespace {

template <class M>
std::vector<uint8_t> wire_of(const M& m) {
  std::vector<uint8_t> wire(link::max_wire);
  wire.resize(link::encode(m, wire.data(), wire.size()));
  return wire;
}

// The frames a reader accepts from `bytes`, as copies of their decoded bytes.
struct Received {
  std::vector<link::Type> types;
  std::vector<std::vector<uint8_t>> payloads;
  uint32_t rejected = 0;
};
Received receive(const std::vector<uint8_t>& bytes) {
  link::FrameReader reader;
  Received r;
  for (uint8_t b : bytes)
    if (reader.push(b)) {
      r.types.push_back(reader.frame().type);
      r.payloads.emplace_back(reader.frame().payload, reader.frame().payload + reader.frame().size);
    }
  r.rejected = reader.rejected();
  return r;
}

template <class M>
M round_trip(const M& m) {
  const std::vector<uint8_t> wire = wire_of(m);
  REQUIRE(!wire.empty());
  CHECK(wire.back() == 0);
  CHECK(std::count(wire.begin(), wire.end(), 0) == 1);  // COBS: the delimiter is the only zero
  link::FrameReader reader;
  bool got = false;
  for (uint8_t b : wire) got = reader.push(b);
  REQUIRE(got);
  M out;
  REQUIRE(link::decode(reader.frame(), out));
  return out;
}

gnc_state ramp_state(float start) {
  gnc_state s;
  float* f = s.pos_I_m;
  for (int i = 0; i < 12; ++i) f[i] = start + 0.1f * float(i);
  return s;
}

bool same(const gnc_state& a, const gnc_state& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("firmware link: CRC-16/CCITT-FALSE gives its check value") {
  const char* check = "123456789";
  CHECK(link::crc16(reinterpret_cast<const uint8_t*>(check), 9) == 0x29B1);
}

TEST_CASE("firmware link: COBS round trips every length up to two blocks and every zero pattern") {
  for (std::size_t n = 1; n <= 600; n += (n < 300 ? 1 : 37)) {
    for (int pattern = 0; pattern < 3; ++pattern) {
      std::vector<uint8_t> in(n);
      for (std::size_t i = 0; i < n; ++i)
        in[i] = pattern == 0 ? 0 : pattern == 1 ? uint8_t(1 + i % 255) : uint8_t(i % 7 ? i : 0);
      std::vector<uint8_t> enc(link::cobs_max_encoded(n)), dec(n);
      const std::size_t e = link::cobs_encode(in.data(), n, enc.data(), enc.size());
      REQUIRE(e > 0);
      CHECK(std::find(enc.begin(), enc.begin() + long(e), 0) == enc.begin() + long(e));
      CHECK(link::cobs_decode(enc.data(), e, dec.data(), dec.size()) == n);
      CHECK(dec == in);
    }
  }
}

TEST_CASE("firmware link: every message survives encode and decode unchanged") {
  CHECK(round_trip(link::SelectController{3}).index == 3);
  const link::ConfigureTelemetry t = round_trip(link::ConfigureTelemetry{10, 0x8000000000000005u});
  CHECK(t.every_ticks == 10);
  CHECK(t.signal_mask == 0x8000000000000005u);

  link::SensorFrame s;
  s.tick = 123456;
  s.time_s = 5.0042f;
  s.sensors.struct_size = sizeof(gnc_sensors);
  s.sensors.accel_B_m_s2 = {{0.1f, -0.2f, -9.81f}, 1, 1, 0};
  s.sensors.gyro_B_rad_s = {{1e-3f, -2e-3f, 3e-38f}, 1, 1, 0};  // a denormal-adjacent value too
  s.sensors.baro_alt_m = {1.25f, 0, 1, 0};
  s.sensors.range_m = {-1.0f, 1, 0, 0};
  s.sensors.flow_B_m_s = {{0.5f, -0.5f}, 0, 0, 0};
  s.has_truth = true;
  s.truth = ramp_state(-1.0f);
  const link::SensorFrame s2 = round_trip(s);
  CHECK(s2.tick == s.tick);
  CHECK(s2.time_s == s.time_s);
  CHECK(std::memcmp(&s2.sensors, &s.sensors, sizeof s.sensors) == 0);
  CHECK(s2.has_truth);
  CHECK(same(s2.truth, s.truth));
  s.has_truth = false;
  CHECK(!round_trip(s).has_truth);

  link::Hello h;
  h.board = uint8_t(link::BoardId::qemu_an386);
  h.state = flight::FirmwareState::calibrating;
  h.image_id = 0xDEADBEEF;
  h.estimated_fields = 0xFFF;
  h.plugin_count = 5;
  h.signal_count = 2;
  h.active_controller = 3;
  h.rate_hz = 119.0f;
  std::strcpy(h.scenario, "Hover and waypoints");
  const link::Hello h2 = round_trip(h);
  CHECK(std::memcmp(&h, &h2, sizeof h) == 0);

  link::PluginInfo p;
  p.index = 2;
  p.role = link::Role::recovery_controller;
  std::strcpy(p.slot, "recovery_controller");
  std::strcpy(p.id, "gnclab.pid_inner");
  const link::PluginInfo p2 = round_trip(p);
  CHECK(p2.role == p.role);
  CHECK(std::string(p2.id) == p.id);
  CHECK(std::string(p2.slot) == p.slot);

  link::SignalInfo si;
  si.index = 63;
  std::strcpy(si.name, "navigation[1].innovation_baro");
  std::strcpy(si.unit, "m");
  const link::SignalInfo si2 = round_trip(si);
  CHECK(std::string(si2.name) == si.name);
  CHECK(std::string(si2.unit) == "m");

  link::MotorFrame m;
  m.tick = 7;
  m.mode = flight::Mode::recovery;
  m.state = flight::FirmwareState::recovery;
  m.fault = flight::Fault::non_finite;
  m.fault_plugin = 4;
  m.saturated = true;
  m.estimate = ramp_state(1.0f);
  m.reference = ramp_state(2.0f);
  m.command.mode = GNC_COMMAND_MOTORS;
  m.command.thrust_N = 5.77f;
  m.command.motor_thrust_N[3] = 1.5f;
  m.motor_thrust_N[0] = 1.44f;
  m.pulse_us[2] = 1523;
  m.step_instructions = 41234;
  m.signal_count = 64;
  for (int i = 0; i < 64; ++i) m.signals[i] = float(i) * 0.5f;
  const link::MotorFrame m2 = round_trip(m);
  CHECK(std::memcmp(&m, &m2, sizeof m) == 0);

  link::Telemetry tel;
  tel.tick = 9;
  tel.state = flight::FirmwareState::flying;
  tel.mode = flight::Mode::recovery;
  tel.saturated = true;
  tel.estimate = ramp_state(3.0f);
  tel.wrench[0] = 5.8f;
  tel.motor_thrust_N[3] = 1.25f;
  tel.signal_mask = 0b1010;
  tel.signals[0] = 1.0f;  // signal 1
  tel.signals[1] = 3.0f;  // signal 3
  const link::Telemetry tel2 = round_trip(tel);
  // The bound holds, and is met by content without a zero byte (COBS's worst case: all 64
  // signals, so the mask is all ones).
  for (uint32_t n : {0u, 2u, 64u}) {
    link::Telemetry full;
    full.tick = 0x01010101u;
    full.time_s = 1.1f;
    full.state = flight::FirmwareState::flying;
    full.mode = flight::Mode::flying;
    full.saturated = true;
    float* fields[] = {full.estimate.pos_I_m, full.reference.pos_I_m};
    for (float* f : fields) std::fill(f, f + 12, 1.1f);
    std::fill(std::begin(full.wrench), std::end(full.wrench), 1.1f);
    std::fill(std::begin(full.motor_thrust_N), std::end(full.motor_thrust_N), 1.1f);
    std::fill(std::begin(full.pulse_us), std::end(full.pulse_us), uint16_t(1111));
    full.signal_mask = n == 64 ? ~uint64_t(0) : (uint64_t(1) << n) - 1;
    std::fill(full.signals, full.signals + n, 1.1f);
    uint8_t wire[link::max_wire];
    const std::size_t size = link::encode(full, wire, sizeof wire);
    CHECK(size > 0);
    CHECK(size <= link::telemetry_max_wire(n));
    if (n == 64) CHECK(size + 2 >= link::telemetry_max_wire(n));  // (the CRC may hold a zero)
  }
  CHECK(tel2.signal_mask == 0b1010);
  CHECK(tel2.signals[1] == 3.0f);
  CHECK(same(tel2.estimate, tel.estimate));
  CHECK(tel2.mode == flight::Mode::recovery);
  CHECK(tel2.saturated);
  CHECK(tel2.motor_thrust_N[3] == 1.25f);

  link::Text text;
  text.level = GNC_LOG_ERROR;
  text.plugin = 1;
  std::strcpy(text.text, "navigation[0] 'x': init failed: r_baro must be > 0");
  CHECK(std::string(round_trip(text).text) == text.text);
  const link::Ack ack = round_trip(link::Ack{link::Type::select_controller, link::ack_status::not_now});
  CHECK(ack.command == link::Type::select_controller);
  CHECK(ack.status == link::ack_status::not_now);
}

TEST_CASE("firmware link: a decoder refuses a frame of another type") {
  const std::vector<uint8_t> wire = wire_of(link::Start{});
  link::FrameReader reader;
  for (uint8_t b : wire) reader.push(b);
  link::Stop stop;
  CHECK(!link::decode(reader.frame(), stop));
}

TEST_CASE("firmware link: any one corrupted byte makes the frame rejected and never misread") {
  link::MotorFrame m;
  m.signal_count = 3;
  m.estimate = ramp_state(0.5f);
  const std::vector<uint8_t> wire = wire_of(m);
  for (std::size_t i = 0; i + 1 < wire.size(); ++i)
    for (uint8_t flip : {uint8_t(0x01), uint8_t(0x80), uint8_t(0xFF)}) {
      std::vector<uint8_t> bad = wire;
      bad[i] ^= flip;
      const Received r = receive(bad);
      CHECK_MESSAGE(r.types.empty(), "byte ", i, " flipped by ", int(flip), " was accepted");
    }
}

TEST_CASE("firmware link: after truncated or garbage input the reader resynchronises") {
  const std::vector<uint8_t> good = wire_of(link::SelectController{2});
  std::vector<uint8_t> stream;
  stream.insert(stream.end(), good.begin(), good.begin() + 3);  // cut off, then a new frame
  stream.push_back(0);
  for (int i = 0; i < 2000; ++i) stream.push_back(uint8_t(1 + i % 200));  // overlong garbage
  stream.push_back(0);
  stream.insert(stream.end(), good.begin(), good.end());
  const Received r = receive(stream);
  REQUIRE(r.types.size() == 1);
  CHECK(r.types[0] == link::Type::select_controller);
  CHECK(r.rejected == 2);
}

TEST_CASE("firmware link: payloads of the wrong length or with invalid fields are rejected") {
  // Builds a frame around an arbitrary payload, with a valid CRC, to reach the decoders.
  auto frame_with = [](link::Type type, std::vector<uint8_t> payload) {
    std::vector<uint8_t> raw = {link::protocol_version, uint8_t(type)};
    raw.insert(raw.end(), payload.begin(), payload.end());
    const uint16_t crc = link::crc16(raw.data(), raw.size());
    raw.push_back(uint8_t(crc));
    raw.push_back(uint8_t(crc >> 8));
    std::vector<uint8_t> wire(link::cobs_max_encoded(raw.size()) + 1);
    const std::size_t n = link::cobs_encode(raw.data(), raw.size(), wire.data(), wire.size());
    wire.resize(n);
    wire.push_back(0);
    return wire;
  };
  auto decodes = [](const std::vector<uint8_t>& wire, auto message) {
    link::FrameReader reader;
    bool got = false;
    for (uint8_t b : wire) got = reader.push(b);
    return got && link::decode(reader.frame(), message);
  };
  CHECK(decodes(frame_with(link::Type::select_controller, {1}), link::SelectController{}));
  CHECK(!decodes(frame_with(link::Type::select_controller, {}), link::SelectController{}));
  CHECK(!decodes(frame_with(link::Type::select_controller, {1, 2}), link::SelectController{}));
  CHECK(!decodes(frame_with(link::Type::start, {0}), link::Start{}));
  // A string longer than its field, a state out of range, a signal count above 64.
  // board, state, image id, estimated fields, counts, controller, rate 119 Hz, scenario "".
  std::vector<uint8_t> hello = {1, 9, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x00, 0x00, 0xEE, 0x42, 0};
  CHECK(!decodes(frame_with(link::Type::hello, hello), link::Hello{}));
  hello[1] = 1;
  CHECK(decodes(frame_with(link::Type::hello, hello), link::Hello{}));
  hello[15] = 0xC0;  // a flight rate of 0 / NaN (0x7FC00000) / 119 again
  hello[16] = 0x7F;
  CHECK(!decodes(frame_with(link::Type::hello, hello), link::Hello{}));
  hello[15] = 0x00;
  hello[16] = 0x00;
  CHECK(!decodes(frame_with(link::Type::hello, hello), link::Hello{}));
  hello[15] = 0xEE;
  hello[16] = 0x42;
  hello.back() = 200;  // the scenario string claims 200 bytes that are not there
  CHECK(!decodes(frame_with(link::Type::hello, hello), link::Hello{}));
  link::MotorFrame m;
  std::vector<uint8_t> wire = wire_of(m);
  CHECK(decodes(wire, link::MotorFrame{}));
  std::vector<uint8_t> raw(link::max_frame);
  const std::size_t n = link::cobs_decode(wire.data(), wire.size() - 1, raw.data(), raw.size());
  std::vector<uint8_t> payload(raw.begin() + 2, raw.begin() + long(n) - 2);
  payload[payload.size() - 1] = 65;  // signal_count
  CHECK(!decodes(frame_with(link::Type::motors, payload), link::MotorFrame{}));
  payload[payload.size() - 1] = 0;
  payload[4] = 4;  // mode
  CHECK(!decodes(frame_with(link::Type::motors, payload), link::MotorFrame{}));
  CHECK(!decodes(frame_with(link::Type(0x7F), {}), link::Start{}));
}

TEST_CASE("firmware link: a frame of another protocol version is rejected") {
  std::vector<uint8_t> raw = {uint8_t(link::protocol_version + 1), uint8_t(link::Type::start)};
  const uint16_t crc = link::crc16(raw.data(), raw.size());
  raw.push_back(uint8_t(crc));
  raw.push_back(uint8_t(crc >> 8));
  std::vector<uint8_t> wire(16);
  wire.resize(link::cobs_encode(raw.data(), raw.size(), wire.data(), wire.size()));
  wire.push_back(0);
  const Received r = receive(wire);
  CHECK(r.types.empty());
  CHECK(r.rejected == 1);
  // ... and its version is kept, so the host can say the image needs rebuilding.
  link::FrameReader reader;
  for (uint8_t b : wire) reader.push(b);
  CHECK(reader.other_version() == link::protocol_version + 1);
}

TEST_CASE("firmware link: a NaN, an infinity or a value beyond its limit rejects the whole frame") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  auto decodes = [](const auto& message) {
    const std::vector<uint8_t> wire = wire_of(message);
    link::FrameReader reader;
    bool got = false;
    for (uint8_t b : wire) got = reader.push(b);
    REQUIRE(got);  // the CRC is valid: only the values are wrong
    auto out = message;
    return link::decode(reader.frame(), out);
  };
  link::SensorFrame s;
  s.time_s = 5.0f;
  s.sensors.accel_B_m_s2 = {{0.1f, -0.2f, -9.81f}, 1, 1, 0};
  s.sensors.range_m = {-1.0f, 1, 0, 0};  // the invalid-range convention is a value, not poison
  s.has_truth = true;
  s.truth = ramp_state(-1.0f);
  REQUIRE(decodes(s));
  for (float time_s : {nan, inf, -0.001f, link::limits::time_s * 1.01f}) {
    link::SensorFrame bad = s;
    bad.time_s = time_s;
    CHECK(!decodes(bad));
  }
  auto rejected_with = [&](auto edit) {
    link::SensorFrame bad = s;
    edit(bad);
    return !decodes(bad);
  };
  CHECK(rejected_with([&](link::SensorFrame& f) { f.sensors.accel_B_m_s2.value[2] = nan; }));
  CHECK(rejected_with([&](link::SensorFrame& f) { f.sensors.gyro_B_rad_s.value[0] = -inf; }));
  CHECK(rejected_with([&](link::SensorFrame& f) { f.sensors.mag_B_uT.value[1] = 1e30f; }));
  CHECK(rejected_with([&](link::SensorFrame& f) { f.sensors.baro_alt_m.value = nan; }));
  CHECK(rejected_with([&](link::SensorFrame& f) { f.sensors.range_m.value = 41.0f; }));
  CHECK(rejected_with([&](link::SensorFrame& f) { f.sensors.flow_B_m_s.value[1] = inf; }));
  // Not fresh, not valid: still no NaN (a held value is a number).
  CHECK(rejected_with([&](link::SensorFrame& f) { f.sensors.mag_B_uT = {{nan, 0, 0}, 0, 0, 0}; }));
  CHECK(rejected_with([&](link::SensorFrame& f) { f.truth.vel_I_m_s[0] = nan; }));
  CHECK(rejected_with([&](link::SensorFrame& f) { f.truth.euler_rad[0] = 7.0f; }));  // not +-pi
  CHECK(rejected_with([&](link::SensorFrame& f) { f.truth.omega_B_rad_s[2] = 400.0f; }));

  // Board -> host: a plugin's outputs may be any finite number; the motors are bounded.
  link::MotorFrame m;
  m.estimate.pos_I_m[0] = 1e20f;  // a diverging filter, logged as the simulator logs it
  REQUIRE(decodes(m));
  link::MotorFrame bad = m;
  bad.estimate.vel_I_m_s[1] = nan;
  CHECK(!decodes(bad));
  bad.fault = flight::Fault::non_finite;  // ...unless it is the NaN the fault reports
  CHECK(decodes(bad));
  bad.motor_thrust_N[2] = nan;  // but never in the motors, fault or not
  CHECK(!decodes(bad));
  bad = m;
  bad.signal_count = 3;
  bad.signals[2] = inf;
  CHECK(!decodes(bad));
  bad = m;
  bad.pulse_us[0] = 40000;
  CHECK(!decodes(bad));
  link::Telemetry t;
  t.time_s = nan;
  CHECK(!decodes(t));
  t.time_s = 1.0f;
  t.signal_mask = 0b100;
  t.signals[0] = nan;  // the only signal sent: number 2
  CHECK(!decodes(t));
  t.signals[0] = 0.0f;
  t.motor_thrust_N[1] = inf;
  CHECK(!decodes(t));
  CHECK(!decodes(link::Ack{link::Type::motors, link::ack_status::accepted}));  // not a command
  CHECK(!decodes(link::Ack{link::Type::start, 7}));
  CHECK(decodes(link::Ack{link::Type::start, link::ack_status::accepted}));
}
