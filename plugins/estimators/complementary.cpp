// gnclab.complementary_roll, gnclab.complementary_pitch, gnclab.complementary_yaw: the
// thesis's single-axis angular complementary filter (digest section 6),
//   angle = a (angle + rate dt) + (1 - a) angle_abs, a per new absolute sample
//   (estimators/complementary_correction.hpp),
// one plugin per axis because the state field it writes is part of the descriptor. The rate is
// that axis's body rate taken as the Euler rate (the thesis's small-angle form;
// attitude_complementary integrates the full Euler kinematics). Absolute angles: roll and pitch
// from the accelerometer, yaw from the magnetometer tilt-compensated with the roll and pitch
// already in the estimate (chain an attitude source before it). Without a new, defined
// absolute angle (free fall, stale or invalid reading) the step integrates the gyro alone; the
// first defined one after init or reset sets the angle instead of being blended in.
#include <optional>

#include "estimators/complementary_correction.hpp"
#include "estimators/readings.hpp"
#include "lib/nav/attitude.hpp"

namespace {

namespace est = gnc::estimators;
namespace nav = gnc::lib::nav;

struct RollAxis {
  static constexpr gnc::Info info{"gnclab.complementary_roll", gnc::Kind::estimator,
                                  "Roll complementary filter", "1.0.0",
                                  "Roll: gyro p integral blended with the accelerometer roll"};
  static constexpr gnc_param_spec params[] = {
      est::gain_form,
      est::alpha("alpha", 0.99,
                 "weight of the gyro integral per new accelerometer sample (gain_form alpha)"),
      est::omega_c("omega_c", 2.43, "cut-off between gyro and accelerometer (gain_form omega_c)"),
  };
  static constexpr unsigned index = 0;  // phi in euler_rad, p in the gyro
  static std::optional<float> absolute(const gnc_sensors& sensors, const gnc_state&, float) {
    if (!est::is_new_sample(sensors.accel_B_m_s2)) return std::nullopt;
    return nav::accel_roll(est::vector_of(sensors.accel_B_m_s2));
  }
};

struct PitchAxis {
  static constexpr gnc::Info info{"gnclab.complementary_pitch", gnc::Kind::estimator,
                                  "Pitch complementary filter", "1.0.0",
                                  "Pitch: gyro q integral blended with the accelerometer pitch"};
  static constexpr auto& params = RollAxis::params;
  static constexpr unsigned index = 1;
  static std::optional<float> absolute(const gnc_sensors& sensors, const gnc_state&, float) {
    if (!est::is_new_sample(sensors.accel_B_m_s2)) return std::nullopt;
    return nav::accel_pitch(est::vector_of(sensors.accel_B_m_s2));
  }
};

struct YawAxis {
  static constexpr gnc::Info info{
      "gnclab.complementary_yaw", gnc::Kind::estimator, "Yaw complementary filter", "1.0.0",
      "Yaw: gyro r integral blended with the tilt-compensated magnetometer heading"};
  static constexpr gnc_param_spec params[] = {
      est::gain_form,
      est::alpha("alpha", 0.95,
                 "weight of the gyro integral per new magnetometer sample (gain_form alpha)"),
      est::omega_c("omega_c", 1.2, "cut-off between gyro and magnetometer (gain_form omega_c)"),
      est::declination,
  };
  static constexpr unsigned index = 2;
  static std::optional<float> absolute(const gnc_sensors& sensors, const gnc_state& estimate,
                                       float declination_rad) {
    if (!est::is_new_sample(sensors.mag_B_uT)) return std::nullopt;
    return nav::mag_heading(est::vector_of(sensors.mag_B_uT), estimate.euler_rad[0],
                            estimate.euler_rad[1], declination_rad);
  }
};

template <class Axis>
class Complementary {
 public:
  static constexpr gnc::Info info = Axis::info;
  static constexpr auto& params = Axis::params;
  static constexpr uint32_t writes = GNC_STATE_BIT(GNC_STATE_PHI + Axis::index);

  gnc_status init(const gnc::Init& in) {
    correction_ = est::ComplementaryCorrection(in.params, "alpha", "omega_c");
    if constexpr (Axis::index == 2)  // yaw: the magnetometer heading needs the declination
      declination_rad_ = float(in.params.real("declination_rad"));
    reset();
    return GNC_OK;
  }

  void reset() {
    correction_.reset();
    angle_rad_ = 0.0f;
  }

  gnc_status step(const gnc_context& context, const gnc_sensors& sensors, gnc_state& estimate) {
    const float dt_s = context.dt_s;
    if (dt_s > 0.0f) {
      float predicted = angle_rad_;
      if (sensors.gyro_B_rad_s.valid)
        predicted = gnc::lib::wrap_pi(predicted + sensors.gyro_B_rad_s.value[Axis::index] * dt_s);
      correction_.elapse(dt_s);
      const std::optional<float> absolute = Axis::absolute(sensors, estimate, declination_rad_);
      angle_rad_ = absolute ? correction_.correct(predicted, *absolute) : predicted;
    }
    estimate.euler_rad[Axis::index] = angle_rad_;
    return GNC_OK;
  }

 private:
  est::ComplementaryCorrection correction_;
  float declination_rad_ = 0.0f;
  float angle_rad_ = 0.0f;
};

using ComplementaryRoll = Complementary<RollAxis>;
using ComplementaryPitch = Complementary<PitchAxis>;
using ComplementaryYaw = Complementary<YawAxis>;

}  // namespace

GNC_PLUGIN(ComplementaryRoll)
GNC_PLUGIN(ComplementaryPitch)
GNC_PLUGIN(ComplementaryYaw)
