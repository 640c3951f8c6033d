// A free-running board's link health and the emergency stop's resending, with the clock given:
// link lost after the stated number of frame periods, back with the next frame; the stop sent
// again each interval until its ack arrives (a lost ack costs one interval).
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fcntl.h>
#include <string>
#include <unistd.h>

#include "common/error.hpp"
#include "firmware/byte_stream.hpp"
#include "station/board_view.hpp"
#include "station/link_watch.hpp"

using namespace gnc;
using namespace gnc::station;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

TEST_CASE("station: the link is lost after N frame periods without a frame, and alive with the next") {
  LinkWatch watch(25ms, 10);  // every 3 ticks at 119 Hz is ~25 ms; lost after 250 ms
  const Clock::time_point t0 = Clock::time_point{} + 1h;
  CHECK(watch.update(t0 + 10s) == LinkWatch::State::waiting);  // nothing yet: connecting, not lost
  watch.frame(t0);
  CHECK(watch.update(t0 + 250ms) == LinkWatch::State::alive);  // exactly N periods: not yet
  CHECK(watch.update(t0 + 251ms) == LinkWatch::State::lost);
  CHECK(watch.update(t0 + 5s) == LinkWatch::State::lost);
  CHECK(watch.losses() == 1);  // one loss, however long it lasts
  watch.frame(t0 + 5s);
  CHECK(watch.update(t0 + 5s + 100ms) == LinkWatch::State::alive);
  CHECK(watch.update(t0 + 6s) == LinkWatch::State::lost);
  CHECK(watch.losses() == 2);
  LinkWatch silent(25ms, 10);
  silent.connected(t0);  // a board that answered its identify but never sends telemetry
  CHECK(silent.update(t0 + 251ms) == LinkWatch::State::lost);
  watch.frame(t0 + 7s);
  watch.set_frame_period(100ms);  // the page slowed the telemetry: lost after 10 of the new periods
  CHECK(watch.update(t0 + 7s + 900ms) == LinkWatch::State::alive);
  CHECK(watch.update(t0 + 8s + 1ms) == LinkWatch::State::lost);
}

TEST_CASE("station: the emergency stop goes out at once and again each interval until acknowledged") {
  StopResend stop(100ms);
  const Clock::time_point t0 = Clock::time_point{} + 1h;
  CHECK(!stop.due(t0));  // not requested
  stop.request();
  CHECK(stop.due(t0));
  stop.sent(t0);
  CHECK(!stop.due(t0 + 99ms));
  CHECK(stop.due(t0 + 100ms));  // its ack was lost: again
  stop.sent(t0 + 100ms);
  stop.request();  // a second press changes nothing
  CHECK(!stop.due(t0 + 150ms));
  stop.acknowledged();
  CHECK(!stop.due(t0 + 10s));
  CHECK(stop.sends() == 2);
  CHECK(stop.is_acknowledged());
  StopResend never(100ms);
  never.acknowledged();  // an ack without a request (another station's stop) is not ours
  CHECK(!never.is_acknowledged());
}

TEST_CASE("station: a telemetry frame's row: the truth NaN, the signals not sent NaN, the rest as sent") {
  link::Telemetry t;
  t.tick = 238;
  t.mode = flight::Mode::flying;
  t.state = flight::FirmwareState::flying;
  t.estimate.pos_I_m[2] = -1.5f;
  t.motor_thrust_N[3] = 1.25f;
  t.pulse_us[0] = 1400;
  t.signal_mask = 0b101;  // signals 0 and 2 sent, in index order
  t.signals[0] = 7.0f;
  t.signals[1] = 9.0f;
  const std::vector<Channel> channels = sample_channels({{"a", ""}, {"b", ""}, {"c", ""}});
  std::vector<double> row(channels.size());
  telemetry_row(t, 119.0, 3, row.data());
  auto at = [&](const std::string& name) {
    for (std::size_t i = 0; i < channels.size(); ++i)
      if (channels[i].name == name) return row[i];
    FAIL("no channel " << name);
    return 0.0;
  };
  CHECK(at("time_s") == 2.0);
  CHECK(at("tick") == 238);
  CHECK(std::isnan(at("truth.z")));
  CHECK(at("estimate.z") == -1.5);
  CHECK(at("motor4.thrust_N") == 1.25);
  CHECK(at("motor1.pulse_us") == 1400);
  CHECK(at("signal.a") == 7.0);
  CHECK(std::isnan(at("signal.b")));
  CHECK(at("signal.c") == 9.0);
}

TEST_CASE("station: a board's text reaches the terminal without its control characters") {
  CHECK(printable("ok \x1b[2Jcleared\r\n") == "ok ?[2Jcleared??");
  CHECK(printable("height 1.0 m") == "height 1.0 m");
}

TEST_CASE("station: a serial device in use by another station, or missing, is refused by name") {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  REQUIRE(master >= 0);
  REQUIRE(::grantpt(master) == 0);
  REQUIRE(::unlockpt(master) == 0);
  const std::string device = ::ptsname(master);
  {
    const auto first = firmware::open_serial(device, 115200);
    CHECK_THROWS_WITH_AS(firmware::open_serial(device, 115200),
                         doctest::Contains("is in use by another program (another gnclab station?)"), gnc::Error);
  }
  CHECK_NOTHROW(firmware::open_serial(device, 115200));  // free again once the first closed
  CHECK_THROWS_WITH_AS(firmware::open_serial(device, 12345), doctest::Contains("refuses 12345 baud"), gnc::Error);
  ::close(master);
  CHECK_THROWS_WITH_AS(firmware::open_serial("/dev/gnclab-no-such-port", 115200),
                       doctest::Contains("is the board plugged in?"), gnc::Error);
  CHECK_THROWS_WITH_AS(firmware::parse_host_port("localhost", "--connect"), doctest::Contains("give HOST:PORT"), gnc::Error);
  CHECK_THROWS_WITH_AS(firmware::parse_host_port("h:70000", "--connect"), doctest::Contains("give HOST:PORT"), gnc::Error);
  CHECK(firmware::parse_host_port("[::1]:5760", "--connect").host == "::1");
  CHECK(firmware::parse_host_port("board.local:5760", "--connect").port == 5760);
}
