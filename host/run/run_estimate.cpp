#include "run/run_estimate.hpp"

#include <cmath>
#include <fmt/format.h>

#include "run/simulation.hpp"

namespace gnc::run {

namespace {

// The instants index / rate_hz within [0, duration_s]: a clock fires at t = 0 and every period.
uint64_t instants(double duration_s, double rate_hz) {
  return uint64_t(std::floor(duration_s * rate_hz + 1e-9)) + 1;
}

// Characters a number takes in the CSV log (csv_log.hpp: shortest round trip), with its comma.
// Measured on the shipped logs: the demo's doubles take 17.6, floats 6.6 (its estimate is the
// truth: many zeros), integers 2.6; Sim 3's 19.0, 9.7 and 2.6. The estimate takes the larger.
double width(Number number) {
  switch (number) {
    case Number::float64: return 19.0;
    case Number::float32: return 10.0;
    case Number::integer: return 3.0;
  }
  return 0;
}

std::string bytes_text(double bytes) {
  if (bytes < 1e3) return fmt::format("{:.0f} B", bytes);
  if (bytes < 1e6) return fmt::format("{:.1f} kB", bytes / 1e3);
  if (bytes < 1e9) return fmt::format("{:.1f} MB", bytes / 1e6);
  return fmt::format("{:.1f} GB", bytes / 1e9);
}

}  // namespace

RunEstimate estimate_run(const scenario::Scenario& sc, const SignalTable& signals) {
  const double duration_s = sc.simulation.duration_s;
  RunEstimate e;
  e.physics_steps = uint64_t(std::ceil(duration_s * sc.simulation.physics_rate_hz));
  e.flight_ticks = instants(duration_s, sc.flight.rate_hz);
  const scenario::SensorRates& r = sc.sensors;
  for (double rate_hz : {r.imu_hz, r.mag_hz, r.baro_hz, r.range_hz, r.flow_hz})
    e.sensor_samples += instants(duration_s, rate_hz);
  if (!sc.output.log) return e;
  // A row every log_decimation-th tick from tick 0, and the last tick always.
  e.log_rows = (e.flight_ticks - 1) / sc.output.log_decimation + 1;
  if ((e.flight_ticks - 1) % sc.output.log_decimation != 0) ++e.log_rows;
  const std::vector<Column> columns = log_columns(signals);
  e.log_columns = columns.size();
  double row_bytes = 0;
  for (const Column& c : columns) row_bytes += width(c.number);
  e.log_bytes = uint64_t(std::llround(double(e.log_rows) * row_bytes));
  return e;
}

std::string describe(const RunEstimate& e) {
  std::string text = fmt::format("{} physics steps, {} flight ticks, {} sensor samples; ",
                                 e.physics_steps, e.flight_ticks, e.sensor_samples);
  if (e.log_rows == 0) return text + "no log";
  return text + fmt::format("log {} rows x {} columns, about {}", e.log_rows, e.log_columns,
                            bytes_text(double(e.log_bytes)));
}

}  // namespace gnc::run
