#include "run/plugin_instance.hpp"

#include <fmt/format.h>
#include <cstring>
#include <exception>
#include <new>

#include "common/error.hpp"
#include "core/signal_name.hpp"

namespace gnc::run {

PluginInstance::PluginInstance(const scenario::PluginChoice& choice, const gnc_vehicle& vehicle,
                               SignalTable& signals, MissionProgress& mission)
    : choice_(choice), signals_(signals), mission_(mission) {
  const gnc_plugin_descriptor& d = *choice.plugin->descriptor;
  for (const scenario::ParamValue& p : choice.params)
    params_.push_back({p.number, p.string.c_str(), p.array.empty() ? nullptr : p.array.data(),
                       p.rows, p.cols});
  host_ = {sizeof(gnc_host),           this, &PluginInstance::log, &PluginInstance::declare_signal,
           &PluginInstance::set_signal, GNC_ABI_MINOR, &PluginInstance::report_mission};
  memory_ = ::operator new(d.instance_size ? d.instance_size : 1,
                           std::align_val_t(d.instance_align));
  char error[512] = "";
  first_signal_ = signals_.values.size();
  in_init_ = true;
  gnc_status status = GNC_FAILED;
  std::string escaped;  // a C++ exception the plugin let out of its C entry point
  try {
    status = d.init(memory_, params_.data(), &vehicle, &host_, error, sizeof error);
  } catch (...) {
    escaped = describe_escaped_exception(std::current_exception());
  }
  in_init_ = false;
  if (GNC_STATUS_FAILED(status)) {
    ::operator delete(memory_, std::align_val_t(d.instance_align));
    memory_ = nullptr;
    const std::string why = !escaped.empty() ? escaped : error[0] ? error : "(the plugin gave no reason)";
    throw Error(fmt::format("{}: {} '{}': init failed: {}", choice.source.str(), choice.slot,
                            d.id, why));
  }
  slot_.descriptor = &d;
  slot_.instance = memory_;
}

std::string describe_escaped_exception(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return fmt::format("a C++ exception escaped the plugin (it must not cross the C ABI): {}", x.what());
  } catch (...) {
    return "a C++ exception of an unknown type escaped the plugin (it must not cross the C ABI)";
  }
}

void PluginInstance::record_failure(std::string text) { last_problem_ = std::move(text); }

PluginInstance::~PluginInstance() {
  if (!memory_) return;
  try {
    slot_.descriptor->fini(memory_);
  } catch (...) {
    // Nothing to stop at the end of a run, and a destructor must not throw: the memory is
    // released all the same.
  }
  ::operator delete(memory_, std::align_val_t(slot_.descriptor->instance_align));
}

void PluginInstance::log(void* context, gnc_log_level level, const char* message) {
  auto* self = static_cast<PluginInstance*>(context);
  const char* text = message ? message : "";
  if (level >= GNC_LOG_WARNING) self->last_problem_ = text;
  if (self->messages_.size() < max_kept_messages) self->messages_.push_back({level, text, self->clock_s_ ? *self->clock_s_ : 0.0f});
  else ++self->dropped_messages_;
}

int32_t PluginInstance::declare_signal(void* context, const char* name, const char* unit) {
  auto* self = static_cast<PluginInstance*>(context);
  SignalTable& table = self->signals_;
  const auto refuse = [&](const std::string& why) {
    log(context, GNC_LOG_WARNING, fmt::format("declare_signal refused: {}", why).c_str());
    return int32_t{-1};
  };
  if (!self->in_init_) return refuse("signals are declared in init only");
  if (!flight::valid_name(name))
    return refuse(fmt::format("the name '{}' must match [a-z][a-z0-9_]{{0,31}}", name ? name : "(null)"));
  if (!flight::valid_unit(unit))
    return refuse(fmt::format("the unit of '{}' holds a comma, quote or line break", name));
  if (table.values.size() >= GNC_MAX_SIGNALS)
    return refuse(fmt::format("the flight's {} signals are all declared ('{}' is one too many)", GNC_MAX_SIGNALS, name));
  const std::string column = fmt::format("{}.{}", self->choice_.slot, name);
  for (std::size_t i = self->first_signal_; i < table.names.size(); ++i)
    if (table.names[i] == column) return refuse(fmt::format("'{}' is declared twice", name));
  table.names.push_back(column);
  table.units.emplace_back(unit ? unit : "");
  table.values.push_back(0.0f);
  return int32_t(self->signal_count_++);
}

void PluginInstance::set_signal(void* context, int32_t handle, float value) {
  auto* self = static_cast<PluginInstance*>(context);
  if (handle >= 0 && std::size_t(handle) < self->signal_count_) {
    self->signals_.values[self->first_signal_ + std::size_t(handle)] = value;
  } else if (self->foreign_signal_sets_++ == 0) {
    self->first_foreign_handle_ = handle;
  }
}

void PluginInstance::report_mission(void* context, uint32_t reached, uint32_t total, int32_t complete) {
  auto* self = static_cast<PluginInstance*>(context);
  if (self->choice_.plugin->descriptor->kind != GNC_KIND_GUIDANCE) return;  // the guidance's outcome only
  self->mission_ = {true, reached, total, complete != 0};
}

}  // namespace gnc::run
