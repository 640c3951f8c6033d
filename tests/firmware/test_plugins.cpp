#define GNC_PLUGIN_STATIC
#include "test_plugins.hpp"

#include <gnclab/plugin.hpp>

namespace {

class TestHold {
 public:
  static constexpr gnc::Info info{"test.hold", gnc::Kind::guidance, "Hold", "1", "z ref -1"};
  gnc_status init(const gnc::Init&) { return GNC_OK; }
  void reset() {}
  gnc_status step(const gnc_context&, const gnc_state&, gnc_state& ref) {
    ref = {};
    ref.pos_I_m[2] = -1.0f;
    return GNC_OK;
  }
};

class TestBaro {
 public:
  static constexpr gnc::Info info{"test.baro", gnc::Kind::estimator, "Baro", "1", "z from baro"};
  static constexpr uint32_t writes = GNC_STATE_BIT(GNC_STATE_Z);
  gnc_status init(const gnc::Init& in) {
    height_ = in.host.signal("height", "m");
    return GNC_OK;
  }
  void reset() {}
  gnc_status step(const gnc_context&, const gnc_sensors& s, gnc_state& est) {
    est.pos_I_m[2] = -s.baro_alt_m.value;
    height_.set(s.baro_alt_m.value);
    return GNC_OK;
  }
  gnc::Signal height_;
};

class TestTrim {
 public:
  static constexpr gnc::Info info{"test.trim", gnc::Kind::controller, "Trim", "1", "hover trim"};
  static constexpr gnc_param_spec params[] = {gnc::real("gain", 1.0, "", 0.0, 10.0, "scales")};
  gnc_status init(const gnc::Init& in) {
    gain_ = float(in.params.real("gain"));
    trim_ = in.vehicle.mass_kg * in.vehicle.gravity_m_s2;
    return GNC_OK;
  }
  void reset() {}
  gnc_status step(const gnc_context& c, const gnc_state&, const gnc_state&, gnc_command& u) {
    test_plugins::last_time_s = c.time_s;
    test_plugins::last_gain = gain_;
    u = {};
    u.thrust_N = gain_ * trim_;
    return GNC_OK;
  }
  float gain_ = 0, trim_ = 0;
};

class TestFailing {
 public:
  static constexpr gnc::Info info{"test.failing", gnc::Kind::controller, "Failing", "1", "fails"};
  gnc_status init(const gnc::Init& in) { return in.fail("gain must be > 0, got %d", -2); }
  void reset() {}
  gnc_status step(const gnc_context&, const gnc_state&, const gnc_state&, gnc_command&) {
    return GNC_FAILED;
  }
};

}  // namespace

GNC_PLUGIN(TestHold)
GNC_PLUGIN(TestBaro)
GNC_PLUGIN(TestTrim)
GNC_PLUGIN(TestFailing)

namespace {
const gnc_plugin_descriptor* const all[] = {&gnc_plugin_descriptor_TestHold, &gnc_plugin_descriptor_TestBaro,
                                            &gnc_plugin_descriptor_TestTrim, &gnc_plugin_descriptor_TestFailing};
uint32_t count() { return 4; }
const gnc_plugin_descriptor* at(uint32_t index) { return index < 4 ? all[index] : nullptr; }
}  // namespace

const gnc_plugin_entry test_plugins_entry = {GNC_ABI_MAJOR, GNC_ABI_MINOR, sizeof(gnc_plugin_entry),
                                             GNC_ABI_LAYOUT_INIT, &count, &at};
