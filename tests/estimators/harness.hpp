// The estimators' test harness: the plugin host of tests/plugins/harness.hpp, plus synthetic
// sensor readings built from a known attitude with the test's own rotation, and an
// independent Kalman filter reference.
#pragma once

#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>

#include "../plugins/harness.hpp"

extern "C" {
extern const gnc_plugin_descriptor gnc_plugin_descriptor_Verbatim;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_LowPassHeight;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_LowPassRates;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_HighPassRates;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_ComplementaryRoll;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_ComplementaryPitch;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_ComplementaryYaw;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_AttitudeComplementary;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_AltitudeKf;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_LateralKf;
}

namespace gnc::test {

inline constexpr double g = 9.81;                  // the test vehicle's gravity
inline constexpr float dt = Instance::nominal_dt_s;  // thesis flight-controller rate

// R_BI = Rx(phi) Ry(theta) Rz(psi) from elementary frame rotations (digest section 2),
// written here independently of the estimators' own rotation.
inline Eigen::Matrix3d rotation_BI(double phi, double theta, double psi) {
  auto Rx = [](double a) {
    Eigen::Matrix3d r;
    r << 1, 0, 0, 0, std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a);
    return r;
  };
  auto Ry = [](double a) {
    Eigen::Matrix3d r;
    r << std::cos(a), 0, -std::sin(a), 0, 1, 0, std::sin(a), 0, std::cos(a);
    return r;
  };
  auto Rz = [](double a) {
    Eigen::Matrix3d r;
    r << std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1;
    return r;
  };
  return Rx(phi) * Ry(theta) * Rz(psi);
}

// Earth field north, east, down (the scenario default, uT).
inline const Eigen::Vector3d mag_field_I(21.0, 0.0, 43.0);

inline void set(gnc_reading3& r, const Eigen::Vector3d& v, bool fresh = true, bool valid = true) {
  r = {{float(v.x()), float(v.y()), float(v.z())}, uint8_t(fresh), uint8_t(valid), 0};
}

// Every sensor fresh and valid for a vehicle at rest at `height_m` with the given attitude:
// the accelerometer reads R_BI (0 - g_I), the magnetometer R_BI m_I.
inline gnc_sensors at_rest(double phi, double theta, double psi, double height_m = 1.0) {
  const Eigen::Matrix3d R_BI = rotation_BI(phi, theta, psi);
  gnc_sensors s{};
  s.struct_size = sizeof s;
  set(s.accel_B_m_s2, R_BI * Eigen::Vector3d(0.0, 0.0, -g));
  set(s.gyro_B_rad_s, Eigen::Vector3d::Zero());
  set(s.mag_B_uT, R_BI * mag_field_I);
  s.baro_alt_m = {float(height_m), 1, 1, 0};
  s.range_m = {float(height_m / R_BI(2, 2)), 1, 1, 0};
  s.flow_B_m_s = {{0.0f, 0.0f}, 1, 1, 0};
  return s;
}

// Every field of the state set to `value`: what earlier estimators in the chain wrote.
inline gnc_state filled(float value) {
  gnc_state s;
  float* fields = s.pos_I_m;  // the ABI's contiguous 12 floats
  for (int i = 0; i < GNC_STATE_COUNT; ++i) fields[i] = value;
  return s;
}

inline float field(const gnc_state& s, int index) { return (&s.pos_I_m[0])[index]; }

// GNC_STATE_BIT set of the fields that differ.
inline uint32_t changed_fields(const gnc_state& before, const gnc_state& after) {
  uint32_t bits = 0;
  for (int i = 0; i < GNC_STATE_COUNT; ++i)
    if (field(before, i) != field(after, i)) bits |= GNC_STATE_BIT(i);
  return bits;
}

// A float estimate against a double reference: within a relative part, and an absolute floor
// for values near zero, where only float rounding of the inputs is left.
inline void check_near(double actual, double expected, double relative, double absolute) {
  INFO(actual << " against " << expected);
  CHECK(std::fabs(actual - expected) <= relative * std::fabs(expected) + absolute);
}

// The textbook Kalman filter in double with a joint update and the short covariance form
// P+ = (I - K H) P-: the independent reference for the plugins' Riccati recursion.
struct RiccatiReference {
  Eigen::VectorXd x;
  Eigen::MatrixXd P;

  void predict(const Eigen::MatrixXd& F, const Eigen::VectorXd& Bu, const Eigen::MatrixXd& Q) {
    x = F * x + Bu;
    P = F * P * F.transpose() + Q;
  }
  // Returns the innovation.
  Eigen::VectorXd update(const Eigen::MatrixXd& H, const Eigen::VectorXd& z,
                         const Eigen::MatrixXd& R) {
    const Eigen::MatrixXd K = P * H.transpose() * (H * P * H.transpose() + R).inverse();
    const Eigen::VectorXd innovation = z - H * x;
    x += K * innovation;
    P = (Eigen::MatrixXd::Identity(P.rows(), P.cols()) - K * H) * P;
    return innovation;
  }
};

}  // namespace gnc::test
