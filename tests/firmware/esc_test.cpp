// ESC thrust profiles: the bench fits of digest section 4, saturation and the weakest motor.
#include <doctest/doctest.h>

#include "core/esc.hpp"

using namespace gnc::flight;

namespace {
constexpr float newton_per_gram = 9.80665e-3f;  // the bench measured grams-force
}

TEST_CASE("firmware ESC: each motor's command follows its bench fit (grams + a) / b") {
  // 147 gf per motor: hover of the 0.588 kg quad shared by four motors.
  const float thrust_N[4] = {147 * newton_per_gram, 147 * newton_per_gram, 147 * newton_per_gram,
                             147 * newton_per_gram};
  const EscOutput out = esc_output(thesis_esc_profile, thrust_N, true);
  const float expected[4] = {(147 + 0.4455f) / 398.55f, (147 - 1.6841f) / 396.23f,
                             (147 - 0.7114f) / 410.05f, (147 + 3.1727f) / 432.18f};
  for (int i = 0; i < 4; ++i) {
    CHECK(out.command[i] == doctest::Approx(expected[i]).epsilon(1e-5));
    CHECK(out.pulse_us[i] == doctest::Approx(1000 + 1000 * expected[i]).epsilon(1e-6));
  }
  CHECK(!out.clipped);
}

TEST_CASE("firmware ESC: a request above the weakest motor's 230 gf is clipped to it") {
  const float thrust_N[4] = {400 * newton_per_gram, 230 * newton_per_gram, 100 * newton_per_gram,
                             100 * newton_per_gram};
  const EscOutput out = esc_output(thesis_esc_profile, thrust_N, true);
  CHECK(out.command[0] == doctest::Approx((230 + 0.4455f) / 398.55f).epsilon(1e-5));
  CHECK(out.command[1] == doctest::Approx((230 - 1.6841f) / 396.23f).epsilon(1e-5));
  CHECK(out.clipped);
}

TEST_CASE("firmware ESC: armed commands saturate between idle 15 % and 100 %") {
  EscProfile strong = thesis_esc_profile;
  strong.weakest_max_g = 1000;  // let a request reach past 100 %
  const float thrust_N[4] = {0, 2 * newton_per_gram, 900 * newton_per_gram, -1};
  const EscOutput out = esc_output(strong, thrust_N, true);
  CHECK(out.command[0] == 0.15f);
  CHECK(out.command[1] == 0.15f);  // (2 - 1.68) / 396 is far below idle
  CHECK(out.command[2] == 1.0f);
  CHECK(out.pulse_us[2] == 2000.0f);
  CHECK(out.command[3] == 0.15f);
  CHECK(out.pulse_us[0] == doctest::Approx(1150.0f));
  CHECK(out.clipped);
}

TEST_CASE("firmware ESC: disarmed motors all get the 1000 us stop pulse") {
  const float thrust_N[4] = {1, 1, 1, 1};
  const EscOutput out = esc_output(thesis_esc_profile, thrust_N, false);
  for (float p : out.pulse_us) CHECK(p == esc_pulse_off_us);
  for (float c : out.command) CHECK(c == 0.0f);
}
