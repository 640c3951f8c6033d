#include <cmath>
#include <doctest/doctest.h>

#include "common/error.hpp"
#include "report/csv_reader.hpp"
#include "report/report.hpp"
#include "test_files.hpp"

using namespace gnc::report;
using gnc::report::test::scratch;
using gnc::report::test::write_text;

namespace {
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const gnc::Error& e) {
    return e.what();
  }
  return "no error";
}

std::vector<std::vector<double>> read_all(const std::filesystem::path& file) {
  CsvReader reader(file);
  std::vector<std::vector<double>> rows;
  std::vector<double> row;
  while (reader.next(row)) rows.push_back(row);
  return rows;
}
}  // namespace

TEST_CASE("report: the CSV reader gives the column names and every number") {
  const auto file = scratch("csv_ok") / "log.csv";
  write_text(file, "t_s,x_m,flag\n0,1.5,0\n0.01,-2e-3,nan\r\n0.02,inf,1\n");
  CsvReader reader(file);
  CHECK(reader.columns() == std::vector<std::string>{"t_s", "x_m", "flag"});
  const auto rows = read_all(file);
  REQUIRE(rows.size() == 3);
  CHECK(rows[1][1] == -2e-3);
  CHECK(std::isnan(rows[1][2]));
  CHECK(std::isinf(rows[2][1]));
  CHECK(last_row_time(file) == 0.02);
}

TEST_CASE("report: a malformed CSV row is an error naming the file and line") {
  const auto dir = scratch("csv_bad");
  write_text(dir / "short.csv", "t_s,x_m,y_m\n0,1,2\n0.01,1\n");
  CHECK(error_of([&] { read_all(dir / "short.csv"); }).ends_with("short.csv:3: 2 values, the header has 3 columns"));
  write_text(dir / "long.csv", "t_s,x_m\n0,1,2\n");
  CHECK(error_of([&] { read_all(dir / "long.csv"); }).ends_with("long.csv:2: 3 values, the header has 2 columns"));
  write_text(dir / "text.csv", "t_s,x_m\n0,1\n0.01,1\n0.02,fast\n");
  CHECK(error_of([&] { read_all(dir / "text.csv"); }).ends_with("text.csv:4: column 2 ('x_m'): 'fast' is not a number"));
  write_text(dir / "empty.csv", "");
  CHECK(error_of([&] { CsvReader r(dir / "empty.csv"); }).ends_with("empty.csv:1: no header row; is this a gnclab log?"));
  CHECK(error_of([&] { CsvReader r(dir / "absent.csv"); }).find("cannot open") != std::string::npos);
}

TEST_CASE("report: a last line cut off mid-write is ignored and a complete one is kept") {
  const auto dir = scratch("csv_cut");
  write_text(dir / "cut.csv", "t_s,x_m,y_m\n0,1,2\n0.01,1,2\n0.02,1");  // a crashed run's log
  CHECK(read_all(dir / "cut.csv").size() == 2);
  CHECK(last_row_time(dir / "cut.csv") == 0.01);
  write_text(dir / "no_newline.csv", "t_s,x_m\n0,1\n0.01,3");
  CHECK(read_all(dir / "no_newline.csv").size() == 2);
  write_text(dir / "header_only.csv", "t_s,x_m\n");
  CHECK(read_all(dir / "header_only.csv").empty());
  CHECK(!last_row_time(dir / "header_only.csv"));
}

TEST_CASE("report: metrics.json gives status, seed and every metric with its unit") {
  const RunMetrics m = parse_metrics_json(R"({
    "scenario": "scenarios/demo/hover_waypoints.toml", "name": "Hover \"and\" waypoints",
    "seed": 42, "status": "crashed", "message": "t = 3 s: hit the ground", "end_time_s": 3,
    "ticks": 357, "metrics": {"flown": {"value": 3, "unit": "s"},
                              "x_settling_time": {"value": "never", "unit": "s"},
                              "position_rms_error": {"value": "NaN", "unit": "m"}}})");
  CHECK(m.scenario_file == "scenarios/demo/hover_waypoints.toml");
  CHECK(m.name == "Hover \"and\" waypoints");
  CHECK(m.seed == 42);
  CHECK(m.status == "crashed");
  CHECK(m.message == "t = 3 s: hit the ground");
  REQUIRE(m.metrics.size() == 3);
  CHECK(m.metrics[0].name == "flown");
  CHECK(m.metrics[0].unit == "s");
  CHECK(m.metrics[1].value == -1);  // never settled: the sentinel the tables print as "never"
  CHECK(std::isnan(m.metrics[2].value));
}

TEST_CASE("report: malformed metrics.json is an error naming line and column") {
  CHECK(error_of([] { parse_metrics_json("{\n  \"seed\": 1\n  \"status\": \"completed\"\n}"); }) ==
        "line 3, column 10: syntax error while parsing object - unexpected string literal; expected '}'");
  CHECK(error_of([] { parse_metrics_json("[1, 2]"); }) == "line 1, column 1: expected an object");
}
