// The correction of the complementary filters' gyro integral by an absolute angle, with the
// gain in the two forms the thesis states it (digest section 6): a fixed alpha per correction
// (flight code: 0.99 roll/pitch, 0.95 yaw) or a cut-off omega_c (Sim 2/3: 2.43 rad/s
// roll/pitch, 1.2 rad/s yaw) turned into alpha for the interval each correction covers.
//
// An absolute angle corrects the gyro integral only on a new sample, so with a sensor slower
// than the flight loop (magnetometer at 40 Hz, flight at 119 Hz) one correction covers several
// ticks. alpha from the tick's dt would shrink the cut-off by sensor rate / flight rate; alpha
// from the time since that angle's previous correction keeps omega_c at any sensor rate. The
// alpha form stays a weight per new sample, as on the thesis's board, where the IMU ran at the
// flight rate.
#pragma once

#include <cstring>

#include "gnclab/plugin.hpp"
#include "lib/nav/attitude.hpp"

namespace gnc::estimators {

inline constexpr gnc_param_spec gain_form = gnc::string(
    "gain_form", "alpha", "alpha|omega_c",
    "complementary gain: a weight alpha per new absolute sample, or a cut-off omega_c with "
    "alpha = 1/(1 + omega_c dt), dt the time since the previous new sample");

constexpr gnc_param_spec alpha(const char* name, double default_value, const char* help) {
  return gnc::real(name, default_value, "", 0.0, 1.0, help);
}

constexpr gnc_param_spec omega_c(const char* name, double default_value, const char* help) {
  return gnc::real(name, default_value, "rad/s", 0.0, 1e4, help);
}

inline constexpr gnc_param_spec declination = gnc::real(
    "declination_rad", 0.0, "rad", -gnc::lib::pi, gnc::lib::pi,
    "horizontal Earth field direction from inertial x towards y: atan2(east, north) of the field");

// One angle's correction of the gyro integral by its absolute reading, one instance per
// corrected angle: each keeps the time since its own previous correction (roll and pitch can
// differ: pitched 90 deg the accelerometer defines pitch, not roll) and whether it has had one.
//
// The first correction after init or reset sets the angle to the reading instead of blending
// it in, as the low-pass filters take their first reading (lib/nav/first_order.hpp): the
// angle started from an arbitrary 0, and blended from there a vehicle standing at a yaw of
// 179 deg would start flight believing 0. The gyro integral before that first reading stands.
class ComplementaryCorrection {
 public:
  ComplementaryCorrection() = default;
  ComplementaryCorrection(const gnc::Params& params, const char* alpha_name,
                          const char* omega_c_name)
      : from_cutoff_(std::strcmp(params.string("gain_form"), "omega_c") == 0),
        alpha_(float(params.real(alpha_name))),
        omega_c_rad_s_(float(params.real(omega_c_name))) {}

  // Every step, with its dt: the time the gyro integral alone has carried the angle.
  void elapse(float dt_s) { since_correction_s_ += dt_s; }

  // The angle after a new absolute sample; the next interval starts here.
  float correct(float predicted_rad, float absolute_rad) {
    const float interval_s = since_correction_s_;
    since_correction_s_ = 0.0f;
    if (!initialised_) {
      initialised_ = true;
      return lib::wrap_pi(absolute_rad);
    }
    const float a =
        from_cutoff_ ? lib::nav::alpha_from_cutoff(omega_c_rad_s_, interval_s) : alpha_;
    return lib::nav::complementary_blend(predicted_rad, absolute_rad, a);
  }

  void reset() {
    since_correction_s_ = 0.0f;
    initialised_ = false;
  }

 private:
  bool from_cutoff_ = false;
  float alpha_ = 1.0f;
  float omega_c_rad_s_ = 0.0f;
  float since_correction_s_ = 0.0f;
  bool initialised_ = false;
};

}  // namespace gnc::estimators
