// The gain of the complementary filters in the two forms the thesis states it (digest
// section 6): a fixed alpha per correction (flight code: 0.99 roll/pitch, 0.95 yaw) or a
// cut-off omega_c (Sim 2/3: 2.43 rad/s roll/pitch, 1.2 rad/s yaw) turned into alpha for the
// interval each correction covers.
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

// The gain of one angle's corrections: one instance per corrected angle, because each keeps
// the time since its own previous correction (roll and pitch can differ: pitched 90 deg the
// accelerometer defines pitch, not roll).
class ComplementaryGain {
 public:
  ComplementaryGain() = default;
  ComplementaryGain(const gnc::Params& params, const char* alpha_name, const char* omega_c_name)
      : from_cutoff_(std::strcmp(params.string("gain_form"), "omega_c") == 0),
        alpha_(float(params.real(alpha_name))),
        omega_c_rad_s_(float(params.real(omega_c_name))) {}

  // Every step, with its dt: the time the gyro integral alone has carried the angle.
  void elapse(float dt_s) { since_correction_s_ += dt_s; }

  // The gyro integral's weight a in a correction now; the next interval starts here.
  float take_correction() {
    const float interval_s = since_correction_s_;
    since_correction_s_ = 0.0f;
    return from_cutoff_ ? lib::nav::alpha_from_cutoff(omega_c_rad_s_, interval_s) : alpha_;
  }

  void reset() { since_correction_s_ = 0.0f; }

 private:
  bool from_cutoff_ = false;
  float alpha_ = 1.0f;
  float omega_c_rad_s_ = 0.0f;
  float since_correction_s_ = 0.0f;
};

}  // namespace gnc::estimators
