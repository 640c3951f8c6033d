// Noisy sensors of the thesis quad (digest sections 4-5): each model turns the noise-free value
// from ideal_sensors() (SensorTruth) into what the real part reports. Rates and
// sample-and-hold belong to the caller; a model is called once per sample with that sample's
// interval. An `ideal = true` model draws nothing and returns the truth unchanged (the
// barometer: the true pressure turned into altitude, equal to the height to micrometres).
//
// Noise bandwidth convention: a noise density d (unit/sqrt(Hz)) is the one-sided amplitude
// spectral density the datasheets quote, and a sensor sampled at f_s = 1/dt delivers the noise
// band up to Nyquist, so the white noise per sample has sigma = d sqrt(f_s / 2) (ST quotes RMS
// noise "related to BW = ODR/2", e.g. LSM6DSO DS12140 Table 2 note 10). The samples' one-sided
// PSD is then d^2; the equivalent continuous two-sided PSD a Kalman filter's Q uses is d^2 / 2,
// and the angle (velocity) random walk of the integrated signal is d / sqrt(2) per sqrt(s).
//
// Determinism: each noise source owns a NoiseStream (random.hpp) seeded from the scenario seed
// and its name ("imu.accel.x.white", "imu.gyro.z.bias_walk", "baro.drift", "motor.3"); streams
// are made at construction, nothing is allocated per sample.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "sim/random.hpp"

namespace gnc::sim {

// ---- Accelerometer and gyro (LSM9DS1) ----------------------------------------------------------

// Per-axis error model in the sensor's SI unit U: m/s^2 (accelerometer) or rad/s (gyro).
// The zero-initialised defaults are a perfect sensor; lsm9ds1_*() give the thesis part.
struct InertialSensorConfig {
  bool ideal = false;
  double noise_density = 0;       // U/sqrt(Hz), one-sided (see the convention above)
  double turn_on_bias_sigma = 0;  // U, 1 sigma, drawn once per run and axis
  Eigen::Vector3d fixed_bias = Eigen::Vector3d::Zero();  // U, added to the drawn bias
  double bias_random_walk = 0;  // U/sqrt(s): the bias moves by this * sqrt(dt) per sample
  double resolution = 0;        // U per LSB; 0 leaves the output unquantised
  double full_scale = std::numeric_limits<double>::infinity();  // U, output clipped to +-this
};

InertialSensorConfig lsm9ds1_accelerometer();  // +-4 g
InertialSensorConfig lsm9ds1_gyroscope();      // +-500 dps

class InertialSensor {
 public:
  // source_name: "imu.accel" or "imu.gyro" (stream names derive from it).
  InertialSensor(const InertialSensorConfig& config, std::uint64_t seed,
                 std::string_view source_name);
  // truth: specific force (m/s^2) or body rate (rad/s) in body axes; dt_s > 0.
  Eigen::Vector3d sample(const Eigen::Vector3d& truth, double dt_s);
  // Turn-on plus accumulated random-walk bias, U.
  const Eigen::Vector3d& bias() const { return bias_; }

 private:
  InertialSensorConfig config_;
  std::vector<NoiseStream> white_, walk_;  // one per axis, sized once
  Eigen::Vector3d bias_;
  double cached_dt_s_ = -1, white_sigma_ = 0, walk_step_ = 0;
};

// ---- Magnetometer (LSM9DS1) --------------------------------------------------------------------

struct MagnetometerConfig {
  bool ideal = false;
  // Per sample, each axis. The LSM9DS1 datasheet (DocID025715 Table 3) gives no noise figure;
  // its magnetometer core (LIS3MDL) is specified at a few mgauss RMS, hence 4 mgauss = 0.4 uT.
  double noise_rms_uT = 0.4;
  // Hard iron of the airframe (motors, battery, wiring) in body axes. Zero: the thesis flew a
  // calibrated magnetometer; the bare part's zero-gauss level is +-1 gauss (M_TyOff, Table 3).
  Eigen::Vector3d hard_iron_B_uT = Eigen::Vector3d::Zero();
};

class Magnetometer {
 public:
  Magnetometer(const MagnetometerConfig& config, std::uint64_t seed);
  Eigen::Vector3d sample(const Eigen::Vector3d& truth_B_uT);

 private:
  MagnetometerConfig config_;
  std::vector<NoiseStream> white_;
};

// ---- Barometer (LPS22HB) -----------------------------------------------------------------------

struct BarometerConfig {
  bool ideal = false;
  // The datasheet's 0.0075 hPa RMS (DocID027083 Table 2, low-pass filter on) is 6 cm of
  // altitude, but on the flying board the thesis found the part "exceedingly noisy" (propwash
  // over the port, board heating) and its altitude filter assumes R = 1 m^2: 0.5 m sits between.
  double noise_m = 0.5;
  // Slow drift as a random walk. 0.02 m/sqrt(s) is 0.15 m after a 60 s flight and 0.5 m after
  // 10 min, inside the +-0.1 hPa (0.8 m) relative accuracy of Table 2.
  double drift_m_per_sqrt_s = 0.02;
};

class Barometer {
 public:
  // ground_pressure_Pa: the reference (the static pressure at the start, on the ground), so
  // the noise-free reading there is 0 m.
  Barometer(const BarometerConfig& config, std::uint64_t seed, double ground_pressure_Pa);
  // pressure_Pa: static_pressure_Pa() at the vehicle; returns the altitude above the reference
  // by the ISA pressure law (what the flight code computes from the part's pressure).
  double sample(double pressure_Pa, double dt_s);
  double drift_m() const { return drift_m_; }

 private:
  BarometerConfig config_;
  NoiseStream white_, walk_;
  double reference_altitude_m_;
  double drift_m_ = 0;
};

// ---- Ultrasonic range (HC-SR04) ----------------------------------------------------------------

struct RangeReading {
  double range_m;  // -1 when invalid (the flight code's convention)
  bool valid;
};

struct UltrasonicConfig {
  bool ideal = false;
  // The HC-SR04 module spec claims 3 mm ranging accuracy on a flat target; 1 cm allows for the
  // vibrating, tilting airframe. (The thesis altitude filter assumed 5 cm.)
  double noise_m = 0.01;
  double range_min_m = 0.02, range_max_m = 4.0;  // HC-SR04 window, as SensorLimits
};

class Ultrasonic {
 public:
  Ultrasonic(const UltrasonicConfig& config, std::uint64_t seed);
  // The noisy reading is checked against the window again: the echo timer cannot report
  // 4.01 m even when the target sits at 3.99 m.
  RangeReading sample(double truth_range_m, bool truth_valid);

 private:
  UltrasonicConfig config_;
  NoiseStream white_;
};

// ---- Optical flow (PMW3901) --------------------------------------------------------------------

struct FlowReading {
  Eigen::Vector2d flow_B_m_s;  // lateral velocity in body x, y; meaningless when !valid
  bool valid;                  // height above 80 mm (SensorLimits, from SensorTruth)
};

struct OpticalFlowConfig {
  bool ideal = false;
  // The PMW3901 measures angular flow, so its velocity error grows with height:
  // sigma = base + per_height * h, per axis and sample. No noise figure is published
  // (assumptions): the base matches the thesis lateral filter's R = 1e-4 (m/s)^2 near the
  // ground, the growth is 0.05 rad/s of angular-rate noise times the height.
  double noise_base_m_s = 0.01;
  double noise_per_height_1_s = 0.05;
};

class OpticalFlow {
 public:
  OpticalFlow(const OpticalFlowConfig& config, std::uint64_t seed);
  FlowReading sample(const Eigen::Vector2d& truth_B_m_s, bool truth_valid, double height_m);

 private:
  OpticalFlowConfig config_;
  std::vector<NoiseStream> white_;
};

// ---- Motor process noise -----------------------------------------------------------------------

struct MotorNoiseConfig {
  bool ideal = false;
  // White thrust noise per motor and draw. The thesis gives no value; 0.02 N (2 gf) is an
  // assumption, 1.4 % of the quad's per-motor hover thrust (5.768 N / 4).
  double thrust_std_N = 0.02;
  // Draws per second, each held until the next: the disturbance's bandwidth, a property of the
  // motors, kept apart from the integrator's step so that physics_rate_hz does not change it.
  double rate_hz = 1000;
};

class MotorNoise {
 public:
  MotorNoise(const MotorNoiseConfig& config, std::uint64_t seed);  // streams "motor.1".."motor.4"
  // One draw per motor and call (hold the result between calls); thrust never goes below 0.
  std::array<double, 4> apply(const std::array<double, 4>& thrust_N);

 private:
  MotorNoiseConfig config_;
  std::vector<NoiseStream> white_;
};

}  // namespace gnc::sim
