#include "core/link/messages.hpp"

#include <cmath>

#include "core/link/crc16.hpp"
#include "core/link/wire.hpp"

namespace gnc::link {

namespace {

// ---- framing ----------------------------------------------------------------------------------

template <class Payload>
std::size_t encode_frame(Type type, const Payload& write_payload, uint8_t* wire,
                         std::size_t capacity) {
  uint8_t raw[max_frame];
  Writer w(raw, max_frame - 2);
  w.u8(protocol_version);
  w.u8(uint8_t(type));
  write_payload(w);
  if (!w.ok()) return 0;
  const uint16_t crc = crc16(raw, w.size());
  std::size_t size = w.size();
  raw[size++] = uint8_t(crc);
  raw[size++] = uint8_t(crc >> 8);
  if (capacity < 1) return 0;
  const std::size_t encoded = cobs_encode(raw, size, wire, capacity - 1);
  if (encoded == 0) return 0;
  wire[encoded] = 0;
  return encoded + 1;
}

// Reads a payload with `read_payload` and accepts it only when it was consumed exactly.
template <class Payload>
bool decode_frame(const Frame& frame, Type type, const Payload& read_payload) {
  if (frame.type != type) return false;
  Reader r(frame.payload, frame.size);
  return read_payload(r) && r.done();
}

// ---- field groups -----------------------------------------------------------------------------

void put(Writer& w, const gnc_state& s) {
  w.f32s(s.pos_I_m, 3);
  w.f32s(s.euler_rad, 3);
  w.f32s(s.vel_I_m_s, 3);
  w.f32s(s.omega_B_rad_s, 3);
}
void get(Reader& r, gnc_state& s) {
  r.f32s(s.pos_I_m, 3);
  r.f32s(s.euler_rad, 3);
  r.f32s(s.vel_I_m_s, 3);
  r.f32s(s.omega_B_rad_s, 3);
}

// The six readings in a fixed order; their flags as two bit masks.
struct Readings {
  float* values[6];
  uint8_t sizes[6];
  uint8_t* fresh[6];
  uint8_t* valid[6];
};
Readings readings(gnc_sensors& s) {
  return {{s.accel_B_m_s2.value, s.gyro_B_rad_s.value, s.mag_B_uT.value, &s.baro_alt_m.value,
           &s.range_m.value, s.flow_B_m_s.value},
          {3, 3, 3, 1, 1, 2},
          {&s.accel_B_m_s2.fresh, &s.gyro_B_rad_s.fresh, &s.mag_B_uT.fresh, &s.baro_alt_m.fresh,
           &s.range_m.fresh, &s.flow_B_m_s.fresh},
          {&s.accel_B_m_s2.valid, &s.gyro_B_rad_s.valid, &s.mag_B_uT.valid, &s.baro_alt_m.valid,
           &s.range_m.valid, &s.flow_B_m_s.valid}};
}

void put(Writer& w, const gnc_sensors& sensors) {
  gnc_sensors copy = sensors;
  const Readings r = readings(copy);
  uint8_t fresh = 0, valid = 0;
  for (int i = 0; i < 6; ++i) {
    fresh |= uint8_t((*r.fresh[i] ? 1 : 0) << i);
    valid |= uint8_t((*r.valid[i] ? 1 : 0) << i);
  }
  w.u8(fresh);
  w.u8(valid);
  for (int i = 0; i < 6; ++i) w.f32s(r.values[i], r.sizes[i]);
}
bool get(Reader& r, gnc_sensors& sensors) {
  sensors = gnc_sensors{};
  sensors.struct_size = sizeof(gnc_sensors);
  const Readings s = readings(sensors);
  const uint8_t fresh = r.u8(), valid = r.u8();
  if ((fresh | valid) >> 6) return false;
  for (int i = 0; i < 6; ++i) {
    *s.fresh[i] = uint8_t((fresh >> i) & 1);
    *s.valid[i] = uint8_t((valid >> i) & 1);
    r.f32s(s.values[i], s.sizes[i]);
  }
  return true;
}

bool in_range(uint8_t value, uint8_t count) { return value < count; }

// |v| <= limit, false for NaN and Inf: the one test every received float passes.
bool within(float v, float limit) { return std::fabs(v) <= limit; }
bool within(const float* v, std::size_t count, float limit) {
  for (std::size_t i = 0; i < count; ++i)
    if (!within(v[i], limit)) return false;
  return true;
}
bool within(const gnc_state& s) {
  return within(s.pos_I_m, 3, limits::position_m) && within(s.euler_rad, 3, limits::angle_rad) &&
         within(s.vel_I_m_s, 3, limits::velocity_m_s) &&
         within(s.omega_B_rad_s, 3, limits::gyro_rad_s);
}
bool within(const gnc_sensors& s) {
  return within(s.accel_B_m_s2.value, 3, limits::accel_m_s2) &&
         within(s.gyro_B_rad_s.value, 3, limits::gyro_rad_s) &&
         within(s.mag_B_uT.value, 3, limits::mag_uT) &&
         within(s.baro_alt_m.value, limits::altitude_m) && within(s.range_m.value, limits::range_m) &&
         within(s.flow_B_m_s.value, 2, limits::flow_m_s);
}
// A plugin's outputs (estimate, reference, command, debug signals): any finite value, logged as
// the simulator logs it.
bool finite(const float* v, std::size_t count) { return within(v, count, limits::plugin_output); }
bool finite(const gnc_state& s) {
  return finite(s.pos_I_m, 3) && finite(s.euler_rad, 3) && finite(s.vel_I_m_s, 3) &&
         finite(s.omega_B_rad_s, 3);
}
bool finite(const gnc_command& c) {
  return finite(&c.thrust_N, 1) && finite(c.moment_B_N_m, 3) && finite(c.motor_thrust_N, 4);
}
bool valid_time(float time_s) { return time_s >= 0.0f && time_s <= limits::time_s; }
bool valid_pulses(const uint16_t (&pulse_us)[4]) {
  for (uint16_t p : pulse_us)
    if (p > limits::pulse_us) return false;
  return true;
}

}  // namespace

// ---- commands ---------------------------------------------------------------------------------

std::size_t encode(const Start&, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::start, [](Writer&) {}, wire, capacity);
}
bool decode(const Frame& f, Start&) {
  return decode_frame(f, Type::start, [](Reader&) { return true; });
}

std::size_t encode(const Stop&, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::stop, [](Writer&) {}, wire, capacity);
}
bool decode(const Frame& f, Stop&) {
  return decode_frame(f, Type::stop, [](Reader&) { return true; });
}

std::size_t encode(const Identify&, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::identify, [](Writer&) {}, wire, capacity);
}
bool decode(const Frame& f, Identify&) {
  return decode_frame(f, Type::identify, [](Reader&) { return true; });
}

std::size_t encode(const SelectController& m, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::select_controller, [&](Writer& w) { w.u8(m.index); }, wire, capacity);
}
bool decode(const Frame& f, SelectController& m) {
  return decode_frame(f, Type::select_controller, [&](Reader& r) {
    m.index = r.u8();
    return true;
  });
}

std::size_t encode(const ConfigureTelemetry& m, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::configure_telemetry, [&](Writer& w) {
    w.u16(m.every_ticks);
    w.u64(m.signal_mask);
  }, wire, capacity);
}
bool decode(const Frame& f, ConfigureTelemetry& m) {
  return decode_frame(f, Type::configure_telemetry, [&](Reader& r) {
    m.every_ticks = r.u16();
    m.signal_mask = r.u64();
    return true;
  });
}

std::size_t encode(const SensorFrame& m, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::sensors, [&](Writer& w) {
    w.u32(m.tick);
    w.f32(m.time_s);
    put(w, m.sensors);
    w.u8(m.has_truth ? 1 : 0);
    if (m.has_truth) put(w, m.truth);
  }, wire, capacity);
}
bool decode(const Frame& f, SensorFrame& m) {
  return decode_frame(f, Type::sensors, [&](Reader& r) {
    m.tick = r.u32();
    m.time_s = r.f32();
    if (!get(r, m.sensors)) return false;
    const uint8_t truth = r.u8();
    if (truth > 1) return false;
    m.has_truth = truth == 1;
    m.truth = gnc_state{};
    if (m.has_truth) get(r, m.truth);
    return valid_time(m.time_s) && within(m.sensors) && within(m.truth);
  });
}

// ---- board reports ----------------------------------------------------------------------------

std::size_t encode(const Hello& m, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::hello, [&](Writer& w) {
    w.u8(m.board);
    w.u8(uint8_t(m.state));
    w.u32(m.image_id);
    w.u32(m.estimated_fields);
    w.u8(m.plugin_count);
    w.u8(m.signal_count);
    w.u8(m.active_controller);
    w.f32(m.rate_hz);
    w.str(m.scenario);
  }, wire, capacity);
}
bool decode(const Frame& f, Hello& m) {
  return decode_frame(f, Type::hello, [&](Reader& r) {
    m.board = r.u8();
    const uint8_t state = r.u8();
    m.image_id = r.u32();
    m.estimated_fields = r.u32();
    m.plugin_count = r.u8();
    m.signal_count = r.u8();
    m.active_controller = r.u8();
    m.rate_hz = r.f32();
    r.str(m.scenario, sizeof m.scenario);
    m.state = flight::FirmwareState(state);
    return in_range(state, flight::firmware_state_count) && m.signal_count <= max_signals &&
           m.rate_hz >= 1.0f && m.rate_hz <= limits::rate_hz &&
           (m.estimated_fields >> GNC_STATE_COUNT) == 0;
  });
}

std::size_t encode(const PluginInfo& m, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::plugin_info, [&](Writer& w) {
    w.u8(m.index);
    w.u8(uint8_t(m.role));
    w.str(m.slot);
    w.str(m.id);
  }, wire, capacity);
}
bool decode(const Frame& f, PluginInfo& m) {
  return decode_frame(f, Type::plugin_info, [&](Reader& r) {
    m.index = r.u8();
    const uint8_t role = r.u8();
    r.str(m.slot, sizeof m.slot);
    r.str(m.id, sizeof m.id);
    m.role = Role(role);
    return in_range(role, 4);
  });
}

std::size_t encode(const SignalInfo& m, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::signal_info, [&](Writer& w) {
    w.u8(m.index);
    w.str(m.name);
    w.str(m.unit);
  }, wire, capacity);
}
bool decode(const Frame& f, SignalInfo& m) {
  return decode_frame(f, Type::signal_info, [&](Reader& r) {
    m.index = r.u8();
    r.str(m.name, sizeof m.name);
    r.str(m.unit, sizeof m.unit);
    return m.index < max_signals;
  });
}

std::size_t encode(const MotorFrame& m, uint8_t* wire, std::size_t capacity) {
  if (m.signal_count > max_signals) return 0;
  return encode_frame(Type::motors, [&](Writer& w) {
    w.u32(m.tick);
    w.u8(uint8_t(m.mode));
    w.u8(uint8_t(m.state));
    w.u8(uint8_t(m.fault));
    w.u8(m.fault_plugin);
    w.u8(m.saturated ? 1 : 0);
    put(w, m.estimate);
    put(w, m.reference);
    w.u8(uint8_t(m.command.mode));
    w.f32(m.command.thrust_N);
    w.f32s(m.command.moment_B_N_m, 3);
    w.f32s(m.command.motor_thrust_N, 4);
    w.f32s(m.motor_thrust_N, 4);
    for (uint16_t p : m.pulse_us) w.u16(p);
    w.u32(m.step_instructions);
    w.u8(m.signal_count);
    w.f32s(m.signals, m.signal_count);
  }, wire, capacity);
}
bool decode(const Frame& f, MotorFrame& m) {
  return decode_frame(f, Type::motors, [&](Reader& r) {
    m.tick = r.u32();
    const uint8_t mode = r.u8(), state = r.u8(), fault = r.u8();
    m.fault_plugin = r.u8();
    const uint8_t saturated = r.u8();
    get(r, m.estimate);
    get(r, m.reference);
    const uint8_t command_mode = r.u8();
    m.command.mode = command_mode;
    m.command.thrust_N = r.f32();
    r.f32s(m.command.moment_B_N_m, 3);
    r.f32s(m.command.motor_thrust_N, 4);
    r.f32s(m.motor_thrust_N, 4);
    for (uint16_t& p : m.pulse_us) p = r.u16();
    m.step_instructions = r.u32();
    m.signal_count = r.u8();
    if (m.signal_count > max_signals) return false;
    r.f32s(m.signals, m.signal_count);
    m.mode = flight::Mode(mode);
    m.state = flight::FirmwareState(state);
    m.fault = flight::Fault(fault);
    m.saturated = saturated == 1;
    if (!(in_range(mode, 4) && in_range(state, flight::firmware_state_count) &&
          in_range(fault, 3) && saturated <= 1 && command_mode <= GNC_COMMAND_MOTORS))
      return false;
    // A non_finite fault reports the NaN that stopped the flight: what the plugins produced may
    // be anything then, but the motors and ESC outputs never are.
    const bool reports_non_finite = m.fault == flight::Fault::non_finite;
    return within(m.motor_thrust_N, 4, limits::thrust_N) && valid_pulses(m.pulse_us) &&
           (reports_non_finite || (finite(m.estimate) && finite(m.reference) &&
                                   finite(m.command) && finite(m.signals, m.signal_count)));
  });
}

std::size_t encode(const Telemetry& m, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::telemetry, [&](Writer& w) {
    w.u32(m.tick);
    w.f32(m.time_s);
    w.u8(uint8_t(m.state));
    w.u8(uint8_t(m.mode));
    w.u8(m.saturated ? 1 : 0);
    put(w, m.estimate);
    put(w, m.reference);
    w.f32s(m.wrench, 4);
    w.f32s(m.motor_thrust_N, 4);
    for (uint16_t p : m.pulse_us) w.u16(p);
    w.u64(m.signal_mask);
    for (unsigned bit = 0, k = 0; bit < max_signals; ++bit)
      if (m.signal_mask >> bit & 1) w.f32(m.signals[k++]);
  }, wire, capacity);
}
bool decode(const Frame& f, Telemetry& m) {
  return decode_frame(f, Type::telemetry, [&](Reader& r) {
    m.tick = r.u32();
    m.time_s = r.f32();
    const uint8_t state = r.u8(), mode = r.u8(), saturated = r.u8();
    get(r, m.estimate);
    get(r, m.reference);
    r.f32s(m.wrench, 4);
    r.f32s(m.motor_thrust_N, 4);
    for (uint16_t& p : m.pulse_us) p = r.u16();
    m.signal_mask = r.u64();
    std::size_t signals = 0;
    for (unsigned bit = 0; bit < max_signals; ++bit)
      if (m.signal_mask >> bit & 1) m.signals[signals++] = r.f32();
    m.state = flight::FirmwareState(state);
    m.mode = flight::Mode(mode);
    m.saturated = saturated == 1;
    return in_range(state, flight::firmware_state_count) && in_range(mode, 4) && saturated <= 1 &&
           valid_time(m.time_s) && finite(m.estimate) && finite(m.reference) && finite(m.wrench, 4) &&
           within(m.motor_thrust_N, 4, limits::thrust_N) && valid_pulses(m.pulse_us) &&
           finite(m.signals, signals);
  });
}

std::size_t encode(const Text& m, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::text, [&](Writer& w) {
    w.u8(uint8_t(m.level));
    w.u8(m.plugin);
    w.str(m.text);
  }, wire, capacity);
}
bool decode(const Frame& f, Text& m) {
  return decode_frame(f, Type::text, [&](Reader& r) {
    const uint8_t level = r.u8();
    m.level = level;
    m.plugin = r.u8();
    r.str(m.text, sizeof m.text);
    return level <= GNC_LOG_ERROR;
  });
}

std::size_t encode(const Ack& m, uint8_t* wire, std::size_t capacity) {
  return encode_frame(Type::ack, [&](Writer& w) {
    w.u8(uint8_t(m.command));
    w.u8(m.status);
  }, wire, capacity);
}
bool decode(const Frame& f, Ack& m) {
  return decode_frame(f, Type::ack, [&](Reader& r) {
    const uint8_t command = r.u8();
    m.command = Type(command);
    m.status = r.u8();
    // Only host -> board commands are acknowledged.
    return command >= uint8_t(Type::start) && command <= uint8_t(Type::identify) &&
           m.status <= ack_status::not_now;
  });
}

// ---- the receiving side -----------------------------------------------------------------------

bool FrameReader::push(uint8_t byte) {
  if (byte != 0) {
    if (used_ < sizeof encoded_) encoded_[used_++] = byte;
    else overflow_ = true;
    return false;
  }
  const std::size_t used = used_;
  const bool overflow = overflow_;
  used_ = 0;
  overflow_ = false;
  if (used == 0) return false;  // an empty frame: a delimiter sent to resynchronise the line
  const std::size_t size = overflow ? 0 : cobs_decode(encoded_, used, decoded_, sizeof decoded_);
  if (size < 4 || crc16(decoded_, size - 2) != uint16_t(decoded_[size - 2] | decoded_[size - 1] << 8)) {
    ++rejected_;
    return false;
  }
  if (decoded_[0] != protocol_version) {  // intact, but of another protocol version
    ++rejected_;
    other_version_ = decoded_[0];
    return false;
  }
  frame_ = {Type(decoded_[1]), decoded_ + 2, size - 4};
  return true;
}

}  // namespace gnc::link
