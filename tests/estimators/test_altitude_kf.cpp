// altitude_kf: vertical acceleration, the Riccati recursion against a double reference on a
// synthetic climb, the baro offset, the ultrasonic de-weighting, sensor flags.
#include <limits>

#include "harness.hpp"
#include "lib/nav/frames.hpp"

using namespace gnc::test;

namespace {

// A climb at constant velocity with a tilted, steady attitude (the attitude an earlier
// estimator wrote), barometer offset 0.7 m, ultrasonic every third tick (40 Hz of 119 Hz).
struct Climb {
  double phi = 0.1, theta = -0.05, h0_m = 0.5, climb_m_s = 0.3, offset_m = 0.7;
  bool range_valid = true;

  double height(int k) const { return h0_m + climb_m_s * (k + 1) * double(dt); }
  bool range_fresh(int k) const { return k % 3 == 0; }
  gnc_sensors sensors(int k) const {
    gnc_sensors s = at_rest(phi, theta, 0.0, height(k));  // constant velocity: f = -R_BI g_I
    s.baro_alt_m = {float(height(k) + offset_m), 1, 1, 0};
    s.range_m.fresh = uint8_t(range_fresh(k));
    if (!range_valid) s.range_m = {std::numeric_limits<float>::quiet_NaN(), s.range_m.fresh, 0, 0};
    return s;
  }
  gnc_state attitude() const {
    gnc_state e = filled(0.0f);
    e.euler_rad[0] = float(phi);
    e.euler_rad[1] = float(theta);
    return e;
  }
};

// The digest's Sim 2/3 tuning and flight-code P0, in double, with Q entering as Q dt.
RiccatiReference reference_at_start() {
  return {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.0, 10.0).asDiagonal()};
}
void reference_predict(RiccatiReference& r, double a_up) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 1) = dt;
  const Eigen::Vector3d B(0.5 * dt * dt, dt, 0.0);
  r.predict(F, B * a_up, Eigen::Vector3d(1.0, 0.5, 0.0).asDiagonal() * double(dt));
}
// Returns the barometer innovation.
double reference_update(RiccatiReference& r, const Climb& c, int k) {
  const bool range = c.range_fresh(k);
  const double cos_tilt = std::cos(c.phi) * std::cos(c.theta);
  Eigen::MatrixXd H(range ? 2 : 1, 3);
  Eigen::VectorXd z(H.rows()), variances(H.rows());
  H.row(0) << 1, 0, 1;
  z(0) = c.height(k) + c.offset_m;
  variances(0) = 1.0;
  if (range) {
    H.row(1) << 1, 0, 0;
    z(1) = c.range_valid ? c.height(k) : -1.0 * cos_tilt;  // de-weighted: the thesis's -1 m
    variances(1) = c.range_valid ? 0.0025 : 1e4;
  }
  return r.update(H, z, variances.asDiagonal())(0);
}

// Float filter against the double reference over thousands of steps: relative 1e-3; heights
// of a few metres carry float rounding of ~1e-6 m, so 1e-5 absolute.
void check_close(double actual, double expected) { check_near(actual, expected, 1e-3, 1e-5); }

void check_against_reference(const Instance& filter, const gnc_state& estimate,
                             const RiccatiReference& r) {
  check_close(-double(estimate.pos_I_m[2]), r.x(0));
  check_close(-double(estimate.vel_I_m_s[2]), r.x(1));
  check_close(filter.host.signal("baro_offset"), r.x(2));
  check_close(filter.host.signal("var_z"), r.P(0, 0));
  check_close(filter.host.signal("var_vz"), r.P(1, 1));
  check_close(filter.host.signal("var_baro_offset"), r.P(2, 2));
}

}  // namespace

TEST_CASE("estimators: height acceleration is zero at rest and minus g in free fall") {
  namespace nav = gnc::lib::nav;
  for (double phi : {-0.5, 0.0, 0.3})
    for (double theta : {-0.4, 0.0, 0.2})
      for (double psi : {-2.0, 0.0, 1.0}) {
        const Eigen::Matrix3f R = nav::rotation_BI(float(phi), float(theta), float(psi));
        const Eigen::Vector3f f =
            (rotation_BI(phi, theta, psi) * Eigen::Vector3d(0, 0, -g)).cast<float>();
        CHECK(nav::inertial_acceleration(R, f, float(g)).norm() < 1e-5f);
        CHECK(-nav::inertial_acceleration(R, Eigen::Vector3f::Zero(), float(g)).z() ==
              -float(g));
      }
}

TEST_CASE("estimators: altitude_kf predicts from the accelerometer at rest and in free fall") {
  Instance rest(gnc_plugin_descriptor_AltitudeKf), falling(gnc_plugin_descriptor_AltitudeKf);
  Climb tilted;
  gnc_state at_rest_estimate = tilted.attitude(), falling_estimate = tilted.attitude();
  gnc_sensors quiet = at_rest(tilted.phi, tilted.theta, 0.0);
  quiet.baro_alt_m.fresh = quiet.range_m.fresh = 0;  // prediction only
  gnc_sensors free_fall = quiet;
  set(free_fall.accel_B_m_s2, Eigen::Vector3d::Zero());
  for (int k = 0; k < 119; ++k) {
    rest.step(quiet, at_rest_estimate);
    falling.step(free_fall, falling_estimate);
  }
  CHECK(std::fabs(at_rest_estimate.pos_I_m[2]) < 1e-5f);
  CHECK(std::fabs(at_rest_estimate.vel_I_m_s[2]) < 1e-5f);
  // Constant acceleration: the discrete model is exact, z = g t^2 / 2 and vz = g t after 1 s.
  CHECK(falling_estimate.pos_I_m[2] == doctest::Approx(g / 2).epsilon(1e-5));
  CHECK(falling_estimate.vel_I_m_s[2] == doctest::Approx(g).epsilon(1e-5));
}

TEST_CASE("estimators: altitude_kf on a climb follows the Riccati recursion and estimates the baro offset") {
  Instance filter(gnc_plugin_descriptor_AltitudeKf);
  const Climb climb;
  RiccatiReference reference = reference_at_start();
  gnc_state estimate = climb.attitude();
  const int steps = 20 * 119;
  for (int k = 0; k < steps; ++k) {
    filter.step(climb.sensors(k), estimate);
    reference_predict(reference, 0.0);
    const double baro_innovation = reference_update(reference, climb, k);
    check_close(filter.host.signal("innovation_baro"), baro_innovation);
    if (k % 119 == 0) check_against_reference(filter, estimate, reference);
  }
  check_against_reference(filter, estimate, reference);
  // Noise-free measurements of an exactly modelled track: the estimate converges.
  CHECK(std::fabs(-double(estimate.pos_I_m[2]) - climb.height(steps - 1)) < 1e-3);
  CHECK(std::fabs(-double(estimate.vel_I_m_s[2]) - climb.climb_m_s) < 1e-3);
  CHECK(std::fabs(filter.host.signal("baro_offset") - climb.offset_m) < 1e-3);
  CHECK(filter.host.signal("var_baro_offset") < 1e-3f);
}

TEST_CASE("estimators: altitude_kf de-weights an invalid ultrasonic reading") {
  Climb climb;
  climb.range_valid = false;  // reported as NaN, not valid
  Instance filter(gnc_plugin_descriptor_AltitudeKf), skipping(gnc_plugin_descriptor_AltitudeKf);
  Instance not_deweighted(gnc_plugin_descriptor_AltitudeKf,
                          ParamValues(gnc_plugin_descriptor_AltitudeKf)
                              .set("range_invalid_variance", 0.0025));
  RiccatiReference reference = reference_at_start();
  gnc_state estimate = climb.attitude(), skipped = climb.attitude(), pulled = climb.attitude();
  for (int k = 0; k < 10 * 119; ++k) {
    filter.step(climb.sensors(k), estimate);
    gnc_sensors no_range = climb.sensors(k);
    no_range.range_m.fresh = 0;
    skipping.step(no_range, skipped);
    not_deweighted.step(climb.sensors(k), pulled);
    reference_predict(reference, 0.0);
    reference_update(reference, climb, k);
  }
  check_against_reference(filter, estimate, reference);
  // De-weighted, the -1 m reading moves the height by millimetres; at the valid variance it
  // drags the height to -1 m.
  CHECK(std::fabs(estimate.pos_I_m[2] - skipped.pos_I_m[2]) < 0.01f);
  CHECK(-pulled.pos_I_m[2] < -0.5f);
  // Without the ultrasonic only the accelerometer model separates offset from height: the
  // offset stays two orders of magnitude less certain than with it (< 1e-3 m^2 on the climb).
  CHECK(filter.host.signal("var_baro_offset") > 0.05f);
  // The de-weighted updates still count, slightly: 0.4 % less variance than skipping them,
  // which the 1e-3 match with the reference above resolves.
  CHECK(filter.host.signal("var_baro_offset") < skipping.host.signal("var_baro_offset"));
}

TEST_CASE("estimators: altitude_kf ignores stale and invalid readings") {
  Instance filter(gnc_plugin_descriptor_AltitudeKf);
  RiccatiReference reference = reference_at_start();
  gnc_state estimate = filled(0.0f);
  gnc_sensors stale = at_rest(0.0, 0.0, 0.0, 1.0);
  stale.baro_alt_m.fresh = stale.range_m.fresh = 0;
  gnc_sensors invalid = at_rest(0.0, 0.0, 0.0, 1.0);
  invalid.baro_alt_m.valid = 0;
  invalid.range_m.fresh = 0;
  for (int k = 0; k < 100; ++k) {
    filter.step(k % 2 ? stale : invalid, estimate);
    reference_predict(reference, 0.0);
  }
  CHECK(std::fabs(estimate.pos_I_m[2]) < 1e-6f);  // 1 m readings did not enter
  check_close(filter.host.signal("var_z"), reference.P(0, 0));
  check_close(filter.host.signal("var_baro_offset"), reference.P(2, 2));
  // Zero dt: no prediction, no update.
  const float variance = filter.host.signal("var_z");
  filter.step(at_rest(0.0, 0.0, 0.0, 1.0), estimate, 0.0f);
  CHECK(filter.host.signal("var_z") == variance);
}

TEST_CASE("estimators: altitude_kf writes exactly z and vz") {
  Instance filter(gnc_plugin_descriptor_AltitudeKf);
  const gnc_state before = filled(7.0f);
  gnc_state estimate = before;
  filter.step(at_rest(0.0, 0.0, 0.0, 1.0), estimate);
  CHECK(changed_fields(before, estimate) == gnc_plugin_descriptor_AltitudeKf.writes_state);
  CHECK(gnc_plugin_descriptor_AltitudeKf.writes_state ==
        (GNC_STATE_BIT(GNC_STATE_Z) | GNC_STATE_BIT(GNC_STATE_VZ)));
}

TEST_CASE("estimators: reset restores altitude_kf to its state after init") {
  Instance filter(gnc_plugin_descriptor_AltitudeKf), fresh(gnc_plugin_descriptor_AltitudeKf);
  const Climb climb;
  gnc_state estimate = climb.attitude(), expected = climb.attitude();
  for (int k = 0; k < 200; ++k) filter.step(climb.sensors(k + 50), estimate);
  filter.reset();
  for (int k = 0; k < 200; ++k) {
    filter.step(climb.sensors(k), estimate);
    fresh.step(climb.sensors(k), expected);
  }
  CHECK(estimate.pos_I_m[2] == expected.pos_I_m[2]);
  CHECK(estimate.vel_I_m_s[2] == expected.vel_I_m_s[2]);
  CHECK(filter.host.signal("var_baro_offset") == fresh.host.signal("var_baro_offset"));
}
