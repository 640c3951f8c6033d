#include "sim/ideal_sensors.hpp"

#include "sim/rotation.hpp"

namespace gnc::sim {

SensorTruth ideal_sensors(const State& x, const Eigen::Vector3d& accel_I_m_s2,
                          double gravity_m_s2, const Eigen::Vector3d& mag_field_I_uT,
                          const SensorLimits& limits) {
  return ideal_sensors(x, euler_trig(x), accel_I_m_s2, gravity_m_s2, mag_field_I_uT, limits);
}

SensorTruth ideal_sensors(const State& x, const EulerTrig& trig, const Eigen::Vector3d& accel_I_m_s2,
                          double gravity_m_s2, const Eigen::Vector3d& mag_field_I_uT,
                          const SensorLimits& limits) {
  const Eigen::Matrix3d R_BI = rotation_BI(trig);
  const double height_m = -x[Z];
  // Cosine of the angle between body z (the sensors look along it) and the vertical.
  const double cos_tilt = R_BI(2, 2);

  SensorTruth truth;
  truth.accel_B_m_s2 = R_BI * (accel_I_m_s2 - Eigen::Vector3d(0.0, 0.0, gravity_m_s2));
  truth.gyro_B_rad_s = x.segment<3>(P);
  truth.mag_B_uT = R_BI * mag_field_I_uT;
  truth.baro_alt_m = height_m;

  // Tilted to or past the horizontal, no echo comes back.
  const double slant_range_m = cos_tilt > 0.0 ? height_m / cos_tilt : -1.0;
  truth.range_valid = slant_range_m >= limits.range_min_m && slant_range_m <= limits.range_max_m;
  truth.range_m = truth.range_valid ? slant_range_m : -1.0;

  // The value is kept when invalid; consumers must check flow_valid.
  truth.flow_B_m_s = (R_BI * x.segment<3>(VX)).head<2>();
  truth.flow_valid = height_m > limits.flow_min_height_m;
  return truth;
}

}  // namespace gnc::sim
