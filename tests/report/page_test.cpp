#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <regex>

#include "common/error.hpp"
#include "report/cdf.hpp"
#include "report/layout.hpp"
#include "report/report.hpp"
#include "test_files.hpp"

using namespace gnc::report;
using namespace gnc::report::test;

namespace {

// A hover at 1 m with a small oscillation; the estimate is off by 1 cm when `with_estimate`.
double hover(const std::string& column, double t, bool with_estimate, double offset) {
  const bool estimate = column.starts_with("est_");
  if (estimate && !with_estimate) return 0;
  const std::string state = estimate ? column.substr(4) : column.starts_with("ref_") ? column.substr(4) : column;
  if (state == "z_m") return column.starts_with("ref_") ? -1 : -1 + 0.1 * std::sin(t) + offset + (estimate ? 0.01 : 0);
  if (state == "x_m") return 0.2 * t + offset;
  if (state == "y_m") return 0.1 * t * t;
  if (column.starts_with("motor") || column == "cmd_thrust_N") return 1.5;
  if (column == "guidance.waypoint_index") return t > 1 ? 1 : 0;
  return 0.01 * std::cos(t);
}

const char* const metrics_json = R"({"scenario": "", "name": "Hover", "seed": 7, "status": "completed",
  "message": "", "metrics": {"position_rms_error": {"value": 0.25, "unit": "m"},
  "max_tilt": {"value": 3.5, "unit": "deg"}, "flown": {"value": 2, "unit": "s"}}})";

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("report: the page has every chart of the thesis and the metrics rows and the scenario") {
  const auto dir = scratch("page_one_run");
  write_log(dir / "log.csv", 200, [](const std::string& c, double t) { return hover(c, t, true, 0); });
  ReportInput input{"gnclab report: Hover", "Hover", "name = \"Hover\" # x < 1 & y > 0\n",
                    {{"run", 7, dir / "log.csv", metrics_json, "completed", ""}}, {}};
  write_report(input, dir / "report.html");
  const std::string html = read_text(dir / "report.html");

  for (const char* id : {"position_x", "position_y", "position_height", "trajectory_xy", "velocity_vx",
                         "velocity_vy", "velocity_climb", "attitude_roll", "attitude_pitch", "attitude_yaw",
                         "rate_p", "rate_q", "rate_r", "error_x", "error_height", "error_yaw", "error_r",
                         "control_thrust", "control_tau_phi", "control_tau_theta", "control_tau_psi",
                         "motor_1", "motor_2", "motor_3", "motor_4", "debug_guidance_waypoint_index"})
    CHECK_MESSAGE(contains(html, fmt::format("id=\"chart-{}\"", id)), id);
  for (const char* metric : {"position_rms_error", "max_tilt", "flown"})
    CHECK_MESSAGE(contains(html, fmt::format("<tr data-metric=\"{}\">", metric)), metric);
  CHECK(contains(html, "<th>position_rms_error</th><td>m</td><td>0.25</td>"));
  CHECK(!contains(html, "class=\"best\""));  // nothing to compare a single run with
  CHECK(contains(html, "status <b class=\"status-ok\">completed</b>"));
  CHECK(contains(html, "seed 7"));
  CHECK(contains(html, "name = &quot;Hover&quot; # x &lt; 1 &amp; y &gt; 0"));
  // Self-contained: uPlot inline, nothing fetched, and one data block the page script reads.
  CHECK(contains(html, "https://github.com/leeoniya/uPlot (v1.6"));
  CHECK(!contains(html, "<link"));
  CHECK(!contains(html, " src="));
  CHECK(contains(html, "<script type=\"application/json\" id=\"report-data\">{\"band\":false"));
  CHECK(contains(html, "\"name\":\"run\",\"runs\":1,\"t\":[0,0.01,"));  // 200 rows: not decimated
}

TEST_CASE("report: the tracking error is reference - truth on each axis, and every sensor is drawn") {
  const auto dir = scratch("page_tracking");
  // Truth at x 0.25 m and 0.8 m high, asked for x 1 m and 1 m high; the gyro reads 0.01 rad/s.
  write_log(dir / "log.csv", 50, [](const std::string& c, double) {
    if (c == "x_m") return 0.25;
    if (c == "ref_x_m") return 1.0;
    if (c == "z_m") return -0.8;
    if (c == "ref_z_m") return -1.0;
    if (c == "gyro_x_rad_s") return 0.01;
    return 0.0;
  });
  write_report({"t", "", "", {{"run", 1, dir / "log.csv", "", "completed", ""}}, {}}, dir / "report.html");
  const std::string html = read_text(dir / "report.html");
  CHECK(contains(html, "\"trk.x\":[0.75,0.75,"));      // 1 - 0.25
  CHECK(contains(html, "\"trk.y\":[0,0,"));
  CHECK(contains(html, "\"trk.height\":[0.2,0.2,"));   // height: 1 - 0.8, z down
  CHECK(contains(html, "\"sensor.gyro_x\":[0.572958,")); // 0.01 rad/s in deg/s
  for (const char* id : {"tracking_x", "tracking_y", "tracking_height", "sensor_accel_x", "sensor_accel_z",
                         "sensor_gyro_z", "sensor_mag_y", "sensor_baro", "sensor_range", "sensor_flow_y"})
    CHECK_MESSAGE(contains(html, fmt::format("id=\"chart-{}\"", id)), id);
}

TEST_CASE("report: an estimate that is zero throughout gives no estimate curve and no estimation error") {
  const auto dir = scratch("page_no_estimate");
  write_log(dir / "log.csv", 50, [](const std::string& c, double t) { return hover(c, t, false, 0); });
  write_report({"r", "", "", {{"run", 1, dir / "log.csv", "", "completed", ""}}, {}}, dir / "report.html");
  const std::string html = read_text(dir / "report.html");
  CHECK(contains(html, "id=\"chart-position_x\""));
  CHECK(!contains(html, "id=\"chart-error_x\""));
  CHECK(!contains(html, "Estimation error"));
  CHECK(!contains(html, "\"est.x\""));
  CHECK(contains(html, "No metrics"));
}

namespace {

// A variant's statistics cell: median, its interval, mean, std, worst, over `count` runs.
MetricCell statistics(double median, double mean, double std, double worst, std::size_t count, bool best = false) {
  MetricCell c;
  c.median = median;
  c.median_low = median - 0.01;
  c.median_high = median + 0.01;
  c.mean = mean;
  c.std = std;
  c.worst = worst;
  c.count = count;
  c.best = best;
  return c;
}

}  // namespace

TEST_CASE("report: Monte Carlo groups are drawn as the median, a 10-90 % band and per-seed traces") {
  const auto dir = scratch("page_compare");
  std::vector<ReportRun> runs;
  for (const std::string variant : {"pid", "lqr"}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const auto log = dir / fmt::format("{}_{}.csv", variant, seed);
      const double offset = 0.01 * double(seed) + (variant == "lqr" ? 0.1 : 0);
      write_log(log, 300, [&](const std::string& c, double t) { return hover(c, t, true, offset); });
      runs.push_back({variant, seed, log, "", seed == 3 && variant == "lqr" ? "crashed" : "completed",
                      "hit the ground"});
    }
  }
  write_report({"compare", "Hover", "", runs, {}}, dir / "report.html");
  const std::string html = read_text(dir / "report.html");

  CHECK(contains(html, "{\"band\":true"));
  CHECK(contains(html, "\"name\":\"pid\",\"runs\":3"));
  CHECK(contains(html, "\"name\":\"lqr\",\"runs\":3"));
  // The statistics over every run, per signal...
  CHECK(contains(html, "\"x\":{\"median\":["));
  CHECK(contains(html, ",\"low\":["));
  CHECK(contains(html, ",\"high\":["));
  CHECK(!contains(html, "\"mean\":["));  // ...not the mean, a path no vehicle flew
  // ...and each of the three seeds (within the budget of 50) as its own trace.
  for (int seed = 1; seed <= 3; ++seed) CHECK(contains(html, fmt::format("{{\"seed\":{},\"t\":[", seed)));
  // x = 0.2 t + offset: seed 2 of pid is 0.02 above 0.2 t; its first trace bin (250 bins over
  // 2.99 s: 0.012 s, rows t = 0 and 0.01) averages x = 0.001 + 0.02.
  CHECK(contains(html, "{\"seed\":2,\"t\":[0.00598,"));
  CHECK(contains(html, "\"x\":[0.021,"));
  CHECK(contains(html, "2 variants x seeds 1-3 &middot; 6 runs: <b class=\"status-ok\">5 completed</b>, "
                       "<b class=\"status-failed\">1 crashed</b>"));
  CHECK(contains(html, "<li>lqr seed 3: <b>crashed</b>: hit the ground</li>"));
}

TEST_CASE("report: at most 50 runs are drawn as traces, spread evenly over the seeds, first and last") {
  const auto dir = scratch("page_trace_budget");
  std::vector<ReportRun> runs;
  for (uint64_t seed = 1; seed <= 120; ++seed) {  // two groups of 60: 25 traces each
    const auto log = dir / fmt::format("{}.csv", seed);
    write_log(log, 5, [&](const std::string& c, double t) { return hover(c, t, false, 0.001 * double(seed)); });
    runs.push_back({seed <= 60 ? "a" : "b", seed, log, "", "completed", ""});
  }
  write_report({"many", "", "", runs, {}}, dir / "report.html");
  const std::string html = read_text(dir / "report.html");
  std::size_t traces = 0;
  for (std::size_t p = 0; (p = html.find("{\"seed\":", p)) != std::string::npos; ++p) ++traces;
  CHECK(traces == 50);
  // Group a: 25 of seeds 1..60, every 59/24 = 2.46 seeds: 1, 3(.46), ..., 60.
  CHECK(contains(html, "{\"seed\":1,"));
  CHECK(contains(html, "{\"seed\":60,"));
  CHECK(contains(html, "{\"seed\":61,"));
  CHECK(contains(html, "{\"seed\":120,"));
  CHECK(!contains(html, "{\"seed\":2,"));
  // The same input, the same page: the choice is deterministic.
  write_report({"many", "", "", runs, {}}, dir / "again.html");
  CHECK(read_text(dir / "again.html") == html);
}

TEST_CASE("report: a compare's table says how the runs ended and over how many runs each figure is") {
  const auto dir = scratch("page_compare_table");
  write_log(dir / "log.csv", 50, [](const std::string& c, double t) { return hover(c, t, true, 0); });
  MetricsTable table;
  table.columns = {{"position_rms_error", "m", Better::lower}, {"flown", "s", Better::higher}};
  MetricsRow pid{"pid", 20, {}, true, {statistics(0.30, 0.31, 0.02, 0.33, 20, true), statistics(60, 60, 0, 60, 20)}};
  pid.outcomes[std::size_t(gnc::run::Outcome::completed)] = 20;
  MetricsRow lqr{"omega_c_2.43", 20, {}, false, {statistics(0.1, 0.2, 0.05, 0.28, 2), statistics(1.5, 2, 0.7, 1.5, 2)}};
  lqr.outcomes[std::size_t(gnc::run::Outcome::completed)] = 2;
  lqr.outcomes[std::size_t(gnc::run::Outcome::crashed)] = 18;
  table.rows = {pid, lqr};
  table.best_rule = "the stated rule";
  write_report({"compare", "Hover", "", {{"pid", 1, dir / "log.csv", "", "completed", ""},
                                         {"omega_c_2.43", 1, dir / "log.csv", "", "crashed", ""}}, table},
               dir / "report.html");
  const std::string html = read_text(dir / "report.html");
  // The success rate first, then the crashes as a figure of their own: 18/20.
  CHECK(contains(html, "<tr data-metric=\"success\"><th>success</th><td>runs</td><td>20/20 <small>100 %</small></td>"
                       "<td class=\"bad\">2/20 <small>10 %</small></td></tr>"));
  CHECK(contains(html, ">crashed</th><td>runs</td><td>0/20</td><td class=\"bad\">18/20</td></tr>"));
  // A variant with failed runs is marked in its heading and never shaded best.
  CHECK(contains(html, "<th class=\"unranked\""));
  CHECK(contains(html, ">omega_c_2.43!</th>"));
  CHECK(std::regex_search(html, std::regex("data-metric=\"position_rms_error\"><th>position_rms_error</th><td>m</td>"
                                           "<td class=\"best\"[^>]*>0\\.3 .*n 20/20</span></small></td><td>0\\.1 .*n 2/20</span></small></td>")));
  CHECK(contains(html, "Shaded: the stated rule"));
}

TEST_CASE("report: a single run's table says never where gnclab run does, not -1") {
  const auto dir = scratch("page_never");
  write_log(dir / "log.csv", 50, [](const std::string& c, double t) { return hover(c, t, true, 0); });
  const std::string metrics = R"({"status": "completed", "metrics": {"z_settling_time": {"value": -1, "unit": "s"},
    "recovery_entered": {"value": -1, "unit": "s"}, "x_overshoot": {"value": -1, "unit": "m"}}})";
  write_report({"r", "", "", {{"run", 1, dir / "log.csv", metrics, "completed", ""}}, {}}, dir / "report.html");
  const std::string html = read_text(dir / "report.html");
  CHECK(contains(html, "<th>z_settling_time</th><td>s</td><td>never</td>"));
  CHECK(contains(html, "<th>recovery_entered</th><td>s</td><td>never</td>"));
  CHECK(contains(html, "<th>x_overshoot</th><td>m</td><td>-1</td>"));  // a number, not an event
}

TEST_CASE("report: an output that cannot be written is one clear error") {
  const auto dir = scratch("page_unwritable");
  write_log(dir / "log.csv", 10, [](const std::string& c, double t) { return hover(c, t, true, 0); });
  CHECK_THROWS_WITH_AS(write_report({"r", "", "", {{"run", 1, dir / "log.csv", "", "completed", ""}}, {}},
                                    dir / "no_such_folder" / "report.html"),
                       doctest::Contains("cannot write '"), gnc::Error);
}

TEST_CASE("report: a CDF is the share of all runs at or below each value, failed runs never reached") {
  // Five runs: three values, one NaN (no value), one infinite (never settled): tops out at 3/5.
  const Cdf cdf = empirical_cdf({3, 1, 2, std::nan(""), INFINITY}, 5);
  CHECK(cdf.x == std::vector<double>{1, 2, 3});
  CHECK(cdf.p == std::vector<double>{0.2, 0.4, 0.6});
  // Equal values are one step, at their highest rank.
  CHECK(empirical_cdf({1, 1, 2}, 4).p == std::vector<double>{0.5, 0.75});
  // 1000 values keep 400 steps at evenly spaced ranks, the largest value at its true share.
  std::vector<double> many;
  for (int i = 1; i <= 1000; ++i) many.push_back(i);
  const Cdf kept = empirical_cdf(many, 2000, 400);
  CHECK(kept.x.size() == 400);
  CHECK(kept.x.front() == 3);  // rank ceil(1000 / 400) = 3
  CHECK(kept.p.front() == 3.0 / 2000);
  CHECK(kept.x.back() == 1000);
  CHECK(kept.p.back() == 0.5);  // 1000 of 2000 runs
  CHECK(empirical_cdf({}, 3).x.empty());
}

TEST_CASE("report: a compare's page holds every run for the runs table and each variant's CDFs") {
  const auto dir = scratch("page_runs_table");
  std::vector<ReportRun> runs;
  for (const std::string variant : {"pid", "lqr"})
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      const auto folder = dir / variant / fmt::format("seed_{}", seed);
      std::filesystem::create_directories(folder);
      write_log(folder / "log.csv", 50, [&](const std::string& c, double t) { return hover(c, t, false, 0.01 * double(seed)); });
      const bool crashed = variant == "lqr" && seed == 3;
      const double error = (variant == "pid" ? 0.1 : 0.2) * double(seed);
      const std::string metrics = fmt::format(
          R"({{"status": "{}", "metrics": {{"position_rms_error": {{"value": {}, "unit": "m"}},
          "mission_completed": {{"value": {}, "unit": ""}}, "mission_time": {{"value": {}, "unit": "s"}}}}}})",
          crashed ? "crashed" : "completed", error, seed == 2 ? 0 : 1, seed == 2 ? "\"never\"" : "12.5");
      runs.push_back({variant, seed, folder / "log.csv", metrics, crashed ? "crashed" : "completed",
                      crashed ? "hit the ground" : "", folder, seed == 1, crashed ? 1.25 : 2.0});
    }
  write_report({"compare", "Hover", "", runs, {}}, dir / "report.html");
  const std::string html = read_text(dir / "report.html");
  // Every run: variant index, seed, outcome, end time, its folder from the report's, own report,
  // message, mission completed, the headline figures (mission_time, position_rms_error), then
  // the log file the run has.
  CHECK(contains(html, "\"runs\":{\"variants\":[\"pid\",\"lqr\"],\"metrics\":[{\"name\":\"mission_time\",\"unit\":\"s\"},"
                       "{\"name\":\"position_rms_error\",\"unit\":\"m\"}]"));
  CHECK(contains(html, "[0,1,\"completed\",2,\"pid/seed_1\",true,\"\",true,12.5,0.1,\"log.csv\"]"));
  CHECK(contains(html, "[0,2,\"completed\",2,\"pid/seed_2\",false,\"\",false,\"never\",0.2,\"log.csv\"]"));
  // Figures at 6 significant digits for display: 0.2 * 3 is 0.6000000000000001 in metrics.json.
  CHECK(contains(html, "[1,3,\"crashed\",1.25,\"lqr/seed_3\",false,\"hit the ground\",true,12.5,0.6,\"log.csv\"]"));
  // The CDFs over all of a variant's runs, from the completed ones: lqr's crashed run never
  // reaches its CDF (2 of 3); a mission never completed is no time (pid: 2 of 3).
  CHECK(contains(html, "\"cdfs\":[{\"name\":\"mission_time\",\"unit\":\"s\",\"variants\":[{\"variant\":\"pid\","
                       "\"runs\":3,\"x\":[12.5],\"p\":[0.6666666666666666]}"));
  CHECK(contains(html, "{\"name\":\"position_rms_error\",\"unit\":\"m\",\"variants\":[{\"variant\":\"pid\",\"runs\":3,"
                       "\"x\":[0.1,0.2,0.30000000000000004],\"p\":[0.3333333333333333,0.6666666666666666,1]},"
                       "{\"variant\":\"lqr\",\"runs\":3,\"x\":[0.2,0.4],\"p\":[0.3333333333333333,0.6666666666666666]}]}"));
}

TEST_CASE("report: the runs drawn as traces are the same in the page and for their own reports") {
  std::vector<ReportRun> runs;
  const auto dir = scratch("page_traced");
  write_log(dir / "log.csv", 5, [](const std::string& c, double t) { return hover(c, t, false, 0); });
  for (uint64_t seed = 1; seed <= 100; ++seed) runs.push_back({seed % 2 ? "a" : "b", seed, dir / "log.csv", "", "completed", ""});
  runs[4].log_csv.clear();  // no log: not drawn, never traced
  const std::vector<std::size_t> traced = traced_runs(runs);
  CHECK(traced.size() == 50);  // 25 per group
  CHECK(traced.front() == 0);  // a's first run (seed 1)...
  CHECK(std::find(traced.begin(), traced.end(), 99) != traced.end());  // ...and b's last (seed 100)
  CHECK(std::find(traced.begin(), traced.end(), 4) == traced.end());
  CHECK(traced_runs({runs[0], runs[1]}).empty());  // one run per group: no traces
}

namespace {

// The columns of test_files.hpp's log and `extra`, each row value(column, t) at 100 Hz.
void write_log_with(const std::filesystem::path& file, int rows, const std::vector<std::string>& extra,
                    const std::function<double(const std::string&, double)>& value) {
  std::vector<std::string> columns = log_columns();
  columns.insert(columns.end(), extra.begin(), extra.end());
  std::ofstream out(file);
  for (std::size_t i = 0; i < columns.size(); ++i) out << (i ? "," : "") << columns[i];
  out << '\n';
  for (int r = 0; r < rows; ++r)
    for (std::size_t i = 0; i < columns.size(); ++i)
      out << (i ? "," : "") << (i == 0 ? r * 0.01 : i == 1 ? r : value(columns[i], r * 0.01)) << (i + 1 == columns.size() ? "\n" : "");
}

}  // namespace

TEST_CASE("report: a variance signal var_<field> in the field's unit squared is the state's") {
  const std::vector<std::string> columns = {"t_s", "z_m", "navigation.var_z_m", "navigation.var_z_m^2",
                                            "navigation[2].var_vz_m^2/s^2", "att.var_phi_rad^2", "var_x_m^2"};
  CHECK(variance_column(columns, "z_m") == "navigation.var_z_m^2");  // not var_z_m: a unit of m
  CHECK(variance_column(columns, "vz_m_s") == "navigation[2].var_vz_m^2/s^2");
  CHECK(variance_column(columns, "phi_rad") == "att.var_phi_rad^2");
  CHECK(variance_column(columns, "x_m").empty());  // no slot: not a debug signal
  CHECK(variance_column(columns, "p_rad_s").empty());
  // Two estimators declaring one: the chain's last writes the estimate.
  CHECK(variance_column({"a.var_y_m^2", "b.var_y_m^2"}, "y_m") == "b.var_y_m^2");
}

TEST_CASE("report: the estimation error is estimate - truth with 3 sqrt(var) around it where declared") {
  const auto dir = scratch("page_sigma");
  // The height estimate 1 cm high; var_z 0.01 m^2 (3 sigma 0.3 m), var_phi 1e-4 rad^2 (3 sigma
  // 0.03 rad = 1.71887 deg).
  write_log_with(dir / "log.csv", 50, {"nav.var_z_m^2", "nav.var_phi_rad^2"}, [](const std::string& c, double) {
    if (c == "z_m") return -1.0;
    if (c == "est_z_m") return -1.01;
    if (c == "est_phi_rad" || c == "est_x_m") return 0.001;
    if (c == "nav.var_z_m^2") return 0.01;
    if (c == "nav.var_phi_rad^2") return 1e-4;
    return 0.0;
  });
  write_report({"t", "", "", {{"run", 1, dir / "log.csv", "", "completed", ""}}, {}}, dir / "report.html");
  const std::string html = read_text(dir / "report.html");
  CHECK(contains(html, "Estimation error (estimate - truth)"));
  CHECK(contains(html, "\"err.height\":[0.01,0.01,"));  // 1.01 - 1: the estimate is higher
  CHECK(contains(html, "\"err.x\":[0.001,"));
  CHECK(contains(html, "\"sigma3.height\":[0.3,0.3,"));
  CHECK(contains(html, "\"sigma3.roll\":[1.71887,"));
  CHECK(!contains(html, "\"sigma3.x\""));  // no var_x declared: no band
  CHECK(contains(html, "{\"signal\":\"sigma3.height\",\"signal_y\":\"\",\"label\":\"3 sigma\",\"kind\":\"bound\"}"));
}

TEST_CASE("report: the three trajectory projections, each with its axes' directions") {
  const auto dir = scratch("page_projections");
  write_log(dir / "log.csv", 50, [](const std::string& c, double t) { return hover(c, t, true, 0); });
  write_report({"t", "", "", {{"run", 1, dir / "log.csv", "", "completed", ""}}, {}}, dir / "report.html");
  const std::string html = read_text(dir / "report.html");
  CHECK(contains(html, "\"id\":\"trajectory_xy\",\"title\":\"x-y, seen from above\",\"unit\":\"m\",\"xy\":true,"
                       "\"horizontal\":\"east: y [m]\",\"vertical\":\"north: x [m]\","
                       "\"series\":[{\"signal\":\"x\",\"signal_y\":\"y\""));
  CHECK(contains(html, "\"id\":\"trajectory_xz\",\"title\":\"x-z, seen from the east\",\"unit\":\"m\",\"xy\":true,"
                       "\"horizontal\":\"north: x [m]\",\"vertical\":\"up: -z [m]\","
                       "\"series\":[{\"signal\":\"height\",\"signal_y\":\"x\""));
  CHECK(contains(html, "\"id\":\"trajectory_yz\",\"title\":\"y-z, seen from the south\",\"unit\":\"m\",\"xy\":true,"
                       "\"horizontal\":\"east: y [m]\",\"vertical\":\"up: -z [m]\","
                       "\"series\":[{\"signal\":\"height\",\"signal_y\":\"y\""));
}

TEST_CASE("report: a fault window spans the ticks with a fault active, at the log's full rate") {
  const auto dir = scratch("page_faults");
  // Active from tick 20 (0.2 s) to tick 29; inactive again at 0.3 s; a second from 0.45 s on.
  write_log_with(dir / "log.csv", 50, {"faults_active"}, [](const std::string& c, double t) {
    if (c != "faults_active") return 0.0;
    return (t > 0.195 && t < 0.295) || t > 0.445 ? 1.0 : 0.0;
  });
  write_report({"t", "", "", {{"run", 1, dir / "log.csv", "", "completed", ""}}, {}}, dir / "report.html");
  const std::string html = read_text(dir / "report.html");
  CHECK(contains(html, "\"faults\":[[0.2,0.3],[0.45,0.49]]"));
  CHECK(contains(html, "id=\"chart-faults\""));
}
