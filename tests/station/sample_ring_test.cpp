// The page's sample ring: a reader behind by more than the ring holds loses the oldest rows,
// counted; the writer never waits.
#include <doctest/doctest.h>

#include "station/sample_ring.hpp"

using gnc::station::SampleRing;

namespace {
void push(SampleRing& ring, double first) {
  const double row[2] = {first, first * 10};
  ring.push(row);
}
}  // namespace

TEST_CASE("station: a reader gets every row from where it is, in order") {
  SampleRing ring(2, 4);
  for (int i = 0; i < 3; ++i) push(ring, i);
  std::vector<double> out;
  const SampleRing::Read r = ring.read(1, 100, out);
  CHECK(r.rows == 2);
  CHECK(r.dropped == 0);
  CHECK(r.next == 3);
  CHECK(out == std::vector<double>{1, 10, 2, 20});
  out.clear();
  CHECK(ring.read(3, 100, out).rows == 0);
}

TEST_CASE("station: a reader behind the ring's capacity loses the oldest rows, counted") {
  SampleRing ring(2, 4);
  for (int i = 0; i < 10; ++i) push(ring, i);  // rows 6..9 held
  std::vector<double> out;
  const SampleRing::Read r = ring.read(0, 100, out);
  CHECK(r.dropped == 6);
  CHECK(r.rows == 4);
  CHECK(out.front() == 6);
  CHECK(out[6] == 9);
}

TEST_CASE("station: a batch holds at most max_rows, the newest") {
  SampleRing ring(2, 100);
  for (int i = 0; i < 50; ++i) push(ring, i);
  std::vector<double> out;
  const SampleRing::Read r = ring.read(0, 10, out);
  CHECK(r.rows == 10);
  CHECK(r.dropped == 40);
  CHECK(out.front() == 40);
}

TEST_CASE("station: a ring needs a width and a capacity") {
  CHECK_THROWS(SampleRing(0, 4));
  CHECK_THROWS(SampleRing(2, 0));
}
