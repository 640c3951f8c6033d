// One live plugin instance on the host: its memory, its gnc_host callbacks (messages, debug
// signals) and its init/fini, wrapped so a run owns it like any other object.
#pragma once

#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "core/flight_core.hpp"
#include "scenario/scenario.hpp"

namespace gnc::run {

// A guidance plugin's own outcome of its mission, as it reported it through
// gnc_host.report_mission (ABI 1.1); `reported` stays false for a guidance that does not.
struct MissionProgress {
  bool reported = false;
  uint32_t reached = 0, total = 0;
  bool complete = false;
};

// The named debug signals of one run: declared at init, set every tick without allocating.
struct SignalTable {
  std::vector<std::string> names;  // "<slot>.<signal>", e.g. "guidance.waypoint_index"
  std::vector<std::string> units;
  std::vector<float> values;
};

// "a C++ exception escaped the plugin ...: <what()>", for an exception caught at a plugin call.
std::string describe_escaped_exception(std::exception_ptr e);

class PluginInstance {
 public:
  // Creates and initialises the plugin chosen in `choice`. Throws gnc::Error naming the slot,
  // the plugin and where it was chosen, with the plugin's own message, when init fails.
  PluginInstance(const scenario::PluginChoice& choice, const gnc_vehicle& vehicle,
                 SignalTable& signals, MissionProgress& mission);
  ~PluginInstance();
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;

  flight::PluginSlot& slot() { return slot_; }
  const scenario::PluginChoice& choice() const { return choice_; }
  // What the plugin said through gnc_host.log, every level, oldest first: the first
  // max_kept_messages of them, then only counted (a plugin warning every tick stays bounded).
  struct Message {
    gnc_log_level level;
    std::string text;
    float time_s;  // the flight tick's time it was said at (0 during init)
  };
  static constexpr std::size_t max_kept_messages = 20;
  const std::vector<Message>& messages() const { return messages_; }
  uint64_t dropped_messages() const { return dropped_messages_; }
  // Where messages take their time from: the flight computer's current tick time (null: 0).
  void set_clock(const float* time_s) { clock_s_ = time_s; }
  // The newest warning or error, kept whatever the count: why a failing step failed.
  const std::string& last_problem() const { return last_problem_; }
  // Why a step failed when the plugin could not say it itself (an exception escaped it).
  void record_failure(std::string text);
  // Calls to set_signal with a handle this instance did not declare (ignored), and the first.
  uint64_t foreign_signal_sets() const { return foreign_signal_sets_; }
  int32_t first_foreign_handle() const { return first_foreign_handle_; }

 private:
  static void log(void* context, gnc_log_level level, const char* message);
  static int32_t declare_signal(void* context, const char* name, const char* unit);
  static void set_signal(void* context, int32_t handle, float value);
  static void report_mission(void* context, uint32_t reached, uint32_t total, int32_t complete);

  const scenario::PluginChoice& choice_;
  SignalTable& signals_;
  MissionProgress& mission_;
  std::vector<gnc_param_value> params_;
  std::vector<Message> messages_;
  uint64_t dropped_messages_ = 0;
  std::string last_problem_;
  // This instance's signals are signals_ entries first_signal_ .. first_signal_ + signal_count_;
  // its handles count from 0, so one plugin's handle can never set another's signal.
  std::size_t first_signal_ = 0, signal_count_ = 0;
  uint64_t foreign_signal_sets_ = 0;
  int32_t first_foreign_handle_ = 0;
  bool in_init_ = false;  // declare_signal is refused outside init
  const float* clock_s_ = nullptr;
  gnc_host host_{};
  void* memory_ = nullptr;
  flight::PluginSlot slot_{};
};

}  // namespace gnc::run
