#include "log/export.hpp"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstring>
#include <span>
#include <fmt/format.h>
#include <limits>
#include <optional>

#include "common/error.hpp"
#include "common/text_file.hpp"
#include "run/csv_log.hpp"
#include "run/simulation.hpp"
#include "sim/rotation.hpp"

namespace gnc::ulog {

namespace fs = std::filesystem;

fs::path log_file_of(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    if (!fs::exists(path, ec))
      throw Error(fmt::format("no log '{}': give a log.ulg file or the folder of a run", path.string()));
    return path;
  }
  for (const char* name : {"log.ulg", "log.ulg.partial"})
    if (fs::is_regular_file(path / name, ec)) return path / name;
  const bool csv = fs::exists(path / "log.csv", ec);
  throw Error(fmt::format("the folder '{}' has no log.ulg{}", path.string(),
                          csv ? " (only a CSV log.csv: fly it again with [output] log_format = \"ulog\")"
                              : "; fly the scenario with gnclab run -o FOLDER first"));
}

namespace {

void append_number(std::string& out, const Topic& t, std::size_t record, const Field& f) {
  char buffer[40];
  const char* at = t.data.data() + record * t.record_size + f.offset;
  std::to_chars_result r{buffer, {}};
  if (f.type == "double" || f.type == "float") {
    double v;
    if (f.type == "double") std::memcpy(&v, at, 8);
    else {
      float x;
      std::memcpy(&x, at, 4);
      v = x;
    }
    if (std::isnan(v)) return;  // NaN: an empty field
    r = f.type == "double" ? std::to_chars(buffer, buffer + sizeof buffer, v)
                           : std::to_chars(buffer, buffer + sizeof buffer, float(v));
  } else if (f.type == "uint64_t") {
    uint64_t v;
    std::memcpy(&v, at, 8);
    r = std::to_chars(buffer, buffer + sizeof buffer, v);
  } else if (f.type == "int64_t") {
    int64_t v;
    std::memcpy(&v, at, 8);
    r = std::to_chars(buffer, buffer + sizeof buffer, v);
  } else {
    r = std::to_chars(buffer, buffer + sizeof buffer, int64_t(t.value(record, f)));
  }
  out.append(buffer, r.ptr);
}

std::string csv_name(const std::string& name) {
  std::string out;
  for (char c : name) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_') ? c : '_';
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "f_" + out;
  return out;
}

}  // namespace

std::vector<fs::path> export_topic_csvs(const Log& log, const fs::path& folder, const std::string& stem) {
  std::vector<fs::path> files;
  for (const Topic& t : log.topics) {
    std::string text;
    std::vector<const Field*> fields;
    for (const Field& f : t.fields)
      if (f.type != "char") fields.push_back(&f);
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i) text += ',';
      text += csv_name(fields[i]->name);
    }
    text += '\n';
    for (std::size_t r = 0; r < t.count(); ++r) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i) text += ',';
        append_number(text, t, r, *fields[i]);
      }
      text += '\n';
    }
    const fs::path file = folder / fmt::format("{}_{}_{}.csv", stem, csv_name(t.name), t.multi_id);
    write_text_file(file, text);
    files.push_back(file);
  }
  return files;
}

namespace {

const Topic& need(const Log& log, std::string_view name) {
  const Topic* t = log.topic(name);
  if (!t)
    throw Error(fmt::format("the log has no '{}' topic, which the flight-tick table needs (is it a gnclab "
                            "run's log?)",
                            name));
  return *t;
}

struct Columns {
  const Topic& topic;
  std::vector<const Field*> fields;
  Columns(const Log& log, std::string_view name, std::initializer_list<std::string_view> names)
      : Columns(log, name, std::span<const std::string_view>(names.begin(), names.size())) {}
  Columns(const Log& log, std::string_view name, std::span<const std::string_view> names)
      : topic(need(log, name)) {
    for (std::string_view n : names) {
      const Field* f = topic.field(n);
      if (!f) throw Error(fmt::format("the log's '{}' topic has no field '{}'", name, n));
      fields.push_back(f);
    }
  }
  double operator()(std::size_t record, std::size_t i) const { return topic.value(record, *fields[i]); }
};

// A sensor's reading as held at each tick: its last sample at or before the tick's time.
struct Held {
  Columns columns;
  std::size_t next = 0;
  bool any = false;
  void advance_to(double t) {
    const Field& t_s = *columns.topic.field("t_s");
    while (next < columns.topic.count() && columns.topic.value(next, t_s) <= t) ++next, any = true;
  }
  double operator()(std::size_t i) const { return any ? columns(next - 1, i) : 0.0; }  // zero before any
};

constexpr std::string_view state_fields[] = {
    "x_m", "y_m", "z_m", "phi_rad", "theta_rad", "psi_rad", "vx_m_s", "vy_m_s", "vz_m_s", "p_rad_s", "q_rad_s", "r_rad_s"};

std::string info_text(const Log& log, const std::string& name) {
  const InfoEntry* e = log.find_info(name);
  return e ? e->text() : std::string();
}

}  // namespace

namespace {

// The flight-tick table; `board_telemetry`: of a board's telemetry recording, which has no
// truth, motor thrust or sensor topics (their columns NaN).
FlightTable table_of(const Log& log, bool board_telemetry) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  std::optional<Columns> truth;
  const Field* on_ground = nullptr;
  if (!board_telemetry) {
    truth.emplace(log, "truth", state_fields);
    on_ground = truth->topic.field("on_ground");
    if (!on_ground) throw Error("the log's 'truth' topic has no field 'on_ground'");
  }
  const Columns estimate(log, "estimate", state_fields), reference(log, "reference", state_fields);
  const Columns command(log, "command", {"t_s", "tick", "thrust_N", "tau_phi_N_m", "tau_theta_N_m", "tau_psi_N_m",
                                         "motor1_cmd_N", "motor2_cmd_N", "motor3_cmd_N", "motor4_cmd_N",
                                         "saturated", "mode"});
  std::optional<Columns> motors;
  std::optional<Held> imu, mag, baro, range, flow;
  if (!board_telemetry) {
    motors.emplace(log, "motors", std::initializer_list<std::string_view>{"motor1_N", "motor2_N", "motor3_N", "motor4_N"});
    imu.emplace(Held{Columns(log, "imu", {"accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2", "gyro_x_rad_s",
                                          "gyro_y_rad_s", "gyro_z_rad_s"})});
    mag.emplace(Held{Columns(log, "magnetometer", {"x_uT", "y_uT", "z_uT"})});
    baro.emplace(Held{Columns(log, "barometer", {"alt_m"})});
    range.emplace(Held{Columns(log, "ultrasonic", {"range_m"})});
    flow.emplace(Held{Columns(log, "optical_flow", {"x_m_s", "y_m_s", "valid"})});
  }

  // The debug topics, in the log's order, with the columns gnclab's CSV log names them by.
  run::SignalTable signals;
  std::vector<const Topic*> debug;
  for (const Topic& t : log.topics) {
    if (!t.name.starts_with("debug_")) continue;
    debug.push_back(&t);
    const std::string slot = info_text(log, "slot/" + t.name);
    for (const Field& f : t.fields) {
      if (f.name == "timestamp" || f.name == "t_s") continue;
      signals.names.push_back(fmt::format("{}.{}", slot.empty() ? t.name : slot, f.name));
      signals.units.push_back(info_text(log, fmt::format("unit/{}/{}", t.name, f.name)));
      signals.values.push_back(0);
    }
  }
  // The ticks every flight-tick topic holds: a log cut mid-tick (a run stopped by a signal
  // between two of a tick's records) ends its table at its last complete tick.
  std::size_t ticks = command.topic.count();
  for (const Topic* t : {&estimate.topic, &reference.topic}) ticks = std::min(ticks, t->count());
  if (truth) ticks = std::min({ticks, truth->topic.count(), motors->topic.count()});
  for (const Topic* d : debug) ticks = std::min(ticks, d->count());

  FlightTable table{run::log_columns(signals), {}};
  std::vector<double> row(table.columns.size());
  table.values.reserve(ticks * row.size());
  {
    for (std::size_t k = 0; k < ticks; ++k) {
      const double t = command(k, 0);
      double* r = row.data();
      *r++ = t;
      *r++ = command(k, 1);
      for (int i = 0; i < 12; ++i) *r++ = truth ? (*truth)(k, i) : nan;
      for (int i = 0; i < 12; ++i) *r++ = estimate(k, i);
      for (int i = 0; i < 12; ++i) *r++ = reference(k, i);
      for (int i = 0; i < 12; ++i) {  // truth as it crossed the ABI (float, angles wrapped) - estimate
        if (!truth) {
          *r++ = nan;
          continue;
        }
        const double x = (*truth)(k, i);
        const float tru = float(i >= 3 && i < 6 ? sim::wrap_angle(x) : x);
        const float est = float(estimate(k, i));
        *r++ = i >= 3 && i < 6 ? sim::wrap_angle(double(tru) - est) : double(tru) - est;
      }
      for (int i = 2; i < 10; ++i) *r++ = command(k, i);
      for (int i = 0; i < 4; ++i) *r++ = motors ? (*motors)(k, i) : nan;
      if (truth) {
        for (std::optional<Held>* h : {&imu, &mag, &baro, &range, &flow}) (*h)->advance_to(t);
        for (int i = 0; i < 6; ++i) *r++ = (*imu)(i);
        for (int i = 0; i < 3; ++i) *r++ = (*mag)(i);
        *r++ = (*baro)(0);
        *r++ = (*range)(0);
        for (int i = 0; i < 3; ++i) *r++ = (*flow)(i);
      } else {
        for (int i = 0; i < 15; ++i) *r++ = nan;
      }
      *r++ = command(k, 10);
      *r++ = truth ? truth->topic.value(k, *on_ground) : nan;
      *r++ = command(k, 11);
      for (const Topic* d : debug)
        for (const Field& f : d->fields)
          if (f.name != "timestamp" && f.name != "t_s") *r++ = d->value(k, f);
      table.values.insert(table.values.end(), row.begin(), row.end());
    }
  }
  return table;
}

}  // namespace

FlightTable flight_table(const Log& log) { return table_of(log, false); }

FlightTable telemetry_table(const Log& log) {
  if (!log.find_info("telemetry/every_ticks"))
    throw Error("the log is not a board's telemetry recording (it has no telemetry/every_ticks)");
  return table_of(log, true);
}

void export_flight_table(const Log& log, const fs::path& file) {
  const FlightTable table = flight_table(log);
  const fs::path partial = file.string() + ".partial";
  {
    run::CsvLog out(partial);
    out.begin(table.columns);
    for (std::size_t k = 0; k < table.rows(); ++k) out.row(table.values.data() + k * table.columns.size());
    out.end();
  }
  std::error_code ec;
  fs::rename(partial, file, ec);
  if (ec) throw Error(fmt::format("cannot rename '{}' to '{}': {}", partial.string(), file.string(), ec.message()));
}

std::string describe(const Log& log) {
  std::string out = fmt::format("{} bytes{}\n", log.file_size,
                                log.truncated_at ? fmt::format(", cut at byte {}", *log.truncated_at) : "");
  out += "topics:\n";
  std::size_t width = 0;
  for (const Topic& t : log.topics) width = std::max(width, t.name.size());
  for (const Topic& t : log.topics) {
    const std::size_t n = t.count();
    const Field* t_s = t.field("t_s");
    std::string span = "";
    if (n >= 2) {
      const double first = t_s ? t.value(0, *t_s) : t.timestamp(0) * 1e-6;
      const double last = t_s ? t.value(n - 1, *t_s) : t.timestamp(n - 1) * 1e-6;
      span = last > first ? fmt::format("{:10.3f} Hz  {:.3f} .. {:.3f} s", double(n - 1) / (last - first), first, last)
                          : "";
    } else if (n == 1) {
      span = fmt::format("{:>13}  at {:.3f} s", "", t_s ? t.value(0, *t_s) : t.timestamp(0) * 1e-6);
    }
    out += fmt::format("  {:<{}}{}  {:>8} records  {:>2} fields  {}\n", t.name,
                       width, t.multi_id ? fmt::format(" [{}]", t.multi_id) : "", n, t.fields.size(), span);
  }
  out += "info:\n";
  for (const InfoEntry& e : log.info) {
    if (e.name.starts_with("unit/")) continue;  // per field: too many to list
    out += fmt::format("  {} = {}\n", e.name, e.text());
  }
  out += fmt::format("parameters: {}\n", log.parameters.size());
  for (const Parameter& p : log.parameters) out += fmt::format("  {} = {}\n", p.name, p.is_int ? fmt::format("{}", int64_t(p.value)) : fmt::format("{}", float(p.value)));
  out += fmt::format("messages: {}\n", log.messages.size());
  for (const Message& m : log.messages) {
    const char* level = m.level <= '3' ? "error" : m.level == '4' ? "warning" : m.level <= '6' ? "info" : "debug";
    out += fmt::format("  {:.6f} s  {}: {}\n", m.timestamp_us * 1e-6, level, m.text);
  }
  return out;
}

}  // namespace gnc::ulog
