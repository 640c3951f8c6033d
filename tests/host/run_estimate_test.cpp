// What gnclab check says a run will cost is what the run then does.
#include <doctest/doctest.h>
#include <filesystem>

#include "plugins/registry.hpp"
#include "run/csv_log.hpp"
#include "run/flight_computer.hpp"
#include "run/run_estimate.hpp"
#include "run/simulation.hpp"
#include "scenario/scenario.hpp"
#include "scratch.hpp"

namespace {

// Counts what a run writes.
class CountingLog final : public gnc::run::LogSink {
 public:
  void begin(const std::vector<gnc::run::Column>& c) override { columns = c.size(); }
  void row(const double*) override { ++rows; }
  void end() override {}
  std::size_t columns = 0, rows = 0;
};

}  // namespace

TEST_CASE("run estimate: the log's rows and columns are the run's, decimated or not") {
  gnc::plugins::Registry registry;
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  for (const char* file : {"demo/hover_waypoints.toml", "representative/sim3_full_lqr_waypoints.toml"}) {
    CAPTURE(file);
    gnc::scenario::Scenario sc = gnc::scenario::load_scenario(
        std::filesystem::path(GNCLAB_SOURCE_DIR) / "scenarios" / file, registry);
    // 7140 ticks after tick 0 at 119 Hz over 60 s: a multiple of 7, not of 11 (one extra row).
    for (uint64_t decimation : {1, 7, 11}) {
      CAPTURE(decimation);
      sc.output.log_decimation = decimation;
      const auto computer = gnc::run::make_host_flight_computer(sc);
      const gnc::run::RunEstimate e = gnc::run::estimate_run(sc, computer->signals());
      CountingLog log;
      const gnc::run::RunResult result = gnc::run::simulate(sc, &log, *computer);
      REQUIRE(result.status == gnc::run::RunStatus::completed);
      CHECK(e.flight_ticks == 7141);
      CHECK(e.physics_steps == 60000);  // 60 s at 1 kHz
      CHECK(e.log_rows == log.rows);
      CHECK(e.log_columns == log.columns);
    }
  }
}

TEST_CASE("run estimate: the log's size is within 40 % above the CSV the run writes") {
  // The estimate takes the widest numbers measured on the shipped logs: never below the file,
  // and above it by what the demo's many zeros save (its floats take 6.6 characters, not 10).
  gnc::plugins::Registry registry;
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  for (const char* file : {"demo/hover_waypoints.toml", "representative/sim3_full_lqr_waypoints.toml"}) {
    CAPTURE(file);
    const gnc::scenario::Scenario sc = gnc::scenario::load_scenario(
        std::filesystem::path(GNCLAB_SOURCE_DIR) / "scenarios" / file, registry);
    const auto computer = gnc::run::make_host_flight_computer(sc);
    const gnc::run::RunEstimate e = gnc::run::estimate_run(sc, computer->signals());
    const std::filesystem::path csv = gnc::test::scratch_file("estimate_log.csv");
    {
      gnc::run::CsvLog log(csv);
      REQUIRE(gnc::run::simulate(sc, &log, *computer).status == gnc::run::RunStatus::completed);
    }
    const double actual = double(std::filesystem::file_size(csv));
    CHECK(double(e.log_bytes) >= actual);
    CHECK(double(e.log_bytes) <= 1.4 * actual);
  }
}

TEST_CASE("run estimate: the description names the work and the log") {
  gnc::run::RunEstimate e{60000, 7141, 28055, 7141, 80, 6600000};
  CHECK(gnc::run::describe(e) == "60000 physics steps, 7141 flight ticks, 28055 sensor samples; "
                                 "log 7141 rows x 80 columns, about 6.6 MB");
  e.log_rows = 0;
  CHECK(gnc::run::describe(e).ends_with("; no log"));
}
