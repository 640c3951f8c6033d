// Pacing to the wall clock, with the clock given: t is due at anchor + t / rate.
#include <doctest/doctest.h>

#include "firmware/pacer.hpp"

using gnc::firmware::Pacer;
using namespace std::chrono_literals;

TEST_CASE("station: real time: one simulated second is due one wall second after the first tick") {
  Pacer pacer(1);
  const Pacer::Clock::time_point t0{};
  CHECK(pacer.due(5.0, t0 + 1h) == t0 + 1h);  // the first call anchors
  CHECK(pacer.due(6.0, t0 + 1h) == t0 + 1h + 1s);
  CHECK(pacer.due(5.5, t0 + 1h) == t0 + 1h + 500ms);
}

TEST_CASE("station: a rate of 10 flies ten simulated seconds per wall second") {
  Pacer pacer(10);
  const Pacer::Clock::time_point t0 = Pacer::Clock::time_point{} + 1h;
  pacer.due(0.0, t0);
  CHECK(pacer.due(10.0, t0) == t0 + 1s);
}

TEST_CASE("station: after a hold, the flight resumes from the wall time it was released") {
  Pacer pacer(1);
  const Pacer::Clock::time_point t0 = Pacer::Clock::time_point{} + 1h;
  pacer.due(0.0, t0);
  pacer.resume(5.0, t0 + 60s);  // waited a minute for start at t = 5 s
  CHECK(pacer.due(6.0, t0 + 60s) == t0 + 61s);
  CHECK(pacer.late() == 0);
}

TEST_CASE("station: far behind, it re-anchors rather than racing, and counts it") {
  Pacer pacer(1);
  const Pacer::Clock::time_point t0 = Pacer::Clock::time_point{} + 1h;
  pacer.due(0.0, t0);
  const Pacer::Clock::time_point late = t0 + 10s;  // t = 1 s was due at t0 + 1 s
  CHECK(pacer.due(1.0, late) == late);
  CHECK(pacer.late() == 1);
  CHECK(pacer.due(2.0, late) == late + 1s);
}

TEST_CASE("station: a rate must be positive") {
  CHECK_THROWS(Pacer(0));
  CHECK_THROWS(Pacer(-1));
}
