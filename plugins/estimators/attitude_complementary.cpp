// gnclab.attitude_complementary: the thesis's attitude package (digest section 6): roll and
// pitch from the accelerometer, yaw from the tilt-compensated magnetometer, each blended with
// the gyro integral, angle = a (angle + angle_rate dt) + (1 - a) angle_abs, where the angle
// rates come from p, q, r through the Euler kinematics (digest section 2) and a is per new
// absolute sample (estimators/complementary_correction.hpp). Also writes the gyro
// rates verbatim (held while invalid), so the standard chain is
// attitude_complementary -> altitude_kf -> lateral_kf.
//
// An absolute angle enters only on a new sample that defines it (accelerometer: not in free
// fall; magnetometer: a horizontal field component); otherwise that angle follows the gyro
// integral alone. The first such sample after init or reset sets the angle instead of being
// blended in. The heading is tilt-compensated with this step's roll and pitch.
#include <optional>

#include "estimators/complementary_correction.hpp"
#include "estimators/readings.hpp"
#include "lib/nav/attitude.hpp"
#include "lib/nav/frames.hpp"

namespace {

namespace est = gnc::estimators;
namespace nav = gnc::lib::nav;

class AttitudeComplementary {
 public:
  static constexpr gnc::Info info{
      "gnclab.attitude_complementary", gnc::Kind::estimator, "Attitude complementary filter",
      "1.0.0", "Roll/pitch from the accelerometer, yaw from the magnetometer, gyro integral"};
  static constexpr gnc_param_spec params[] = {
      est::gain_form,
      est::alpha("alpha_roll_pitch", 0.99,
                 "roll/pitch weight of the gyro integral per new accelerometer sample"),
      est::alpha("alpha_yaw", 0.95, "yaw weight of the gyro integral per new magnetometer sample"),
      est::omega_c("omega_c_roll_pitch", 2.43, "roll/pitch cut-off between gyro and accelerometer"),
      est::omega_c("omega_c_yaw", 1.2, "yaw cut-off between gyro and magnetometer"),
      est::declination,
  };
  static constexpr uint32_t writes =
      GNC_STATE_BIT(GNC_STATE_PHI) | GNC_STATE_BIT(GNC_STATE_THETA) |
      GNC_STATE_BIT(GNC_STATE_PSI) | GNC_STATE_BIT(GNC_STATE_P) | GNC_STATE_BIT(GNC_STATE_Q) |
      GNC_STATE_BIT(GNC_STATE_R);

  gnc_status init(const gnc::Init& in) {
    roll_ = est::ComplementaryCorrection(in.params, "alpha_roll_pitch", "omega_c_roll_pitch");
    pitch_ = roll_;
    yaw_ = est::ComplementaryCorrection(in.params, "alpha_yaw", "omega_c_yaw");
    declination_rad_ = float(in.params.real("declination_rad"));
    reset();
    return GNC_OK;
  }

  void reset() {
    roll_.reset();
    pitch_.reset();
    yaw_.reset();
    euler_rad_.setZero();
    rates_rad_s_.setZero();
  }

  gnc_status step(const gnc_context& context, const gnc_sensors& sensors, gnc_state& estimate) {
    const bool gyro_valid = sensors.gyro_B_rad_s.valid;
    if (gyro_valid) rates_rad_s_ = est::vector_of(sensors.gyro_B_rad_s);
    const float dt_s = context.dt_s;
    if (dt_s > 0.0f) {
      Eigen::Vector3f predicted = euler_rad_;
      if (gyro_valid) {
        predicted += nav::euler_rates(euler_rad_.x(), euler_rad_.y(), rates_rad_s_) * dt_s;
        for (float& angle : predicted) angle = gnc::lib::wrap_pi(angle);
      }
      euler_rad_ = predicted;
      roll_.elapse(dt_s);
      pitch_.elapse(dt_s);
      yaw_.elapse(dt_s);
      if (est::is_new_sample(sensors.accel_B_m_s2)) {
        const Eigen::Vector3f f = est::vector_of(sensors.accel_B_m_s2);
        if (const std::optional<float> roll = nav::accel_roll(f))
          euler_rad_.x() = roll_.correct(predicted.x(), *roll);
        if (const std::optional<float> pitch = nav::accel_pitch(f))
          euler_rad_.y() = pitch_.correct(predicted.y(), *pitch);
      }
      if (est::is_new_sample(sensors.mag_B_uT)) {
        if (const std::optional<float> yaw =
                nav::mag_heading(est::vector_of(sensors.mag_B_uT), euler_rad_.x(),
                                 euler_rad_.y(), declination_rad_))
          euler_rad_.z() = yaw_.correct(predicted.z(), *yaw);
      }
    }
    for (unsigned i = 0; i < 3; ++i) {
      estimate.euler_rad[i] = euler_rad_[i];
      estimate.omega_B_rad_s[i] = rates_rad_s_[i];
    }
    return GNC_OK;
  }

 private:
  est::ComplementaryCorrection roll_, pitch_, yaw_;
  float declination_rad_ = 0.0f;
  Eigen::Vector3f euler_rad_ = Eigen::Vector3f::Zero();
  Eigen::Vector3f rates_rad_s_ = Eigen::Vector3f::Zero();
};

}  // namespace

GNC_PLUGIN(AttitudeComplementary)
