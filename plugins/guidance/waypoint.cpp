// gnclab.waypoint: flies a list of waypoints, advancing once the vehicle has stayed inside the
// current waypoint's neighbourhood for the dwell time (thesis sim: squared distance <= 0.01 m^2
// for 2 s). Publishes the current (0-based) index as the debug signal `waypoint_index`.
#include <cstring>

#include "gnclab/plugin.hpp"
#include "lib/angle.hpp"

namespace {

// Thesis waypoints, "1 m up" (z down).
constexpr double default_waypoints_m[] = {
    0.0, 0.0, -1.0,
    1.0, 0.0, -1.0,
    1.0, 1.0, -1.0,
    0.0, 0.0, -1.0,
};

class Waypoint {
 public:
  static constexpr gnc::Info info{"gnclab.waypoint", gnc::Kind::guidance, "Waypoints", "1.0.0",
                                  "Advances through waypoints after a dwell inside each"};
  static constexpr gnc_param_spec params[] = {
      gnc::matrix("waypoints_m", default_waypoints_m, 4, 0, 3, "m", -1e4, 1e4,
                  "rows [x, y, z] in the inertial frame, z down, flown in order"),
      gnc::real("radius_m", 0.1, "m", 0.0, 100.0,
                "a waypoint is reached within this distance of it"),
      gnc::real("dwell_s", 2.0, "s", 0.0, 3600.0,
                "time to stay within radius_m, without leaving, before advancing"),
      gnc::string("at_end", "hold", "hold|cycle",
                  "after the last waypoint: hold it, or cycle back to the first"),
      gnc::real("yaw_rad", 0.0, "rad", -gnc::lib::pi, gnc::lib::pi, "yaw set point"),
  };

  // Instance memory is fixed (firmware places it statically), hence a bounded list.
  static constexpr unsigned max_waypoints = 64;

  gnc_status init(const gnc::Init& in) {
    const gnc::Params& p = in.params;
    const gnc::Array waypoints = p.array("waypoints_m");
    if (waypoints.rows == 0) return in.fail("waypoints_m needs at least one waypoint");
    if (waypoints.rows > max_waypoints)
      return in.fail("waypoints_m has %u rows; at most %u are supported", waypoints.rows,
                     max_waypoints);
    count_ = waypoints.rows;
    for (unsigned w = 0; w < count_; ++w)
      for (unsigned i = 0; i < 3; ++i) waypoints_[w][i] = float(waypoints(w, i));
    const float radius_m = float(p.real("radius_m"));
    radius_squared_m2_ = radius_m * radius_m;
    dwell_s_ = float(p.real("dwell_s"));
    cycle_ = std::strcmp(p.string("at_end"), "cycle") == 0;
    yaw_rad_ = float(p.real("yaw_rad"));
    index_signal_ = in.host.signal("waypoint_index", "");
    host_ = in.host;
    reset();
    return GNC_OK;
  }

  void reset() {
    index_ = 0;
    inside_ = false;
    entered_s_ = 0.0f;
    reached_ = 0;
    complete_ = false;
    reported_ = false;
  }

  gnc_status step(const gnc_context& context, const gnc_state& state, gnc_state& reference) {
    const bool last = index_ + 1 == count_;
    if (!complete_) {
      float distance_squared = 0.0f;
      for (unsigned i = 0; i < 3; ++i) {
        const float d = state.pos_I_m[i] - waypoints_[index_][i];
        distance_squared += d * d;
      }
      if (distance_squared > radius_squared_m2_) {
        inside_ = false;
      } else if (!inside_) {
        inside_ = true;
        entered_s_ = context.time_s;
      }
      if (inside_ && context.time_s - entered_s_ >= dwell_s_) {
        // Reached: its dwell is over. The last one of a "hold" mission completes it and is held.
        reached_ = cycle_ ? (reached_ + 1 < count_ ? reached_ + 1 : count_) : index_ + 1;
        complete_ = last && !cycle_;
        if (!complete_) index_ = last ? 0 : index_ + 1;
        inside_ = false;  // the next waypoint's dwell starts when it is reached
        reported_ = false;
      }
    }
    if (!reported_) {
      host_.report_mission(reached_, count_, complete_);
      reported_ = true;
    }
    index_signal_.set(float(index_));
    reference = {};
    for (unsigned i = 0; i < 3; ++i) reference.pos_I_m[i] = waypoints_[index_][i];
    reference.euler_rad[2] = yaw_rad_;
    return GNC_OK;
  }

 private:
  float waypoints_[max_waypoints][3]{};
  unsigned count_ = 0;
  float radius_squared_m2_ = 0.0f;
  float dwell_s_ = 0.0f;
  bool cycle_ = false;
  float yaw_rad_ = 0.0f;
  gnc::Signal index_signal_;
  gnc::Host host_{nullptr};
  unsigned reached_ = 0;   // waypoints whose dwell is over (a cycle counts each once)
  bool complete_ = false;  // the last waypoint of a "hold" mission reached
  bool reported_ = false;  // the host has the current progress
  unsigned index_ = 0;
  bool inside_ = false;
  float entered_s_ = 0.0f;  // time_s of the tick the vehicle entered the current neighbourhood
};

}  // namespace

GNC_PLUGIN(Waypoint)
