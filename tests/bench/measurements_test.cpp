// Reading thrust-bench CSV files as spreadsheets and bench loggers write them.
#include <doctest/doctest.h>
#include <fstream>
#include <string>
#include <vector>

#include "bench/measurements.hpp"
#include "common/error.hpp"
#include "scratch.hpp"

using namespace gnc;

namespace {

std::filesystem::path csv_file(const std::string& name, const std::string& text) {
  const std::filesystem::path file = test::scratch_file(name);
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

std::string error_of(const std::filesystem::path& file) {
  try {
    bench::read_measurements(file);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

bool same(const std::vector<bench::Sample>& a, const std::vector<bench::Sample>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].motor != b[i].motor || a[i].command != b[i].command || a[i].thrust_g != b[i].thrust_g)
      return false;
  return true;
}

const std::string plain = "motor,command_pct,thrust_g\n1,0,0.1\n1,50,198.5\n2,50,201\n";

}  // namespace

TEST_CASE("bench CSV: every line is read, the last one without its newline too") {
  const std::vector<bench::Sample> s = bench::read_measurements(
      csv_file("unterminated.csv", "motor,command_pct,thrust_g\n1,0,0.1\n1,50,198.5"));
  REQUIRE(s.size() == 2);
  CHECK(s[1].command == 0.5);
  CHECK(s[1].thrust_g == 198.5);
  // Issue 17: a malformed last line was taken for a truncated log row and dropped in silence.
  CHECK(error_of(csv_file("garbage.csv", "motor,command_pct,thrust_g\n1,0,0.1\n1,50,garbage")) ==
        test::scratch_file("garbage.csv").string() + ":3: thrust_g 'garbage' is not a number");
}

TEST_CASE("bench CSV: other columns, text or numbers, are ignored as the help says") {
  const std::vector<bench::Sample> s = bench::read_measurements(csv_file(
      "notes.csv", "time,motor,note,command_pct,thrust_g\n"
                   "10:01,1,warm-up,0,0.1\n10:02,1,\"fan on, door open\",50,198.5\n"
                   "10:03,2,,50,201\n"));
  CHECK(same(s, bench::read_measurements(csv_file("plain.csv", plain))));
}

TEST_CASE("bench CSV: a spreadsheet's BOM, quoted header, ', ' separators and CRLF read alike") {
  const std::vector<bench::Sample> expected = bench::read_measurements(csv_file("plain.csv", plain));
  CHECK(same(bench::read_measurements(csv_file("bom.csv", "\xEF\xBB\xBF" + plain)), expected));
  CHECK(same(bench::read_measurements(csv_file(
                 "quoted.csv", "\"motor\",\"command_pct\",\"thrust_g\"\n\"1\",\"0\",\"0.1\"\n"
                               "1,50,198.5\n2,50,201\n")),
             expected));
  CHECK(same(bench::read_measurements(csv_file(
                 "spaced.csv", "motor, command_pct, thrust_g\r\n1, 0, 0.1\r\n1, 50, 198.5\r\n"
                               "\r\n2, 50, 201\r\n\r\n")),
             expected));
}

TEST_CASE("bench CSV: errors name the file and line and say what is wrong") {
  CHECK(error_of(csv_file("no_motor.csv", "motors,command_pct,thrust_g\n1,0,0\n")).ends_with(
      "no_motor.csv:1: no 'motor' column in the header; give the columns motor, command_pct, "
      "thrust_g"));
  CHECK(error_of(csv_file("open_quote.csv", "motor,command_pct,thrust_g\n1,0,\"0.1\n")).ends_with(
      "open_quote.csv:2: a quote is not closed"));
  CHECK(error_of(csv_file("short.csv", "motor,command_pct,thrust_g\n1,0\n")).ends_with(
      "short.csv:2: 2 values, but the 'thrust_g' column is number 3"));
  CHECK(error_of(csv_file("empty_value.csv", "motor,command_pct,thrust_g\n1,,0.1\n")).ends_with(
      "empty_value.csv:2: command_pct '' is not a number"));
  CHECK(error_of(csv_file("header_only.csv", "motor,command_pct,thrust_g\n")).ends_with(
      "header_only.csv: no readings below the header"));
}
