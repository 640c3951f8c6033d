#include "report/report.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "common/error.hpp"
#include "common/json.hpp"
#include "report/cdf.hpp"
#include "log/export.hpp"
#include "log/ulog_reader.hpp"
#include "report/csv_reader.hpp"
#include "report/decimate.hpp"
#include "common/text_file.hpp"
#include "report/layout.hpp"
#include "report/page.hpp"
#include "run/metrics.hpp"

namespace gnc::report {

namespace fs = std::filesystem;

Better default_better(std::string_view metric_name) {
  return metric_name == "flown" ? Better::higher : Better::lower;
}

RunMetrics parse_metrics_json(std::string_view text) {
  const json::Json doc = json::parse(text);
  if (!doc.is_object()) throw Error("line 1, column 1: expected an object");
  auto text_of = [&](const char* key) {
    const auto it = doc.find(key);
    return it != doc.end() && it->is_string() ? it->get<std::string>() : std::string();
  };
  RunMetrics m;
  m.scenario_file = text_of("scenario");
  m.name = text_of("name");
  m.status = text_of("status");
  m.message = text_of("message");
  if (const auto seed = doc.find("seed"); seed != doc.end() && seed->is_number_unsigned()) m.seed = seed->get<uint64_t>();
  if (const auto end = doc.find("end_time_s"); end != doc.end()) m.end_time_s = json::to_number(*end).value_or(no_value);
  if (const auto metrics = doc.find("metrics"); metrics != doc.end()) {
    const std::optional<std::vector<run::Figure>> figures = run::figures_from_json(*metrics);
    if (!figures) throw Error("\"metrics\": expected {name: {\"value\": number or \"never\", \"unit\": text}, ...}");
    for (const run::Figure& f : *figures) m.metrics.push_back({f.name, f.value, f.unit});
  }
  return m;
}

namespace {

// Two points per bin: about 2000 points per series, plenty for a chart a screen wide.
constexpr std::size_t display_bins = 1000;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

struct Group {
  std::string name;
  std::vector<const ReportRun*> runs;  // those with a log to draw
};

std::vector<Group> drawn_groups(const std::vector<ReportRun>& runs) {
  std::vector<Group> groups;
  for (const ReportRun& run : runs) {
    // An empty log: the run's process died before writing anything (its failure is reported).
    std::error_code error;
    if (run.log_csv.empty() || fs::file_size(run.log_csv, error) == 0 || error) continue;
    auto it = std::find_if(groups.begin(), groups.end(), [&](const Group& g) { return g.name == run.variant; });
    if (it == groups.end()) it = groups.insert(groups.end(), Group{run.variant, {}});
    it->runs.push_back(&run);
  }
  return groups;
}

// How many of the scenario's faults are active at each of the table's ticks, from the log's
// fault topic (written at each change, seen at the flight tick); empty without the topic.
std::vector<double> faults_active(const ulog::Log& log, const ulog::FlightTable& table) {
  const ulog::Topic* fault = log.topic("fault");
  if (!fault || table.columns.empty()) return {};
  const ulog::Field *t_s = fault->field("t_s"), *index = fault->field("index"), *active = fault->field("active");
  if (!t_s || !index || !active) return {};
  std::map<double, bool> state;  // by fault index
  std::vector<double> out(table.rows());
  std::size_t next = 0;
  for (std::size_t k = 0; k < table.rows(); ++k) {
    const double t = table.values[k * table.columns.size()];  // t_s is the table's first column
    for (; next < fault->count() && fault->value(next, *t_s) <= t; ++next)
      state[fault->value(next, *index)] = fault->value(next, *active) != 0;
    out[k] = double(std::count_if(state.begin(), state.end(), [](const auto& f) { return f.second; }));
  }
  return out;
}

// A run's flight-tick rows: log.csv streamed, or log.ulg's flight-tick table (log/export.hpp),
// whose columns and values are those of the CSV log, and a column "faults_active" from its
// fault topic.
class LogRows {
 public:
  explicit LogRows(const fs::path& log) {
    if (log.extension() == ".ulg" || log.extension() == ".partial") {
      const ulog::Log l = ulog::read(log);
      // A station's or a board's telemetry recording has no truth: its own table.
      table_ = l.find_info("telemetry/every_ticks") && !l.topic("truth") ? ulog::telemetry_table(l) : ulog::flight_table(l);
      for (const run::Column& c : table_.columns) columns_.push_back(c.name);
      faults_ = faults_active(l, table_);
      if (!faults_.empty()) columns_.push_back("faults_active");
    } else {
      csv_.emplace(log);
      columns_ = csv_->columns();
    }
  }
  const std::vector<std::string>& columns() const { return columns_; }
  bool next(std::vector<double>& row) {
    if (csv_) return csv_->next(row);
    if (next_ >= table_.rows()) return false;
    const std::size_t width = table_.columns.size();
    const double* at = table_.values.data() + next_ * width;
    row.assign(at, at + width);
    if (!faults_.empty()) row.push_back(faults_[next_]);
    ++next_;
    return true;
  }

 private:
  std::optional<CsvReader> csv_;
  ulog::FlightTable table_;
  std::vector<double> faults_;
  std::size_t next_ = 0;
  std::vector<std::string> columns_;
};

// The time of a log's last flight tick; nullopt when it has none.
std::optional<double> log_end_time(const fs::path& log) {
  if (log.extension() != ".ulg" && log.extension() != ".partial") return last_row_time(log);
  const ulog::Log l = ulog::read(log);
  const ulog::Topic* command = l.topic("command");
  const ulog::Field* t_s = command ? command->field("t_s") : nullptr;
  if (!t_s || command->count() == 0) return std::nullopt;
  return command->value(command->count() - 1, *t_s);
}

// Where one log holds a signal's columns; column -1: the log lacks them, the signal is NaN.
struct Source {
  int column = -1, minus = -1;
  double scale = 1;
  bool wrap_angle = false;
  bool square_root = false;
};

class RunReader {
 public:
  RunReader(const fs::path& log, const std::vector<SignalSpec>& signals)
      : reader_(log), values_(signals.size()) {
    std::map<std::string, int> index;
    for (std::size_t i = 0; i < reader_.columns().size(); ++i) index.emplace(reader_.columns()[i], int(i));
    auto find = [&](const std::string& name) { return index.count(name) ? index[name] : -1; };
    time_ = find("t_s");
    faults_ = find("faults_active");
    if (time_ < 0) throw Error(fmt::format("{}:1: no 't_s' column; is this a gnclab log?", log.string()));
    for (const SignalSpec& s : signals) {
      Source src{find(s.column), s.minus_column.empty() ? -1 : find(s.minus_column), s.scale, s.wrap_angle,
                 s.square_root};
      if (!s.minus_column.empty() && src.minus < 0) src.column = -1;
      sources_.push_back(src);
    }
  }

  // The next row's time and signal values; false at the end.
  bool next(double& t) {
    if (!reader_.next(row_)) return false;
    t = row_[std::size_t(time_)];
    for (std::size_t i = 0; i < sources_.size(); ++i) {
      const Source& s = sources_[i];
      if (s.column < 0) {
        values_[i] = nan;
        continue;
      }
      double v = row_[std::size_t(s.column)] - (s.minus < 0 ? 0 : row_[std::size_t(s.minus)]);
      if (s.wrap_angle) v = std::remainder(v, 2 * std::numbers::pi);
      if (s.square_root) v = std::sqrt(v);
      values_[i] = s.scale * v;
    }
    // Fault windows at the full rate: from the first tick a fault is active to the first it
    // is not (or the log's last tick).
    const bool active = faults_ >= 0 && row_[std::size_t(faults_)] > 0;
    if (active && !in_fault_) fault_windows_.push_back({t, t});
    if (active || in_fault_) fault_windows_.back()[1] = t;
    in_fault_ = active;
    return true;
  }
  const double* values() const { return values_.data(); }
  // [from, to] in s of each span of ticks with a scenario fault active.
  const std::vector<std::array<double, 2>>& fault_windows() const { return fault_windows_; }

 private:
  LogRows reader_;
  int time_ = -1, faults_ = -1;
  bool in_fault_ = false;
  std::vector<std::array<double, 2>> fault_windows_;
  std::vector<Source> sources_;
  std::vector<double> row_, values_;
};

struct GroupData {
  std::string name;
  std::size_t runs = 0;
  std::vector<double> t;
  std::vector<std::vector<double>> lines;  // one run per group: [signal][point]
  std::vector<Band> bands;                 // otherwise: [signal]
  std::vector<std::pair<uint64_t, Decimated>> traces;  // and a few runs' own curves, by seed
  std::vector<std::array<double, 2>> fault_windows;    // one run per group: its fault windows
};

// Monte Carlo: at most this many runs drawn as thin traces over all groups (the median and
// percentiles take every run), each at this many points: the page stays small at 10^5 runs.
constexpr std::size_t trace_budget = 50, trace_bins = 250;

// Which of a group's `runs` are drawn as traces: `count` spread evenly over them in their order
// (a compare's: by seed), the first and the last included.
std::vector<std::size_t> evenly_spread(std::size_t runs, std::size_t count) {
  std::vector<std::size_t> picked;
  if (runs == 0 || count == 0) return picked;
  if (count >= runs) count = runs;
  for (std::size_t i = 0; i < count; ++i)
    picked.push_back(count == 1 ? 0 : (i * (runs - 1) + (count - 1) / 2) / (count - 1));
  return picked;
}

GroupData line_data(const Group& group, const std::vector<SignalSpec>& signals) {
  const ReportRun& run = *group.runs.front();
  RunReader reader(run.log_csv, signals);
  std::optional<MinMaxDecimator> decimator;
  double t = 0;
  while (reader.next(t)) {
    if (!decimator)  // the bins span the log, from its first row to its last
      decimator.emplace(signals.size(), TimeBins(t, log_end_time(run.log_csv).value_or(t), display_bins));
    decimator->add(t, reader.values());
  }
  GroupData data{group.name, 1, {}, {}, {}, {}, reader.fault_windows()};
  if (!decimator) {
    data.lines.resize(signals.size());
    return data;
  }
  Decimated d = decimator->finish();
  data.t = std::move(d.t);
  data.lines = std::move(d.values);
  return data;
}

// Every group on the same bins, from t = 0 to the end of the longest run, so groups line up.
GroupData band_data(const Group& group, const std::vector<SignalSpec>& signals, const TimeBins& bins,
                    const TimeBins& trace_grid, const std::set<const ReportRun*>& traced) {
  BandAccumulator accumulator(signals.size(), bins);
  std::vector<std::pair<uint64_t, Decimated>> trace_data;
  for (std::size_t r = 0; r < group.runs.size(); ++r) {
    const ReportRun* run = group.runs[r];
    const bool trace = traced.count(run) > 0;
    std::optional<BinMeans> means;
    if (trace) means.emplace(signals.size(), trace_grid);
    RunReader reader(run->log_csv, signals);
    double t = 0;
    while (reader.next(t)) {
      accumulator.add(t, reader.values());
      if (means) means->add(t, reader.values());
    }
    accumulator.end_run();
    if (means) trace_data.emplace_back(run->seed, means->finish());
  }
  Bands bands = accumulator.finish();
  return {group.name, group.runs.size(), std::move(bands.t), {}, std::move(bands.signals), std::move(trace_data), {}};
}

bool any_value(const std::vector<double>& v, bool nonzero) {
  return std::any_of(v.begin(), v.end(), [&](double x) { return std::isfinite(x) && (!nonzero || x != 0); });
}

// Whether signal `i` has a number in `g` (with `nonzero`: a number other than 0).
bool has_data(const GroupData& g, std::size_t i, bool nonzero) {
  return g.bands.empty() ? any_value(g.lines[i], nonzero)
                         : any_value(g.bands[i].min, nonzero) || any_value(g.bands[i].max, nonzero);
}

void append_numbers(std::string& out, const std::vector<double>& values, int digits) {
  out += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += ',';
    if (std::isfinite(values[i])) fmt::format_to(std::back_inserter(out), "{:.{}g}", values[i], digits);
    else out += "null";
  }
  out += ']';
}

// The object page.js reads: {band, charts: [...], groups: [{name, runs, t, data: {signal: ...}}]}.
std::string data_json(const Layout& layout, const std::vector<SignalSpec>& signals,
                      const std::vector<GroupData>& groups, bool band) {
  // Display values: 6 digits are far below a pixel; times get 9 so that runs on the same
  // ticks share their times exactly and their charts join without extra points.
  constexpr int value_digits = 6, time_digits = 9;
  std::string out = fmt::format("{{\"band\":{},\"charts\":[", band);
  bool first = true;
  for (const SectionSpec& section : layout.sections) {
    for (const ChartSpec& c : section.charts) {
      out += fmt::format("{}{{\"id\":{},\"title\":{},\"unit\":{},\"xy\":{},", first ? "" : ",",
                         json::quote(c.id), json::quote(c.title), json::quote(c.unit), c.xy);
      if (c.xy)
        out += fmt::format("\"horizontal\":{},\"vertical\":{},", json::quote(c.horizontal), json::quote(c.vertical));
      out += "\"series\":[";
      first = false;
      for (std::size_t i = 0; i < c.series.size(); ++i) {
        const SeriesSpec& s = c.series[i];
        out += fmt::format("{}{{\"signal\":{},\"signal_y\":{},\"label\":{},\"kind\":{}}}", i ? "," : "",
                           json::quote(s.signal), json::quote(s.signal_y), json::quote(s.label), json::quote(s.kind));
      }
      out += "]}";
    }
  }
  out += "],\"groups\":[";
  std::set<std::string> drawn;
  for (const SignalSpec& s : layout.signals) drawn.insert(s.key);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    out += fmt::format("{}{{\"name\":{},\"runs\":{},\"t\":", g ? "," : "", json::quote(groups[g].name), groups[g].runs);
    append_numbers(out, groups[g].t, time_digits);
    if (!groups[g].fault_windows.empty()) {
      out += ",\"faults\":[";
      for (std::size_t w = 0; w < groups[g].fault_windows.size(); ++w)
        out += fmt::format("{}[{:.{}g},{:.{}g}]", w ? "," : "", groups[g].fault_windows[w][0], time_digits,
                           groups[g].fault_windows[w][1], time_digits);
      out += ']';
    }
    out += ",\"data\":{";
    bool first_signal = true;
    for (std::size_t i = 0; i < signals.size(); ++i) {
      if (!drawn.count(signals[i].key) || !has_data(groups[g], i, false)) continue;
      out += fmt::format("{}{}:", first_signal ? "" : ",", json::quote(signals[i].key));
      first_signal = false;
      if (!band) {
        append_numbers(out, groups[g].lines[i], value_digits);
        continue;
      }
      // The median and the 10-90 % band over every run; the traces below show a few runs.
      out += "{\"median\":";
      append_numbers(out, groups[g].bands[i].median, value_digits);
      out += ",\"low\":";
      append_numbers(out, groups[g].bands[i].low, value_digits);
      out += ",\"high\":";
      append_numbers(out, groups[g].bands[i].high, value_digits);
      out += '}';
    }
    out += '}';
    if (band) {
      // Thin traces: 4 digits are a fraction of a pixel on a chart of many runs.
      constexpr int trace_digits = 4;
      out += ",\"traces\":[";
      for (std::size_t k = 0; k < groups[g].traces.size(); ++k) {
        const auto& [seed, trace] = groups[g].traces[k];
        out += fmt::format("{}{{\"seed\":{},\"t\":", k ? "," : "", seed);
        append_numbers(out, trace.t, time_digits);
        out += ",\"data\":{";
        bool first_signal = true;
        for (std::size_t i = 0; i < signals.size(); ++i) {
          if (!drawn.count(signals[i].key) || !any_value(trace.values[i], false)) continue;
          out += fmt::format("{}{}:", first_signal ? "" : ",", json::quote(signals[i].key));
          first_signal = false;
          append_numbers(out, trace.values[i], trace_digits);
        }
        out += "}}";
      }
      out += ']';
    }
    out += '}';
  }
  out += "]}";
  return json::script_safe(out);
}

// One column per run, from each run's metrics.json.
MetricsTable table_from_runs(const std::vector<ReportRun>& runs) {
  std::map<std::string, int> runs_of_variant;
  for (const ReportRun& run : runs) ++runs_of_variant[run.variant];
  MetricsTable table;
  for (const ReportRun& run : runs) {
    if (run.metrics_json.empty()) continue;
    RunMetrics m;
    try {
      m = parse_metrics_json(run.metrics_json);
    } catch (const Error& e) {
      throw Error(fmt::format("metrics.json of '{}' seed {}: {}", run.variant, run.seed, e.what()));
    }
    MetricsRow row;
    row.label = run.variant;
    const std::optional<run::Outcome> outcome = run::outcome_from_text(run.status);
    if (outcome) ++row.outcomes[std::size_t(*outcome)];
    row.ranked = false;  // one run per column: nothing to rank
    if (runs_of_variant[run.variant] > 1) row.label += fmt::format(" seed {}", run.seed);
    for (const RunMetrics::Metric& metric : m.metrics) {
      auto it = std::find_if(table.columns.begin(), table.columns.end(),
                             [&](const MetricColumn& c) { return c.name == metric.name; });
      if (it == table.columns.end())
        it = table.columns.insert(it, {metric.name, metric.unit, default_better(metric.name)});
      const std::size_t column = std::size_t(it - table.columns.begin());
      row.cells.resize(std::max(row.cells.size(), column + 1));
      row.cells[column].mean = metric.value;
      row.cells[column].never = run::never_happened({metric.name, metric.value, metric.unit});
    }
    table.rows.push_back(std::move(row));
  }
  for (MetricsRow& row : table.rows) row.cells.resize(table.columns.size());
  return table;
}

// The metrics a researcher asks about first: the runs table shows them for every run, and a
// Monte Carlo report draws their CDFs over each variant's runs.
constexpr const char* headline_metrics[] = {"mission_time", "position_rms_error", "position_max_error",
                                            "max_tilt", "moment_rms", "time_saturated"};

// Each run's headline figures, by name, from its metrics.json (none when it has none).
std::vector<std::map<std::string, run::Figure>> headline_figures(const std::vector<ReportRun>& runs) {
  std::vector<std::map<std::string, run::Figure>> out(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].metrics_json.empty()) continue;
    RunMetrics m;
    try {
      m = parse_metrics_json(runs[i].metrics_json);
    } catch (const Error& e) {
      throw Error(fmt::format("metrics.json of '{}' seed {}: {}", runs[i].variant, runs[i].seed, e.what()));
    }
    for (const RunMetrics::Metric& metric : m.metrics)
      if (metric.name == "mission_completed" ||
          std::find(std::begin(headline_metrics), std::end(headline_metrics), metric.name) != std::end(headline_metrics))
        out[i].emplace(metric.name, run::Figure{metric.name, metric.value, metric.unit});
  }
  return out;
}

// A link from the report's folder to `target`, with '/' separators; empty when there is none.
std::string relative_link(const fs::path& target, const fs::path& html_file) {
  if (target.empty()) return "";
  const fs::path from = fs::absolute(html_file).lexically_normal().parent_path();
  return fs::absolute(target).lexically_normal().lexically_relative(from).generic_string();
}

// A figure for display and sorting in the runs table: 6 significant digits (the table shows 4;
// runs.csv and metrics.json keep every digit) keep a row near 100 bytes.
json::Json display_number(double value) {
  if (std::isnan(value)) return nullptr;
  return std::isfinite(value) ? json::Json(std::stod(fmt::format("{:.6g}", value))) : json::number(value);
}

// The runs table's data: {variants, metrics: [{name, unit}], rows: [[variant index, seed,
// outcome, end time, folder link, own report, message, mission completed, figures...]]}; a
// figure that never happened is "never", one without a value null, an infinite one
// "Infinity". Compact: 10^5 runs are
// about 10 MB, drawn a page at a time by page.js.
json::Json runs_data(const std::vector<ReportRun>& runs, const std::vector<std::map<std::string, run::Figure>>& figures,
                     const fs::path& html_file) {
  std::vector<std::string> variants;
  json::Json metrics = json::Json::array(), rows = json::Json::array();
  std::vector<std::string> shown;
  for (const char* name : headline_metrics)
    for (const auto& f : figures)
      if (const auto it = f.find(name); it != f.end()) {
        metrics.push_back({{"name", name}, {"unit", it->second.unit}});
        shown.push_back(name);
        break;
      }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const ReportRun& r = runs[i];
    auto v = std::find(variants.begin(), variants.end(), r.variant);
    if (v == variants.end()) v = variants.insert(v, r.variant);
    const std::optional<run::Outcome> outcome = run::outcome_from_text(r.status);
    const auto mission = figures[i].find("mission_completed");
    json::Json row = {std::size_t(v - variants.begin()), r.seed,
                      outcome ? std::string(run::outcome_id(*outcome)) : r.status,
                      display_number(r.end_time_s), relative_link(r.folder, html_file), r.own_report, r.message,
                      mission == figures[i].end() ? json::Json() : json::Json(mission->second.value == 1)};
    for (const std::string& name : shown) {
      const auto it = figures[i].find(name);
      if (it == figures[i].end() || std::isnan(it->second.value)) row.push_back(nullptr);
      else if (run::never_happened(it->second)) row.push_back("never");
      else row.push_back(display_number(it->second.value));
    }
    // Last, after the metrics: the run's log file as it is on disk (log.ulg, log.ulg.partial of
    // a stopped run, log.csv), or null when it has none.
    std::error_code ec;
    row.push_back(!r.log_csv.empty() && fs::exists(r.log_csv, ec) ? json::Json(r.log_csv.filename().string()) : json::Json());
    rows.push_back(std::move(row));
  }
  return {{"variants", variants}, {"metrics", std::move(metrics)}, {"rows", std::move(rows)}};
}

// Per headline metric, each variant's CDF over all its runs (report/cdf.hpp), from the
// completed runs' values as the statistics take them: [{name, unit, variants: [{variant, runs,
// x, p}]}], every variant with runs (those without a value have empty x and p).
json::Json cdf_data(const std::vector<ReportRun>& runs, const std::vector<std::map<std::string, run::Figure>>& figures) {
  std::vector<std::string> variants;
  for (const ReportRun& r : runs)
    if (std::find(variants.begin(), variants.end(), r.variant) == variants.end()) variants.push_back(r.variant);
  json::Json out = json::Json::array();
  for (const char* name : headline_metrics) {
    json::Json per_variant = json::Json::array();
    std::string unit;
    bool any = false;
    for (const std::string& variant : variants) {
      std::vector<double> values;
      std::size_t count = 0;
      for (std::size_t i = 0; i < runs.size(); ++i) {
        if (runs[i].variant != variant) continue;
        ++count;
        const auto it = figures[i].find(name);
        if (it == figures[i].end() || run::outcome_from_text(runs[i].status) != run::Outcome::completed) continue;
        unit = it->second.unit;
        if (!run::never_happened(it->second)) values.push_back(it->second.value);
      }
      const Cdf cdf = empirical_cdf(std::move(values), count);
      any = any || !cdf.x.empty();
      json::Json x = json::Json::array(), p = json::Json::array();
      for (double v : cdf.x) x.push_back(json::number(v));
      for (double v : cdf.p) p.push_back(json::number(v));
      per_variant.push_back({{"variant", variant}, {"runs", count}, {"x", std::move(x)}, {"p", std::move(p)}});
    }
    if (any) out.push_back({{"name", name}, {"unit", unit}, {"variants", std::move(per_variant)}});
  }
  return out;
}

}  // namespace

std::vector<std::size_t> traced_runs(const std::vector<ReportRun>& runs) {
  const std::vector<Group> groups = drawn_groups(runs);
  std::vector<std::size_t> traced;
  if (std::none_of(groups.begin(), groups.end(), [](const Group& g) { return g.runs.size() > 1; })) return traced;
  const std::size_t per_group = std::max<std::size_t>(1, trace_budget / std::max<std::size_t>(groups.size(), 1));
  for (const Group& g : groups)
    for (std::size_t k : evenly_spread(g.runs.size(), per_group)) traced.push_back(std::size_t(g.runs[k] - runs.data()));
  std::sort(traced.begin(), traced.end());
  return traced;
}

void write_report(const ReportInput& input, const fs::path& html_file) {
  const std::vector<Group> groups = drawn_groups(input.runs);
  std::vector<std::string> columns;  // the union over the logs, in order of first appearance
  for (const Group& g : groups)
    for (const ReportRun* run : g.runs) {
      const LogRows header(run->log_csv);
      for (const std::string& c : header.columns())
        if (std::find(columns.begin(), columns.end(), c) == columns.end()) columns.push_back(c);
    }

  Layout layout = make_layout(columns);
  const std::vector<SignalSpec> signals = layout.signals;  // before pruning: the data's order
  const bool band = std::any_of(groups.begin(), groups.end(), [](const Group& g) { return g.runs.size() > 1; });
  std::vector<GroupData> data;
  if (band) {
    double t_last = 0;
    for (const Group& g : groups)
      for (const ReportRun* run : g.runs) t_last = std::max(t_last, log_end_time(run->log_csv).value_or(0));
    const TimeBins bins(0, t_last, display_bins), trace_grid(0, t_last, trace_bins);
    std::set<const ReportRun*> traced;
    for (std::size_t i : traced_runs(input.runs)) traced.insert(&input.runs[i]);
    for (const Group& g : groups) data.push_back(band_data(g, signals, bins, trace_grid, traced));
  } else {
    for (const Group& g : groups) data.push_back(line_data(g, signals));
  }

  // An estimate that is zero throughout means no estimator fills that state: no estimate
  // curve and no estimation error for it.
  std::set<std::string> kept;
  for (std::size_t i = 0; i < signals.size(); ++i) {
    const bool estimate = signals[i].key.starts_with("est.");
    if (std::any_of(data.begin(), data.end(), [&](const GroupData& g) { return has_data(g, i, estimate); }))
      kept.insert(signals[i].key);
  }
  prune(layout, [&](const std::string& key) {
    if (key.starts_with("err.") && !kept.count("est." + key.substr(4))) return false;
    if (key.starts_with("sigma3.") && !kept.count("est." + key.substr(7))) return false;
    return kept.count(key) > 0;
  });

  const MetricsTable table = input.metrics.columns.empty() ? table_from_runs(input.runs) : input.metrics;
  std::string chart_data = data_json(layout, signals, data, band);
  if (input.runs.size() > 1) {
    // The runs table for any comparison; the CDFs only where a variant has several runs.
    const auto figures = headline_figures(input.runs);
    json::Json more = {{"runs", runs_data(input.runs, figures, html_file)}};
    if (band) more["cdfs"] = cdf_data(input.runs, figures);
    const std::string text = json::script_safe(json::dump(more, json::Layout::compact));
    // Into data_json's object: its closing '}' becomes ',' and the members of `more` follow.
    chart_data.back() = ',';
    chart_data.append(text, 1, std::string::npos);
  }
  const std::string page = render_page(input, table, layout, chart_data);
  write_text_file(html_file, page);
}

}  // namespace gnc::report
