#include "firmware/pacer.hpp"

#include <stdexcept>

namespace gnc::firmware {

Pacer::Pacer(double rate) : rate_(rate) {
  if (!(rate > 0)) throw std::invalid_argument("Pacer: the rate must be > 0");
}

void Pacer::resume(double t_s, Clock::time_point now) {
  anchored_ = true;
  anchor_sim_s_ = t_s;
  anchor_wall_ = now;
}

Pacer::Clock::time_point Pacer::due(double t_s, Clock::time_point now) {
  if (!anchored_) resume(t_s, now);
  const auto offset = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>((t_s - anchor_sim_s_) / rate_));
  const Clock::time_point at = anchor_wall_ + offset;
  if (now - at > max_lag) {
    ++late_;
    resume(t_s, now);
    return now;
  }
  return at;
}

}  // namespace gnc::firmware
