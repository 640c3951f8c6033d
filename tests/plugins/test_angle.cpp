// The angle helpers of plugins/lib on their own.
#include <doctest/doctest.h>

#include <cmath>

#include "lib/angle.hpp"

using gnc::lib::pi;
using gnc::lib::wrap_pi;

TEST_CASE("plugins/angle: wrap_pi maps onto the half-open interval from minus pi to pi") {
  CHECK(wrap_pi(pi) == pi);
  CHECK(wrap_pi(-pi) == pi);
  CHECK(wrap_pi(1.0f) == 1.0f);  // inside the range: untouched, bit for bit
  CHECK(wrap_pi(std::nextafter(-pi, 0.0f)) == std::nextafter(-pi, 0.0f));
  CHECK(std::signbit(wrap_pi(-0.0f)));
  CHECK(wrap_pi(1.5f * pi) == doctest::Approx(-0.5f * pi));
  CHECK(wrap_pi(-1.5f * pi) == doctest::Approx(0.5f * pi));
  CHECK(wrap_pi(std::nextafter(pi, 4.0f)) == doctest::Approx(-pi));
}

TEST_CASE("plugins/angle: wrap_pi equals remainder()'s wrap bit for bit, inside the range too") {
  // The angles inside skip remainder(): it would have returned them unchanged.
  for (int k = -40000; k <= 40000; ++k) {
    const float angle_rad = float(k) * (4.0f * pi / 40000.0f);  // four turns, either way
    const float wrapped = std::remainder(angle_rad, 2.0f * pi);
    const float expected = wrapped <= -pi ? wrapped + 2.0f * pi : wrapped;
    REQUIRE(wrap_pi(angle_rad) == expected);
    REQUIRE(std::signbit(wrap_pi(angle_rad)) == std::signbit(expected));
  }
}
