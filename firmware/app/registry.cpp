#include "app/registry.hpp"

#include "core/signal_name.hpp"

#include <cstdio>
#include <cstring>

namespace gnc::firmware {

bool Registry::fail(uint8_t plugin, const char* text) {
  sink_(sink_context_, plugin, GNC_LOG_ERROR, text);
  return false;
}

// A struct of an older minor is a prefix of this one's (minors only append), so the board
// passes its own and the plugin reads what it knows; the structs no minor changed must match.
static bool layout_fits(const gnc_abi_layout& l) {
  const gnc_abi_layout own GNC_ABI_LAYOUT_INIT;
  return l.state == own.state && l.command == own.command && l.sensors == own.sensors &&
         l.context == own.context && l.param_spec == own.param_spec &&
         l.param_value == own.param_value && l.descriptor == own.descriptor &&
         l.vehicle <= own.vehicle && l.host <= own.host;
}

const gnc_plugin_descriptor* Registry::find(const StaticPlugin& p, char* text, std::size_t size) {
  if (p.descriptor) {
    if (p.descriptor->struct_size == sizeof(gnc_plugin_descriptor) && std::strcmp(p.descriptor->id, p.id) == 0)
      return p.descriptor;
    std::snprintf(text, size, "%s: %s's archive gives another plugin in its place; rebuild the archive "
                  "and the image", p.id, p.library_name);
    return nullptr;
  }
  const gnc_plugin_entry& e = *p.library;
  if (e.abi_major != GNC_ABI_MAJOR || e.abi_minor > GNC_ABI_MINOR) {
    std::snprintf(text, size, "%s: %s was built for plugin ABI %u.%u, this image has %u.%u; "
                  "build the image with a gnclab of ABI %u.%u or later", p.id, p.library_name,
                  unsigned(e.abi_major), unsigned(e.abi_minor), unsigned(GNC_ABI_MAJOR),
                  unsigned(GNC_ABI_MINOR), unsigned(e.abi_major), unsigned(e.abi_minor));
    return nullptr;
  }
  if (e.struct_size != sizeof(gnc_plugin_entry) || !layout_fits(e.layout)) {
    std::snprintf(text, size, "%s: %s was built with other struct layouts than this image "
                  "(another compiler or target); rebuild it for this board", p.id, p.library_name);
    return nullptr;
  }
  for (uint32_t k = 0; k < e.plugin_count(); ++k) {
    const gnc_plugin_descriptor* d = e.plugin_at(k);
    if (d && d->struct_size == sizeof(gnc_plugin_descriptor) && std::strcmp(d->id, p.id) == 0) return d;
  }
  std::snprintf(text, size, "%s: %s's archive does not provide it; rebuild the archive and the image",
                p.id, p.library_name);
  return nullptr;
}

bool Registry::init(const StaticImage& image) {
  image_ = &image;
  char text[200];
  if (image.plugin_count > max_plugins) {
    std::snprintf(text, sizeof text, "the image has %u plugins; the board takes at most %u",
                  unsigned(image.plugin_count), unsigned(max_plugins));
    return fail(link::no_plugin, text);
  }
  for (uint32_t i = 0; i < image.plugin_count; ++i) {
    const StaticPlugin& p = image.plugins[i];
    const uint8_t index = uint8_t(i);
    const gnc_plugin_descriptor* found = find(p, text, sizeof text);
    if (!found) return fail(index, text);
    const gnc_plugin_descriptor& d = *found;
    // The generated table was made from the host's build of the same source: a difference here
    // means the archive was built from other plugin sources than the host's library.
    if (d.param_count != p.param_count) {
      std::snprintf(text, sizeof text, "%s: the archive's plugin has %u parameters, the host's %u; "
                    "rebuild %s and the image", p.id, unsigned(d.param_count),
                    unsigned(p.param_count), p.library_name);
      return fail(index, text);
    }
    if (d.instance_size > p.storage_size || p.storage_align % d.instance_align != 0) {
      std::snprintf(text, sizeof text, "%s: needs %u bytes aligned to %u; the image reserved %u "
                    "aligned to %u", p.id, unsigned(d.instance_size), unsigned(d.instance_align),
                    unsigned(p.storage_size), unsigned(p.storage_align));
      return fail(index, text);
    }
    hosts_[i] = {this, index, uint8_t(signal_count_), 0, true};
    abi_hosts_[i] = {sizeof(gnc_host),     &hosts_[i], &Registry::log, &Registry::declare_signal,
                     &Registry::set_signal, GNC_ABI_MINOR, &Registry::report_mission};
    char error[160] = "";
    const gnc_status status = d.init(p.storage, p.params, &image.vehicle, &abi_hosts_[i], error, sizeof error);
    hosts_[i].in_init = false;
    if (GNC_STATUS_FAILED(status)) {
      std::snprintf(text, sizeof text, "%s '%s': init failed: %s", p.slot, p.id,
                    error[0] ? error : "(the plugin gave no reason)");
      return fail(index, text);
    }
    slots_[i].descriptor = &d;
    slots_[i].instance = p.storage;
    if (p.role == link::Role::navigation) estimated_fields_ |= d.writes_state;
    count_ = i + 1;
  }
  return true;
}

void Registry::log(void* context, gnc_log_level level, const char* message) {
  const PluginHost& host = *static_cast<PluginHost*>(context);
  host.registry->sink_(host.registry->sink_context_, host.index, level, message ? message : "");
}

int32_t Registry::store(const char* a, const char* b) {
  const std::size_t la = std::strlen(a), lb = std::strlen(b);
  if (pool_used_ + la + lb + 1 > sizeof pool_) return -1;
  const uint32_t at = pool_used_;
  std::memcpy(pool_ + at, a, la);
  std::memcpy(pool_ + at + la, b, lb + 1);
  pool_used_ += uint32_t(la + lb + 1);
  return int32_t(at);
}

int32_t Registry::refuse_signal(const PluginHost& host, const char* why) {
  char text[96];
  std::snprintf(text, sizeof text, "declare_signal refused: %s", why);
  sink_(sink_context_, host.index, GNC_LOG_WARNING, text);
  return -1;
}

// The simulator's rules (host/run/plugin_instance.cpp), so that SITL flies what it flies.
int32_t Registry::declare_signal(void* context, const char* name, const char* unit) {
  PluginHost& host = *static_cast<PluginHost*>(context);
  Registry& r = *host.registry;
  if (!host.in_init) return r.refuse_signal(host, "signals are declared in init only");
  if (!flight::valid_name(name)) return r.refuse_signal(host, "the name must match [a-z][a-z0-9_]{0,31}");
  if (!flight::valid_unit(unit)) return r.refuse_signal(host, "the unit holds a comma, quote or line break");
  if (r.signal_count_ >= max_signals) return r.refuse_signal(host, "the flight's signals are all declared");
  for (uint32_t i = host.first_signal; i < r.signal_count_; ++i)
    if (std::strcmp(r.pool_ + r.name_at_[i] + std::strlen(r.image_->plugins[host.index].slot) + 1, name) == 0)
      return r.refuse_signal(host, "declared twice");
  // "<slot>.<name>": the simulator's naming, so both logs have the same columns.
  char prefix[40];
  std::snprintf(prefix, sizeof prefix, "%s.", r.image_->plugins[host.index].slot);
  const int32_t name_at = r.store(prefix, name);
  const int32_t unit_at = name_at < 0 ? -1 : r.store("", unit ? unit : "");
  if (unit_at < 0) return -1;
  r.name_at_[r.signal_count_] = uint16_t(name_at);
  r.unit_at_[r.signal_count_] = uint16_t(unit_at);
  r.values_[r.signal_count_] = 0.0f;
  ++r.signal_count_;
  return int32_t(host.signal_count++);
}

void Registry::set_signal(void* context, int32_t handle, float value) {
  const PluginHost& host = *static_cast<PluginHost*>(context);
  // Only its own signals: a handle it did not declare is ignored, never another plugin's.
  if (handle >= 0 && handle < host.signal_count) host.registry->values_[host.first_signal + handle] = value;
}

void Registry::report_mission(void* context, uint32_t reached, uint32_t total, int32_t complete) {
  const PluginHost& host = *static_cast<PluginHost*>(context);
  Registry& r = *host.registry;
  if (r.image_->plugins[host.index].role != link::Role::guidance) return;
  r.mission_ = {true, reached, total, complete != 0};
}

}  // namespace gnc::firmware
