// The telemetry decimation a link allows.
#include <doctest/doctest.h>

#include "core/link/messages.hpp"
#include "firmware/link_budget.hpp"

using namespace gnc;

TEST_CASE("link budget: the nano33ble's 115200-baud UART takes every third tick's telemetry at 119 Hz") {
  // 3 signals: a 173-byte frame at most; 119 frames a second would be 20.6 KB/s of its 11.52.
  const firmware::TelemetryBudget b = firmware::telemetry_budget(firmware::nano33ble_baud, 119.0, 3);
  CHECK(b.frame_bytes == link::telemetry_max_wire(3));
  CHECK(b.frame_bytes == 173);
  CHECK(b.link_bytes_per_s == 11520.0);
  CHECK(b.every_ticks == 3);
  CHECK(b.telemetry_bytes_per_s == doctest::Approx(173.0 * 119.0 / 3));
  CHECK(b.share() <= 0.75);
  // One tick more in between would fit under the share too, one fewer would not.
  CHECK(173.0 * 119.0 / 2 > 0.75 * 11520.0);
}

TEST_CASE("link budget: a fast link sends every tick; more signals need a larger decimation") {
  CHECK(firmware::telemetry_budget(2000000, 119.0, 64).every_ticks == 1);
  const uint32_t few = firmware::telemetry_budget(firmware::nano33ble_baud, 119.0, 0).every_ticks;
  const uint32_t many = firmware::telemetry_budget(firmware::nano33ble_baud, 119.0, 64).every_ticks;
  CHECK(few == 3);
  CHECK(many == 6);
}
