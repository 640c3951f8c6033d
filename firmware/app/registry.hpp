// The static registry at run time: creates the image's plugins in their static storage,
// initialises them with their baked parameters, and gives them the gnc_host services (messages,
// debug signals) without allocating. Boot-time only, except the signal values.
#pragma once

#include <cstddef>
#include <cstdint>

#include "app/static_image.hpp"
#include "core/flight_core.hpp"

namespace gnc::firmware {

class Registry {
 public:
  static constexpr uint32_t max_plugins = 16;
  using MessageSink = void (*)(void* context, uint8_t plugin, gnc_log_level level,
                               const char* text);

  // `sink` receives every message a plugin logs (and the registry's own boot errors).
  Registry(MessageSink sink, void* sink_context) : sink_(sink), sink_context_(sink_context) {}

  // Initialises every plugin of `image`, in order. False on the first failure, after telling
  // the sink which plugin failed and why.
  bool init(const StaticImage& image);

  flight::PluginSlot& slot(uint32_t index) { return slots_[index]; }
  uint32_t plugin_count() const { return count_; }
  uint32_t estimated_fields() const { return estimated_fields_; }

  // The guidance's mission progress as it last reported it (ABI 1.1 report_mission).
  struct Mission {
    bool reported;
    uint32_t reached, total;
    bool complete;
  };
  const Mission& mission() const { return mission_; }

  uint32_t signal_count() const { return signal_count_; }
  const char* signal_name(uint32_t i) const { return pool_ + name_at_[i]; }
  const char* signal_unit(uint32_t i) const { return pool_ + unit_at_[i]; }
  const float* signal_values() const { return values_; }

 private:
  struct PluginHost {
    Registry* registry;
    uint8_t index;
    uint8_t first_signal = 0, signal_count = 0;  // its handles 0.. map to values_[first_signal..]
    bool in_init = false;                        // declare_signal is refused outside init
  };
  static void log(void* context, gnc_log_level level, const char* message);
  static int32_t declare_signal(void* context, const char* name, const char* unit);
  static void set_signal(void* context, int32_t handle, float value);
  static void report_mission(void* context, uint32_t reached, uint32_t total, int32_t complete);
  int32_t refuse_signal(const PluginHost& host, const char* why);
  // The descriptor of `p.id` in its library's archive, after checking the archive's ABI and
  // layout; nullptr with the reason in `text` when there is none.
  static const gnc_plugin_descriptor* find(const StaticPlugin& p, char* text, std::size_t size);
  bool fail(uint8_t plugin, const char* text);
  // Copies `a` then `b` into the string pool; the offset of the copy, or -1 when it is full.
  int32_t store(const char* a, const char* b);

  MessageSink sink_;
  void* sink_context_;
  const StaticImage* image_ = nullptr;
  uint32_t count_ = 0;
  uint32_t estimated_fields_ = 0;
  flight::PluginSlot slots_[max_plugins]{};
  PluginHost hosts_[max_plugins]{};
  gnc_host abi_hosts_[max_plugins]{};
  Mission mission_{};

  static constexpr uint32_t max_signals = GNC_MAX_SIGNALS;  // as the simulator
  uint32_t signal_count_ = 0;
  uint16_t name_at_[max_signals]{}, unit_at_[max_signals]{};
  float values_[max_signals]{};
  char pool_[2048]{};
  uint32_t pool_used_ = 0;
};

}  // namespace gnc::firmware
