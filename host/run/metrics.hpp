// Per-run metrics (DESIGN.md section 6), accumulated tick by tick without storing the log.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gnclab/plugin_api.h"
#include "sim/vehicle.hpp"

namespace gnc::run {

// One reference step on one position axis: from a reference change until the next (or the end).
// Bands and fractions are of the step's size |to - from|.
struct StepMetrics {
  double at_s = 0;              // when the reference changed
  double from_m = 0, to_m = 0;  // the reference before and after (the first: from the start)
  double overshoot_m = 0;       // beyond the new reference, in the direction of the step
  double rise_time_s = -1;      // from 10 % to 90 % of the step; -1 if 90 % was never reached
  double settling_time_s = -1;  // from the step until the error stays inside the band (5 % of
                                // the step, at least 2 cm) to the step's end; -1 if never
};

// Step-response figures of one position axis, the step figures of its last reference change
// (or of t = 0 when the first reference differs from the initial position).
struct AxisMetrics {
  double rms_error_m = 0;
  double max_error_m = 0;
  double overshoot_m = 0;       // of the last step
  double rise_time_s = -1;      // of the last step
  double settling_time_s = -1;  // of the last step; 0 without a step
  std::vector<StepMetrics> steps;  // every step in time order, the first max_steps of them
};
inline constexpr std::size_t max_steps = 32;  // per axis; a reference that moves every tick is no step train

struct Metrics {
  double flown_s = 0;
  uint32_t flying_ticks = 0;  // ticks after calibration; none: the flight figures are NaN
  double position_rms_error_m = 0;  // 3-D distance to the reference
  double position_max_error_m = 0;
  std::array<AxisMetrics, 3> axis{};  // x, y, z
  double max_roll_deg = 0, max_pitch_deg = 0, max_tilt_deg = 0;
  double thrust_rms_deviation_N = 0;  // from hover trim: the control effort on height
  double moment_rms_N_m = 0;          // Euclidean norm of the moment command (of the motor
                                      // thrusts', for a controller commanding those)
  double time_saturated_s = 0;
  bool crashed = false;
  // Navigation: truth - estimate per state field, for the fields the chain writes.
  uint32_t estimated_fields = 0;  // GNC_STATE_BIT set
  std::array<double, 12> estimation_rms_error{}, estimation_max_error{};
  // Supervisor events (simulation time; -1 = never).
  double recovery_entered_s = -1, recovery_time_s = 0, shutdown_s = -1;
  int recovery_count = 0;
  // The guidance's own mission outcome (ABI 1.1 report_mission), when it reports one.
  bool mission_reported = false;
  uint32_t goals_reached = 0, goal_count = 0;
  double mission_completed_s = -1;  // when it said the mission was complete; -1 = never
};

// The version of metrics.json's layout (`schema_version`, its first member; CHANGELOG.md).
constexpr int metrics_schema_version = 1;

// One named figure for tables and JSON.
struct Figure {
  std::string name;
  double value;
  std::string unit;
};
std::vector<Figure> figures(const Metrics& m);
// A settling time or supervisor event time whose -1 says it never happened (not a time).
bool never_happened(const Figure& figure);

// The "metrics" object of a metrics.json, {name: {"value": v, "unit": u}, ...}, under the JSON
// rule of common/json.hpp; a figure that never happened has the value "never".
nlohmann::ordered_json figures_json(const std::vector<Figure>& figures);
// Back from such an object, each value as figures() gave it ("never" is the -1 sentinel);
// nullopt when a member is not of that shape.
std::optional<std::vector<Figure>> figures_from_json(const nlohmann::ordered_json& metrics);

class MetricsAccumulator {
 public:
  // `estimated_fields`: the state fields the navigation chain writes (their errors are metrics).
  // `vehicle`: its hover thrust, and its arms to turn a controller's motor thrusts into the
  // moment they command.
  MetricsAccumulator(const gnc_state& initial_truth, const sim::Vehicle& vehicle,
                     uint32_t estimated_fields);
  // One flight tick; `period_s` is the time this tick stands for (the flight period).
  void add(double time_s, double period_s, const gnc_state& truth, const gnc_state& estimate,
           const gnc_state& reference, const gnc_command& command, bool saturated,
           int supervisor_mode);
  Metrics finish(double flown_s, bool crashed) const;

 private:
  struct AxisTracker {
    StepMetrics step;
    double last_outside_s = -1;  // last tick outside the band, -1 = none since the step
    double last_tick_s = 0;      // the step's last tick so far
    double rise_start_s = -1;    // first tick past 10 % of the step
    double sum_sq = 0, max_abs = 0;
    bool has_step = false;
    std::array<StepMetrics, max_steps> done{};  // the steps before this one (no allocation)
    std::size_t done_count = 0;
  };
  static StepMetrics finished(const AxisTracker& a);
  std::array<AxisTracker, 3> axes_{};
  std::array<double, 3> previous_reference_{};
  const sim::Vehicle& vehicle_;
  std::array<double, 12> sum_sq_estimation_{};
  int previous_mode_ = -1;
  double time_ = 0, sum_sq_position_ = 0, sum_sq_thrust_ = 0, sum_sq_moment_ = 0;
  double last_time_s_ = 0;
  Metrics m_;
};

}  // namespace gnc::run
