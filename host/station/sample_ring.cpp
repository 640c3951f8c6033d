#include "station/sample_ring.hpp"

#include <algorithm>
#include <stdexcept>

namespace gnc::station {

SampleRing::SampleRing(std::size_t width, std::size_t capacity)
    : width_(width), capacity_(capacity), rows_(width * capacity) {
  if (width == 0 || capacity == 0) throw std::invalid_argument("SampleRing: width and capacity must be > 0");
}

void SampleRing::push(const double* row) {
  std::copy(row, row + width_, rows_.begin() + std::ptrdiff_t((next_ % capacity_) * width_));
  ++next_;
}

SampleRing::Read SampleRing::read(uint64_t from, std::size_t max_rows, std::vector<double>& out) const {
  Read r;
  r.next = next_;
  if (from >= next_) return r;
  const uint64_t oldest = next_ > capacity_ ? next_ - capacity_ : 0;
  uint64_t first = std::max(from, oldest);
  if (next_ - first > max_rows) first = next_ - max_rows;
  r.dropped = first - from;
  for (uint64_t s = first; s < next_; ++s) {
    const auto begin = rows_.begin() + std::ptrdiff_t((s % capacity_) * width_);
    out.insert(out.end(), begin, begin + std::ptrdiff_t(width_));
  }
  r.rows = std::size_t(next_ - first);
  return r;
}

}  // namespace gnc::station
