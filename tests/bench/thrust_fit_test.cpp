// The thrust bench fit: exact profiles come back exactly, the readings above the linear range
// do not bend the fit, the weakest motor sets the ceiling, and data without a line is an error.
#include "bench/thrust_fit.hpp"

#include <doctest/doctest.h>

#include "common/error.hpp"

using namespace gnc::bench;
using doctest::Approx;

namespace {

constexpr double offset_g[4] = {0.4455, -1.6841, -0.7114, 3.1727};  // the thesis's bench (digest 4)
constexpr double grams_per_command[4] = {398.55, 396.23, 410.05, 432.18};

// The thesis procedure: 0 -> 100 % in 5 % steps, `repetitions` times, readings off the line by
// `wobble` grams alternately up and down; above 60 % the motors fall 20 % short of the line.
std::vector<Sample> bench_readings(int repetitions, double wobble) {
  std::vector<Sample> s;
  for (int m = 0; m < 4; ++m)
    for (int r = 0; r < repetitions; ++r)
      for (int pct = 0; pct <= 100; pct += 5) {
        const double c = pct / 100.0;
        double g = grams_per_command[m] * c - offset_g[m] + ((pct / 5 + r) % 2 ? wobble : -wobble);
        if (c > 0.6) g -= 0.2 * grams_per_command[m] * (c - 0.6);
        s.push_back({m + 1, c, g});
      }
  return s;
}

}  // namespace

TEST_CASE("bench: exact readings give back the thesis's profiles and the ceiling at 60 %") {
  const ThrustFit fit = fit_thrust_profiles(bench_readings(4, 0.0));
  for (int m = 0; m < 4; ++m) {
    CAPTURE(m);
    CHECK(fit.motors[m].offset_g == Approx(offset_g[m]).epsilon(1e-9).scale(1));
    CHECK(fit.motors[m].grams_per_command == Approx(grams_per_command[m]).epsilon(1e-12));
    CHECK(fit.motors[m].samples == 4 * 13);  // 0 .. 60 % in 5 % steps: the rest is above the line
    CHECK(fit.motors[m].rms_residual_g < 1e-9);
    CHECK(fit.profile.grams_per_command[m] == float(grams_per_command[m]));
  }
  // The weakest at 60 % is M1: 398.55 * 0.6 - 0.4455 = 238.68 g (M2 239.42, M3 246.74, M4 256.14).
  const double m1_g = grams_per_command[0] * 0.6 - offset_g[0];
  CHECK(fit.weakest_motor == 1);
  CHECK(fit.profile.weakest_max_g == Approx(m1_g).epsilon(1e-6));
  CHECK(fit.profile.idle_command == 0.15f);
  CHECK(fit.motors[3].max_measured_g == Approx(grams_per_command[3] * 0.92 - offset_g[3]));
}

TEST_CASE("bench: readings scattered +-2 g move the fit by a fraction of a gram") {
  const ThrustFit fit = fit_thrust_profiles(bench_readings(5, 2.0), 0.6, 0.12);
  for (int m = 0; m < 4; ++m) {
    CAPTURE(m);
    CHECK(std::abs(fit.motors[m].offset_g - offset_g[m]) < 1.0);
    CHECK(fit.motors[m].grams_per_command == Approx(grams_per_command[m]).epsilon(0.01));
    CHECK(fit.motors[m].rms_residual_g == Approx(2.0).epsilon(0.05));
    CHECK(fit.motors[m].r_squared > 0.999);
  }
  CHECK(fit.profile.idle_command == 0.12f);
}

TEST_CASE("bench: the esc table holds the fit as a scenario's [vehicle.esc]") {
  const std::string toml = esc_toml(fit_thrust_profiles(bench_readings(1, 0.0)), "bench.csv");
  CHECK(toml.find("[vehicle.esc]\noffset_g = [0.4455, -1.6841, -0.7114, 3.1727]\n") != std::string::npos);
  CHECK(toml.find("grams_per_command = [398.55, 396.23, 410.05, 432.18]\n") != std::string::npos);
  CHECK(toml.find("weakest_max_g = 238.684  # M1 at 60 %") != std::string::npos);
}

TEST_CASE("bench: a motor measured at one command only, or whose thrust falls, is an error") {
  std::vector<Sample> s = bench_readings(1, 0.0);
  std::erase_if(s, [](const Sample& x) { return x.motor == 3 && x.command != 0.3; });
  CHECK_THROWS_WITH_AS(fit_thrust_profiles(s),
                       doctest::Contains("motor 3: 1 distinct command(s) up to 60 %: a line needs two"),
                       gnc::Error);
  std::vector<Sample> falling = bench_readings(1, 0.0);
  for (Sample& x : falling)
    if (x.motor == 2) x.thrust_g = 300 - x.thrust_g;
  CHECK_THROWS_WITH_AS(fit_thrust_profiles(falling),
                       doctest::Contains("motor 2: its thrust does not rise with the command"), gnc::Error);
}
