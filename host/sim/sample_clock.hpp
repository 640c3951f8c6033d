// The instants of a periodic event: index / rate, computed from the index at each advance so
// they never drift and are never rounded to another clock's grid (119 Hz stays 119 Hz against
// 1 kHz).
#pragma once

#include <cstdint>

namespace gnc::sim {

// Events closer than this are one event: it only merges floating-point noise in the divisions,
// never moves a real event.
inline constexpr double simultaneous_s = 1e-9;

class SampleClock {
 public:
  explicit SampleClock(double rate_hz) : rate_hz_(rate_hz), next_s_(instant_s(0)) {}
  // Queried several times per physics step, advanced once per event: the division is made once.
  double next_s() const { return next_s_; }
  bool due(double t_s) const { return next_s() <= t_s + simultaneous_s; }
  void advance() { next_s_ = instant_s(++index_); }
  uint64_t index() const { return index_; }

 private:
  double instant_s(uint64_t index) const { return double(index) / rate_hz_; }

  double rate_hz_;
  uint64_t index_ = 0;
  double next_s_;
};

}  // namespace gnc::sim
