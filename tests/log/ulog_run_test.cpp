// A whole run's log.ulg: each topic at its own instants, byte-identical for the same scenario
// and seed, and its flight-tick export equal, byte for byte, to the CSV log of the same run.
#include <algorithm>
#include <cmath>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <memory>
#include <string>
#include <vector>

#include "common/text_file.hpp"
#include "log/export.hpp"
#include "log/ulog_reader.hpp"
#include "run/csv_log.hpp"
#include "run/flight_computer.hpp"
#include "run/simulation.hpp"
#include "run/ulog_recorder.hpp"
#include "scenario/scenario.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using gnc::run::RunStatus;
using gnc::test::scratch_file;

namespace {

// The scenario's plugins stay loaded for the test's whole run: the registry owns them.
gnc::scenario::Scenario load(const std::string& relative) {
  static gnc::plugins::Registry registry = [] {
    gnc::plugins::Registry r;
    r.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
    return r;
  }();
  return gnc::scenario::load_scenario(fs::path(GNCLAB_SOURCE_DIR) / "scenarios" / relative, registry);
}

// Flies `sc` with both logs on: log.ulg and log.csv of the same flight.
RunStatus fly_both(const gnc::scenario::Scenario& sc, const fs::path& ulg, const fs::path& csv) {
  gnc::run::UlogRecorder ulog(ulg, sc.output.log_decimation);
  gnc::run::CsvLog table(csv);
  return gnc::run::simulate(sc, gnc::run::RunLogs{&table, &ulog}).status;
}

std::string bytes_of(const fs::path& file) { return *gnc::read_text_file(file); }

}  // namespace

TEST_CASE("a run's log.ulg holds each sensor at its own sample instants and the flight topics at each tick") {
  const gnc::scenario::Scenario sc = load("representative/sim3_full_lqr_waypoints.toml");
  const fs::path ulg = scratch_file("sim3.ulg"), csv = scratch_file("sim3.csv");
  REQUIRE(fly_both(sc, ulg, csv) == RunStatus::completed);
  const gnc::ulog::Log log = gnc::ulog::read(ulg);
  CHECK(log.warnings.empty());
  const double duration_s = sc.simulation.duration_s;
  // Each clock's instants k / rate from 0 to the end, both ends included.
  auto expect_instants = [&](const char* topic, double rate_hz) {
    CAPTURE(topic);
    const gnc::ulog::Topic* t = log.topic(topic);
    REQUIRE(t);
    const std::size_t expected = std::size_t(std::floor(duration_s * rate_hz + 1e-9)) + 1;
    REQUIRE(t->count() == expected);
    const gnc::ulog::Field& t_s = *t->field("t_s");
    for (std::size_t k = 0; k < t->count(); ++k) {
      const double exact = double(k) / rate_hz;
      REQUIRE(std::abs(t->value(k, t_s) - exact) < 1e-9);
      REQUIRE(t->timestamp(k) == uint64_t(std::llround(t->value(k, t_s) * 1e6)));
      if (k) REQUIRE(t->timestamp(k) >= t->timestamp(k - 1));
    }
  };
  expect_instants("imu", sc.sensors.imu_hz);
  expect_instants("magnetometer", sc.sensors.mag_hz);
  expect_instants("barometer", sc.sensors.baro_hz);
  expect_instants("ultrasonic", sc.sensors.range_hz);
  expect_instants("optical_flow", sc.sensors.flow_hz);
  for (const char* topic : {"truth", "estimate", "reference", "command", "motors", "wind"})
    expect_instants(topic, sc.flight.rate_hz);
  // The mode: calibrating first, then flying, each once (Sim 3 flies without recovery).
  const gnc::ulog::Topic& mode = *log.topic("flight_mode");
  REQUIRE(mode.count() == 2);
  CHECK(mode.value(0, *mode.field("mode")) == 0);
  CHECK(mode.value(1, *mode.field("mode")) == 1);
  CHECK(mode.value(1, *mode.field("t_s")) == doctest::Approx(sc.flight.calibration_s).epsilon(0.01));
  // What describes the run.
  CHECK(log.find_info("sys_name")->text() == "gnclab");
  CHECK(log.find_info("ver_sw")->text().find("git") != std::string::npos);
  CHECK(log.find_info("scenario/name")->text() == sc.name);
  CHECK(log.find_info("seed")->text() == std::to_string(sc.simulation.seed));
  CHECK(log.find_info("plugin/controller/id")->text() == sc.controller.plugin->descriptor->id);
  CHECK(log.find_info("run/status")->text() == "completed");
  CHECK(log.find_info("unit/truth/z_m")->text() == "m");
  CHECK_FALSE(log.parameters.empty());
  for (const gnc::ulog::Parameter& p : log.parameters) {
    CAPTURE(p.name);
    CHECK(p.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-/") ==
          std::string::npos);
  }
}

TEST_CASE("the flight-tick export of log.ulg is byte for byte the CSV log of the same run") {
  // Sim 3 and the demo complete; the faulty ESC crashes the vehicle (its log ends there).
  const std::pair<std::string, RunStatus> runs[] = {
      {"representative/sim3_full_lqr_waypoints.toml", RunStatus::completed},
      {"demo/hover_waypoints.toml", RunStatus::completed},
      {"faults/faulty_esc_free_flight_estimates.toml", RunStatus::crashed}};
  for (const auto& [scenario, status] : runs) {
    CAPTURE(scenario);
    const gnc::scenario::Scenario sc = load(scenario);
    const fs::path ulg = scratch_file("same.ulg"), csv = scratch_file("same.csv");
    REQUIRE(fly_both(sc, ulg, csv) == status);
    const fs::path exported = scratch_file("exported.csv");
    gnc::ulog::export_flight_table(gnc::ulog::read(ulg), exported);
    const std::string expected = bytes_of(csv), got = bytes_of(exported);
    CHECK(got.size() == expected.size());
    CHECK(got == expected);
  }
}

TEST_CASE("the same scenario and seed give a byte-identical log.ulg") {
  const gnc::scenario::Scenario sc = load("fidelity/stage4.toml");
  std::string bytes[2];
  for (int i = 0; i < 2; ++i) {
    const fs::path file = scratch_file(fmt::format("same_{}.ulg", i));
    gnc::run::UlogRecorder ulog(file, 1);
    REQUIRE(gnc::run::simulate(sc, gnc::run::RunLogs{nullptr, &ulog}).status == RunStatus::completed);
    bytes[i] = bytes_of(file);
  }
  CHECK(bytes[0].size() > 100000);
  CHECK(bytes[0] == bytes[1]);
}

TEST_CASE("a decimated log.ulg keeps every N-th record of each topic, and every event") {
  gnc::scenario::Scenario sc = load("demo/hover_waypoints.toml");
  const fs::path full_file = scratch_file("full.ulg"), decimated_file = scratch_file("decimated.ulg");
  {
    gnc::run::UlogRecorder full(full_file, 1);
    REQUIRE(gnc::run::simulate(sc, gnc::run::RunLogs{nullptr, &full}).status == RunStatus::completed);
    gnc::run::UlogRecorder decimated(decimated_file, 7);
    REQUIRE(gnc::run::simulate(sc, gnc::run::RunLogs{nullptr, &decimated}).status == RunStatus::completed);
  }
  const gnc::ulog::Log full = gnc::ulog::read(full_file), decimated = gnc::ulog::read(decimated_file);
  for (const gnc::ulog::Topic& t : full.topics) {
    CAPTURE(t.name);
    const gnc::ulog::Topic& d = *decimated.topic(t.name);
    const bool event = t.name == "flight_mode" || t.name == "fault";
    REQUIRE(d.count() == (event ? t.count() : (t.count() + 6) / 7));
    for (std::size_t k = 0; k < d.count(); ++k)
      REQUIRE(d.data.compare(k * d.record_size, d.record_size, t.data, (event ? k : 7 * k) * t.record_size,
                             t.record_size) == 0);
  }
}

TEST_CASE("a run's log.ulg cut at any byte after its definitions opens up to its last complete message") {
  const gnc::scenario::Scenario sc = load("demo/hover_waypoints.toml");
  const fs::path file = scratch_file("cut.ulg");
  {
    gnc::run::UlogRecorder ulog(file, 1);
    REQUIRE(gnc::run::simulate(sc, gnc::run::RunLogs{nullptr, &ulog}).status == RunStatus::completed);
  }
  const std::string bytes = bytes_of(file);
  const gnc::ulog::Log whole = gnc::ulog::parse(bytes, "whole");
  const gnc::ulog::Topic& truth = *whole.topic("truth");
  // A spread of cut points (a prime stride over the data section): each opens, holds a prefix
  // of every topic, and a later cut never holds fewer records.
  std::size_t data_at = 16;
  while (bytes[data_at + 2] != 'A') data_at += 3 + uint8_t(bytes[data_at]) + 256 * uint8_t(bytes[data_at + 1]);
  std::size_t previous = 0;
  const gnc::ulog::FlightTable whole_table = gnc::ulog::flight_table(whole);
  for (std::size_t cut = data_at + 3; cut < bytes.size(); cut += 7919) {
    const gnc::ulog::Log log = gnc::ulog::parse(std::string_view(bytes).substr(0, cut), "cut");
    // Its flight-tick table: the whole log's first rows, up to the last tick all its topics hold.
    if (log.topic("wind")) {
      const gnc::ulog::FlightTable table = gnc::ulog::flight_table(log);
      std::size_t complete = log.topic("command")->count();
      for (const char* topic : {"truth", "estimate", "reference", "motors", "debug_guidance"})
        complete = std::min(complete, log.topic(topic)->count());
      REQUIRE(table.rows() == complete);
      REQUIRE(std::equal(table.values.begin(), table.values.end(), whole_table.values.begin(),
                         [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }));
    }
    CHECK(log.warnings.size() == (log.truncated_at ? 1 : 0));  // none when cut between two messages
    const gnc::ulog::Topic* t = log.topic("truth");
    const std::size_t n = t ? t->count() : 0;
    REQUIRE(n >= previous);
    if (t) REQUIRE(truth.data.compare(0, t->data.size(), t->data) == 0);
    previous = n;
  }
  CHECK(previous > truth.count() / 2);
}

namespace {

// The host's flight computer, whose plugins also "say" three messages through gnc_host.log:
// one at 1 s, two at 2 s (from two plugins), as a plugin's warning would reach the log.
class TalkingComputer final : public gnc::run::FlightComputer {
 public:
  explicit TalkingComputer(const gnc::scenario::Scenario& sc) : inner_(gnc::run::make_host_flight_computer(sc)) {}
  gnc::flight::TickResult step(const gnc::flight::TickInput& in, gnc::flight::TickOutput& out) override {
    if (in.time_s >= 1.0f && said_.empty()) said_.push_back({GNC_LOG_WARNING, in.time_s, "controller 'c'", "first"});
    if (in.time_s >= 2.0f && said_.size() == 1) {
      said_.push_back({GNC_LOG_ERROR, in.time_s, "controller 'c'", "second"});
      said_.push_back({GNC_LOG_INFO, in.time_s, "guidance 'g'", "third"});
    }
    return inner_->step(in, out);
  }
  std::string describe_fault(const gnc::flight::TickResult& f) const override { return inner_->describe_fault(f); }
  const gnc::run::SignalTable& signals() const override { return inner_->signals(); }
  uint32_t estimated_fields() const override { return inner_->estimated_fields(); }
  std::vector<std::string> warnings() const override { return inner_->warnings(); }
  std::size_t message_count() const override { return said_.size(); }
  std::vector<PluginMessage> messages() const override { return said_; }
  gnc::run::MissionProgress mission() const override { return inner_->mission(); }

 private:
  std::unique_ptr<gnc::run::FlightComputer> inner_;
  std::vector<PluginMessage> said_;
};

}  // namespace

TEST_CASE("what plugins say through gnc_host.log becomes ULog logged messages, each once, with level and time") {
  const gnc::scenario::Scenario sc = load("demo/hover_waypoints.toml");
  const fs::path file = scratch_file("messages.ulg");
  TalkingComputer computer(sc);
  {
    gnc::run::UlogRecorder ulog(file, 1);
    REQUIRE(gnc::run::simulate(sc, gnc::run::RunLogs{nullptr, &ulog}, computer).status == RunStatus::completed);
  }
  const gnc::ulog::Log log = gnc::ulog::read(file);
  REQUIRE(log.messages.size() == 3);
  // The first flight tick at or after 1 s and 2 s of a 119 Hz clock: 119 / 119 and 238 / 119.
  const uint64_t one_s = gnc::ulog::timestamp_us(float(119 / 119.0)), two_s = gnc::ulog::timestamp_us(float(238 / 119.0));
  CHECK(log.messages[0].level == '4');  // warning
  CHECK(log.messages[0].timestamp_us == one_s);
  CHECK(log.messages[0].text == "controller 'c': first");
  CHECK(log.messages[1].level == '3');  // error
  CHECK(log.messages[1].timestamp_us == two_s);
  CHECK(log.messages[1].text == "controller 'c': second");
  CHECK(log.messages[2].level == '6');  // info
  CHECK(log.messages[2].text == "guidance 'g': third");
}

TEST_CASE("[output] log_truth_every_step adds the truth at every integrator step: the physics grid and every tick") {
  gnc::scenario::Scenario sc = load("demo/hover_waypoints.toml");
  sc.simulation.duration_s = 5;
  sc.output.log_truth_every_step = true;
  const fs::path file = scratch_file("every_step.ulg");
  {
    gnc::run::UlogRecorder ulog(file, 1);
    REQUIRE(gnc::run::simulate(sc, gnc::run::RunLogs{nullptr, &ulog}).status == RunStatus::completed);
  }
  const gnc::ulog::Log log = gnc::ulog::read(file);
  const gnc::ulog::Topic& steps = *log.topic("truth_every_step");
  const gnc::ulog::Topic& ticks = *log.topic("truth");
  const gnc::ulog::Field& t_s = *steps.field("t_s");
  // Every physics instant k / 1000 Hz, 0 to 5 s, is one of its records ...
  std::size_t k = 0;
  for (std::size_t r = 0; r < steps.count(); ++r) {
    if (r) REQUIRE(steps.value(r, t_s) > steps.value(r - 1, t_s));
    if (std::abs(steps.value(r, t_s) - double(k) / sc.simulation.physics_rate_hz) < 1e-9) ++k;
  }
  CHECK(k == 5001);
  // ... and so is every flight tick's truth, byte for byte.
  std::size_t found = 0;
  for (std::size_t r = 0, tick = 0; r < steps.count() && tick < ticks.count(); ++r)
    if (steps.data.compare(r * steps.record_size, steps.record_size, ticks.data, tick * ticks.record_size,
                           ticks.record_size) == 0)
      ++found, ++tick;
  CHECK(found == ticks.count());
  CHECK(ticks.count() == 596);  // 5 s at 119 Hz: ticks 0 .. 595
  // Without the option the topic is defined but not logged.
  sc.output.log_truth_every_step = false;
  {
    gnc::run::UlogRecorder ulog(file, 1);
    gnc::run::simulate(sc, gnc::run::RunLogs{nullptr, &ulog});
  }
  CHECK_FALSE(gnc::ulog::read(file).topic("truth_every_step"));
}
