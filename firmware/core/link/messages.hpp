// The gnclab link: a small, versioned binary protocol between the host (simulator, logger) and
// a flight board, the same code on both ends.
//
// Wire format: each frame is COBS-encoded (cobs.hpp) and ends with one 0x00 byte. Decoded,
//   [version u8][type u8][payload ...][CRC-16/CCITT-FALSE u16, little-endian]
// with the CRC over version, type and payload. All fields are little-endian; floats travel as
// their IEEE-754 bits, so a value arrives exactly as it was sent. A frame with another version,
// a bad CRC, an unknown type or a payload of the wrong length is dropped whole.
//
// Everything arriving is untrusted: a decoder also rejects, whole, a frame holding a NaN or Inf,
// or a number beyond its quantity's limit below (a CRC guards against noise, not against a
// sender that computes a NaN or a hostile one). The receiver then treats it as never sent: the
// board counts a rejected sensor frame as a missed sample (app/firmware.hpp).
//
// Host -> board: start, stop (emergency: motors off at once, for good), select_controller (one
// of the compiled-in controllers, before flight), configure_telemetry, sensors (one flight tick
// of processor-in-the-loop: the board replies with one `motors` frame), identify (the board
// sends its hello and lists again: a host that connects to a running board learns what it is;
// in flight one item a flight tick).
// Board -> host: hello (after boot, then plugin_info and signal_info for each plugin and debug
// signal), motors, telemetry, text (boot errors, plugin messages), ack (for every command).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/link/cobs.hpp"
#include "core/state_machine.hpp"
#include "gnclab/plugin_api.h"

namespace gnc::link {

// 2: telemetry carries mode, saturation, motor commands; 3: identify, the hello's flight rate.
inline constexpr uint8_t protocol_version = 3;
inline constexpr std::size_t max_frame = 512;  // decoded: version + type + payload + CRC
inline constexpr std::size_t max_payload = max_frame - 4;
inline constexpr std::size_t max_wire = cobs_max_encoded(max_frame) + 1;  // + the delimiter
inline constexpr std::size_t max_signals = 64;
inline constexpr uint8_t no_plugin = 0xFF;

// The largest magnitude each kind of measured number may have on the link. Each is about ten
// times what the sensors' full scale or the vehicle can reach (thesis digest: LSM9DS1 IMU at
// 16 g and 2000 deg/s, 16 gauss magnetometer, HC-SR04 to 4 m), so a real flight never meets one
// and a wild value always does. What plugins compute (estimates, references, commands, debug
// signals) is only required to be finite: the host logs it as the simulator would.
namespace limits {
inline constexpr float time_s = 86400.0f;       // since power-on: a day (a flight lasts < 1 h)
inline constexpr float accel_m_s2 = 1600.0f;    // 10 x 16 g
inline constexpr float gyro_rad_s = 350.0f;     // 10 x 2000 deg/s; also the truth's body rates
inline constexpr float mag_uT = 16000.0f;       // 10 x 16 gauss
inline constexpr float altitude_m = 100000.0f;  // barometric altitude: 10 x any ceiling
inline constexpr float range_m = 40.0f;         // ultrasonic: 10 x 4 m (-1 = invalid)
inline constexpr float flow_m_s = 1000.0f;      // optical-flow velocity
inline constexpr float position_m = 1.0e6f;     // the truth: 1000 km from the origin
inline constexpr float angle_rad = 4.0f;        // the truth's Euler angles, wrapped to +-pi
inline constexpr float velocity_m_s = 1000.0f;  // 3 x the speed of sound
inline constexpr float thrust_N = 10000.0f;     // the motors' thrust (a 0.6 kg quad: ~2 N each)
inline constexpr float plugin_output = 3.4028235e38f;  // the largest float: finite is enough
inline constexpr uint16_t pulse_us = 2500;      // ESC pulse (1000 stop .. 2000 full)
inline constexpr float rate_hz = 100000.0f;     // a flight loop's rate, >= 1 Hz (the thesis flies 119 Hz)
}  // namespace limits

enum class Type : uint8_t {
  start = 0x01,
  stop = 0x02,
  select_controller = 0x03,
  configure_telemetry = 0x04,
  sensors = 0x05,
  identify = 0x06,
  hello = 0x81,
  plugin_info = 0x82,
  signal_info = 0x83,
  motors = 0x84,
  telemetry = 0x85,
  text = 0x86,
  ack = 0x87,
};

// A checked frame: right version and CRC; `payload` points into the reader's buffer.
struct Frame {
  Type type{};
  const uint8_t* payload = nullptr;
  std::size_t size = 0;
};

// ---- host -> board ---------------------------------------------------------------------------

struct Start {};
struct Stop {};
struct Identify {};
struct SelectController {
  uint8_t index = 0;  // among the image's controllers, in plugin_info order
};
struct ConfigureTelemetry {
  uint16_t every_ticks = 0;  // one telemetry frame per this many flight ticks; 0 = off
  uint64_t signal_mask = 0;  // bit i: debug signal i is sent
};
struct SensorFrame {
  uint32_t tick = 0;
  float time_s = 0;
  gnc_sensors sensors{};  // values, fresh and valid flags (struct_size is the receiver's)
  bool has_truth = false;  // only when the image flies on truth feedback
  gnc_state truth{};
};

// ---- board -> host ---------------------------------------------------------------------------

enum class BoardId : uint8_t { sitl = 1, qemu_an386 = 2, nano33ble = 3 };

struct Hello {
  uint8_t board = 0;               // BoardId
  flight::FirmwareState state{};
  uint32_t image_id = 0;           // identifies the generated registry the image was built from
  uint32_t estimated_fields = 0;   // GNC_STATE_BIT set the navigation chain writes
  uint8_t plugin_count = 0;
  uint8_t signal_count = 0;
  uint8_t active_controller = 0;   // plugin index of the controller that flies
  float rate_hz = 0;               // flight ticks a second: a tick's time is tick / rate_hz
  char scenario[64] = "";          // the scenario's name
};

enum class Role : uint8_t { guidance = 0, navigation = 1, controller = 2, recovery_controller = 3 };

struct PluginInfo {
  uint8_t index = 0;
  Role role{};
  char slot[32] = "";  // the scenario's slot, e.g. "navigation[1]"
  char id[64] = "";
};

struct SignalInfo {
  uint8_t index = 0;
  char name[64] = "";  // "<slot>.<signal>", as the simulator names it
  char unit[24] = "";
};

// The board's reply to one sensor frame: everything the simulator logs for the tick.
struct MotorFrame {
  uint32_t tick = 0;
  flight::Mode mode{};
  flight::FirmwareState state{};
  flight::Fault fault{};
  uint8_t fault_plugin = no_plugin;  // plugin index when fault != none
  bool saturated = false;
  gnc_state estimate{}, reference{};
  gnc_command command{};
  float motor_thrust_N[4]{};
  uint16_t pulse_us[4]{};            // the ESC outputs
  uint32_t step_instructions = 0;    // cost of the tick on the board (0 = not measured)
  uint8_t signal_count = 0;
  float signals[max_signals]{};
};

// What a board sends of its flight every `every_ticks` ticks (configure_telemetry) when the host
// does not fly it in lockstep: what the simulator logs of a tick as the estimate, reference,
// command and flight_mode topics (host/log/topics.hpp), the ESC outputs and the selected debug
// signals. The host records it as those topics (host/firmware/telemetry_log.hpp).
struct Telemetry {
  uint32_t tick = 0;
  float time_s = 0;
  flight::FirmwareState state{};
  flight::Mode mode{};
  bool saturated = false;
  gnc_state estimate{}, reference{};
  float wrench[4]{};          // commanded thrust and moments
  float motor_thrust_N[4]{};  // the motor commands after the mixer and saturation
  uint16_t pulse_us[4]{};
  uint64_t signal_mask = 0;       // which signals follow, in index order
  float signals[max_signals]{};   // signals[k]: the k-th set bit of the mask
};

// The most bytes a telemetry frame with `signals` debug signals takes on the wire: the payload
// (tick, time, state, mode, saturated, estimate, reference, wrench, motor commands, ESC
// outputs, mask, signals), version, type and CRC, COBS's worst case and the delimiter.
constexpr std::size_t telemetry_max_wire(uint32_t signals) {
  const std::size_t payload = 4 + 4 + 1 + 1 + 1 + 2 * sizeof(gnc_state) + 4 * 4 + 4 * 4 + 4 * 2 + 8 + 4 * signals;
  return cobs_max_encoded(payload + 4) + 1;
}

struct Text {
  gnc_log_level level = GNC_LOG_INFO;
  uint8_t plugin = no_plugin;  // the plugin that said it, if any
  char text[200] = "";
};

struct Ack {
  Type command{};
  uint8_t status = 0;  // 0 accepted, else rejected (ack_status)
};
namespace ack_status {
inline constexpr uint8_t accepted = 0, unknown_controller = 1, not_now = 2;
}

// Each encode writes one complete wire frame (COBS + delimiter) into `wire` and returns its
// size, or 0 when it does not fit in `capacity` (max_wire always suffices).
std::size_t encode(const Start&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const Stop&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const Identify&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const SelectController&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const ConfigureTelemetry&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const SensorFrame&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const Hello&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const PluginInfo&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const SignalInfo&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const MotorFrame&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const Telemetry&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const Text&, uint8_t* wire, std::size_t capacity);
std::size_t encode(const Ack&, uint8_t* wire, std::size_t capacity);

// Each decode accepts a frame of its type whose payload has exactly the right length and valid
// field values (enums in range, counts within limits, strings that fit, every float finite and
// within its `limits`, time_s in [0, limits::time_s]); else returns false. A motor frame that
// reports a non_finite fault may carry the non-finite estimate, reference or command it reports.
bool decode(const Frame&, Start&);
bool decode(const Frame&, Stop&);
bool decode(const Frame&, Identify&);
bool decode(const Frame&, SelectController&);
bool decode(const Frame&, ConfigureTelemetry&);
bool decode(const Frame&, SensorFrame&);
bool decode(const Frame&, Hello&);
bool decode(const Frame&, PluginInfo&);
bool decode(const Frame&, SignalInfo&);
bool decode(const Frame&, MotorFrame&);
bool decode(const Frame&, Telemetry&);
bool decode(const Frame&, Text&);
bool decode(const Frame&, Ack&);

// Splits a received byte stream into checked frames.
class FrameReader {
 public:
  // Takes one received byte; true when it completed a valid frame, then frame() holds it until
  // the next call.
  bool push(uint8_t byte);
  const Frame& frame() const { return frame_; }
  // Frames dropped so far: not COBS, too long, wrong version or CRC.
  uint32_t rejected() const { return rejected_; }
  // The version of the last intact frame of another protocol version (0: none seen).
  uint8_t other_version() const { return other_version_; }

 private:
  uint8_t encoded_[max_wire];
  std::size_t used_ = 0;
  bool overflow_ = false;
  uint8_t decoded_[max_frame];
  Frame frame_{};
  uint32_t rejected_ = 0;
  uint8_t other_version_ = 0;
};

}  // namespace gnc::link
