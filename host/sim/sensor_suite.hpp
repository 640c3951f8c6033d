// The vehicle's sensors as the flight computer sees them: each samples the truth at its own
// rate through its error model (ideal or noisy, host/sim/sensor_models.hpp) and holds the
// reading until its next sample (digest section 5), with injected sensor faults (dropout,
// freeze, gyro bias) applied.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "gnclab/plugin_api.h"
#include "sim/environment.hpp"
#include "sim/faults.hpp"
#include "sim/ideal_sensors.hpp"
#include "sim/sample_clock.hpp"
#include "sim/sensor_models.hpp"

namespace gnc::sim {

struct SensorModels {
  InertialSensorConfig accel, gyro;
  MagnetometerConfig mag;
  BarometerConfig baro;
  UltrasonicConfig range;
  OpticalFlowConfig flow;
};

// The thesis quad's parts (LSM9DS1, LPS22HB, HC-SR04, PMW3901) with their noise switched off.
SensorModels ideal_sensor_models();

// What one sensor delivers at an instant: nothing (not its time), nothing because it dropped
// out, its previous value again (frozen), or a new sample.
enum class SampleOutcome { none, dropped, frozen, fresh };

class SensorSuite {
 public:
  // rates_hz indexed by SensorId: imu, magnetometer, barometer, ultrasonic, optical_flow.
  // Every noise source draws from its own stream seeded by `seed` and its name.
  SensorSuite(const std::array<double, 5>& rates_hz, const SensorModels& models,
              const EnvironmentConfig& environment, uint64_t seed,
              const std::vector<Fault>& faults);

  bool due(double t_s) const;
  double next_sample_s() const;
  // Samples every sensor due at t_s from `truth` (height_m: above the ground, for the
  // barometer's pressure and the flow's noise); the others keep their readings. Returns the
  // sensors that took a sample now (dropped-out and frozen ones included), bit 1 << SensorId.
  unsigned sample(double t_s, const SensorTruth& truth, double height_m);
  const gnc_sensors& readings() const { return readings_; }
  // After the flight computer read them: nothing is fresh until the next sample.
  void clear_fresh();

 private:
  SampleOutcome begin_sample(SensorId id, double t_s);

  std::array<double, 5> period_s_;
  std::array<SampleClock, 5> clocks_;
  const std::vector<Fault>& faults_;
  EnvironmentConfig environment_;
  InertialSensor accel_, gyro_;
  Magnetometer mag_;
  Barometer baro_;
  Ultrasonic range_;
  OpticalFlow flow_;
  gnc_sensors readings_{};
};

}  // namespace gnc::sim
