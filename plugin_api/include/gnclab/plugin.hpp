// gnclab C++ plugin helper (header-only). A plugin is a small class plus one macro line:
//
//   class Hover {
//    public:
//     static constexpr gnc::Info info{"example.hover", gnc::Kind::controller, "Hover",
//                                     "1.0.0", "Holds thrust at hover trim"};
//     static constexpr gnc_param_spec params[] = {
//         gnc::real("gain", 1.0, "", 0.0, 10.0, "Scales the trim thrust")};
//     gnc_status init(const gnc::Init& in) { ... return GNC_OK; }   // [init]
//     void reset() { ... }                                          // [rt]
//     gnc_status step(const gnc_context&, const gnc_state& state,   // [rt], kind-specific:
//                     const gnc_state& reference, gnc_command& out); // see below
//   };
//   GNC_PLUGIN(Hover)
//
// step signatures by kind:
//   guidance:   gnc_status step(const gnc_context&, const gnc_state& state, gnc_state& reference)
//   estimator:  gnc_status step(const gnc_context&, const gnc_sensors&, gnc_state& estimate)
//               plus `static constexpr uint32_t writes = GNC_STATE_BIT(...) | ...;`
//   controller: gnc_status step(const gnc_context&, const gnc_state& state,
//                               const gnc_state& reference, gnc_command& command)
// `params` may be omitted when the plugin has none. The class must be default-constructible;
// the host provides its memory (placement new), so it must not allocate in step.
//
// Builds: by default GNC_PLUGIN registers the plugin for the library's exported entry (one
// library may hold several plugins). With GNC_PLUGIN_STATIC defined it instead defines the
// external descriptor `gnc_plugin_descriptor_<Class>` for a static registry (firmware).
// Exceptions escaping init or step are caught at the boundary when exceptions are enabled.
#ifndef GNCLAB_PLUGIN_HPP
#define GNCLAB_PLUGIN_HPP

#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>

#include "gnclab/plugin_api.h"

namespace gnc {

enum class Kind : gnc_kind {
  guidance = GNC_KIND_GUIDANCE,
  estimator = GNC_KIND_ESTIMATOR,
  controller = GNC_KIND_CONTROLLER,
};

struct Info {
  const char* id;
  Kind kind;
  const char* name;
  const char* version;
  const char* description;
};

inline constexpr double unbounded = std::numeric_limits<double>::infinity();

// ---- parameter specs -------------------------------------------------------------------------

constexpr gnc_param_spec real(const char* name, double default_value, const char* unit,
                              double min_value, double max_value, const char* help) {
  return {name, GNC_PARAM_REAL, unit, help, default_value, nullptr, nullptr, 0, 0, 0, 0,
          min_value, max_value, nullptr};
}

constexpr gnc_param_spec integer(const char* name, int default_value, int min_value,
                                 int max_value, const char* help) {
  return {name, GNC_PARAM_INT, "", help, double(default_value), nullptr, nullptr, 0, 0, 0, 0,
          double(min_value), double(max_value), nullptr};
}

constexpr gnc_param_spec boolean(const char* name, bool default_value, const char* help) {
  return {name, GNC_PARAM_BOOL, "", help, default_value ? 1.0 : 0.0, nullptr, nullptr, 0, 0, 0,
          0, 0.0, 1.0, nullptr};
}

// `choices`: allowed values separated by '|', or nullptr for any string.
constexpr gnc_param_spec string(const char* name, const char* default_value, const char* choices,
                                const char* help) {
  return {name, GNC_PARAM_STRING, "", help, 0.0, default_value, nullptr, 0, 0, 0, 0, 0.0, 0.0,
          choices};
}

// A vector parameter; `length` 0 accepts any length >= 1.
template <unsigned N>
constexpr gnc_param_spec real_array(const char* name, const double (&default_value)[N],
                                    unsigned length, const char* unit, double min_value,
                                    double max_value, const char* help) {
  return {name, GNC_PARAM_REAL_ARRAY, unit, help, 0.0, nullptr, default_value, 1, N, 1, length,
          min_value, max_value, nullptr};
}

// A row-major matrix parameter, default `default_rows` x `cols`; `rows`/`cols` 0 accept any.
template <unsigned N>
constexpr gnc_param_spec matrix(const char* name, const double (&default_value)[N],
                                unsigned default_rows, unsigned rows, unsigned cols,
                                const char* unit, double min_value, double max_value,
                                const char* help) {
  return {name, GNC_PARAM_MATRIX, unit, help, 0.0, nullptr, default_value, default_rows,
          default_rows ? N / default_rows : 0, rows, cols, min_value, max_value, nullptr};
}

// ---- what init receives -------------------------------------------------------------------------

struct Array {
  const double* data;
  unsigned rows, cols;
  unsigned size() const { return rows * cols; }
  double operator[](unsigned i) const { return data[i]; }
  double operator()(unsigned row, unsigned col) const { return data[row * cols + col]; }
};

// Parameter values looked up by the names of the plugin's own spec table. A name that is not in
// the table is a bug in the plugin, found by the first test that creates it: it traps.
class Params {
 public:
  Params(const gnc_param_spec* specs, unsigned count, const gnc_param_value* values)
      : specs_(specs), count_(count), values_(values) {}
  double real(const char* name) const { return find(name).number; }
  int integer(const char* name) const { return int(find(name).number); }
  bool boolean(const char* name) const { return find(name).number != 0.0; }
  const char* string(const char* name) const { return find(name).string; }
  Array array(const char* name) const {
    const gnc_param_value& v = find(name);
    return {v.array, v.rows, v.cols};
  }

 private:
  const gnc_param_value& find(const char* name) const {
    for (unsigned i = 0; i < count_; ++i)
      if (std::strcmp(specs_[i].name, name) == 0) return values_[i];
    __builtin_trap();
  }
  const gnc_param_spec* specs_;
  unsigned count_;
  const gnc_param_value* values_;
};

// A named debug signal declared at init; set() is real-time safe.
class Signal {
 public:
  Signal() = default;
  Signal(const gnc_host* host, int32_t handle) : host_(host), handle_(handle) {}
  void set(float value) const {
    if (handle_ >= 0) host_->set_signal(host_->context, handle_, value);
  }

 private:
  const gnc_host* host_ = nullptr;
  int32_t handle_ = -1;
};

class Host {
 public:
  explicit Host(const gnc_host* host) : host_(host) {}
  Signal signal(const char* name, const char* unit) const {
    return {host_, host_->declare_signal(host_->context, name, unit)};
  }
  const gnc_host* abi() const { return host_; }  // the C struct it wraps, valid until fini
  // [rt] Guidance: the mission's progress, on the tick it changes (gnc_host.report_mission).
  // Does nothing on a host of ABI minor 0, which has no such service.
  void report_mission(uint32_t reached, uint32_t total, bool complete) const {
    if (GNC_HAS_FIELD(host_, gnc_host, report_mission) && host_->report_mission)
      host_->report_mission(host_->context, reached, total, complete ? 1 : 0);
  }
  void info(const char* message) const { host_->log(host_->context, GNC_LOG_INFO, message); }
  void warning(const char* message) const { host_->log(host_->context, GNC_LOG_WARNING, message); }
  void error(const char* message) const { host_->log(host_->context, GNC_LOG_ERROR, message); }
  // printf-style error for step: formats on the stack, no allocation.
  __attribute__((format(printf, 2, 3))) void errorf(const char* format, ...) const {
    char text[256];
    va_list args;
    va_start(args, format);
    std::vsnprintf(text, sizeof text, format, args);
    va_end(args);
    error(text);
  }

 private:
  const gnc_host* host_;
};

struct Init {
  Params params;
  const gnc_vehicle& vehicle;
  Host host;
  char* error;
  unsigned error_size;
  // Writes the reason for a failed init and returns GNC_FAILED: `return in.fail("...", x);`
  __attribute__((format(printf, 2, 3))) gnc_status fail(const char* format, ...) const {
    va_list args;
    va_start(args, format);
    std::vsnprintf(error, error_size, format, args);
    va_end(args);
    return GNC_FAILED;
  }
};

// ---- the adapter from a class to the C descriptor -------------------------------------------------

namespace detail {

template <class P>
concept HasParams = requires { P::params; };

template <class P>
struct Holder {
  const gnc_host* host;
  P plugin;
};

#if defined(__cpp_exceptions)
#define GNC_DETAIL_TRY try
#define GNC_DETAIL_CATCH(on_exception)                                  \
  catch (const std::exception& e) { const char* what = e.what(); on_exception } \
  catch (...) { const char* what = "unknown exception"; on_exception }
#else
#define GNC_DETAIL_TRY if (true)
#define GNC_DETAIL_CATCH(on_exception) else {}
#endif

template <class P>
struct Adapter {
  static constexpr const gnc_param_spec* specs() {
    if constexpr (HasParams<P>) return P::params; else return nullptr;
  }
  static constexpr unsigned spec_count() {
    if constexpr (HasParams<P>) return sizeof(P::params) / sizeof(P::params[0]); else return 0;
  }
  static Holder<P>* holder(void* memory) { return static_cast<Holder<P>*>(memory); }

  static void report(const gnc_host* host, const char* what) {
    char text[256];
    std::snprintf(text, sizeof text, "%s: uncaught exception: %s", P::info.id, what);
    host->log(host->context, GNC_LOG_ERROR, text);
  }

  static gnc_status init(void* memory, const gnc_param_value* values, const gnc_vehicle* vehicle,
                         const gnc_host* host, char* error, uint32_t error_size) {
    if (error_size) error[0] = '\0';
    Holder<P>* h = nullptr;
    GNC_DETAIL_TRY {
      h = new (memory) Holder<P>{host, P{}};
      const Init in{Params{specs(), spec_count(), values}, *vehicle, Host{host}, error,
                    error_size};
      const gnc_status status = h->plugin.init(in);
      if (GNC_STATUS_FAILED(status)) {
        h->~Holder<P>();
        if (error_size && !error[0]) std::snprintf(error, error_size, "init failed");
      }
      return status;
    }
    GNC_DETAIL_CATCH({
      if (h) h->~Holder<P>();
      std::snprintf(error, error_size, "uncaught exception in init: %s", what);
      return GNC_FAILED;
    })
  }

  // reset and fini return nothing: an exception is reported and goes no further than here.
  static void reset(void* memory) {
    GNC_DETAIL_TRY { holder(memory)->plugin.reset(); }
    GNC_DETAIL_CATCH({ report(holder(memory)->host, what); })
  }
  static void fini(void* memory) {
    const gnc_host* host = holder(memory)->host;
    GNC_DETAIL_TRY { holder(memory)->~Holder<P>(); }
    GNC_DETAIL_CATCH({ report(host, what); })
  }

  static gnc_status guidance_step(void* memory, const gnc_context* context,
                                  const gnc_state* state, gnc_state* reference) {
    GNC_DETAIL_TRY { return holder(memory)->plugin.step(*context, *state, *reference); }
    GNC_DETAIL_CATCH({ report(holder(memory)->host, what); return GNC_FAILED; })
  }
  static gnc_status estimator_step(void* memory, const gnc_context* context,
                                   const gnc_sensors* sensors, gnc_state* estimate) {
    GNC_DETAIL_TRY { return holder(memory)->plugin.step(*context, *sensors, *estimate); }
    GNC_DETAIL_CATCH({ report(holder(memory)->host, what); return GNC_FAILED; })
  }
  static gnc_status controller_step(void* memory, const gnc_context* context,
                                    const gnc_state* state, const gnc_state* reference,
                                    gnc_command* command) {
    GNC_DETAIL_TRY { return holder(memory)->plugin.step(*context, *state, *reference, *command); }
    GNC_DETAIL_CATCH({ report(holder(memory)->host, what); return GNC_FAILED; })
  }

  static constexpr uint32_t writes() {
    if constexpr (P::info.kind == Kind::estimator) return P::writes; else return 0;
  }

  // Only the step of the plugin's kind may be instantiated: the others would call a step()
  // signature the class does not have.
  static constexpr decltype(gnc_plugin_descriptor::guidance_step) guidance_pointer() {
    if constexpr (P::info.kind == Kind::guidance) return &guidance_step; else return nullptr;
  }
  static constexpr decltype(gnc_plugin_descriptor::estimator_step) estimator_pointer() {
    if constexpr (P::info.kind == Kind::estimator) return &estimator_step; else return nullptr;
  }
  static constexpr decltype(gnc_plugin_descriptor::controller_step) controller_pointer() {
    if constexpr (P::info.kind == Kind::controller) return &controller_step; else return nullptr;
  }

  static constexpr gnc_plugin_descriptor descriptor() {
    return {sizeof(gnc_plugin_descriptor), P::info.id, gnc_kind(P::info.kind), P::info.name,
            P::info.version, P::info.description, specs(), spec_count(), writes(),
            sizeof(Holder<P>), alignof(Holder<P>), &init, &reset, guidance_pointer(),
            estimator_pointer(), controller_pointer(), &fini};
  }
};

}  // namespace detail
}  // namespace gnc

#if defined(GNC_PLUGIN_STATIC)
#define GNC_PLUGIN(Class)                                                       \
  extern "C" constinit const gnc_plugin_descriptor gnc_plugin_descriptor_##Class = \
      ::gnc::detail::Adapter<Class>::descriptor();
#else
// The descriptor's address goes into the `gnc_plugins` section; the library's entry
// (gnclab/plugin_entry.hpp) lists that section, so any number of plugins share one library.
#define GNC_PLUGIN(Class)                                                           \
  static constinit const gnc_plugin_descriptor gnc_plugin_descriptor_##Class =      \
      ::gnc::detail::Adapter<Class>::descriptor();                                  \
  [[gnu::used, gnu::section("gnc_plugins")]] static const gnc_plugin_descriptor*    \
      const gnc_plugin_pointer_##Class = &gnc_plugin_descriptor_##Class;
#endif

#endif  // GNCLAB_PLUGIN_HPP
