#include "run/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

#include "common/json.hpp"
#include "sim/actuators.hpp"

namespace gnc::run {

namespace {
constexpr double deg_per_rad = 180.0 / std::numbers::pi;
constexpr double min_band_m = 0.02;
constexpr double band_fraction = 0.05;
}  // namespace

// Supervisor modes as firmware/core/supervisor.hpp numbers them.
constexpr int mode_recovery = 2, mode_shutdown = 3;

// Inside [-pi, pi] remainder() would return the angle itself: skip the libm call.
double wrap(double angle_rad) {
  constexpr double pi = std::numbers::pi;
  return std::abs(angle_rad) <= pi ? angle_rad : std::remainder(angle_rad, 2 * pi);
}

MetricsAccumulator::MetricsAccumulator(const gnc_state& initial_truth, const sim::Vehicle& vehicle,
                                       uint32_t estimated_fields)
    : vehicle_(vehicle) {
  for (int i = 0; i < 3; ++i) previous_reference_[i] = initial_truth.pos_I_m[i];
  m_.estimated_fields = estimated_fields;
}

void MetricsAccumulator::add(double time_s, double period_s, const gnc_state& truth,
                             const gnc_state& estimate, const gnc_state& reference,
                             const gnc_command& command, bool saturated, int mode) {
  if (mode == mode_recovery) {
    if (previous_mode_ != mode_recovery) {
      ++m_.recovery_count;
      if (m_.recovery_entered_s < 0) m_.recovery_entered_s = time_s;
    }
    m_.recovery_time_s += period_s;
  }
  if (mode == mode_shutdown && m_.shutdown_s < 0) m_.shutdown_s = time_s;
  previous_mode_ = mode;

  static_assert(sizeof(gnc_state) == 12 * sizeof(float));
  const float* t = truth.pos_I_m;
  const float* e = estimate.pos_I_m;
  for (int i = 0; i < 12; ++i) {
    if (!(m_.estimated_fields & (1u << i))) continue;
    const bool angle = i >= 3 && i < 6;
    const double error = angle ? wrap(double(t[i]) - e[i]) : double(t[i]) - e[i];
    sum_sq_estimation_[i] += error * error * period_s;
    m_.estimation_max_error[i] = std::max(m_.estimation_max_error[i], std::fabs(error));
  }

  double distance_sq = 0;
  for (int i = 0; i < 3; ++i) {
    AxisTracker& a = axes_[i];
    const double ref = reference.pos_I_m[i], pos = truth.pos_I_m[i];
    // previous_reference_ starts at the initial position, so a first reference elsewhere
    // counts as a step from where the vehicle starts (a take-off is the height's first step).
    if (std::fabs(ref - previous_reference_[i]) > 1e-6) {
      if (a.has_step && a.done_count < max_steps) a.done[a.done_count++] = finished(a);
      a.step = StepMetrics{time_s, previous_reference_[i], ref, 0, -1, -1};
      a.last_outside_s = a.rise_start_s = -1;
      a.has_step = true;
    }
    previous_reference_[i] = ref;
    const double error = pos - ref;
    distance_sq += error * error;
    a.sum_sq += error * error * period_s;
    a.max_abs = std::max(a.max_abs, std::fabs(error));
    if (a.has_step) {
      const double step = a.step.to_m - a.step.from_m;
      const double direction = step >= 0 ? 1.0 : -1.0;
      a.step.overshoot_m = std::max(a.step.overshoot_m, error * direction);
      const double band = std::max(band_fraction * std::fabs(step), min_band_m);
      if (std::fabs(error) > band) a.last_outside_s = time_s;
      const double progress = (pos - a.step.from_m) / step;  // 0 at the start, 1 at the reference
      if (a.rise_start_s < 0 && progress >= 0.1) a.rise_start_s = time_s;
      if (a.step.rise_time_s < 0 && progress >= 0.9) a.step.rise_time_s = time_s - a.rise_start_s;
      a.last_tick_s = time_s;
    }
  }
  const double distance = std::sqrt(distance_sq);
  sum_sq_position_ += distance_sq * period_s;
  m_.position_max_error_m = std::max(m_.position_max_error_m, distance);

  const double roll = std::fabs(truth.euler_rad[0]), pitch = std::fabs(truth.euler_rad[1]);
  const double tilt = std::acos(std::clamp(std::cos(double(truth.euler_rad[0])) *
                                               std::cos(double(truth.euler_rad[1])),
                                           -1.0, 1.0));
  m_.max_roll_deg = std::max(m_.max_roll_deg, roll * deg_per_rad);
  m_.max_pitch_deg = std::max(m_.max_pitch_deg, pitch * deg_per_rad);
  m_.max_tilt_deg = std::max(m_.max_tilt_deg, tilt * deg_per_rad);

  double thrust = command.thrust_N;
  Eigen::Vector3d moment_N_m(command.moment_B_N_m[0], command.moment_B_N_m[1], command.moment_B_N_m[2]);
  if (command.mode == GNC_COMMAND_MOTORS) {
    const sim::Wrench w = sim::wrench_from_motors(
        vehicle_, {command.motor_thrust_N[0], command.motor_thrust_N[1], command.motor_thrust_N[2],
                   command.motor_thrust_N[3]});
    thrust = w.thrust_N;
    moment_N_m = w.moment_B_N_m;
  }
  const double thrust_dev = thrust - vehicle_.hover_thrust_N();
  sum_sq_thrust_ += thrust_dev * thrust_dev * period_s;
  sum_sq_moment_ += moment_N_m.squaredNorm() * period_s;
  if (saturated) m_.time_saturated_s += period_s;
  time_ += period_s;
  last_time_s_ = time_s;
  ++m_.flying_ticks;
}

// A step's figures once its last tick is known: settled when the last tick outside the band is
// before the step's last tick.
StepMetrics MetricsAccumulator::finished(const AxisTracker& a) {
  StepMetrics s = a.step;
  if (a.last_outside_s < 0) s.settling_time_s = 0;
  else if (a.last_outside_s < a.last_tick_s) s.settling_time_s = a.last_outside_s - a.step.at_s;
  else s.settling_time_s = -1;
  return s;
}

Metrics MetricsAccumulator::finish(double flown_s, bool crashed) const {
  Metrics m = m_;
  m.flown_s = flown_s;
  m.crashed = crashed;
  const double t = time_ > 0 ? time_ : 1.0;
  m.position_rms_error_m = std::sqrt(sum_sq_position_ / t);
  m.thrust_rms_deviation_N = std::sqrt(sum_sq_thrust_ / t);
  m.moment_rms_N_m = std::sqrt(sum_sq_moment_ / t);
  for (int i = 0; i < 12; ++i) m.estimation_rms_error[i] = std::sqrt(sum_sq_estimation_[i] / t);
  for (int i = 0; i < 3; ++i) {
    const AxisTracker& a = axes_[i];
    AxisMetrics& out = m.axis[i];
    out.rms_error_m = std::sqrt(a.sum_sq / t);
    out.max_error_m = a.max_abs;
    out.steps.assign(a.done.begin(), a.done.begin() + std::ptrdiff_t(a.done_count));
    if (!a.has_step) {
      out.overshoot_m = 0;
      out.settling_time_s = 0;
      continue;
    }
    const StepMetrics last = finished(a);
    if (out.steps.size() < max_steps) out.steps.push_back(last);
    out.overshoot_m = last.overshoot_m;
    out.rise_time_s = last.rise_time_s;
    out.settling_time_s = last.settling_time_s;
  }
  return m;
}

std::vector<Figure> figures(const Metrics& m) {
  // Without a flying tick nothing was measured: NaN (null, "-"), not a flattering 0.
  const bool flew = m.flying_ticks > 0;
  const auto measured = [flew](double value) { return flew ? value : std::nan(""); };
  std::vector<Figure> f = {
      {"flown", m.flown_s, "s"},
      {"position_rms_error", measured(m.position_rms_error_m), "m"},
      {"position_max_error", measured(m.position_max_error_m), "m"},
  };
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const std::string a = axes[i];
    f.push_back({a + "_rms_error", measured(m.axis[i].rms_error_m), "m"});
    f.push_back({a + "_overshoot", measured(m.axis[i].overshoot_m), "m"});
    f.push_back({a + "_settling_time", measured(m.axis[i].settling_time_s), "s"});
  }
  f.push_back({"max_roll", measured(m.max_roll_deg), "deg"});
  f.push_back({"max_pitch", measured(m.max_pitch_deg), "deg"});
  f.push_back({"max_tilt", measured(m.max_tilt_deg), "deg"});
  f.push_back({"thrust_rms_deviation", measured(m.thrust_rms_deviation_N), "N"});
  f.push_back({"moment_rms", measured(m.moment_rms_N_m), "N m"});
  f.push_back({"time_saturated", measured(m.time_saturated_s), "s"});
  f.push_back({"crashed", m.crashed ? 1.0 : 0.0, ""});
  f.push_back({"recovery_count", double(m.recovery_count), ""});
  f.push_back({"recovery_entered", m.recovery_entered_s, "s"});
  f.push_back({"recovery_time", m.recovery_time_s, "s"});
  f.push_back({"shutdown", m.shutdown_s, "s"});
  if (m.mission_reported) {
    f.push_back({"mission_completed", m.mission_completed_s >= 0 ? 1.0 : 0.0, ""});
    f.push_back({"goals_reached", double(m.goals_reached), ""});
    f.push_back({"goal_count", double(m.goal_count), ""});
    f.push_back({"mission_time", m.mission_completed_s, "s"});
  }
  const char* fields[] = {"x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "p", "q", "r"};
  const char* units[] = {"m", "m", "m", "deg", "deg", "deg", "m/s", "m/s", "m/s", "deg/s", "deg/s", "deg/s"};
  for (int i = 0; i < 12; ++i) {
    if (!(m.estimated_fields & (1u << i))) continue;
    const double scale = i >= 3 && (i < 6 || i >= 9) ? deg_per_rad : 1.0;
    f.push_back({fmt::format("est_rms_error_{}", fields[i]), measured(m.estimation_rms_error[i] * scale), units[i]});
    f.push_back({fmt::format("est_max_error_{}", fields[i]), measured(m.estimation_max_error[i] * scale), units[i]});
  }
  // Every step of every axis, numbered from 1 in time order (z_step_1: the take-off), after the
  // figures above so that their order stays what it was.
  for (int i = 0; i < 3; ++i)
    for (std::size_t k = 0; k < m.axis[i].steps.size(); ++k) {
      const StepMetrics& s = m.axis[i].steps[k];
      const std::string p = fmt::format("{}_step_{}_", axes[i], k + 1);
      f.push_back({p + "at", s.at_s, "s"});
      f.push_back({p + "size", s.to_m - s.from_m, "m"});
      f.push_back({p + "overshoot", s.overshoot_m, "m"});
      f.push_back({p + "rise_time", s.rise_time_s, "s"});
      f.push_back({p + "settling_time", s.settling_time_s, "s"});
    }
  return f;
}

bool never_happened(const Figure& figure) {
  return figure.value < 0 && (figure.name.ends_with("_settling_time") || figure.name.ends_with("_rise_time") ||
                              figure.name == "recovery_entered" || figure.name == "shutdown" ||
                              figure.name == "mission_time");
}

nlohmann::ordered_json figures_json(const std::vector<Figure>& figures) {
  json::Json metrics = json::Json::object();
  for (const Figure& f : figures)
    metrics[f.name] = {{"value", never_happened(f) ? json::Json("never") : json::number(f.value)},
                       {"unit", f.unit}};
  return metrics;
}

std::optional<std::vector<Figure>> figures_from_json(const nlohmann::ordered_json& metrics) {
  if (!metrics.is_object()) return std::nullopt;
  std::vector<Figure> figures;
  for (auto it = metrics.begin(); it != metrics.end(); ++it) {
    const json::Json& m = it.value();
    if (!m.is_object() || !m.contains("value") || !m.contains("unit") || !m["unit"].is_string())
      return std::nullopt;
    Figure f{it.key(), 0, m["unit"].get<std::string>()};
    if (m["value"] == "never") {
      f.value = -1;
      if (!never_happened(f)) return std::nullopt;  // only events and settling times can be
    } else if (const std::optional<double> v = json::to_number(m["value"])) {
      f.value = *v;
    } else {
      return std::nullopt;
    }
    figures.push_back(std::move(f));
  }
  return figures;
}

}  // namespace gnc::run
