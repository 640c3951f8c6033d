// The per-run metrics on hand-made flights: every reference step measured (take-off included),
// the last step under the old names, and a run without a flying tick measured as nothing.
#include <doctest/doctest.h>
#include <cmath>

#include "run/metrics.hpp"
#include "run/simulation.hpp"

using namespace gnc;

namespace {

constexpr double dt_s = 0.01;  // 100 Hz ticks: every time below is a whole number of ticks

gnc_state at_height(double height_m) {
  gnc_state s{};
  s.pos_I_m[2] = float(-height_m);  // z down
  return s;
}

const run::Figure& figure(const std::vector<run::Figure>& figures, const std::string& name) {
  for (const run::Figure& f : figures)
    if (f.name == name) return f;
  FAIL("no figure ", name);
  return figures.front();
}

// A take-off to 1 m that climbs at 1.3 m/s to 1.3 m at t = 1 s, sinks at 0.3 m/s to 1 m at
// t = 2 s and holds, then a step down to 0.5 m at t = 5 s flown exactly. (The crossings below
// fall between ticks, so float heights cannot move them.)
run::Metrics take_off_and_step() {
  const sim::Vehicle vehicle = sim::thesis_quad();
  run::MetricsAccumulator metrics(at_height(0), vehicle, 0);
  const gnc_command hover{GNC_COMMAND_WRENCH, float(vehicle.hover_thrust_N()), {0, 0, 0}, {0, 0, 0, 0}};
  for (int tick = 0; tick <= 800; ++tick) {
    const double t = tick * dt_s;
    const double reference_m = t < 5 ? 1.0 : 0.5;
    const double height_m = t < 1 ? 1.3 * t : t < 2 ? 1.3 - 0.3 * (t - 1) : reference_m;
    metrics.add(t, dt_s, at_height(height_m), at_height(height_m), at_height(reference_m), hover, false, 1);
  }
  return metrics.finish(8, false);
}

}  // namespace

TEST_CASE("metrics measure every reference step on an axis, the take-off first") {
  const run::Metrics m = take_off_and_step();
  const auto& steps = m.axis[2].steps;
  REQUIRE(steps.size() == 2);
  // Take-off: 0 -> 1 m (z -1), peaking at 1.3 m at t = 1 s: 0.3 m beyond the reference.
  CHECK(steps[0].at_s == 0);
  CHECK(steps[0].to_m - steps[0].from_m == doctest::Approx(-1.0).epsilon(1e-6));
  CHECK(steps[0].overshoot_m == doctest::Approx(0.3).epsilon(1e-5));  // float heights: ~1e-7 m
  // 10 % (0.1 m) passed at the tick t = 0.08 s (0.104 m), 90 % at t = 0.70 s (0.91 m).
  CHECK(steps[0].rise_time_s == doctest::Approx(0.70 - 0.08).epsilon(1e-9));
  // Band: 5 % of 1 m = 5 cm; outside while 1.3 - 0.3 (t - 1) > 1.05, i.e. t < 1.833 s: last
  // outside at the tick t = 1.83 s.
  CHECK(steps[0].settling_time_s == doctest::Approx(1.83).epsilon(1e-9));
  // The step down, flown exactly: no overshoot, risen and settled on its first tick.
  CHECK(steps[1].at_s == doctest::Approx(5.0).epsilon(1e-12));
  CHECK(steps[1].overshoot_m == doctest::Approx(0.0).epsilon(1e-6));
  CHECK(steps[1].rise_time_s == 0);
  CHECK(steps[1].settling_time_s == 0);
  // The last step keeps its old names.
  CHECK(m.axis[2].overshoot_m == steps[1].overshoot_m);
  CHECK(m.axis[2].settling_time_s == steps[1].settling_time_s);
  const auto f = run::figures(m);
  CHECK(figure(f, "z_step_1_overshoot").value == steps[0].overshoot_m);
  CHECK(figure(f, "z_step_1_rise_time").value == steps[0].rise_time_s);
  CHECK(figure(f, "z_step_1_settling_time").value == steps[0].settling_time_s);
  CHECK(figure(f, "z_step_2_at").value == steps[1].at_s);
  CHECK(figure(f, "z_overshoot").value == m.axis[2].overshoot_m);
  CHECK(m.axis[0].steps.empty());  // x never moved: no step, no step figures
  for (const run::Figure& fig : f) CHECK(fig.name.rfind("x_step_", 0) != 0);
}

TEST_CASE("metrics say never for a step that never rose or settled") {
  const sim::Vehicle vehicle = sim::thesis_quad();
  run::MetricsAccumulator metrics(at_height(0), vehicle, 0);
  const gnc_command hover{GNC_COMMAND_WRENCH, float(vehicle.hover_thrust_N()), {0, 0, 0}, {0, 0, 0, 0}};
  for (int tick = 0; tick <= 100; ++tick)  // asked for 1 m, stays at 0.5 m
    metrics.add(tick * dt_s, dt_s, at_height(0.5), at_height(0.5), at_height(1), hover, false, 1);
  const run::Metrics m = metrics.finish(1, false);
  REQUIRE(m.axis[2].steps.size() == 1);
  CHECK(m.axis[2].steps[0].rise_time_s == -1);
  CHECK(m.axis[2].steps[0].settling_time_s == -1);
  const auto f = run::figures(m);
  CHECK(run::never_happened(figure(f, "z_step_1_rise_time")));
  CHECK(run::never_happened(figure(f, "z_settling_time")));
}

TEST_CASE("metrics of a run without a flying tick are empty, not zero") {
  const sim::Vehicle vehicle = sim::thesis_quad();
  const run::MetricsAccumulator metrics(at_height(0), vehicle, 0);
  const run::Metrics m = metrics.finish(2, false);
  CHECK(m.flying_ticks == 0);
  const auto f = run::figures(m);
  CHECK(std::isnan(figure(f, "position_rms_error").value));
  CHECK(std::isnan(figure(f, "z_overshoot").value));
  CHECK(std::isnan(figure(f, "moment_rms").value));
  CHECK(figure(f, "flown").value == 2);  // what happened is still said
}

TEST_CASE("metrics keep the first max_steps steps of a reference that moves every tick") {
  const sim::Vehicle vehicle = sim::thesis_quad();
  run::MetricsAccumulator metrics(at_height(0), vehicle, 0);
  const gnc_command hover{GNC_COMMAND_WRENCH, float(vehicle.hover_thrust_N()), {0, 0, 0}, {0, 0, 0, 0}};
  for (int tick = 0; tick < 200; ++tick)
    metrics.add(tick * dt_s, dt_s, at_height(0), at_height(0), at_height(0.01 * (tick + 1)), hover, false, 1);
  const run::Metrics m = metrics.finish(2, false);
  CHECK(m.axis[2].steps.size() == run::max_steps);
  CHECK(m.axis[2].steps.front().at_s == 0);
}

// The scenario loader refuses such a run (calibration_s >= duration_s); handed one anyway (a
// plugin failing on the first tick ends the same way), the simulator says so.
TEST_CASE("a run that ends before its calibration does says it never flew, with empty flight metrics") {
  gnc::plugins::Registry registry;
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  gnc::scenario::Scenario sc =
      gnc::scenario::load_scenario(std::filesystem::path(GNCLAB_SOURCE_DIR) / "scenarios/demo/hover_waypoints.toml", registry);
  REQUIRE(sc.flight.calibration_s == 5.0);  // the demo calibrates for the thesis's 5 s
  sc.simulation.duration_s = 3.0;           // over while it calibrates
  const run::RunResult result = run::simulate(sc, nullptr);
  CHECK(result.metrics.flying_ticks == 0);
  CHECK(result.message.find("no flying tick") != std::string::npos);
  CHECK(std::isnan(figure(run::figures(result.metrics), "position_rms_error").value));
}
