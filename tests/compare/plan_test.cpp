// Loading a compare: variants from [[variant]] tables and from files, shared Monte Carlo.
#include <doctest/doctest.h>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "common/error.hpp"
#include "compare/plan.hpp"
#include "run/simulation.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using namespace gnc::compare;

namespace {

constexpr const char* base = R"(name = "base"
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 1.0
seed = 11
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.go_to_point"
[controller]
plugin = "gnclab.pid_cascaded"
)";

fs::path write(const std::string& name, const std::string& text) {
  const fs::path file = gnc::test::scratch_file(name);
  std::ofstream(file) << text;
  return file;
}

// The plan points into the registry's loaded plugins: it must outlive every plan.
gnc::plugins::Registry& registry() {
  static gnc::plugins::Registry r = [] {
    gnc::plugins::Registry loaded;
    loaded.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
    return loaded;
  }();
  return r;
}

Plan load(const std::vector<fs::path>& files, std::optional<std::vector<uint64_t>> seeds = {}) {
  return load_plan(files, seeds, registry());
}

}  // namespace

TEST_CASE("compare makes one variant per variant table with its overrides") {
  const Plan plan = load({write("variants.toml", std::string(base) + R"(
[[variant]]
name = "cascaded"
[[variant]]
name = "inner light"
[variant.controller]
plugin = "gnclab.pid_inner"
[variant.vehicle]
mass_kg = 0.5
[variant.simulation]
dynamics = "linear"
)")});
  REQUIRE(plan.variants.size() == 2);
  CHECK(plan.variants[0].name == "cascaded");
  CHECK(std::string(plan.variants[0].scenario.controller.plugin->descriptor->id) == "gnclab.pid_cascaded");
  CHECK(plan.variants[1].folder == "inner_light");
  CHECK(std::string(plan.variants[1].scenario.controller.plugin->descriptor->id) == "gnclab.pid_inner");
  CHECK(plan.variants[1].scenario.vehicle.mass_kg == 0.5);
  CHECK(plan.variants[1].scenario.simulation.dynamics == gnc::sim::Model::linear);
  CHECK(plan.variants[0].scenario.vehicle.mass_kg == 0.588);  // the preset: untouched
  CHECK(plan.monte_carlo.seeds == std::vector<uint64_t>{11});  // the scenario's own seed
}

TEST_CASE("compare makes a scenario file without variant tables one variant named by its name") {
  std::string second = base;
  second.replace(second.find("\"base\""), 6, "\"second\"");
  const Plan plan = load({write("one.toml", base), write("two.toml", second + "[monte_carlo]\nseeds = 2\n")});
  REQUIRE(plan.variants.size() == 2);
  CHECK(plan.variants[1].name == "second");
  CHECK(plan.monte_carlo.seeds.size() == 2);  // a file without [monte_carlo] takes the other's
  CHECK_THROWS_WITH_AS(load({write("one.toml", base), write("one_again.toml", base)}),
                       doctest::Contains("two variants are named 'base'"), gnc::Error);
}

TEST_CASE("compare takes seeds from the command line over the scenario") {
  const fs::path file = write("seeds.toml", std::string(base) + "[monte_carlo]\nseeds = 5\n[[variant]]\nname = 'a'\n");
  CHECK(load({file}).monte_carlo.seeds.size() == 5);
  CHECK(load({file}, std::vector<uint64_t>{3, 1}).monte_carlo.seeds == std::vector<uint64_t>{3, 1});
}

TEST_CASE("compare reports an override's error at the override and names the variant") {
  const fs::path file = write("bad_override.toml", std::string(base) + R"([[variant]]
name = "wrong"
[variant.controller]
gains_rol = [1.0, 0.0, 0.1]
)");
  // base has 12 lines: the override's key is on line 16, column 1.
  const std::string at_override = "variant 'wrong': " + file.string() + ":16:1: controller.gains_rol: unknown parameter";
  CHECK_THROWS_WITH_AS(load({file}), doctest::Contains(at_override.c_str()), gnc::Error);
  const fs::path range = write("bad_value.toml", std::string(base) + "[[variant]]\nname = 'w'\n[variant.simulation]\nduration_s = -1\n");
  const std::string at_value = range.string() + ":16:14: simulation.duration_s";
  CHECK_THROWS_WITH_AS(load({range}), doctest::Contains(at_value.c_str()), gnc::Error);
}

TEST_CASE("compare refuses variants without a name or with a shared setting or twice the same name") {
  CHECK_THROWS_WITH_AS(load({write("no_name.toml", std::string(base) + "[[variant]]\n[variant.vehicle]\nmass_kg = 1\n")}),
                       doctest::Contains("variant[0].name: missing required key"), gnc::Error);
  CHECK_THROWS_WITH_AS(load({write("shared.toml", std::string(base) + "[[variant]]\nname = 'a'\n[variant.monte_carlo]\nseeds = 2\n")}),
                       doctest::Contains("variant[0].monte_carlo: applies to every variant"), gnc::Error);
  CHECK_THROWS_WITH_AS(load({write("seed.toml", std::string(base) + "[[variant]]\nname = 'a'\n[variant.simulation]\nseed = 2\n")}),
                       doctest::Contains("variant[0].simulation.seed: the run seeds come from"), gnc::Error);
  CHECK_THROWS_WITH_AS(load({write("twice.toml", std::string(base) + "[[variant]]\nname = 'a'\n[[variant]]\nname = 'a'\n")}),
                       doctest::Contains("two variants are named 'a'"), gnc::Error);
}

TEST_CASE("compare refuses scenario files whose Monte Carlo settings differ") {
  const fs::path a = write("mc_a.toml", std::string(base) + "[monte_carlo]\nseeds = 2\n[[variant]]\nname = 'a'\n");
  const fs::path b = write("mc_b.toml", std::string(base) + "[monte_carlo]\nseeds = 3\n[[variant]]\nname = 'b'\n");
  CHECK_THROWS_WITH_AS(load({a, b}), doctest::Contains("different [monte_carlo] settings"), gnc::Error);
  CHECK(load({a, b}, std::vector<uint64_t>{1}).variants.size() == 2);  // the same seeds given
}

namespace {
// Chosen columns of every tick.
struct ColumnLog final : gnc::run::LogSink {
  explicit ColumnLog(std::vector<std::string> wanted) : names(std::move(wanted)) {}
  std::vector<std::string> names;
  std::vector<std::size_t> index;
  std::vector<std::vector<double>> values;  // [name][tick]
  void begin(const std::vector<gnc::run::Column>& columns) override {
    for (const std::string& name : names) {
      std::size_t i = 0;
      while (columns[i].name != name) ++i;
      index.push_back(i);
    }
    values.resize(names.size());
  }
  void row(const double* row) override {
    for (std::size_t k = 0; k < index.size(); ++k) values[k].push_back(row[index[k]]);
  }
  void end() override {}
};
}  // namespace

TEST_CASE("compare: a dispersed plant flies under a flight computer that knows the nominal vehicle") {
  // Hovering exactly at the set point: the full LQR commands its hover trim m g, from the mass
  // it was told; the heavier plant then sinks.
  const Plan plan = load({write("nominal.toml", R"(name = "nominal"
[vehicle]
preset = "thesis-quad"
[simulation]
duration_s = 0.5
ground = false
[initial]
position_m = [0.0, 0.0, -1.0]
[flight_computer]
calibration_s = 0.0
[guidance]
plugin = "gnclab.go_to_point"
position_m = [0.0, 0.0, -1.0]
[controller]
plugin = "gnclab.lqr_full"
)")});
  const gnc::scenario::Scenario& nominal = plan.variants.front().scenario;
  Dispersion heavier{};
  heavier.mass_rel = 0.10;
  uint64_t seed = 1;
  while (draw(heavier, seed).mass_factor < 1.05) ++seed;  // a seed that draws >= +5 % mass
  const gnc::scenario::Scenario sc = for_seed(nominal, heavier, seed);
  ColumnLog log({"cmd_thrust_N", "z_m"});
  const gnc::run::RunResult r = gnc::run::simulate(sc, &log);
  REQUIRE(r.status == gnc::run::RunStatus::completed);
  const std::vector<double>&thrust_N = log.values[0], &z_m = log.values[1];
  const double nominal_trim_N = nominal.vehicle.mass_kg * nominal.vehicle.gravity_m_s2;
  CHECK(thrust_N.front() == doctest::Approx(nominal_trim_N).epsilon(1e-6));
  CHECK(sc.vehicle.mass_kg > 1.05 * nominal.vehicle.mass_kg);
  CHECK(z_m.back() > -1.0 + 1e-3);                  // sank (z is down) ...
  CHECK(thrust_N.back() > nominal_trim_N + 1e-3);  // ... and the controller pushes back

  // A weakened motor delivers at most its own strength, above which the flight computer, with
  // the nominal limit, still commands it on a hard climb.
  Dispersion weaker{};
  weaker.motor_strength_rel = 0.2;
  seed = 1;
  while (draw(weaker, seed).motor_strength_factor[0] > 0.9) ++seed;
  gnc::scenario::Scenario climb = for_seed(nominal, weaker, seed);
  climb.actuators.saturation = true;
  climb.simulation.duration_s = 2.0;
  climb.guidance.params.front().array = {0.0, 0.0, -30.0};  // position_m: 29 m up
  ColumnLog motors({"motor1_cmd_N", "motor1_N"});
  REQUIRE(gnc::run::simulate(climb, &motors).status == gnc::run::RunStatus::completed);
  const double weak_N = climb.vehicle.max_thrust_N[0];
  CHECK(*std::max_element(motors.values[0].begin(), motors.values[0].end()) > weak_N + 0.05);
  CHECK(*std::max_element(motors.values[1].begin(), motors.values[1].end()) <= weak_N);
}
