#include "plugins/registry.hpp"

#include <algorithm>
#include <boost/dll/library_info.hpp>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <fstream>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fmt/std.h>

#include "common/error.hpp"
#include "core/signal_name.hpp"
#include "common/version.hpp"
#include "plugins/abi_layouts.hpp"

namespace gnc::plugins {

struct LoadedLibrary {
  boost::dll::shared_library library;
};

namespace fs = std::filesystem;

const char* kind_name(gnc_kind kind) {
  switch (kind) {
    case GNC_KIND_GUIDANCE: return "guidance";
    case GNC_KIND_ESTIMATOR: return "estimator";
    case GNC_KIND_CONTROLLER: return "controller";
    default: return "unknown";
  }
}

namespace {

// The library's struct sizes against the published ones of its minor.
void check_layout(const gnc_plugin_entry& entry, const std::string& origin) {
  const gnc_abi_layout& published = published_layouts[entry.abi_minor].structs;
  const struct { const char* name; uint32_t library, published; } fields[] = {
      {"gnc_state", entry.layout.state, published.state},
      {"gnc_command", entry.layout.command, published.command},
      {"gnc_sensors", entry.layout.sensors, published.sensors},
      {"gnc_context", entry.layout.context, published.context},
      {"gnc_vehicle", entry.layout.vehicle, published.vehicle},
      {"gnc_param_spec", entry.layout.param_spec, published.param_spec},
      {"gnc_param_value", entry.layout.param_value, published.param_value},
      {"gnc_host", entry.layout.host, published.host},
      {"gnc_plugin_descriptor", entry.layout.descriptor, published.descriptor},
  };
  for (const auto& f : fields)
    if (f.library != f.published)
      throw Error(fmt::format(
          "{}: sizeof({}) is {} bytes in the library but {} in ABI {}.{} as published (a modified "
          "or foreign plugin_api.h): rebuild the plugin against gnclab's installed plugin_api headers",
          origin, f.name, f.library, f.published, entry.abi_major, entry.abi_minor));
}

bool in_choices(const char* value, const char* choices) {
  const std::string_view all = choices, wanted = value;
  for (std::size_t begin = 0; begin <= all.size();) {
    const std::size_t end = std::min(all.find('|', begin), all.size());
    if (all.substr(begin, end - begin) == wanted) return true;
    begin = end + 1;
  }
  return false;
}

// What is wrong with one parameter spec ("" when nothing): its default must pass exactly the
// checks a scenario's value passes, since init receives it as it would a user's value.
std::string param_spec_problem(const gnc_param_spec& p) {
  if (!flight::valid_name(p.name))
    return "the name must match [a-z][a-z0-9_]{0,31} (an identifier in C, Python and MATLAB)";
  if (p.type < GNC_PARAM_REAL || p.type > GNC_PARAM_MATRIX) return fmt::format("unknown type {}", p.type);
  if (!p.unit) return "unit is NULL; use \"\" for a dimensionless parameter";
  if (!p.help) return "help is NULL; give one line";
  const bool numeric = p.type == GNC_PARAM_REAL || p.type == GNC_PARAM_INT ||
                       p.type == GNC_PARAM_REAL_ARRAY || p.type == GNC_PARAM_MATRIX;
  if (numeric) {
    if (std::isnan(p.min_value) || std::isnan(p.max_value)) return "min_value or max_value is NaN";
    if (p.min_value > p.max_value) return fmt::format("min_value {} > max_value {}", p.min_value, p.max_value);
  }
  const auto in_range = [&](double v) { return std::isfinite(v) && v >= p.min_value && v <= p.max_value; };
  switch (p.type) {
    case GNC_PARAM_REAL:
      if (!in_range(p.default_number))
        return fmt::format("default {} is outside [{}, {}]", p.default_number, p.min_value, p.max_value);
      break;
    case GNC_PARAM_INT:
      if (!in_range(p.default_number) || std::trunc(p.default_number) != p.default_number)
        return fmt::format("default {} is not an integer in [{}, {}]", p.default_number, p.min_value, p.max_value);
      break;
    case GNC_PARAM_BOOL:
      if (p.default_number != 0 && p.default_number != 1) return fmt::format("default {} is not 0 or 1", p.default_number);
      break;
    case GNC_PARAM_STRING:
      if (!p.default_string) return "default_string is NULL";
      if (p.choices && !in_choices(p.default_string, p.choices))
        return fmt::format("default '{}' is not one of '{}'", p.default_string, p.choices);
      break;
    default: {  // REAL_ARRAY, MATRIX
      if (!p.default_array || p.default_rows * p.default_cols == 0) return "array parameter without a default";
      if (p.type == GNC_PARAM_REAL_ARRAY && (p.default_rows != 1 || p.rows > 1))
        return "a real-array's default has one row";
      if (p.rows && p.default_rows != p.rows) return fmt::format("default has {} rows, the shape {}", p.default_rows, p.rows);
      if (p.cols && p.default_cols != p.cols) return fmt::format("default has {} columns, the shape {}", p.default_cols, p.cols);
      for (uint32_t k = 0; k < p.default_rows * p.default_cols; ++k)
        if (!in_range(p.default_array[k]))
          return fmt::format("default element {} is {}, outside [{}, {}]", k, p.default_array[k], p.min_value, p.max_value);
    }
  }
  return "";
}

bool step_matches_kind(const gnc_plugin_descriptor& d) {
  const int set = (d.guidance_step != nullptr) + (d.estimator_step != nullptr) +
                  (d.controller_step != nullptr);
  if (set != 1) return false;
  switch (d.kind) {
    case GNC_KIND_GUIDANCE: return d.guidance_step != nullptr;
    case GNC_KIND_ESTIMATOR: return d.estimator_step != nullptr;
    case GNC_KIND_CONTROLLER: return d.controller_step != nullptr;
    default: return false;
  }
}

void check_descriptor(const gnc_plugin_descriptor* d, uint32_t index, const std::string& origin,
                      uint32_t abi_minor) {
  auto fail = [&](const std::string& what) {
    throw Error(fmt::format("{}: plugin #{}{}: {}; fix the plugin's descriptor", origin, index,
                            d && d->id ? fmt::format(" '{}'", d->id) : std::string{}, what));
  };
  if (!d) fail("plugin_at returned NULL");
  if (d->struct_size != published_layouts[abi_minor].structs.descriptor)
    fail(fmt::format("descriptor struct_size is {}, expected {} (ABI 1.{})", d->struct_size,
                     published_layouts[abi_minor].structs.descriptor, abi_minor));
  if (!d->id || !*d->id) fail("empty id");
  if (!d->name || !d->version || !d->description) fail("name, version and description are required");
  if (d->kind < GNC_KIND_GUIDANCE || d->kind > GNC_KIND_CONTROLLER)
    fail(fmt::format("unknown kind {}", d->kind));
  if (!step_matches_kind(*d)) fail(fmt::format("must set exactly the {} step function", kind_name(d->kind)));
  if (!d->init || !d->reset || !d->fini) fail("init, reset and fini are required");
  if (d->instance_align == 0 || (d->instance_align & (d->instance_align - 1)) != 0)
    fail(fmt::format("instance_align {} is not a power of two", d->instance_align));
  if (d->param_count && !d->params) fail("param_count > 0 but params is NULL");
  for (uint32_t i = 0; i < d->param_count; ++i) {
    const gnc_param_spec& p = d->params[i];
    if (!p.name) fail(fmt::format("parameter #{} has no name", i));
    const std::string problem = param_spec_problem(p);
    if (!problem.empty()) fail(fmt::format("parameter '{}': {}", p.name, problem));
    for (uint32_t j = 0; j < i; ++j)
      if (std::strcmp(d->params[j].name, p.name) == 0)
        fail(fmt::format("parameter '{}' is declared twice", p.name));
  }
  if (d->kind != GNC_KIND_ESTIMATOR && d->writes_state != 0)
    fail("only estimators declare written state fields");
  if (d->writes_state >> GNC_STATE_COUNT) fail("writes_state has bits beyond the 12 state fields");
}

// The ABI version check, from the library's entry or its manifest: one message either way.
void check_abi_version(uint32_t major, uint32_t minor, const std::string& origin) {
  const bool newer = major > GNC_ABI_MAJOR || (major == GNC_ABI_MAJOR && minor > GNC_ABI_MINOR);
  if (major != GNC_ABI_MAJOR || minor > GNC_ABI_MINOR)
    throw Error(fmt::format("{}: plugin ABI {}.{} is not compatible with this host's ABI {}.{} "
                            "(needs the same major and a minor <= {}); {}",
                            origin, major, minor, GNC_ABI_MAJOR, GNC_ABI_MINOR, GNC_ABI_MINOR,
                            newer ? fmt::format("the plugin is newer: upgrade gnclab to one with ABI {}.{} or later",
                                                major, minor)
                                  : "rebuild the plugin against this gnclab's plugin_api headers"));
}

// A library loaded and checked: its entry, layout and every descriptor.
struct OpenedLibrary {
  std::shared_ptr<LoadedLibrary> library;
  const gnc_plugin_entry* entry = nullptr;
  std::vector<const gnc_plugin_descriptor*> descriptors;
};

OpenedLibrary open_library(const fs::path& file) {
  const std::string origin = file.string();
  // Look for the entry symbol before loading, so a library that is not a plugin never runs code.
  {
    char magic[4] = {};
    std::ifstream in(file, std::ios::binary);
    in.read(magic, sizeof magic);
    if (in.gcount() != 4 || std::memcmp(magic, "\x7f" "ELF", 4) != 0)
      throw Error(fmt::format("{}: not a shared library (not an ELF file: {}); remove it from the "
                              "plugin folder", origin,
                              in.gcount() == 0 ? std::string("empty") : fmt::format("it starts with {:?}",
                                  std::string(magic, std::size_t(in.gcount())))));
  }
  bool has_entry = false;
  try {
    boost::dll::library_info info(boost::dll::fs::path(origin), /*throw_if_not_native=*/true);
    for (const std::string& symbol : info.symbols())
      if (symbol == GNC_ENTRY_SYMBOL) has_entry = true;
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: not a shared library this host can load ({}); remove it from "
                            "the plugin folder", origin, e.what()));
  }
  if (!has_entry)
    throw Error(fmt::format("{}: not a gnclab plugin (no '{}' symbol); build it with "
                            "gnc_add_plugin() or remove it from the plugin folder",
                            origin, GNC_ENTRY_SYMBOL));

  OpenedLibrary opened{std::make_shared<LoadedLibrary>(), nullptr, {}};
  try {
    namespace mode = boost::dll::load_mode;
    opened.library->library.load(boost::dll::fs::path(origin), mode::rtld_now | mode::rtld_local);
  } catch (const std::exception& e) {
    throw Error(fmt::format("{}: failed to load: {}", origin, e.what()));
  }
  const auto& entry = opened.library->library.get<const gnc_plugin_entry>(GNC_ENTRY_SYMBOL);
  opened.entry = &entry;
  check_abi_version(entry.abi_major, entry.abi_minor, origin);
  if (entry.struct_size != published_layouts[entry.abi_minor].entry)
    throw Error(fmt::format("{}: gnc_plugin_entry struct_size is {}, expected {} (ABI 1.{}); rebuild "
                            "the plugin against this gnclab's plugin_api headers",
                            origin, entry.struct_size, published_layouts[entry.abi_minor].entry, entry.abi_minor));
  check_layout(entry, origin);
  if (!entry.plugin_count || !entry.plugin_at)
    throw Error(fmt::format("{}: entry has no plugin_count/plugin_at functions", origin));

  const uint32_t count = entry.plugin_count();
  for (uint32_t i = 0; i < count; ++i) {
    const gnc_plugin_descriptor* d = entry.plugin_at(i);
    check_descriptor(d, i, origin, entry.abi_minor);
    for (const gnc_plugin_descriptor* other : opened.descriptors)
      if (std::strcmp(other->id, d->id) == 0)
        throw Error(fmt::format("{}: plugin id '{}' appears twice in this library", origin, d->id));
    opened.descriptors.push_back(d);
  }
  return opened;
}

Manifest manifest_of(const OpenedLibrary& opened, const fs::path& file, std::string sources_sha256) {
  Manifest m;
  m.gnclab_version = fmt::format("{} (git {})", gnc::version, gnc::git_revision);
  m.abi_major = opened.entry->abi_major;
  m.abi_minor = opened.entry->abi_minor;
  m.layout = opened.entry->layout;
  for (const gnc_plugin_descriptor* d : opened.descriptors)
    m.plugins.push_back({d->id, d->kind, d->name, d->version, d->description});
  m.sources_sha256 = std::move(sources_sha256);
  m.targets.push_back({"host", file.filename().string(), file_sha256(file), "", "", 0});
  return m;
}

// Why a library's manifest cannot index it ("" when it can): missing, unreadable, for another
// file, stale (the library changed since), or of an ABI this host cannot load.
std::string manifest_problem(const fs::path& library, const fs::path& folder, std::optional<Manifest>& manifest) {
  const fs::path file = manifest_path(library);
  const std::string index = fmt::format("run `gnclab plugins index {}`", folder.string());
  std::error_code ec;
  if (!fs::exists(file, ec))
    return fmt::format("{}: no manifest ({}); gnclab loads only indexed libraries: {} once to check it "
                       "and write one (gnc_add_plugin() does this after each build)",
                       library.string(), file.filename().string(), index);
  try {
    manifest = read_manifest(file);
    const ManifestTarget* host = manifest->target("host");
    if (!host || host->file != library.filename().string())
      return fmt::format("{}: is not the library {} describes: {} again", library.string(), file.string(), index);
    if (file_sha256(library) != host->sha256)
      return fmt::format("{}: changed since it was indexed (its SHA-256 is not the one {} records): {} again",
                         library.string(), file.filename().string(), index);
    check_abi_version(manifest->abi_major, manifest->abi_minor, library.string());
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// Anyone on the machine could replace what a world-writable file or folder holds, and gnclab
// would run it as this user: refused unless GNCLAB_ALLOW_WORLD_WRITABLE_PLUGINS=1.
std::string world_writable_problem(const fs::path& path, const char* what) {
  if (const char* allow = std::getenv("GNCLAB_ALLOW_WORLD_WRITABLE_PLUGINS"); allow && std::string_view(allow) == "1")
    return "";
  std::error_code ec;
  const fs::perms perms = fs::status(path, ec).permissions();
  if (ec || (perms & fs::perms::others_write) == fs::perms::none) return "";
  return fmt::format("{}: the {} is world-writable (anyone on this machine could replace the code gnclab "
                     "would run): `chmod o-w {}`, or set GNCLAB_ALLOW_WORLD_WRITABLE_PLUGINS=1 to accept it",
                     path.string(), what, path.string());
}

}  // namespace

Manifest inspect_library(const fs::path& file, std::string sources_sha256) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw Error(fmt::format("{}: not a regular file; give a plugin library (.so)", file.string()));
  return manifest_of(open_library(file), file, std::move(sources_sha256));
}

void Registry::add_static(const gnc_plugin_descriptor* descriptor, const std::string& origin) {
  check_descriptor(descriptor, 0, origin, GNC_ABI_MINOR);
  entries_.push_back(std::make_unique<Entry>(Entry{Plugin{descriptor, fs::path(origin), nullptr}, descriptor->id,
                                                   descriptor->kind, no_library}));
}

void Registry::add_library(const fs::path& file) {
  const OpenedLibrary opened = open_library(file);
  for (const gnc_plugin_descriptor* d : opened.descriptors)
    entries_.push_back(std::make_unique<Entry>(
        Entry{Plugin{d, file, opened.library, opened.entry->abi_minor}, d->id, d->kind, no_library}));
}

void Registry::add_folder(const fs::path& folder) {
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(folder, ec);
  if (!fs::is_directory(folder, ec))
    throw Error(fmt::format("plugin folder '{}' does not exist or is not a folder; create it "
                            "or correct the path", folder.string()));
  if (std::find(folders_.begin(), folders_.end(), canonical) != folders_.end()) return;
  folders_.push_back(canonical);
  if (const std::string problem = world_writable_problem(folder, "plugin folder"); !problem.empty()) {
    skip_library({folder, problem + "; none of its libraries is used"});
    return;
  }

  for (const fs::path& library : library_files(folder)) {
    SkippedLibrary skip{library, ""};
    std::optional<Manifest> manifest;
    // Only regular files are read: a FIFO named x.so would block the open forever.
    if (!fs::is_regular_file(library, ec))
      skip.reason = fmt::format("{}: not a regular file; remove it from the plugin folder", library.string());
    else if (skip.reason = world_writable_problem(library, "library"); skip.reason.empty())
      skip.reason = manifest_problem(library, folder, manifest);
    if (skip.reason.empty()) {
      // Indexed, not loaded: its code runs only when one of its plugins is selected.
      libraries_.push_back({library, nullptr});
      for (const ManifestPlugin& p : manifest->plugins)
        entries_.push_back(std::make_unique<Entry>(
            Entry{Plugin{nullptr, library, nullptr, manifest->abi_minor}, p.id, p.kind, libraries_.size() - 1}));
      continue;
    }
    skip_library(std::move(skip));
  }
}

void Registry::skip_library(SkippedLibrary skip) const {
  skipped_.push_back(std::move(skip));
  if (on_skip_) on_skip_(skipped_.back());
}

void Registry::load(std::size_t index) const {
  IndexedLibrary& library = libraries_[index];
  if (library.loaded) return;
  const OpenedLibrary opened = open_library(library.file);
  std::vector<Entry*> listed;
  for (const std::unique_ptr<Entry>& e : entries_)
    if (e->library == index) listed.push_back(e.get());
  for (Entry* e : listed) {
    const auto d = std::find_if(opened.descriptors.begin(), opened.descriptors.end(),
                                [&](const gnc_plugin_descriptor* d) { return e->id == d->id && e->kind == d->kind; });
    if (d == opened.descriptors.end() || opened.descriptors.size() != listed.size())
      throw Error(fmt::format("{}: does not provide what its manifest lists ({} '{}' among {} plugins, the "
                              "library has {}): run `gnclab plugins index {}` again",
                              library.file.string(), kind_name(e->kind), e->id, listed.size(),
                              opened.descriptors.size(), library.file.parent_path().string()));
    e->plugin.descriptor = *d;
    e->plugin.library = opened.library;
    e->plugin.abi_minor = opened.entry->abi_minor;
  }
  library.loaded = opened.library;
}

std::string Registry::search_summary() const {
  std::vector<std::string> folders;
  for (const fs::path& f : folders_) folders.push_back(f.string());
  std::string text = fmt::format("searched {}", folders.empty() ? std::string("no plugin folder")
                                                                  : fmt::format("{}", fmt::join(folders, ", ")));
  if (!skipped_.empty()) {
    std::vector<std::string> files;
    for (const SkippedLibrary& s : skipped_) files.push_back(s.file.filename().string());
    text += fmt::format("; skipped {} unusable librar{} there ({}), see the warnings", skipped_.size(),
                        skipped_.size() == 1 ? "y" : "ies", fmt::join(files, ", "));
  }
  return text;
}

const Plugin* Registry::find(std::string_view id) const {
  const Entry* found = nullptr;
  for (const std::unique_ptr<Entry>& e : entries_) {
    if (e->unusable || id != e->id) continue;
    if (found)
      throw Error(fmt::format("duplicate plugin id '{}': in {} and in {}; rename one of them or "
                              "remove one file from the plugin folders",
                              id, found->plugin.file.string(), e->plugin.file.string()));
    found = e.get();
  }
  if (!found) return nullptr;
  if (found->library != no_library) load(found->library);  // selected: a failure is an error
  return &found->plugin;
}

std::vector<const Plugin*> Registry::all() const {
  for (std::size_t i = 0; i < libraries_.size(); ++i) {
    if (libraries_[i].loaded || libraries_[i].unusable) continue;
    try {
      load(i);
    } catch (const Error& e) {
      libraries_[i].unusable = true;
      for (const std::unique_ptr<Entry>& entry : entries_)
        if (entry->library == i) entry->unusable = true;
      skip_library({libraries_[i].file, e.what()});
    }
  }
  std::vector<const Plugin*> out;
  for (const std::unique_ptr<Entry>& e : entries_)
    if (!e->unusable) out.push_back(&e->plugin);
  std::stable_sort(out.begin(), out.end(), [](const Plugin* a, const Plugin* b) {
    return std::strcmp(a->descriptor->id, b->descriptor->id) < 0;
  });
  return out;
}

std::vector<std::string> Registry::ids_of_kind(std::optional<gnc_kind> kind) const {
  std::vector<std::string> out;
  for (const std::unique_ptr<Entry>& e : entries_)
    if (!e->unusable && (!kind || e->kind == *kind)) out.push_back(e->id);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::string> Registry::ids() const { return ids_of_kind(std::nullopt); }

std::vector<fs::path> Registry::loaded_libraries() const {
  std::vector<fs::path> out;
  for (const IndexedLibrary& l : libraries_)
    if (l.loaded) out.push_back(l.file);
  return out;
}

std::vector<fs::path> library_files(const fs::path& folder) {
  std::error_code ec;
  std::vector<fs::path> libraries;
  for (const fs::directory_entry& e : fs::directory_iterator(folder))
    if (e.path().extension() == ".so" && !e.is_directory(ec)) libraries.push_back(e.path());
  std::sort(libraries.begin(), libraries.end());
  return libraries;
}

std::vector<fs::path> default_plugin_folders() {
  std::vector<fs::path> folders;
  const fs::path exe_dir = boost::dll::program_location().parent_path().string();
  folders.push_back(exe_dir.parent_path() / GNCLAB_PLUGIN_DIR_NAME);
  if (const char* path = std::getenv("GNC_PLUGIN_PATH")) {
    std::string_view rest = path;
    while (!rest.empty()) {
      const std::size_t colon = rest.find(':');
      const std::string_view item = rest.substr(0, colon);
      if (!item.empty()) folders.emplace_back(item);
      if (colon == std::string_view::npos) break;
      rest.remove_prefix(colon + 1);
    }
  }
  return folders;
}

}  // namespace gnc::plugins
