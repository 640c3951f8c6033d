// go_to_point, setpoint_schedule and waypoint through their C descriptors.
#include <algorithm>
#include <vector>

#include "harness.hpp"

using namespace gnc::test;
using doctest::Approx;

namespace {

// Every field except the ones listed is 0.
void check_zero_except(const gnc_state& r, std::initializer_list<int> set) {
  const float* groups[] = {r.pos_I_m, r.euler_rad, r.vel_I_m_s, r.omega_B_rad_s};
  for (int i = 0; i < GNC_STATE_COUNT; ++i) {
    if (std::find(set.begin(), set.end(), i) != set.end()) continue;
    INFO("state field " << i);
    CHECK(groups[i / 3][i % 3] == 0.0f);
  }
}

gnc_state at(float x, float y, float z) {
  gnc_state s{};
  s.pos_I_m[0] = x;
  s.pos_I_m[1] = y;
  s.pos_I_m[2] = z;
  return s;
}

}  // namespace

// ---- go_to_point ----------------------------------------------------------------------------

TEST_CASE("plugins/go_to_point: the reference is the set point and yaw, all else zero") {
  Instance g(gnc_plugin_descriptor_GoToPoint);
  REQUIRE(g.ok());
  const gnc_state r = g.guide(0.0f, at(3.0f, 4.0f, 0.0f));
  CHECK(r.pos_I_m[0] == 0.0f);
  CHECK(r.pos_I_m[1] == 0.0f);
  CHECK(r.pos_I_m[2] == -1.0f);  // default: 1 m up, z down
  check_zero_except(r, {GNC_STATE_Z});

  ParamValues p(gnc_plugin_descriptor_GoToPoint);
  p.set("position_m", {1.0, -2.0, -3.0}).set("yaw_rad", 0.5);
  Instance moved(gnc_plugin_descriptor_GoToPoint, p);
  const gnc_state m = moved.guide(10.0f, at(0.0f, 0.0f, 0.0f));
  CHECK(m.pos_I_m[0] == 1.0f);
  CHECK(m.pos_I_m[1] == -2.0f);
  CHECK(m.pos_I_m[2] == -3.0f);
  CHECK(m.euler_rad[2] == 0.5f);
  check_zero_except(m, {GNC_STATE_X, GNC_STATE_Y, GNC_STATE_Z, GNC_STATE_PSI});
}

// ---- setpoint_schedule ----------------------------------------------------------------------

TEST_CASE("plugins/setpoint_schedule: the default is the Sim 1 pitch pulses at 1 m up") {
  Instance g(gnc_plugin_descriptor_SetpointSchedule);
  REQUIRE(g.ok());
  const gnc_state hover = at(0.0f, 0.0f, -1.0f);
  const struct {
    float t, theta_deg;
  } expected[] = {{0.0f, 0.0f},   {19.99f, 0.0f}, {20.0f, 5.0f},   {21.99f, 5.0f},
                  {22.0f, 0.0f},  {26.99f, 0.0f}, {27.0f, -5.0f},  {28.99f, -5.0f},
                  {29.0f, 0.0f},  {60.0f, 0.0f}};
  for (const auto& e : expected) {
    INFO("t = " << e.t);
    const gnc_state r = g.guide(e.t, hover);
    CHECK(r.euler_rad[1] == Approx(e.theta_deg * deg));
    CHECK(r.pos_I_m[2] == -1.0f);
    check_zero_except(r, {GNC_STATE_Z, GNC_STATE_THETA});
  }
}

TEST_CASE("plugins/setpoint_schedule: later rows win where windows overlap") {
  ParamValues p(gnc_plugin_descriptor_SetpointSchedule);
  // Validation-style: y = 1 from 15 s, overridden by y = 2 from 20 s to 25 s.
  p.set_matrix("schedule", {15.0, 35.0, 1.0, 1.0,
                            20.0, 25.0, 1.0, 2.0}, 2, 4);
  Instance g(gnc_plugin_descriptor_SetpointSchedule, p);
  REQUIRE(g.ok());
  const gnc_state s = at(0.0f, 0.0f, -1.0f);
  CHECK(g.guide(10.0f, s).pos_I_m[1] == 0.0f);
  CHECK(g.guide(16.0f, s).pos_I_m[1] == 1.0f);
  CHECK(g.guide(21.0f, s).pos_I_m[1] == 2.0f);
  CHECK(g.guide(30.0f, s).pos_I_m[1] == 1.0f);
  CHECK(g.guide(35.0f, s).pos_I_m[1] == 0.0f);
}

TEST_CASE("plugins/setpoint_schedule: invalid rows fail init naming the row") {
  auto error_for = [](std::vector<double> rows) {
    ParamValues p(gnc_plugin_descriptor_SetpointSchedule);
    const uint32_t count = uint32_t(rows.size() / 4);
    p.set_matrix("schedule", std::move(rows), count, 4);
    Instance g(gnc_plugin_descriptor_SetpointSchedule, p);
    CHECK(g.init_status == GNC_FAILED);
    return g.error;
  };
  const std::string field = error_for({0.0, 1.0, 4.0, 0.1, 2.0, 3.0, 12.0, 0.1});
  CHECK(field.find("row 2") != std::string::npos);
  CHECK(field.find("field 12") != std::string::npos);
  CHECK(error_for({0.0, 1.0, -1.0, 0.0}).find("field -1") != std::string::npos);
  CHECK(error_for({0.0, 1.0, 2.5, 0.0}).find("field 2.5") != std::string::npos);
  const std::string order = error_for({5.0, 5.0, 4.0, 0.1});
  CHECK(order.find("row 1") != std::string::npos);
  CHECK(order.find("end_s") != std::string::npos);
  CHECK(error_for(std::vector<double>(33 * 4, 0.0)).find("at most 32") != std::string::npos);
}

// ---- waypoint -------------------------------------------------------------------------------

namespace {

// Keeps the vehicle at `where` for the 50 ms ticks from `tick` up to (excluding) `until_s`;
// returns the last reference. The dwell ends on the first tick at least dwell_s after entry,
// so checks stay a tick clear of the exact boundary (float time).
constexpr float tick_s = 0.05f;
gnc_state hold(Instance& g, const gnc_state& where, int& tick, float until_s) {
  gnc_state r{};
  for (; float(tick) * tick_s < until_s - 1e-3f; ++tick)
    r = g.guide(float(tick) * tick_s, where, tick_s);
  return r;
}

float waypoint_index(const Instance& g) {
  return g.host.signal_values.at(size_t(g.host.handle("waypoint_index")));
}

}  // namespace

TEST_CASE("plugins/waypoint: advances only after dwelling 2 s within 0.1 m") {
  Instance g(gnc_plugin_descriptor_Waypoint);
  REQUIRE(g.ok());
  REQUIRE(g.host.handle("waypoint_index") == 0);  // declared at init
  int t = 0;
  const gnc_state first = at(0.0f, 0.0f, -1.0f);
  gnc_state r = hold(g, first, t, 1.95f);  // inside since t = 0, last tick at 1.9 s
  CHECK(r.pos_I_m[0] == 0.0f);
  CHECK(r.pos_I_m[2] == -1.0f);
  CHECK(waypoint_index(g) == 0.0f);
  r = hold(g, first, t, 2.1f);  // last tick at 2.05 s: the 2 s dwell is complete
  CHECK(r.pos_I_m[0] == 1.0f);   // second thesis waypoint (1, 0, -1)
  CHECK(r.pos_I_m[1] == 0.0f);
  CHECK(waypoint_index(g) == 1.0f);
  check_zero_except(r, {GNC_STATE_X, GNC_STATE_Z});
}

TEST_CASE("plugins/waypoint: leaving the neighbourhood restarts the dwell") {
  Instance g(gnc_plugin_descriptor_Waypoint);
  int t = 0;
  // 0.09 m off: inside (0.0081 <= 0.01 m^2); 0.11 m off: outside.
  const gnc_state inside = at(0.09f, 0.0f, -1.0f), outside = at(0.0f, 0.11f, -1.0f);
  hold(g, inside, t, 1.5f);
  hold(g, outside, t, 1.6f);
  hold(g, inside, t, 3.5f);  // 3.45 s since the first entry but only 1.85 s since the last
  CHECK(waypoint_index(g) == 0.0f);
  hold(g, inside, t, 3.7f);  // 2.05 s after re-entering at 1.6 s
  CHECK(waypoint_index(g) == 1.0f);
}

TEST_CASE("plugins/waypoint: at the end, hold keeps the last point, cycle returns to the first") {
  for (const char* at_end : {"hold", "cycle"}) {
    INFO("at_end = " << std::string(at_end));
    ParamValues p(gnc_plugin_descriptor_Waypoint);
    // The thesis's cyclic example: (0,0,1) (1,0,1) (0,0,1) up; z down. Dwell shortened.
    p.set_matrix("waypoints_m", {0.0, 0.0, -1.0, 1.0, 0.0, -1.0, 0.0, 0.0, -1.0}, 3, 3)
        .set("dwell_s", 0.5)
        .set("at_end", at_end);
    Instance g(gnc_plugin_descriptor_Waypoint, p);
    REQUIRE(g.ok());
    int t = 0;
    const gnc_state origin = at(0.0f, 0.0f, -1.0f), ahead = at(1.0f, 0.0f, -1.0f);
    hold(g, origin, t, 0.6f);  // last tick 0.55 s
    CHECK(waypoint_index(g) == 1.0f);
    hold(g, ahead, t, 1.2f);  // entered at 0.6 s, last tick 1.15 s
    CHECK(waypoint_index(g) == 2.0f);  // the last point, at the origin again
    const gnc_state r = hold(g, origin, t, 10.0f);
    const bool cycle = std::string(at_end) == "cycle";
    // After cycling, the vehicle is inside waypoint 0 (the origin) too and moves on to 1.
    CHECK(waypoint_index(g) == (cycle ? 1.0f : 2.0f));
    CHECK(r.pos_I_m[0] == (cycle ? 1.0f : 0.0f));
    // The mission as the host hears it (ABI 1.1 report_mission): once at the start, then on
    // each waypoint reached; a hold mission completes with its last waypoint, a cycle never.
    const auto& m = g.host.missions;
    REQUIRE(m.size() >= 4);
    CHECK((m[0].reached == 0 && m[0].total == 3 && !m[0].complete));
    CHECK((m[1].reached == 1 && m[2].reached == 2));
    CHECK(m[3].reached == 3);
    CHECK(m.back().complete == !cycle);
    if (!cycle) CHECK(m.size() == 4);  // nothing more to report once it is complete
  }
}

TEST_CASE("plugins/waypoint: reset goes back to the first waypoint and restarts the dwell") {
  ParamValues p(gnc_plugin_descriptor_Waypoint);
  p.set("yaw_rad", 0.3);
  Instance g(gnc_plugin_descriptor_Waypoint, p);
  int t = 0;
  const gnc_state first = at(0.0f, 0.0f, -1.0f);
  hold(g, first, t, 2.1f);
  REQUIRE(waypoint_index(g) == 1.0f);
  hold(g, at(1.0f, 0.0f, -1.0f), t, 3.0f);  // half-way through the second dwell
  g.reset();
  t = 0;
  gnc_state r = g.guide(0.0f, at(1.0f, 0.0f, -1.0f), tick_s);
  ++t;
  CHECK(waypoint_index(g) == 0.0f);
  CHECK(r.pos_I_m[0] == 0.0f);
  CHECK(r.euler_rad[2] == 0.3f);
  r = hold(g, first, t, 1.95f);  // a fresh dwell: not yet
  CHECK(waypoint_index(g) == 0.0f);
}

TEST_CASE("plugins/go_to_point and setpoint_schedule: reset repeats the run after init") {
  for (const gnc_plugin_descriptor* d :
       {&gnc_plugin_descriptor_GoToPoint, &gnc_plugin_descriptor_SetpointSchedule}) {
    INFO(std::string(d->id));
    Instance g(*d);
    std::vector<gnc_state> first;
    for (float t : {0.0f, 20.5f, 27.5f, 40.0f}) first.push_back(g.guide(t, at(1.0f, 1.0f, 0.0f)));
    g.reset();
    size_t i = 0;
    for (float t : {0.0f, 20.5f, 27.5f, 40.0f}) {
      const gnc_state again = g.guide(t, at(1.0f, 1.0f, 0.0f));
      CHECK(std::memcmp(&first[i++], &again, sizeof again) == 0);
    }
  }
}
