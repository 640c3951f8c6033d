// Pacing a lockstep flight to the wall clock: simulated time t is due at
// anchor_wall + (t - anchor_sim) / rate. Pure logic over time points the caller passes.
#pragma once

#include <chrono>
#include <cstdint>

namespace gnc::firmware {

class Pacer {
 public:
  using Clock = std::chrono::steady_clock;
  // `rate`: simulated seconds per wall second (1 = real time), > 0.
  explicit Pacer(double rate);

  // When simulated time `t_s` is due. The first call anchors the clock at (t_s, now). When the
  // flight is more than `max_lag` behind (a loaded machine, a rate too high for it), it
  // re-anchors at `now` instead of racing to catch up, and counts it in late().
  Clock::time_point due(double t_s, Clock::time_point now);
  // After a hold (waiting for start): `t_s` is due at `now`.
  void resume(double t_s, Clock::time_point now);
  uint64_t late() const { return late_; }
  double rate() const { return rate_; }

  static constexpr std::chrono::milliseconds max_lag{200};

 private:
  double rate_;
  bool anchored_ = false;
  double anchor_sim_s_ = 0;
  Clock::time_point anchor_wall_;
  uint64_t late_ = 0;
};

}  // namespace gnc::firmware
