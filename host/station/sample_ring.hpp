// The latest telemetry samples for the page: fixed-width rows of numbers in a ring that the
// flight loop writes and never waits on. A reader that falls behind by more than the ring holds
// loses the oldest rows (counted), never the flight's. Not thread-safe: the Hub locks it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gnc::station {

class SampleRing {
 public:
  // `width` numbers a row, room for `capacity` rows (both > 0).
  SampleRing(std::size_t width, std::size_t capacity);

  std::size_t width() const { return width_; }
  void push(const double* row);             // `width` numbers; overwrites the oldest when full
  uint64_t next_sequence() const { return next_; }  // the sequence number the next push gets

  struct Read {
    uint64_t next = 0;     // the sequence to read from next time
    uint64_t dropped = 0;  // rows since `from` that are no longer held, or beyond `max_rows`
    std::size_t rows = 0;  // rows appended to `out`
  };
  // Appends the rows from sequence `from` on to `out` (row after row), at most the newest
  // `max_rows` of them: a reader far behind skips to the present rather than replaying it.
  Read read(uint64_t from, std::size_t max_rows, std::vector<double>& out) const;

 private:
  std::size_t width_, capacity_;
  std::vector<double> rows_;
  uint64_t next_ = 0;
};

}  // namespace gnc::station
