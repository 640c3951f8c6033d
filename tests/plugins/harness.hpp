// Test-side host: drives a plugin through its C descriptor exactly as the gnclab host does
// (instance memory of the declared size and alignment, params in spec order, host callbacks).
#pragma once

#include <doctest/doctest.h>

#include <cstring>
#include <deque>
#include <new>
#include <string>
#include <vector>

#include "gnclab/plugin_api.h"

extern "C" {
extern const gnc_plugin_descriptor gnc_plugin_descriptor_GoToPoint;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_SetpointSchedule;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_Waypoint;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_PidInner;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_PidCascaded;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_OpenLoop;
extern const gnc_plugin_descriptor gnc_plugin_descriptor_Verbatim;
}

namespace gnc::test {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double deg = pi / 180.0;

// Thesis quad (digest section 4): 0.588 kg, 225 gf motor saturation.
inline gnc_vehicle thesis_quad() {
  gnc_vehicle v{};
  v.struct_size = sizeof v;
  v.mass_kg = 0.588f;
  v.inertia_kg_m2[0] = 0.002390945f;
  v.inertia_kg_m2[4] = 0.003543197f;
  v.inertia_kg_m2[8] = 0.002317318f;
  for (int i = 0; i < 4; ++i) {
    v.arm_x_m[i] = 0.081f;
    v.arm_y_m[i] = i < 2 ? 0.076f : 0.080f;
    v.max_thrust_N[i] = 0.225f * 9.81f;
  }
  v.yaw_coeff_m = 0.015f;
  v.gravity_m_s2 = 9.81f;
  v.idle_thrust_N = 0.2f;
  v.flight_rate_hz = 119.0f;
  return v;
}

// Rolling Spider (digest section 4); its motor maximum is not in the digest: ~2x its weight.
inline gnc_vehicle rolling_spider() {
  gnc_vehicle v = thesis_quad();
  v.mass_kg = 0.063f;
  v.inertia_kg_m2[0] = 0.00005829f;
  v.inertia_kg_m2[4] = 0.00007169f;
  v.inertia_kg_m2[8] = 0.0001f;
  for (int i = 0; i < 4; ++i) {
    v.arm_x_m[i] = v.arm_y_m[i] = 0.0441f;
    v.max_thrust_N[i] = 0.3f;
  }
  v.idle_thrust_N = 0.0f;
  return v;
}

// Host callbacks that record what the plugin sends.
struct RecordingHost {
  struct Message {
    gnc_log_level level;
    std::string text;
  };
  std::vector<Message> messages;
  std::vector<std::string> signal_names;  // index = handle
  std::vector<float> signal_values;       // last value set, per handle
  struct Mission {
    uint32_t reached, total;
    bool complete;
  };
  std::vector<Mission> missions;  // every report_mission call
  gnc_host abi{sizeof(gnc_host), this, &log, &declare_signal, &set_signal, GNC_ABI_MINOR, &report_mission};

  RecordingHost() = default;
  RecordingHost(const RecordingHost&) = delete;
  RecordingHost& operator=(const RecordingHost&) = delete;

  // The last value of the signal `name` (REQUIREs that the plugin declared it).
  float signal(const std::string& name) const {
    const int h = handle(name);
    REQUIRE_MESSAGE(h >= 0, "no signal named " << name);
    return signal_values[size_t(h)];
  }

  int handle(const std::string& name) const {
    for (size_t i = 0; i < signal_names.size(); ++i)
      if (signal_names[i] == name) return int(i);
    return -1;
  }

 private:
  static RecordingHost& self(void* context) { return *static_cast<RecordingHost*>(context); }
  static void log(void* context, gnc_log_level level, const char* message) {
    self(context).messages.push_back({level, message});
  }
  static int32_t declare_signal(void* context, const char* name, const char*) {
    self(context).signal_names.emplace_back(name);
    self(context).signal_values.push_back(0.0f);
    return int32_t(self(context).signal_names.size() - 1);
  }
  static void set_signal(void* context, int32_t handle, float value) {
    REQUIRE(handle >= 0);
    REQUIRE(size_t(handle) < self(context).signal_values.size());
    self(context).signal_values[size_t(handle)] = value;
  }
  static void report_mission(void* context, uint32_t reached, uint32_t total, int32_t complete) {
    self(context).missions.push_back({reached, total, complete != 0});
  }
};

// One value per spec of a descriptor, in spec order: the spec defaults unless overridden.
class ParamValues {
 public:
  explicit ParamValues(const gnc_plugin_descriptor& descriptor) : descriptor_(descriptor) {
    for (uint32_t i = 0; i < descriptor.param_count; ++i) {
      const gnc_param_spec& s = descriptor.params[i];
      values_.push_back({s.default_number, s.default_string, s.default_array, s.default_rows,
                         s.default_cols});
    }
  }
  ParamValues& set(const char* name, double number) {
    at(name).number = number;
    return *this;
  }
  ParamValues& set(const char* name, const char* text) {
    at(name).string = strings_.emplace_back(text).c_str();
    return *this;
  }
  ParamValues& set(const char* name, std::vector<double> array) {
    const uint32_t cols = uint32_t(array.size());
    return set_matrix(name, std::move(array), 1, cols);
  }
  ParamValues& set_matrix(const char* name, std::vector<double> data, uint32_t rows,
                          uint32_t cols) {
    REQUIRE(data.size() == size_t(rows) * cols);
    gnc_param_value& v = at(name);
    v.array = arrays_.emplace_back(std::move(data)).data();
    v.rows = rows;
    v.cols = cols;
    return *this;
  }
  const gnc_param_value* data() const { return values_.data(); }

 private:
  gnc_param_value& at(const char* name) {
    for (uint32_t i = 0; i < descriptor_.param_count; ++i)
      if (std::strcmp(descriptor_.params[i].name, name) == 0) return values_[i];
    FAIL("no parameter named " << name << " in " << descriptor_.id);
    return values_[0];
  }
  const gnc_plugin_descriptor& descriptor_;
  std::vector<gnc_param_value> values_;
  std::deque<std::vector<double>> arrays_;  // deques: pointers into them stay valid
  std::deque<std::string> strings_;
};

// A plugin instance in host-provided memory. Steps CHECK that they return GNC_OK.
class Instance {
 public:
  Instance(const gnc_plugin_descriptor& descriptor, const ParamValues& params,
           const gnc_vehicle& vehicle = thesis_quad())
      : d_(descriptor),
        memory_(::operator new(descriptor.instance_size,
                               std::align_val_t{descriptor.instance_align})) {
    std::memset(memory_, 0xA5, descriptor.instance_size);  // no reliance on zeroed memory
    char error[256];
    init_status = d_.init(memory_, params.data(), &vehicle, &host.abi, error, sizeof error);
    this->error = error;
  }
  explicit Instance(const gnc_plugin_descriptor& descriptor)
      : Instance(descriptor, ParamValues(descriptor)) {}
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;
  ~Instance() {
    if (init_status != GNC_FAILED) d_.fini(memory_);
    ::operator delete(memory_, std::align_val_t{d_.instance_align});
  }

  bool ok() const { return init_status == GNC_OK; }
  // Stepping an instance whose init failed is a test's own mistake. (No message is built on
  // the passing path: the allocation tests step through here.)
  void require_initialised() const {
    if (!ok()) FAIL("stepping a plugin whose init failed: " << error);
  }
  void reset() { d_.reset(memory_); }

  gnc_state guide(float time_s, const gnc_state& state, float dt_s = nominal_dt_s) {
    require_initialised();
    const gnc_context c = next_context(time_s, dt_s);
    gnc_state reference;
    std::memset(&reference, 0xA5, sizeof reference);  // every field must be written
    CHECK(d_.guidance_step(memory_, &c, &state, &reference) == GNC_OK);
    return reference;
  }
  gnc_command control(float time_s, const gnc_state& state, const gnc_state& reference,
                      float dt_s = nominal_dt_s) {
    require_initialised();
    const gnc_context c = next_context(time_s, dt_s);
    gnc_command command;
    std::memset(&command, 0xA5, sizeof command);
    CHECK(d_.controller_step(memory_, &c, &state, &reference, &command) == GNC_OK);
    return command;
  }
  void estimate(float time_s, const gnc_sensors& sensors, gnc_state& estimate,
                float dt_s = nominal_dt_s) {
    require_initialised();
    const gnc_context c = next_context(time_s, dt_s);
    CHECK(d_.estimator_step(memory_, &c, &sensors, &estimate) == GNC_OK);
  }
  // An estimator step at the next tick's time, tick * dt_s.
  void step(const gnc_sensors& sensors, gnc_state& state, float dt_s = nominal_dt_s) {
    estimate(float(tick_) * dt_s, sensors, state, dt_s);
  }

  static constexpr float nominal_dt_s = 1.0f / 119.0f;  // thesis flight-controller rate
  RecordingHost host;
  gnc_status init_status = GNC_FAILED;
  std::string error;

 private:
  gnc_context next_context(float time_s, float dt_s) {
    return {sizeof(gnc_context), tick_++, time_s, dt_s};
  }
  const gnc_plugin_descriptor& d_;
  void* memory_;
  uint32_t tick_ = 0;
};

// A state at rest at `z_m` (z down), level, yaw 0.
inline gnc_state hover_at(float z_m) {
  gnc_state s{};
  s.pos_I_m[2] = z_m;
  return s;
}

// Flies `controller` from `s` towards `reference` on the linearised hover model of digest
// section 3 (psi = 0): x_ddot = -g theta, y_ddot = g phi, z_ddot = -(T - m g)/m, angular
// accelerations tau / I. Physics at 1 kHz (explicit Euler), the controller at 119 Hz with its
// command held in between; observe(t_s, state) after every physics step. Returns the end state.
template <class Observe>
gnc_state fly_linear_hover(Instance& controller, const gnc_vehicle& v, gnc_state s,
                           const gnc_state& reference, double duration_s, Observe&& observe) {
  gnc_command u{};
  const double physics_dt = 1e-3;
  double next_control = 0.0;
  for (int k = 0; k * physics_dt < duration_s; ++k) {
    const double t = k * physics_dt;
    if (t >= next_control) {
      u = controller.control(float(t), s, reference);
      next_control += 1.0 / 119.0;
    }
    const float g = v.gravity_m_s2;
    const float accel[3] = {-g * s.euler_rad[1], g * s.euler_rad[0],
                            -(u.thrust_N - v.mass_kg * g) / v.mass_kg};
    for (int i = 0; i < 3; ++i) {
      s.omega_B_rad_s[i] += float(physics_dt) * u.moment_B_N_m[i] / v.inertia_kg_m2[4 * i];
      s.euler_rad[i] += float(physics_dt) * s.omega_B_rad_s[i];
      s.vel_I_m_s[i] += float(physics_dt) * accel[i];
      s.pos_I_m[i] += float(physics_dt) * s.vel_I_m_s[i];
    }
    observe(t, s);
  }
  return s;
}

}  // namespace gnc::test
