// gnclab.altitude_kf: the thesis's altitude Kalman filter (digest section 6), state
// [h, h_dot, b]: height (up), climb rate, and a constant barometer offset.
//
// Prediction: constant acceleration over the step, F = [1 dt 0; 0 1 0; 0 0 1],
// B = [dt^2/2; dt; 0], driven by the height acceleration a_up = -(R_IB f_B + g_I)_z, the
// accelerometer's specific force rotated with the attitude already in the estimate (chain an
// attitude estimator first): 0 at rest, -g in free fall. q_diag is a spectral density: the
// process covariance of a step is Q dt (first-order discretisation), so a change of flight
// rate does not retune the filter.
//
// Measurements, each on a new sample, as sequential scalar updates (equal to the joint update
// because R is diagonal): barometer h + b, variance r_baro; ultrasonic h = range cos(phi)
// cos(theta), variance r_range. An out-of-range ultrasonic sample is de-weighted as in the
// thesis flight code: the HC-SR04's -1 m enters with range_invalid_variance (the value is set
// here, so a driver reporting anything else, even NaN, cannot reach the filter).
#include "estimators/readings.hpp"
#include "gnclab/plugin.hpp"
#include "lib/nav/frames.hpp"
#include "lib/nav/kalman.hpp"

namespace {

namespace est = gnc::estimators;
namespace nav = gnc::lib::nav;

// Sim 2/3 process noise and measurement variances; flight code P0 (digest section 6).
constexpr double default_q_diag[] = {1.0, 0.5, 0.0};
constexpr double default_p0_diag[] = {0.0, 0.0, 10.0};
constexpr float out_of_range_m = -1.0f;  // what the HC-SR04 reports out of range

class AltitudeKf {
 public:
  static constexpr gnc::Info info{
      "gnclab.altitude_kf", gnc::Kind::estimator, "Altitude Kalman filter", "1.0.0",
      "Height, climb rate and barometer offset from accelerometer, barometer and ultrasonic"};
  static constexpr gnc_param_spec params[] = {
      gnc::real_array("q_diag", default_q_diag, 3, "m^2/s, m^2/s^3, m^2/s", 0.0, 1e6,
                      "process noise density of [h, h_dot, b]; a step adds Q dt"),
      gnc::real("r_baro", 1.0, "m^2", 1e-9, 1e6, "barometer variance"),
      gnc::real("r_range", 0.0025, "m^2", 1e-9, 1e6, "ultrasonic variance (0.05 m std)"),
      gnc::real("range_invalid_variance", 1e4, "m^2", 1e-9, 1e20,
                "ultrasonic variance of an out-of-range sample (the thesis's de-weighting)"),
      gnc::real_array("p0_diag", default_p0_diag, 3, "m^2, m^2/s^2, m^2", 0.0, 1e6,
                      "initial covariance of [h, h_dot, b]; the state starts at zero"),
  };
  static constexpr uint32_t writes = GNC_STATE_BIT(GNC_STATE_Z) | GNC_STATE_BIT(GNC_STATE_VZ);

  gnc_status init(const gnc::Init& in) {
    const gnc::Params& p = in.params;
    const gnc::Array q = p.array("q_diag"), p0 = p.array("p0_diag");
    for (unsigned i = 0; i < 3; ++i) {
      q_density_(i) = float(q[i]);
      p0_diag_(i) = float(p0[i]);
    }
    r_baro_ = float(p.real("r_baro"));
    r_range_ = float(p.real("r_range"));
    r_range_invalid_ = float(p.real("range_invalid_variance"));
    gravity_m_s2_ = in.vehicle.gravity_m_s2;
    innovation_baro_ = in.host.signal("innovation_baro", "m");
    innovation_range_ = in.host.signal("innovation_range", "m");
    variance_[0] = in.host.signal("var_z", "m^2");
    variance_[1] = in.host.signal("var_vz", "m^2/s^2");
    variance_[2] = in.host.signal("var_baro_offset", "m^2");
    baro_offset_ = in.host.signal("baro_offset", "m");
    reset();
    return GNC_OK;
  }

  void reset() {
    filter_.x.setZero();
    filter_.P = p0_diag_.asDiagonal();
  }

  gnc_status step(const gnc_context& context, const gnc_sensors& sensors, gnc_state& estimate) {
    const float dt_s = context.dt_s;
    if (dt_s > 0.0f) {
      const Eigen::Matrix3f R_BI =
          nav::rotation_BI(estimate.euler_rad[0], estimate.euler_rad[1], estimate.euler_rad[2]);
      predict(R_BI, sensors.accel_B_m_s2, dt_s);
      if (est::is_new_sample(sensors.baro_alt_m))
        innovation_baro_.set(update({1.0f, 0.0f, 1.0f}, sensors.baro_alt_m.value, r_baro_));
      if (sensors.range_m.fresh) {
        const bool valid = sensors.range_m.valid;
        const float range_m = valid ? sensors.range_m.value : out_of_range_m;
        const float cos_tilt = R_BI(2, 2);  // cos(phi) cos(theta): body z against the vertical
        innovation_range_.set(update({1.0f, 0.0f, 0.0f}, range_m * cos_tilt,
                                     valid ? r_range_ : r_range_invalid_));
      }
    }
    for (unsigned i = 0; i < 3; ++i) variance_[i].set(filter_.P(i, i));
    baro_offset_.set(filter_.x(2));
    estimate.pos_I_m[2] = -filter_.x(0);
    estimate.vel_I_m_s[2] = -filter_.x(1);
    return GNC_OK;
  }

 private:
  void predict(const Eigen::Matrix3f& R_BI, const gnc_reading3& accel, float dt_s) {
    nav::Vector<1> height_acceleration{0.0f};
    if (accel.valid)
      height_acceleration(0) =
          -nav::inertial_acceleration(R_BI, est::vector_of(accel), gravity_m_s2_).z();
    nav::Matrix<3, 3> F = nav::Matrix<3, 3>::Identity();
    F(0, 1) = dt_s;
    const nav::Matrix<3, 1> B{0.5f * dt_s * dt_s, dt_s, 0.0f};
    filter_.predict(F, B, height_acceleration, nav::Matrix<3, 3>(q_density_.asDiagonal()) * dt_s);
  }

  float update(const nav::Matrix<1, 3>& H, float measurement, float variance) {
    return filter_.update(H, nav::Vector<1>{measurement}, nav::Matrix<1, 1>{variance})(0);
  }

  nav::Kalman<3> filter_;
  nav::Vector<3> q_density_ = nav::Vector<3>::Zero();
  nav::Vector<3> p0_diag_ = nav::Vector<3>::Zero();
  float r_baro_ = 1.0f, r_range_ = 1.0f, r_range_invalid_ = 1.0f;
  float gravity_m_s2_ = 0.0f;
  gnc::Signal innovation_baro_, innovation_range_, variance_[3], baro_offset_;
};

}  // namespace

GNC_PLUGIN(AltitudeKf)
