#include "report/layout.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <set>

namespace gnc::report {

namespace {

constexpr double deg = 180 / std::numbers::pi;

struct State {
  const char* column;
  const char* key;
  const char* title;
  const char* unit;
  double scale;
  bool angle;
};

// The 12 states of the log, grouped three by three as the thesis plots them.
constexpr State states[4][3] = {
    {{"x_m", "x", "x", "m", 1, false},
     {"y_m", "y", "y", "m", 1, false},
     {"z_m", "height", "height (-z)", "m", -1, false}},
    {{"vx_m_s", "vx", "vx", "m/s", 1, false},
     {"vy_m_s", "vy", "vy", "m/s", 1, false},
     {"vz_m_s", "climb", "climb rate (-vz)", "m/s", -1, false}},
    {{"phi_rad", "roll", "roll (phi)", "deg", deg, true},
     {"theta_rad", "pitch", "pitch (theta)", "deg", deg, true},
     {"psi_rad", "yaw", "yaw (psi)", "deg", deg, true}},
    {{"p_rad_s", "p", "roll rate (p)", "deg/s", deg, false},
     {"q_rad_s", "q", "pitch rate (q)", "deg/s", deg, false},
     {"r_rad_s", "r", "yaw rate (r)", "deg/s", deg, false}},
};
constexpr const char* state_sections[4] = {"Position", "Velocity", "Attitude", "Angular rate"};
constexpr const char* state_ids[4] = {"position", "velocity", "attitude", "rate"};

class Builder {
 public:
  explicit Builder(const std::vector<std::string>& columns) : columns_(columns.begin(), columns.end()) {}

  // Adds the signal when its columns exist; returns whether it did.
  bool signal(std::string key, const std::string& column, double scale = 1,
              const std::string& minus_column = "", bool wrap_angle = false, bool square_root = false) {
    if (!columns_.count(column) || (!minus_column.empty() && !columns_.count(minus_column)))
      return false;
    layout.signals.push_back({std::move(key), column, minus_column, scale, wrap_angle, square_root});
    return true;
  }

  void state_signals(const State& s, const std::vector<std::string>& columns) {
    signal(s.key, s.column, s.scale);
    signal(std::string("est.") + s.key, std::string("est_") + s.column, s.scale);
    signal(std::string("ref.") + s.key, std::string("ref_") + s.column, s.scale);
    signal(std::string("err.") + s.key, std::string("est_") + s.column, s.scale, s.column, s.angle);
    // 3 sigma in the shown unit (a height's sigma is z's: the scale's sign does not matter).
    const std::string variance = variance_column(columns, s.column);
    if (!variance.empty())
      signal(std::string("sigma3.") + s.key, variance, 3 * std::abs(s.scale), "", false, true);
  }

  std::vector<SeriesSpec> state_series(const std::string& key) const {
    return {{key, "", "truth", "truth"},
            {"est." + key, "", "estimate", "estimate"},
            {"ref." + key, "", "reference", "reference"}};
  }

  Layout layout;

 private:
  std::set<std::string> columns_;
};

std::string html_id(const std::string& name) {
  std::string id = name;
  for (char& c : id)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return id;
}

}  // namespace

std::string variance_column(const std::vector<std::string>& columns, const std::string& state_column) {
  // "x_m" is the field x in m; "vx_m_s" vx in m/s, whose square is written m^2/s^2.
  const std::size_t cut = state_column.find('_');
  const std::string field = state_column.substr(0, cut), unit = state_column.substr(cut + 1);
  const std::size_t per = unit.find('_');
  const std::string squared = per == std::string::npos ? unit + "^2" : unit.substr(0, per) + "^2/" + unit.substr(per + 1) + "^2";
  const std::string suffix = ".var_" + field + "_" + squared;
  std::string found;
  for (const std::string& c : columns)
    if (c.size() > suffix.size() && c.ends_with(suffix) && c.find('.') == c.size() - suffix.size()) found = c;
  return found;
}

Layout make_layout(const std::vector<std::string>& columns) {
  Builder b(columns);
  for (const auto& row : states)
    for (const State& s : row) b.state_signals(s, columns);

  std::vector<SectionSpec>& sections = b.layout.sections;
  for (int group = 0; group < 4; ++group) {
    SectionSpec section{state_sections[group], {}};
    for (const State& s : states[group])
      section.charts.push_back({std::string(state_ids[group]) + "_" + s.key, s.title, s.unit, false, "", "",
                                b.state_series(s.key)});
    sections.push_back(std::move(section));
    if (group == 0) {
      // Three projections, each with a metre as long across as up: from above (north up, east
      // right: the mirror image would be the view from below), from the east (north right,
      // height up) and from the south (east right, height up).
      auto projection = [](const char* id, const char* title, const char* up, const char* across,
                           const char* horizontal, const char* vertical) {
        const std::string u = up, a = across;
        return ChartSpec{id, title, "m", true, horizontal, vertical,
                         {{u, a, "truth", "truth"},
                          {"est." + u, "est." + a, "estimate", "estimate"},
                          {"ref." + u, "ref." + a, "reference", "reference"}}};
      };
      sections.push_back({"Trajectory projections (labels: time)",
                          {projection("trajectory_xy", "x-y, seen from above", "x", "y", "east: y [m]", "north: x [m]"),
                           projection("trajectory_xz", "x-z, seen from the east", "height", "x", "north: x [m]",
                                      "up: -z [m]"),
                           projection("trajectory_yz", "y-z, seen from the south", "height", "y", "east: y [m]",
                                      "up: -z [m]")}});
      // How far the vehicle is from where guidance asks it to be, per axis.
      SectionSpec tracking{"Tracking error (reference - truth)", {}};
      for (const State& s : states[0]) {
        b.signal(std::string("trk.") + s.key, std::string("ref_") + s.column, s.scale, s.column);
        tracking.charts.push_back({std::string("tracking_") + s.key, std::string(s.title) + " tracking error",
                                   s.unit, false, "", "", {{std::string("trk.") + s.key, "", "error", "error"}}});
      }
      sections.push_back(std::move(tracking));
    }
  }

  // With +-3 sigma around zero where an estimator declares the state's variance.
  SectionSpec errors{"Estimation error (estimate - truth)", {}};
  for (const auto& row : states)
    for (const State& s : row)
      errors.charts.push_back({std::string("error_") + s.key, std::string(s.title) + " error", s.unit, false, "", "",
                               {{std::string("err.") + s.key, "", "error", "error"},
                                {std::string("sigma3.") + s.key, "", "3 sigma", "bound"}}});
  sections.push_back(std::move(errors));

  // What the flight computer read: each sensor at its own rate, held between samples.
  SectionSpec sensors{"Sensor readings", {}};
  struct Sensor {
    const char *column, *key, *title, *unit;
    double scale;
  };
  constexpr Sensor readings[] = {
      {"accel_x_m_s2", "accel_x", "accelerometer x (specific force, body)", "m/s^2", 1},
      {"accel_y_m_s2", "accel_y", "accelerometer y", "m/s^2", 1},
      {"accel_z_m_s2", "accel_z", "accelerometer z", "m/s^2", 1},
      {"gyro_x_rad_s", "gyro_x", "gyro x", "deg/s", deg},
      {"gyro_y_rad_s", "gyro_y", "gyro y", "deg/s", deg},
      {"gyro_z_rad_s", "gyro_z", "gyro z", "deg/s", deg},
      {"mag_x_uT", "mag_x", "magnetometer x", "uT", 1},
      {"mag_y_uT", "mag_y", "magnetometer y", "uT", 1},
      {"mag_z_uT", "mag_z", "magnetometer z", "uT", 1},
      {"baro_alt_m", "baro", "barometer altitude", "m", 1},
      {"range_m", "range", "ultrasonic range", "m", 1},
      {"flow_x_m_s", "flow_x", "optical flow x", "m/s", 1},
      {"flow_y_m_s", "flow_y", "optical flow y", "m/s", 1}};
  for (const Sensor& r : readings) {
    const std::string key = std::string("sensor.") + r.key;
    b.signal(key, r.column, r.scale);
    sensors.charts.push_back({std::string("sensor_") + r.key, r.title, r.unit, false, "", "", {{key, "", "reading", "signal"}}});
  }
  sections.push_back(std::move(sensors));

  SectionSpec control{"Control output", {}};
  struct Command {
    const char *column, *key, *title, *unit;
  };
  constexpr Command commands[] = {{"cmd_thrust_N", "thrust", "thrust", "N"},
                                  {"cmd_tau_phi_N_m", "tau_phi", "roll moment", "N m"},
                                  {"cmd_tau_theta_N_m", "tau_theta", "pitch moment", "N m"},
                                  {"cmd_tau_psi_N_m", "tau_psi", "yaw moment", "N m"}};
  for (const Command& c : commands) {
    const std::string key = std::string("cmd.") + c.key;
    b.signal(key, c.column);
    control.charts.push_back({std::string("control_") + c.key, c.title, c.unit, false, "", "",
                              {{key, "", "command", "signal"}}});
  }
  sections.push_back(std::move(control));

  SectionSpec motors{"Motor output", {}};
  for (char m = '1'; m <= '4'; ++m) {
    const std::string n(1, m);
    b.signal("motor" + n + ".cmd", "motor" + n + "_cmd_N");
    b.signal("motor" + n, "motor" + n + "_N");
    motors.charts.push_back({"motor_" + n, "motor " + n, "N", false, "", "",
                             {{"motor" + n + ".cmd", "", "commanded", "command"},
                              {"motor" + n, "", "actual", "actual"}}});
  }
  sections.push_back(std::move(motors));

  // The flight computer's mode (host/run/simulation.cpp log_columns); page.js also shades the
  // recovery and shutdown windows on every time chart of a single run.
  b.signal("mode", "mode");
  // And how many scenario faults are active (report.cpp's reader adds the column from the
  // log's fault topic); page.js shades their windows too.
  b.signal("faults", "faults_active");
  sections.push_back({"Flight mode and faults",
                      {{"mode", "flight mode: 0 calibrating, 1 flying, 2 recovery, 3 shutdown", "mode", false, "", "",
                        {{"mode", "", "mode", "signal"}}},
                       {"faults", "active scenario faults", "", false, "", "", {{"faults", "", "faults", "signal"}}}}});

  // Plugin debug signals are the columns named "<slot>.<name>_<unit>".
  SectionSpec debug{"Plugin debug signals", {}};
  for (const std::string& column : columns) {
    if (column.find('.') == std::string::npos) continue;
    if (!b.signal("debug." + column, column)) continue;
    debug.charts.push_back({"debug_" + html_id(column), column, "", false, "", "",
                            {{"debug." + column, "", column, "signal"}}});
  }
  sections.push_back(std::move(debug));
  return std::move(b.layout);
}

void prune(Layout& layout, const std::function<bool(const std::string&)>& keep) {
  std::set<std::string> used;
  for (SectionSpec& section : layout.sections) {
    for (ChartSpec& chart : section.charts) {
      std::erase_if(chart.series, [&](const SeriesSpec& s) {
        return !keep(s.signal) || (!s.signal_y.empty() && !keep(s.signal_y));
      });
      for (const SeriesSpec& s : chart.series) used.insert({s.signal, s.signal_y});
    }
    std::erase_if(section.charts, [](const ChartSpec& c) { return c.series.empty(); });
  }
  std::erase_if(layout.sections, [](const SectionSpec& s) { return s.charts.empty(); });
  std::erase_if(layout.signals, [&](const SignalSpec& s) { return !used.count(s.key); });
}

}  // namespace gnc::report
