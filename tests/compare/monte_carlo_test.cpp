// Seeds and dispersion draws: reproducible, bounded, and the same for every variant.
#include <doctest/doctest.h>
#include <toml++/toml.h>

#include "common/error.hpp"
#include "compare/monte_carlo.hpp"
#include "sim/vehicle.hpp"

using namespace gnc::compare;

TEST_CASE("compare SplitMix64 gives the reference sequence") {
  // The published generator's first outputs from state 0, so draws are the same everywhere.
  SplitMix64 g(0);
  CHECK(g.next() == 0xe220a8397b1dcdafull);
  CHECK(g.next() == 0x6e789e6aa1b965f4ull);
  CHECK(g.next() == 0x06c45d188009454full);
}

TEST_CASE("compare uniform draws stay within minus one to one and centre on 0") {
  SplitMix64 g(42);
  double sum = 0, low = 1, high = -1;
  constexpr int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double u = g.symmetric();
    sum += u, low = std::min(low, u), high = std::max(high, u);
  }
  CHECK(low >= -1.0);
  CHECK(high < 1.0);
  CHECK(low < -0.999);  // the whole interval is reached
  CHECK(high > 0.999);
  // Mean of n uniforms on [-1, 1): standard error 1/sqrt(3 n) = 0.0018; 5 sigma.
  CHECK(std::abs(sum / n) < 0.01);
}

TEST_CASE("compare draws depend on the seed alone") {
  const Dispersion d{0.10, 0.05, 0.05, {0.05, 0.05, 0}};
  const Draw a = draw(d, 7), b = draw(d, 7), c = draw(d, 8);
  CHECK(a.mass_factor == b.mass_factor);
  CHECK(a.motor_strength_factor == b.motor_strength_factor);
  CHECK(a.initial_offset_m == b.initial_offset_m);
  CHECK(a.mass_factor != c.mass_factor);
  CHECK(std::abs(a.mass_factor - 1) <= 0.10);
  for (double f : a.motor_strength_factor) CHECK(std::abs(f - 1) <= 0.05);
  CHECK(std::abs(a.initial_offset_m[0]) <= 0.05);
  CHECK(a.initial_offset_m[2] == 0);
}

TEST_CASE("compare gives each dispersed quantity its own stream") {
  // Adding a dispersion must not change the draws of the others.
  const Draw mass_only = draw(Dispersion{0.10, 0, 0, {}}, 3);
  const Draw all = draw(Dispersion{0.10, 0.2, 0.05, {0.1, 0.1, 0.1}}, 3);
  CHECK(mass_only.mass_factor == all.mass_factor);
  CHECK(mass_only.inertia_factor == std::array<double, 3>{1, 1, 1});
}

TEST_CASE("compare applies a seed's draw and the seed to the scenario") {
  gnc::scenario::Scenario base;
  base.vehicle = gnc::sim::thesis_quad();
  const Dispersion d{0.10, 0.10, 0.05, {0.05, 0.05, 0}};
  const gnc::scenario::Scenario sc = for_seed(base, d, 5);
  const Draw expected = draw(d, 5);
  CHECK(sc.simulation.seed == 5);
  CHECK(sc.vehicle.mass_kg == doctest::Approx(0.588 * expected.mass_factor));  // thesis mass
  for (int i = 0; i < 3; ++i)
    CHECK(sc.vehicle.inertia_kg_m2(i, i) ==
          doctest::Approx(base.vehicle.inertia_kg_m2(i, i) * expected.inertia_factor[i]));
  for (int i = 0; i < 4; ++i)
    CHECK(sc.vehicle.max_thrust_N[i] ==
          doctest::Approx(base.vehicle.max_thrust_N[i] * expected.motor_strength_factor[i]));
  CHECK(sc.initial_state[gnc::sim::X] == expected.initial_offset_m[0]);
  CHECK(for_seed(base, Dispersion{}, 5).vehicle.mass_kg == base.vehicle.mass_kg);
  // The flight computer keeps the nominal vehicle; only the plant is drawn.
  REQUIRE(sc.nominal_vehicle.has_value());
  CHECK(sc.known_vehicle().mass_kg == base.vehicle.mass_kg);
  CHECK(sc.known_vehicle().max_thrust_N == base.vehicle.max_thrust_N);
  CHECK_FALSE(for_seed(base, Dispersion{}, 5).nominal_vehicle.has_value());
}

namespace {
std::optional<MonteCarlo> read(std::string_view text) {
  return read_monte_carlo(toml::parse(text, std::string_view("mc.toml")), "mc.toml");
}
}  // namespace

TEST_CASE("compare reads seeds as a count or a list") {
  CHECK_FALSE(read("name = 'x'\n"));
  CHECK(read("[monte_carlo]\nseeds = 3\n")->seeds == std::vector<uint64_t>{1, 2, 3});
  CHECK(read("[monte_carlo]\nseed_list = [9, 4]\n")->seeds == std::vector<uint64_t>{9, 4});
  const MonteCarlo mc = *read("[monte_carlo.dispersion]\nmass_rel = 0.1\ninitial_position_m = 0.05\n");
  CHECK(mc.dispersion.mass_rel == 0.1);
  CHECK(mc.dispersion.initial_position_m == std::array<double, 3>{0.05, 0.05, 0.05});
}

TEST_CASE("compare refuses zero seeds and both seed forms and bad dispersions") {
  CHECK_THROWS_WITH_AS(read("[monte_carlo]\nseeds = 0\n"),
                       doctest::Contains("mc.toml:2:9: monte_carlo.seeds: zero seeds"), gnc::Error);
  CHECK_THROWS_WITH_AS(read("[monte_carlo]\nseed_list = []\n"), doctest::Contains("zero seeds"), gnc::Error);
  CHECK_THROWS_WITH_AS(read("[monte_carlo]\nseeds = 2\nseed_list = [1]\n"),
                       doctest::Contains("not both"), gnc::Error);
  CHECK_THROWS_WITH_AS(read("[monte_carlo]\nseed_list = [1, 1]\n"), doctest::Contains("twice"), gnc::Error);
  CHECK_THROWS_WITH_AS(read("[monte_carlo.dispersion]\nmass_rel = 1.0\n"),
                       doctest::Contains("[0, 1)"), gnc::Error);
  CHECK_THROWS_WITH_AS(read("[monte_carlo.dispersion]\nmas_rel = 0.1\n"),
                       doctest::Contains("did you mean 'mass_rel'"), gnc::Error);
}

TEST_CASE("compare refuses a dispersion that could start below the ground or weaken a motor below idle") {
  gnc::scenario::Scenario sc;
  sc.file = "x.toml";
  sc.vehicle = gnc::sim::thesis_quad();  // idle 0.398 N of 2.207 N max
  CHECK_NOTHROW(check_dispersion_fits(Dispersion{0, 0, 0.05, {0.05, 0.05, 0}}, sc));
  CHECK_THROWS_WITH_AS(check_dispersion_fits(Dispersion{0, 0, 0.9, {}}, sc),
                       doctest::Contains("below the idle thrust"), gnc::Error);
  CHECK_THROWS_WITH_AS(check_dispersion_fits(Dispersion{0, 0, 0, {0, 0, 0.01}}, sc),
                       doctest::Contains("below the ground"), gnc::Error);
}
