// The thrust bench (digest section 8): from bench measurements of each motor's thrust against
// its ESC command, the per-motor thrust profile the firmware flies with (core/esc.hpp),
//   grams = b * command - a   on the linear range 0 .. linear_top of the command,
// and the weakest motor's thrust at the top of that range, the ceiling of every request.
// Pure computation; host/cli/bench_command.cpp reads the CSV and writes [vehicle.esc].
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/esc.hpp"

namespace gnc::bench {

struct Sample {
  int motor;        // 1..4
  double command;   // ESC command, 0..1 (1 = 100 %)
  double thrust_g;  // measured thrust, grams
};

struct MotorFit {
  double offset_g = 0;           // a
  double grams_per_command = 0;  // b
  double rms_residual_g = 0;     // of the samples in the linear range
  double r_squared = 0;
  int samples = 0;               // in the linear range
  double max_measured_g = 0;     // mean thrust at the motor's highest command
};

struct ThrustFit {
  std::array<MotorFit, 4> motors;
  double linear_top = 0.6;  // the command up to which the fit holds
  flight::EscProfile profile;
  int weakest_motor = 1;    // whose thrust at linear_top is the profile's weakest_max_g
};

// Least squares per motor over the samples with command <= linear_top. Throws gnc::Error for a
// motor with fewer than two distinct commands in that range (no line through it) or a profile
// whose thrust does not rise with the command.
ThrustFit fit_thrust_profiles(const std::vector<Sample>& samples, double linear_top = 0.6,
                              double idle_command = 0.15);

// [vehicle.esc] for a scenario, with the fit's figures as comments.
std::string esc_toml(const ThrustFit& fit, const std::string& source);

}  // namespace gnc::bench
