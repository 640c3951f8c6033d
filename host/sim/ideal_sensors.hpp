// What perfect sensors read from the true state (digest sections 4-5). Noise, bias, rates and
// sample-and-hold are applied on top of these by the sensor models.
#pragma once

#include <Eigen/Core>

#include "sim/dynamics.hpp"

namespace gnc::sim {

struct SensorTruth {
  Eigen::Vector3d accel_B_m_s2;   // specific force a - g in body axes (reads -g on z at rest)
  Eigen::Vector3d gyro_B_rad_s;   // body rates
  Eigen::Vector3d mag_B_uT;       // Earth field in body axes
  double baro_alt_m;              // height above the ground reference (-z)
  double range_m;                 // ultrasonic range along body z, -1 when invalid
  bool range_valid;               // 0.02 m <= range <= 4 m and pointing at the ground
  Eigen::Vector2d flow_B_m_s;     // lateral velocity in body axes (x, y), kept when invalid
  bool flow_valid;                // height above 0.08 m
};

struct SensorLimits {
  double range_min_m = 0.02, range_max_m = 4.0;  // HC-SR04
  double flow_min_height_m = 0.08;               // PMW3901
};

// accel_I_m_s2: the vehicle's true inertial acceleration (zero while resting on the ground).
// mag_field_I_uT: the Earth field in the inertial frame.
SensorTruth ideal_sensors(const State& x, const Eigen::Vector3d& accel_I_m_s2,
                          double gravity_m_s2, const Eigen::Vector3d& mag_field_I_uT,
                          const SensorLimits& limits = {});
// The same with the sin and cos of x's Euler angles given.
SensorTruth ideal_sensors(const State& x, const EulerTrig& trig, const Eigen::Vector3d& accel_I_m_s2,
                          double gravity_m_s2, const Eigen::Vector3d& mag_field_I_uT,
                          const SensorLimits& limits = {});

}  // namespace gnc::sim
