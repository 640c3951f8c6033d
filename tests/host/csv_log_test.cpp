// The run log's rows: every number in its shortest round-trip text, integers as integers, no
// row lost or cut at the buffer's flushes.
#include <charconv>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "run/csv_log.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;

namespace {

template <class Number>
std::string reference_text(Number x) {
  char text[64];
  return {text, std::to_chars(text, text + sizeof text, x).ptr};
}

}  // namespace

TEST_CASE("the CSV log's rows, across its buffer's flushes: each number as std::to_chars writes it") {
  const fs::path file = gnc::test::scratch_file("csv_log.csv");
  using enum gnc::run::Number;
  const std::vector<gnc::run::Column> columns = {
      {"t_s", float64}, {"tick", integer}, {"held_m", float32}, {"noisy_m", float32}, {"x_m", float64}};
  std::string expected = "t_s,tick,held_m,noisy_m,x_m,schema_version\n";  // the layout's version last
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0, 1);
  {
    gnc::run::CsvLog log(file);
    log.begin(columns);
    double held = 0.25;
    // Enough rows to fill the 64 KiB buffer many times over.
    for (int tick = 0; tick < 20'000; ++tick) {
      if (tick % 7 == 0) held = noise(rng);  // a sample-and-hold sensor
      const double row[] = {tick / 1000.0, double(10 * tick), held, noise(rng), tick % 3 ? 1.5 : noise(rng)};
      log.row(row);
      // The tick as an integer: 100000, not 1e+05.
      expected += reference_text(row[0]) + ',' + std::to_string(10 * tick) + ',' +
                  reference_text(float(row[2])) + ',' + reference_text(float(row[3])) + ',' +
                  reference_text(row[4]) + ",1\n";
    }
    log.end();
  }
  std::ifstream in(file, std::ios::binary);
  std::stringstream written;
  written << in.rdbuf();
  fs::remove(file);
  REQUIRE(written.str().size() == expected.size());
  CHECK(written.str() == expected);
}
