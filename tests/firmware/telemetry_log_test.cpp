// A board's telemetry recorded as the log's topics: the records, their instants, the signals
// not sent, and the frames that never arrived.
#include <cmath>
#include <cstring>
#include <doctest/doctest.h>

#include "firmware/telemetry_log.hpp"
#include "log/ulog_reader.hpp"
#include "scratch.hpp"

using namespace gnc;

TEST_CASE("telemetry log: each frame is a record of its topics at tick / rate; gaps are counted as missed") {
  const auto file = gnc::test::scratch_file("telemetry.ulg");
  link::Hello hello;
  hello.board = uint8_t(link::BoardId::sitl);
  std::strcpy(hello.scenario, "a test");
  const std::vector<std::string> names = {"guidance.progress", "controller.e_z", "controller.e_vz"};
  firmware::TelemetryLog log(file, hello, 100.0, 3, names, {"", "m", "m/s"});
  link::Telemetry t;
  t.mode = flight::Mode::flying;
  t.signal_mask = 0b101;  // guidance.progress and controller.e_vz
  t.signals[0] = 0.5f;
  t.signals[1] = -2.0f;
  for (uint32_t tick : {2u, 5u, 11u}) {  // 8 never arrives
    t.tick = tick;
    t.estimate.pos_I_m[2] = -float(tick);
    t.mode = tick < 11 ? flight::Mode::flying : flight::Mode::recovery;
    log.record(t, 180);
  }
  CHECK(log.counts().frames == 3);
  CHECK(log.counts().missed == 1);
  CHECK(log.counts().bytes == 540);
  log.finish();

  const ulog::Log read = ulog::read(file);
  const ulog::Topic* estimate = read.topic("estimate");
  REQUIRE(estimate);
  REQUIRE(estimate->count() == 3);
  CHECK(estimate->value(2, *estimate->field("t_s")) == 0.11);
  CHECK(estimate->timestamp(2) == 110000);
  CHECK(estimate->value(1, *estimate->field("z_m")) == -5.0);
  const ulog::Topic* modes = read.topic("flight_mode");
  REQUIRE(modes);
  CHECK(modes->count() == 2);  // flying, then recovery at tick 11
  const ulog::Topic* controller = read.topic("debug_controller");
  REQUIRE(controller);
  CHECK(std::isnan(controller->value(0, *controller->field("e_z"))));  // not sent
  CHECK(controller->value(0, *controller->field("e_vz")) == -2.0);
  CHECK(read.find_info("telemetry/missed")->text() == "1");
  CHECK(read.find_info("unit/debug_controller/e_z")->text() == "m");
}
