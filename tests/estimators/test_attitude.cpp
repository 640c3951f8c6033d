// The attitude estimators (complementary_roll/_pitch/_yaw, attitude_complementary) and their
// formulas in lib/nav/frames.hpp and lib/nav/attitude.hpp, on synthetic accelerometer and
// magnetometer vectors built with the test's own R_BI = Rx Ry Rz.
#include "harness.hpp"
#include "lib/nav/attitude.hpp"
#include "lib/nav/frames.hpp"

using namespace gnc::test;
namespace nav = gnc::lib::nav;

namespace {

// Float trigonometry on unit-scale vectors: a few float ulps.
constexpr double angle_tolerance = 2e-6;

Eigen::Vector3f to_float(const Eigen::Vector3d& v) { return v.cast<float>(); }

double wrap(double angle) {
  const double w = std::remainder(angle, 2.0 * pi);
  return w <= -pi ? w + 2.0 * pi : w;
}

// The digest's Euler kinematics (section 2), written out here.
Eigen::Vector3d digest_euler_rates(double phi, double theta, const Eigen::Vector3d& w) {
  const double p = w.x(), q = w.y(), r = w.z();
  return {p + q * std::sin(phi) * std::tan(theta) + r * std::cos(phi) * std::tan(theta),
          q * std::cos(phi) - r * std::sin(phi),
          q * std::sin(phi) / std::cos(theta) + r * std::cos(phi) / std::cos(theta)};
}

gnc_sensors free_fall(const Eigen::Vector3d& rates) {
  gnc_sensors s = at_rest(0.0, 0.0, 0.0);
  set(s.accel_B_m_s2, Eigen::Vector3d::Zero());
  set(s.gyro_B_rad_s, rates);
  set(s.mag_B_uT, mag_field_I, true, false);
  return s;
}

const gnc_plugin_descriptor* const attitude_plugins[] = {
    &gnc_plugin_descriptor_ComplementaryRoll, &gnc_plugin_descriptor_ComplementaryPitch,
    &gnc_plugin_descriptor_ComplementaryYaw, &gnc_plugin_descriptor_AttitudeComplementary};

}  // namespace

TEST_CASE("estimators: rotation_BI equals Rx Ry Rz") {
  for (double phi : {-2.5, -0.3, 0.0, 0.7})
    for (double theta : {-1.2, 0.0, 0.4})
      for (double psi : {-3.0, 0.0, 1.6}) {
        const Eigen::Matrix3f R = nav::rotation_BI(float(phi), float(theta), float(psi));
        CHECK((R.cast<double>() - rotation_BI(phi, theta, psi)).cwiseAbs().maxCoeff() < 1e-6);
      }
}

TEST_CASE("estimators: accelerometer roll and pitch recover the angles of a rotated gravity") {
  for (double phi_deg = -170; phi_deg <= 170; phi_deg += 20)
    for (double theta_deg = -80; theta_deg <= 80; theta_deg += 20)
      for (double psi_deg : {-120.0, 0.0, 45.0}) {
        const double phi = phi_deg * deg, theta = theta_deg * deg;
        const Eigen::Vector3d f = rotation_BI(phi, theta, psi_deg * deg) * Eigen::Vector3d(0, 0, -g);
        const auto roll = nav::accel_roll(to_float(f));
        const auto pitch = nav::accel_pitch(to_float(f));
        REQUIRE(roll.has_value());
        REQUIRE(pitch.has_value());
        CHECK(std::fabs(double(*roll) - phi) < angle_tolerance);
        CHECK(std::fabs(double(*pitch) - theta) < angle_tolerance);
        // The digest's pitch formula assumes an accelerometer reading +g level: with the
        // specific force it returns -theta.
        CHECK(std::fabs(std::atan(-f.x() / std::hypot(f.y(), f.z())) + theta) < 1e-9);
      }
}

TEST_CASE("estimators: accelerometer angles are undefined in free fall") {
  CHECK_FALSE(nav::accel_roll(Eigen::Vector3f::Zero()).has_value());
  CHECK_FALSE(nav::accel_pitch(Eigen::Vector3f::Zero()).has_value());
  // Pitched 90 deg: gravity along body x, pitch defined, roll not.
  const Eigen::Vector3f f = to_float(rotation_BI(0.0, pi / 2, 0.0) * Eigen::Vector3d(0, 0, -g));
  CHECK_FALSE(nav::accel_roll(f).has_value());
  CHECK(std::fabs(double(*nav::accel_pitch(f)) - pi / 2) < 1e-3);  // sqrt of a float ~1e-7 g
}

TEST_CASE("estimators: the tilt-compensated heading recovers yaw") {
  // Yawed +90 deg and level the body reads [0, -B_north, B_down].
  const Eigen::Vector3d yawed = rotation_BI(0.0, 0.0, pi / 2) * mag_field_I;
  CHECK((yawed - Eigen::Vector3d(0.0, -21.0, 43.0)).norm() < 1e-12);
  CHECK(std::fabs(double(*nav::mag_heading(to_float(yawed), 0.0f, 0.0f, 0.0f)) - pi / 2) <
        angle_tolerance);
  for (double phi : {-0.6, 0.0, 0.4})
    for (double theta : {-0.5, 0.0, 0.3})
      for (double psi_deg = -170; psi_deg <= 180; psi_deg += 25) {
        const double psi = psi_deg * deg;
        const Eigen::Vector3d m = rotation_BI(phi, theta, psi) * mag_field_I;
        const auto heading = nav::mag_heading(to_float(m), float(phi), float(theta), 0.0f);
        REQUIRE(heading.has_value());
        CHECK(std::fabs(wrap(double(*heading) - psi)) < 5e-6);
      }
  // A field 10 deg east of inertial x reads a heading 10 deg short; the declination restores it.
  const double declination = 10 * deg;
  const Eigen::Vector3d east_field(21.0 * std::cos(declination), 21.0 * std::sin(declination),
                                   43.0);
  const Eigen::Vector3d m = rotation_BI(0.2, -0.1, 1.0) * east_field;
  CHECK(std::fabs(double(*nav::mag_heading(to_float(m), 0.2f, -0.1f, float(declination))) -
                  1.0) < 5e-6);
  CHECK_FALSE(nav::mag_heading(Eigen::Vector3f::Zero(), 0.0f, 0.0f, 0.0f).has_value());
}

TEST_CASE("estimators: Euler rates follow the digest kinematics") {
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  for (double phi : {-1.0, 0.0, 0.5})
    for (double theta : {-1.2, 0.0, 0.8}) {
      const Eigen::Vector3f rates = nav::euler_rates(float(phi), float(theta), to_float(w));
      CHECK((rates.cast<double>() - digest_euler_rates(phi, theta, w)).norm() < 1e-5);
    }
}

TEST_CASE("estimators: alpha from a cut-off is one over one plus omega_c dt") {
  // Sim 2/3 cut-offs at the 119 Hz flight rate.
  CHECK(nav::alpha_from_cutoff(2.43f, dt) == doctest::Approx(1.0 / (1.0 + 2.43 / 119.0)));
  CHECK(nav::alpha_from_cutoff(1.2f, dt) == doctest::Approx(1.0 / (1.0 + 1.2 / 119.0)));
  CHECK(nav::alpha_from_cutoff(0.0f, dt) == 1.0f);  // no cut-off: gyro only
}

TEST_CASE("estimators: the complementary blend takes the short way across plus or minus pi") {
  // 179 deg and -179 deg are 2 deg apart: half-way is 180 deg, not 0.
  const float blended = nav::complementary_blend(float(179 * deg), float(-179 * deg), 0.5f);
  CHECK(std::fabs(std::fabs(double(blended)) - pi) < 1e-6);
  CHECK(blended > 0.0f);  // (-pi, pi]
}

TEST_CASE("estimators: single-axis complementary filters converge at the rate alpha implies") {
  struct Case {
    const gnc_plugin_descriptor* descriptor;
    int index;  // into euler_rad
    double phi, theta, psi;
  };
  const Case cases[] = {{&gnc_plugin_descriptor_ComplementaryRoll, 0, 20 * deg, -10 * deg, 0.5},
                        {&gnc_plugin_descriptor_ComplementaryPitch, 1, 20 * deg, -10 * deg, 0.5},
                        {&gnc_plugin_descriptor_ComplementaryYaw, 2, 20 * deg, -10 * deg, 0.5}};
  for (const Case& c : cases)
    for (const char* form : {"alpha", "omega_c"}) {
      INFO(c.descriptor->id << " " << form);
      Instance filter(*c.descriptor, ParamValues(*c.descriptor).set("gain_form", form));
      const double alpha = c.index == 2 ? 0.95 : 0.99;
      const double omega_c = c.index == 2 ? 1.2 : 2.43;
      const double a = std::string(form) == "alpha" ? alpha : 1.0 / (1.0 + omega_c * double(dt));
      const double truth[] = {c.phi, c.theta, c.psi};
      const gnc_sensors sensors = at_rest(c.phi, c.theta, c.psi);  // gyro reads 0
      // The yaw filter's tilt compensation uses the roll and pitch already in the estimate.
      gnc_state estimate = filled(0.0f);
      estimate.euler_rad[0] = float(c.phi);
      estimate.euler_rad[1] = float(c.theta);
      // The first sample sets the angle: 0 here, so that the truth is a step from 0.
      double initial[] = {c.phi, c.theta, c.psi};
      initial[c.index] = 0.0;
      filter.step(at_rest(initial[0], initial[1], initial[2]), estimate);
      REQUIRE(std::fabs(double(estimate.euler_rad[c.index])) < 1e-6);
      double error = -truth[c.index];
      for (int k = 0; k < 300; ++k) {
        filter.step(sensors, estimate);
        error *= a;
        CHECK(std::fabs(double(estimate.euler_rad[c.index]) - truth[c.index] - error) < 1e-5);
      }
    }
}

namespace {

// The time constant of the estimate's decay after a 30 deg step of the absolute angle
// (accelerometer roll or magnetometer heading), with the absolute sensor sampling at source_hz
// and the flight loop at 119 Hz: t / -ln(remaining part of the step) at the first tick that
// has covered 63.2 % of it. t counts from the start of the interval the step's first sample
// corrects (the previous sample): backward Euler spreads that sample over the whole interval.
// The sensor samples and holds: a tick sees a fresh reading when a sample fell since the
// previous tick, so at 40 Hz the corrections are 2 or 3 ticks apart.
double step_time_constant_s(const gnc_plugin_descriptor& d, int index, double source_hz) {
  Instance filter(d, ParamValues(d).set("gain_form", "omega_c"));
  const double step_rad = 30 * deg;
  gnc_state estimate = filled(0.0f);  // the yaw filter's tilt compensation: level
  gnc_sensors held = at_rest(0.0, 0.0, 0.0);
  const int step_tick = 119;  // 1 s on the initial angle first
  int previous_sample_tick = 0, interval_start_tick = -1;
  for (int tick = 0; tick < 119 * 10; ++tick) {
    const double t_s = tick * double(dt);
    const bool sampled = tick == 0 || std::floor(t_s * source_hz + 1e-9) >
                                          std::floor((t_s - double(dt)) * source_hz + 1e-9);
    gnc_sensors sensors = held;
    if (sampled) {
      double angles[3] = {0.0, 0.0, 0.0};
      if (tick >= step_tick) angles[index] = step_rad;
      sensors = held = at_rest(angles[0], angles[1], angles[2]);
      if (tick >= step_tick && interval_start_tick < 0) interval_start_tick = previous_sample_tick;
      previous_sample_tick = tick;
    } else {
      sensors.accel_B_m_s2.fresh = sensors.mag_B_uT.fresh = 0;
    }
    filter.step(sensors, estimate);
    const double remaining = 1.0 - double(estimate.euler_rad[index]) / step_rad;
    if (interval_start_tick >= 0 && remaining <= std::exp(-1.0))
      return (tick - interval_start_tick) * double(dt) / -std::log(remaining);
  }
  return -1.0;
}

}  // namespace

TEST_CASE("estimators: omega_c is the cut-off whatever the absolute sensor's rate") {
  // Defaults: roll/pitch 2.43 rad/s (tau 0.41 s), yaw 1.2 rad/s (tau 0.83 s). Backward Euler
  // over a correction interval T decays by 1/(1 + omega_c T) instead of exp(-omega_c T): a
  // time constant longer by about omega_c T / 2, 3 % for the roll at 40 Hz.
  struct Case {
    const gnc_plugin_descriptor* descriptor;
    int index;  // into euler_rad
    double omega_c_rad_s;
  };
  const Case cases[] = {{&gnc_plugin_descriptor_ComplementaryRoll, 0, 2.43},
                        {&gnc_plugin_descriptor_ComplementaryYaw, 2, 1.2},
                        {&gnc_plugin_descriptor_AttitudeComplementary, 0, 2.43},
                        {&gnc_plugin_descriptor_AttitudeComplementary, 2, 1.2}};
  for (const Case& c : cases)
    for (double source_hz : {119.0, 40.0}) {  // the IMU's rate, and a magnetometer at 40 Hz
      INFO(std::string(c.descriptor->id) << " angle " << c.index << " sampled at " << source_hz
                                         << " Hz");
      const double tau_s = 1.0 / c.omega_c_rad_s;
      const double measured_s = step_time_constant_s(*c.descriptor, c.index, source_hz);
      INFO("time constant " << measured_s << " s, 1/omega_c " << tau_s << " s");
      CHECK(measured_s >= tau_s);
      CHECK(measured_s <= 1.04 * tau_s);
    }
}

TEST_CASE("estimators: the first defining reading sets each angle, and reset waits for it again") {
  // A vehicle starting at a yaw of 179 deg: blended from 0 the estimate would read 0.15 deg
  // after the first sample and the controller would swing the vehicle round.
  const double phi = 0.2, theta = -0.1, psi = 3.124;
  const Eigen::Vector3f f = to_float(rotation_BI(phi, theta, psi) * Eigen::Vector3d(0, 0, -g));
  const Eigen::Vector3f m = to_float(rotation_BI(phi, theta, psi) * mag_field_I);
  const float roll = *nav::accel_roll(f), pitch = *nav::accel_pitch(f);
  const float heading = *nav::mag_heading(m, roll, pitch, 0.0f);
  REQUIRE(std::fabs(double(heading) - psi) < 1e-5);
  const float measured[] = {roll, pitch, heading};
  struct Case {
    const gnc_plugin_descriptor* descriptor;
    int first, last;  // the euler_rad entries it writes
  };
  const Case cases[] = {{&gnc_plugin_descriptor_ComplementaryRoll, 0, 0},
                        {&gnc_plugin_descriptor_ComplementaryPitch, 1, 1},
                        {&gnc_plugin_descriptor_ComplementaryYaw, 2, 2},
                        {&gnc_plugin_descriptor_AttitudeComplementary, 0, 2}};
  for (const Case& c : cases)
    for (const char* form : {"alpha", "omega_c"}) {
      INFO(std::string(c.descriptor->id) << " " << form);
      Instance filter(*c.descriptor, ParamValues(*c.descriptor).set("gain_form", form));
      for (int pass = 0; pass < 2; ++pass) {  // after init, then after reset
        gnc_state estimate = filled(0.0f);
        estimate.euler_rad[0] = roll;  // what the yaw filter's tilt compensation uses
        estimate.euler_rad[1] = pitch;
        // Before the first defining reading the angles follow the gyro alone.
        gnc_sensors no_absolute = free_fall({0.0, 0.0, 0.5});
        for (int k = 0; k < 10; ++k) filter.step(no_absolute, estimate);
        if (c.last == 2) CHECK(double(estimate.euler_rad[2]) == doctest::Approx(5 * double(dt)));
        gnc_sensors first = at_rest(phi, theta, psi);
        set(first.gyro_B_rad_s, {0.0, 0.0, 0.5});
        filter.step(first, estimate);
        for (int i = c.first; i <= c.last; ++i) CHECK(estimate.euler_rad[i] == measured[i]);
        // From the second sample on, the blend: a reading 1 deg off moves the angle by 1 - a.
        filter.step(at_rest(phi + 1 * deg, theta, psi), estimate);
        if (c.first == 0) {
          const double a =
              std::string(form) == "alpha" ? 0.99 : 1.0 / (1.0 + 2.43 * double(dt));  // defaults
          // Float rounding of a 0.02 deg move of a 0.2 rad angle: about 1e-7 rad, 3e-4 of it.
          CHECK(double(estimate.euler_rad[0] - roll) ==
                doctest::Approx((1.0 - a) * 1 * deg).epsilon(1e-3));
        }
        filter.reset();
      }
    }
}

TEST_CASE("estimators: complementary filters integrate the gyro alone in free fall") {
  Instance roll(gnc_plugin_descriptor_ComplementaryRoll);
  Instance attitude(gnc_plugin_descriptor_AttitudeComplementary);
  gnc_state single = filled(0.0f), full = filled(0.0f);
  for (int k = 1; k <= 100; ++k) {
    roll.step(free_fall({0.3, 0.0, 0.0}), single);
    attitude.step(free_fall({0.3, 0.0, 0.0}), full);
    CHECK(double(single.euler_rad[0]) == doctest::Approx(0.3 * k * double(dt)).epsilon(1e-5));
    CHECK(full.euler_rad[0] == single.euler_rad[0]);  // level: p is the roll rate
  }
}

TEST_CASE("estimators: gyro integration wraps yaw to the half-open interval") {
  Instance yaw(gnc_plugin_descriptor_ComplementaryYaw);
  Instance attitude(gnc_plugin_descriptor_AttitudeComplementary);
  gnc_state single = filled(0.0f), full = filled(0.0f);
  single.euler_rad[0] = single.euler_rad[1] = 0.0f;
  const int steps = 476;  // 4 s at 1 rad/s: past +pi
  for (int k = 1; k <= steps; ++k) {
    yaw.step(free_fall({0.0, 0.0, 1.0}), single);
    attitude.step(free_fall({0.0, 0.0, 1.0}), full);
    CHECK(single.euler_rad[2] > -float(pi));
    CHECK(single.euler_rad[2] <= float(pi));
  }
  const double expected = wrap(steps * double(dt));  // 4 - 2 pi
  CHECK(std::fabs(double(single.euler_rad[2]) - expected) < 1e-4);
  CHECK(std::fabs(double(full.euler_rad[2]) - expected) < 1e-4);
}

TEST_CASE("estimators: a yaw across plus or minus pi is approached the short way") {
  for (const gnc_plugin_descriptor* d :
       {&gnc_plugin_descriptor_ComplementaryYaw, &gnc_plugin_descriptor_AttitudeComplementary}) {
    INFO(d->id);
    Instance filter(*d);
    gnc_state estimate = filled(0.0f);
    for (int k = 0; k < 1000; ++k) filter.step(at_rest(0.0, 0.0, 179 * deg), estimate);
    REQUIRE(std::fabs(double(estimate.euler_rad[2]) - 179 * deg) < 1e-4);
    // The heading now reads -179 deg: every step stays within 1 deg of 180 deg.
    for (int k = 0; k < 1000; ++k) {
      filter.step(at_rest(0.0, 0.0, -179 * deg), estimate);
      CHECK(std::fabs(double(estimate.euler_rad[2])) > 179 * deg - 1e-4);
    }
    CHECK(std::fabs(double(estimate.euler_rad[2]) + 179 * deg) < 1e-4);
  }
}

TEST_CASE("estimators: attitude_complementary recovers roll pitch and yaw from accelerometer and magnetometer") {
  for (double phi : {-40 * deg, 0.0, 25 * deg})
    for (double theta : {-30 * deg, 0.0, 15 * deg})
      for (double psi : {-170 * deg, 0.0, 100 * deg, 179 * deg})
        for (const char* form : {"alpha", "omega_c"}) {
          Instance filter(gnc_plugin_descriptor_AttitudeComplementary,
                          ParamValues(gnc_plugin_descriptor_AttitudeComplementary)
                              .set("gain_form", form));
          gnc_state estimate = filled(0.0f);
          for (int k = 0; k < 2000; ++k) filter.step(at_rest(phi, theta, psi), estimate);
          INFO("phi " << phi << " theta " << theta << " psi " << psi << " " << form);
          CHECK(std::fabs(double(estimate.euler_rad[0]) - phi) < 1e-4);
          CHECK(std::fabs(double(estimate.euler_rad[1]) - theta) < 1e-4);
          CHECK(std::fabs(wrap(double(estimate.euler_rad[2]) - psi)) < 1e-4);
        }
}

TEST_CASE("estimators: attitude_complementary integrates body rates through the Euler kinematics") {
  Instance filter(gnc_plugin_descriptor_AttitudeComplementary);
  const Eigen::Vector3d w(0.4, 0.3, -0.5);
  Eigen::Vector3d expected(0.0, 0.0, 0.0), naive(0.0, 0.0, 0.0);
  gnc_state estimate = filled(0.0f);
  for (int k = 0; k < 300; ++k) {
    filter.step(free_fall(w), estimate);
    expected += digest_euler_rates(expected.x(), expected.y(), w) * double(dt);
    naive += w * double(dt);
  }
  for (int i = 0; i < 3; ++i) {
    CHECK(std::fabs(double(estimate.euler_rad[i]) - expected[i]) < 1e-4);
    CHECK(estimate.omega_B_rad_s[i] == float(w[i]));  // gyro verbatim
  }
  CHECK((expected - naive).norm() > 0.05);  // the kinematics matter on this track
}

TEST_CASE("estimators: attitude filters ignore stale and invalid absolute readings") {
  Instance attitude(gnc_plugin_descriptor_AttitudeComplementary);
  Instance roll(gnc_plugin_descriptor_ComplementaryRoll);
  Instance yaw(gnc_plugin_descriptor_ComplementaryYaw);
  gnc_sensors stale = at_rest(0.5, -0.4, 1.0);
  stale.accel_B_m_s2.fresh = 0;
  stale.mag_B_uT.fresh = 0;
  gnc_sensors invalid = at_rest(0.5, -0.4, 1.0);
  invalid.accel_B_m_s2.valid = 0;
  invalid.mag_B_uT.valid = 0;
  for (const gnc_sensors& sensors : {stale, invalid}) {
    gnc_state estimate = filled(0.0f);
    for (int k = 0; k < 50; ++k) {
      attitude.step(sensors, estimate);
      roll.step(sensors, estimate);
      yaw.step(sensors, estimate);
    }
    for (float angle : estimate.euler_rad) CHECK(angle == 0.0f);  // the gyro reads 0
  }
}

TEST_CASE("estimators: attitude_complementary holds the last valid gyro rates") {
  Instance filter(gnc_plugin_descriptor_AttitudeComplementary);
  gnc_state estimate = filled(0.0f);
  gnc_sensors sensors = at_rest(0.0, 0.0, 0.0);
  set(sensors.gyro_B_rad_s, {0.1, -0.2, 0.3});
  filter.step(sensors, estimate);
  set(sensors.gyro_B_rad_s, {5.0, 5.0, 5.0}, true, false);
  filter.step(sensors, estimate);
  CHECK(estimate.omega_B_rad_s[0] == 0.1f);
  CHECK(estimate.omega_B_rad_s[1] == -0.2f);
  CHECK(estimate.omega_B_rad_s[2] == 0.3f);
}

TEST_CASE("estimators: attitude filters write exactly their declared fields") {
  for (const gnc_plugin_descriptor* d : attitude_plugins) {
    INFO(d->id);
    Instance filter(*d);
    const gnc_state before = filled(7.0f);
    gnc_state estimate = before;
    gnc_sensors sensors = at_rest(0.3, -0.2, 0.4);
    set(sensors.gyro_B_rad_s, {0.1, 0.2, 0.3});
    filter.step(sensors, estimate);
    CHECK(changed_fields(before, estimate) == d->writes_state);
  }
  CHECK(gnc_plugin_descriptor_ComplementaryRoll.writes_state == GNC_STATE_BIT(GNC_STATE_PHI));
  CHECK(gnc_plugin_descriptor_ComplementaryPitch.writes_state == GNC_STATE_BIT(GNC_STATE_THETA));
  CHECK(gnc_plugin_descriptor_ComplementaryYaw.writes_state == GNC_STATE_BIT(GNC_STATE_PSI));
  CHECK(gnc_plugin_descriptor_AttitudeComplementary.writes_state == 0b111000111000u);
}

TEST_CASE("estimators: reset restores the attitude filters to their state after init") {
  for (const gnc_plugin_descriptor* d : attitude_plugins) {
    INFO(d->id);
    Instance filter(*d), fresh(*d);
    gnc_state estimate = filled(0.0f), expected = filled(0.0f);
    gnc_sensors spin = at_rest(0.3, -0.2, 2.0);
    set(spin.gyro_B_rad_s, {0.5, 0.5, 0.5});
    for (int k = 0; k < 30; ++k) filter.step(spin, estimate);
    filter.reset();
    estimate = filled(0.0f);
    for (int k = 0; k < 30; ++k) {
      filter.step(at_rest(0.1, 0.2, -1.0), estimate);
      fresh.step(at_rest(0.1, 0.2, -1.0), expected);
    }
    CHECK(std::memcmp(&estimate, &expected, sizeof estimate) == 0);
  }
}
