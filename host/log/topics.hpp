// The flight log's topics, each defined once: one list of (type, name, unit) gives the packed
// record struct the simulator fills, its ULog format string and its units. A record is written
// by copying the struct, so each struct is laid out with explicit padding (ULog fields are
// packed) and a static_assert holds its size to the sum of its fields'.
//
// Every record starts with `timestamp` (ULog's microseconds, llround(t_s * 1e6)) and `t_s`, the
// exact simulation time (the simulator's events are not on a microsecond grid). Several records
// of one topic at one instant keep their order; timestamps never decrease within a topic.
// Plugin debug signals are not here: their fields are the names each plugin declares at init
// (run/ulog_recorder.hpp writes one topic per plugin instance).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

namespace gnc::ulog {

struct FieldSpec {
  std::string_view type;  // a ULog type: "double", "float", "uint8_t", ...
  std::string_view name;
  std::string_view unit;  // "" when dimensionless
  std::size_t count;      // 0 for a scalar, N for type[N]
  std::size_t size;       // bytes
};

template <class T> constexpr std::string_view type_name();
template <> constexpr std::string_view type_name<uint64_t>() { return "uint64_t"; }
template <> constexpr std::string_view type_name<uint32_t>() { return "uint32_t"; }
template <> constexpr std::string_view type_name<uint16_t>() { return "uint16_t"; }
template <> constexpr std::string_view type_name<uint8_t>() { return "uint8_t"; }
template <> constexpr std::string_view type_name<double>() { return "double"; }
template <> constexpr std::string_view type_name<float>() { return "float"; }

constexpr std::size_t format_size(std::span<const FieldSpec> fields) {
  std::size_t size = 0;
  for (const FieldSpec& f : fields) size += f.size;
  return size;
}

// "name:type field;type field;...;" (padding fields as "uint8_t[N] _paddingK").
std::string format_string(std::string_view topic, std::span<const FieldSpec> fields);

// llround(t_s * 1e6) for t_s >= 0, without libm's call (75 instructions a record): the
// fraction x - trunc(x) of a non-negative double is exact, and a half rounds up, as llround's.
inline uint64_t timestamp_us(double t_s) {
  const double us = t_s * 1e6;
  const double whole = std::trunc(us);
  return uint64_t(whole) + uint64_t(us - whole >= 0.5);
}

template <class Record> struct TopicOf;  // name and fields of each record type below

#define GNC_ULOG_STRUCT_FIELD(type, name, unit) type name;
#define GNC_ULOG_STRUCT_PAD(name, n) uint8_t name[n];
#define GNC_ULOG_SPEC_FIELD(type, name, unit) FieldSpec{type_name<type>(), #name, unit, 0, sizeof(type)},
#define GNC_ULOG_SPEC_PAD(name, n) FieldSpec{"uint8_t", #name, "", n, n},
#define GNC_ULOG_TOPIC(Record, topic_name, LIST)                                                  \
  struct Record {                                                                                 \
    LIST(GNC_ULOG_STRUCT_FIELD, GNC_ULOG_STRUCT_PAD)                                              \
  };                                                                                              \
  inline constexpr FieldSpec Record##_fields[] = {LIST(GNC_ULOG_SPEC_FIELD, GNC_ULOG_SPEC_PAD)};  \
  template <> struct TopicOf<Record> {                                                            \
    static constexpr std::string_view name = topic_name;                                         \
    static constexpr std::span<const FieldSpec> fields{Record##_fields};                         \
  };                                                                                              \
  static_assert(std::is_trivially_copyable_v<Record>);                                            \
  static_assert(sizeof(Record) == format_size(Record##_fields),                                   \
                #Record " has implicit padding: add explicit _padding fields")

#define GNC_ULOG_TIME(F) F(uint64_t, timestamp, "us") F(double, t_s, "s")
// The simulated state (inertial frame I, z down; Euler angles as integrated), at the flight rate.
#define GNC_TRUTH(F, P)                                                                           \
  GNC_ULOG_TIME(F)                                                                                \
  F(double, x_m, "m") F(double, y_m, "m") F(double, z_m, "m") F(double, phi_rad, "rad")          \
  F(double, theta_rad, "rad") F(double, psi_rad, "rad") F(double, vx_m_s, "m/s")                 \
  F(double, vy_m_s, "m/s") F(double, vz_m_s, "m/s") F(double, p_rad_s, "rad/s")                  \
  F(double, q_rad_s, "rad/s") F(double, r_rad_s, "rad/s") F(uint8_t, on_ground, "")              \
  P(_padding0, 7)
GNC_ULOG_TOPIC(TruthRecord, "truth", GNC_TRUTH);
// The same at every step of the integrator ([output] log_truth_every_step): the physics grid
// and every other clock's instant between (sensors, flight ticks, motor noise).
GNC_ULOG_TOPIC(StepTruthRecord, "truth_every_step", GNC_TRUTH);

#define GNC_STATE32(F, P)                                                                         \
  GNC_ULOG_TIME(F)                                                                                \
  F(float, x_m, "m") F(float, y_m, "m") F(float, z_m, "m") F(float, phi_rad, "rad")              \
  F(float, theta_rad, "rad") F(float, psi_rad, "rad") F(float, vx_m_s, "m/s")                    \
  F(float, vy_m_s, "m/s") F(float, vz_m_s, "m/s") F(float, p_rad_s, "rad/s")                     \
  F(float, q_rad_s, "rad/s") F(float, r_rad_s, "rad/s")
// The navigation chain's estimate and the guidance's reference, as they crossed the ABI.
GNC_ULOG_TOPIC(EstimateRecord, "estimate", GNC_STATE32);
GNC_ULOG_TOPIC(ReferenceRecord, "reference", GNC_STATE32);

// The controller's command (absolute wrench), the motor commands after the mixer and
// saturation, and the flight tick's index and mode (0 calibrating, 1 flying, 2 recovery,
// 3 shutdown): one record per flight tick.
#define GNC_COMMAND(F, P)                                                                         \
  GNC_ULOG_TIME(F)                                                                                \
  F(uint32_t, tick, "") F(float, thrust_N, "N") F(float, tau_phi_N_m, "N m")                     \
  F(float, tau_theta_N_m, "N m") F(float, tau_psi_N_m, "N m") F(float, motor1_cmd_N, "N")        \
  F(float, motor2_cmd_N, "N") F(float, motor3_cmd_N, "N") F(float, motor4_cmd_N, "N")            \
  F(uint8_t, saturated, "") F(uint8_t, mode, "") P(_padding0, 2)
GNC_ULOG_TOPIC(CommandRecord, "command", GNC_COMMAND);

// The thrust each motor delivers to the airframe (faults, air density, process noise in), held
// from this flight tick.
#define GNC_MOTORS(F, P)                                                                          \
  GNC_ULOG_TIME(F)                                                                                \
  F(double, motor1_N, "N") F(double, motor2_N, "N") F(double, motor3_N, "N") F(double, motor4_N, "N")
GNC_ULOG_TOPIC(MotorsRecord, "motors", GNC_MOTORS);

// Each sensor at its own sample instants, as the flight computer reads it (a dropped-out
// sample: valid 0, the last value kept).
#define GNC_IMU(F, P)                                                                             \
  GNC_ULOG_TIME(F)                                                                                \
  F(float, accel_x_m_s2, "m/s^2") F(float, accel_y_m_s2, "m/s^2") F(float, accel_z_m_s2, "m/s^2") \
  F(float, gyro_x_rad_s, "rad/s") F(float, gyro_y_rad_s, "rad/s") F(float, gyro_z_rad_s, "rad/s") \
  F(uint8_t, accel_valid, "") F(uint8_t, gyro_valid, "") P(_padding0, 6)
GNC_ULOG_TOPIC(ImuRecord, "imu", GNC_IMU);
#define GNC_MAG(F, P)                                                                             \
  GNC_ULOG_TIME(F)                                                                                \
  F(float, x_uT, "uT") F(float, y_uT, "uT") F(float, z_uT, "uT") F(uint8_t, valid, "") P(_padding0, 3)
GNC_ULOG_TOPIC(MagnetometerRecord, "magnetometer", GNC_MAG);
#define GNC_BARO(F, P) GNC_ULOG_TIME(F) F(float, alt_m, "m") F(uint8_t, valid, "") P(_padding0, 3)
GNC_ULOG_TOPIC(BarometerRecord, "barometer", GNC_BARO);
#define GNC_RANGE(F, P) GNC_ULOG_TIME(F) F(float, range_m, "m") F(uint8_t, valid, "") P(_padding0, 3)
GNC_ULOG_TOPIC(UltrasonicRecord, "ultrasonic", GNC_RANGE);
#define GNC_FLOW(F, P)                                                                            \
  GNC_ULOG_TIME(F) F(float, x_m_s, "m/s") F(float, y_m_s, "m/s") F(uint8_t, valid, "") P(_padding0, 7)
GNC_ULOG_TOPIC(OpticalFlowRecord, "optical_flow", GNC_FLOW);

// The flight mode, at the first tick and at every change (the supervisor's recovery and
// shutdown included): 0 calibrating, 1 flying, 2 recovery, 3 shutdown.
#define GNC_MODE(F, P) GNC_ULOG_TIME(F) F(uint8_t, mode, "") P(_padding0, 7)
GNC_ULOG_TOPIC(FlightModeRecord, "flight_mode", GNC_MODE);

// A scenario [[fault]] (index in the file, kind as sim::FaultKind) becoming active or inactive,
// seen at the flight tick.
#define GNC_FAULT(F, P)                                                                           \
  GNC_ULOG_TIME(F) F(uint16_t, index, "") F(uint8_t, kind, "") F(uint8_t, active, "") P(_padding0, 4)
GNC_ULOG_TOPIC(FaultRecord, "fault", GNC_FAULT);

// The wind in I (steady + turbulence + gusts) at the flight tick.
#define GNC_WIND(F, P) GNC_ULOG_TIME(F) F(double, x_m_s, "m/s") F(double, y_m_s, "m/s") F(double, z_m_s, "m/s")
GNC_ULOG_TOPIC(WindRecord, "wind", GNC_WIND);

}  // namespace gnc::ulog
