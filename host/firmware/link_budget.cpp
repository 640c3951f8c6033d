#include "firmware/link_budget.hpp"

#include <algorithm>
#include <cmath>

#include "core/link/messages.hpp"

namespace gnc::firmware {

TelemetryBudget telemetry_budget(uint32_t baud, double rate_hz, uint32_t signals, double share) {
  TelemetryBudget b;
  b.frame_bytes = link::telemetry_max_wire(signals);
  b.link_bytes_per_s = baud / 10.0;
  const double per_tick_bytes_per_s = double(b.frame_bytes) * rate_hz;
  b.every_ticks = uint32_t(std::max(1.0, std::ceil(per_tick_bytes_per_s / (share * b.link_bytes_per_s))));
  b.telemetry_bytes_per_s = per_tick_bytes_per_s / b.every_ticks;
  return b;
}

}  // namespace gnc::firmware
