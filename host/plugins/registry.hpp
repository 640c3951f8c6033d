// The plugins the host can use: every indexed gnclab plugin library in a set of folders, by
// plugin id. A folder is indexed from the libraries' manifests (plugins/manifest.hpp) without
// running any library's code; a library is loaded (dlopen, its ABI, layout and descriptors
// checked) only when one of its plugins is asked for, and stays loaded for the registry's life.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gnclab/plugin_api.h"
#include "plugins/manifest.hpp"

namespace gnc::plugins {

struct LoadedLibrary;  // owns the dlopen handle

// A plugin as find() and all() return it: loaded, its descriptor checked.
struct Plugin {
  const gnc_plugin_descriptor* descriptor;
  std::filesystem::path file;                // the library it came from
  std::shared_ptr<LoadedLibrary> library;    // keeps the code alive while the Plugin is
  uint32_t abi_minor = GNC_ABI_MINOR;        // the ABI minor the library was built with
};

const char* kind_name(gnc_kind kind);        // "guidance", "estimator", "controller"

// A library in a plugin folder that cannot be used, and why (no manifest or a stale one, not
// ELF, no entry symbol, another ABI, a layout or descriptor the host refuses, not a regular
// file). It disables nothing else.
struct SkippedLibrary {
  std::filesystem::path file;
  std::string reason;  // one line: what is wrong and what to do
};

class Registry {
 public:
  // Called once per skipped library, as it is skipped (the CLI prints a warning).
  using SkipHandler = std::function<void(const SkippedLibrary&)>;
  void on_skip(SkipHandler handler) { on_skip_ = std::move(handler); }

  // Indexes every regular *.so file in `folder` (not recursive) from its manifest; a library
  // without a valid, current manifest is skipped (see skipped()); only a folder that does not
  // exist is an error (gnc::Error). A folder already added is skipped.
  void add_folder(const std::filesystem::path& folder);

  // Loads one library file now, manifest or not (the file was named explicitly). Throws
  // gnc::Error naming the file when it cannot be used.
  void add_library(const std::filesystem::path& file);

  // Registers a descriptor linked into this program (a static plugin, e.g. in tests or SITL).
  // `origin` stands in for the file in messages. Throws for a descriptor the host refuses.
  void add_static(const gnc_plugin_descriptor* descriptor, const std::string& origin);

  // The plugin with this id, its library loaded: nullptr when no library provides it;
  // gnc::Error naming both files when two libraries do (an error only for an id that is
  // selected), or naming the library when it cannot be loaded.
  const Plugin* find(std::string_view id) const;
  // Ids from the index, no library loaded: sorted, each once.
  std::vector<std::string> ids() const;
  std::vector<std::string> ids_of_kind(std::optional<gnc_kind> kind) const;
  // Every plugin, sorted by id, then file, duplicates included: loads every indexed library (a
  // library that fails to load is skipped with a warning).
  std::vector<const Plugin*> all() const;
  // The indexed libraries loaded so far (what find() and all() have opened).
  std::vector<std::filesystem::path> loaded_libraries() const;

  const std::vector<SkippedLibrary>& skipped() const { return skipped_; }
  const std::vector<std::filesystem::path>& folders() const { return folders_; }
  // For an "unknown plugin" message: the folders searched and the libraries skipped there.
  std::string search_summary() const;

 private:
  static constexpr std::size_t no_library = std::size_t(-1);
  struct IndexedLibrary {
    std::filesystem::path file;
    std::shared_ptr<LoadedLibrary> loaded;  // null until one of its plugins is asked for
    bool unusable = false;                  // indexed, but failed to load
  };
  struct Entry {
    Plugin plugin;        // descriptor null until its library is loaded
    std::string id;
    gnc_kind kind;
    std::size_t library;  // in libraries_; no_library for a static or explicitly loaded one
    bool unusable = false;
  };
  void load(std::size_t library) const;  // throws gnc::Error naming the library
  void skip_library(SkippedLibrary skip) const;

  // Loading on demand changes what is loaded, not what the registry holds: mutable. Entries
  // are owned by pointer so that a Plugin* stays valid as more are added.
  mutable std::vector<std::unique_ptr<Entry>> entries_;
  mutable std::vector<IndexedLibrary> libraries_;
  std::vector<std::filesystem::path> folders_;
  mutable std::vector<SkippedLibrary> skipped_;
  SkipHandler on_skip_;
};

// Loads `file` (runs its code), checks it as the registry does, and returns the manifest that
// describes it, hashes included; `sources_sha256` as plugins::sources_sha256 gives it, or "".
// Throws gnc::Error naming the file and what is wrong. `gnclab plugins index` writes the result
// to manifest_path(file).
Manifest inspect_library(const std::filesystem::path& file, std::string sources_sha256 = "");

// The candidate libraries of a plugin folder: its *.so entries that are not folders, sorted
// (the same order on every file system). Not recursive.
std::vector<std::filesystem::path> library_files(const std::filesystem::path& folder);

// The default search path: the built-in folder next to the executable
// (<exe>/../lib/gnclab/plugins), then every folder of GNC_PLUGIN_PATH (':'-separated).
std::vector<std::filesystem::path> default_plugin_folders();

}  // namespace gnc::plugins
