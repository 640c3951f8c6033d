#include "sim/sensor_suite.hpp"

#include <algorithm>

namespace gnc::sim {

namespace {

void set3(gnc_reading3& r, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) r.value[i] = float(v[i]);
  r.valid = 1;
}

}  // namespace

SensorModels ideal_sensor_models() {
  SensorModels m{lsm9ds1_accelerometer(), lsm9ds1_gyroscope(), {}, {}, {}, {}};
  m.accel.ideal = m.gyro.ideal = m.mag.ideal = m.baro.ideal = m.range.ideal = m.flow.ideal = true;
  return m;
}

SensorSuite::SensorSuite(const std::array<double, 5>& rates_hz, const SensorModels& models,
                         const EnvironmentConfig& environment, uint64_t seed,
                         const std::vector<Fault>& faults)
    : period_s_{1 / rates_hz[0], 1 / rates_hz[1], 1 / rates_hz[2], 1 / rates_hz[3], 1 / rates_hz[4]},
      clocks_{SampleClock(rates_hz[0]), SampleClock(rates_hz[1]), SampleClock(rates_hz[2]),
              SampleClock(rates_hz[3]), SampleClock(rates_hz[4])},
      faults_(faults),
      environment_(environment),
      accel_(models.accel, seed, "imu.accel"),
      gyro_(models.gyro, seed, "imu.gyro"),
      mag_(models.mag, seed),
      baro_(models.baro, seed, static_pressure_Pa(environment, 0.0)),
      range_(models.range, seed),
      flow_(models.flow, seed) {
  readings_.struct_size = sizeof(gnc_sensors);
}

bool SensorSuite::due(double t_s) const {
  return std::any_of(clocks_.begin(), clocks_.end(), [&](const SampleClock& c) { return c.due(t_s); });
}

double SensorSuite::next_sample_s() const {
  double next = clocks_[0].next_s();
  for (const SampleClock& c : clocks_) next = std::min(next, c.next_s());
  return next;
}

SampleOutcome SensorSuite::begin_sample(SensorId id, double t_s) {
  SampleClock& clock = clocks_[std::size_t(id)];
  if (!clock.due(t_s)) return SampleOutcome::none;
  clock.advance();
  if (faults_.empty()) return SampleOutcome::fresh;  // most runs: no fault list to search twice
  if (sensor_dropped(faults_, id, t_s)) return SampleOutcome::dropped;
  return sensor_frozen(faults_, id, t_s) ? SampleOutcome::frozen : SampleOutcome::fresh;
}

namespace {

// Applies one sample outcome to a reading: a dropped-out sensor goes silent (its last value no
// longer valid), a frozen one keeps reporting its last value, a working one takes `update`.
template <class Reading, class Update>
void apply(Reading& reading, SampleOutcome outcome, Update update) {
  if (outcome == SampleOutcome::none) return;
  if (outcome == SampleOutcome::dropped) {
    reading.valid = 0;
    return;
  }
  if (outcome == SampleOutcome::fresh) update(reading);
  reading.fresh = 1;
}

}  // namespace

unsigned SensorSuite::sample(double t, const SensorTruth& truth, double height_m) {
  gnc_sensors& r = readings_;
  unsigned sampled = 0;
  auto outcome = [&](SensorId id) {
    const SampleOutcome o = begin_sample(id, t);
    if (o != SampleOutcome::none) sampled |= 1u << unsigned(id);
    return o;
  };
  const SampleOutcome imu = outcome(SensorId::imu);
  const double imu_dt = period_s_[std::size_t(SensorId::imu)];
  apply(r.accel_B_m_s2, imu,
        [&](gnc_reading3& a) { set3(a, accel_.sample(truth.accel_B_m_s2, imu_dt)); });
  apply(r.gyro_B_rad_s, imu, [&](gnc_reading3& g) {
    set3(g, gyro_.sample(truth.gyro_B_rad_s, imu_dt) + gyro_bias_rad_s(faults_, t));
  });
  apply(r.mag_B_uT, outcome(SensorId::magnetometer),
        [&](gnc_reading3& m) { set3(m, mag_.sample(truth.mag_B_uT)); });
  apply(r.baro_alt_m, outcome(SensorId::barometer), [&](gnc_reading1& b) {
    b.value = float(baro_.sample(static_pressure_Pa(environment_, height_m),
                                 period_s_[std::size_t(SensorId::barometer)]));
    b.valid = 1;
  });
  apply(r.range_m, outcome(SensorId::ultrasonic), [&](gnc_reading1& u) {
    const RangeReading reading = range_.sample(truth.range_m, truth.range_valid);
    u.value = float(reading.range_m);
    u.valid = reading.valid;
  });
  apply(r.flow_B_m_s, outcome(SensorId::optical_flow), [&](gnc_reading2& f) {
    const FlowReading reading = flow_.sample(truth.flow_B_m_s, truth.flow_valid, height_m);
    f.value[0] = float(reading.flow_B_m_s[0]);
    f.value[1] = float(reading.flow_B_m_s[1]);
    f.valid = reading.valid;
  });
  return sampled;
}

void SensorSuite::clear_fresh() {
  gnc_sensors& r = readings_;
  r.accel_B_m_s2.fresh = r.gyro_B_rad_s.fresh = r.mag_B_uT.fresh = 0;
  r.baro_alt_m.fresh = r.range_m.fresh = r.flow_B_m_s.fresh = 0;
}

}  // namespace gnc::sim
