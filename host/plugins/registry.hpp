// The plugins the host can use: every gnclab plugin library found in a set of folders, checked
// against the host's ABI, indexed by plugin id. Libraries stay loaded for the registry's life.
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "gnclab/plugin_api.h"

namespace gnc::plugins {

struct LoadedLibrary;  // owns the dlopen handle

struct Plugin {
  const gnc_plugin_descriptor* descriptor;
  std::filesystem::path file;                // the library it came from
  std::shared_ptr<LoadedLibrary> library;    // keeps the code alive while the Plugin is
  uint32_t abi_minor = GNC_ABI_MINOR;        // the ABI minor the library was built with
};

const char* kind_name(gnc_kind kind);        // "guidance", "estimator", "controller"

// A library in a plugin folder that cannot be used, and why (not ELF, no entry symbol, another
// ABI, a layout or descriptor the host refuses, not a regular file). It disables nothing else.
struct SkippedLibrary {
  std::filesystem::path file;
  std::string reason;  // one line: what is wrong and what to do
};

class Registry {
 public:
  // Called once per skipped library, as it is skipped (the CLI prints a warning).
  using SkipHandler = std::function<void(const SkippedLibrary&)>;
  void on_skip(SkipHandler handler) { on_skip_ = std::move(handler); }

  // Loads every regular *.so file in `folder` (not recursive). A library that cannot be used
  // is skipped (see skipped()); only a folder that does not exist is an error (gnc::Error). A
  // folder already added is skipped.
  void add_folder(const std::filesystem::path& folder);

  // Loads one library file. Throws gnc::Error naming the file when it cannot be used.
  void add_library(const std::filesystem::path& file);

  // Registers a descriptor linked into this program (a static plugin, e.g. in tests or SITL).
  // `origin` stands in for the file in messages. Throws for a descriptor the host refuses.
  void add_static(const gnc_plugin_descriptor* descriptor, const std::string& origin);

  // The plugin with this id: nullptr when no library provides it; gnc::Error naming both files
  // when two libraries do (an error only for an id that is selected).
  const Plugin* find(std::string_view id) const;
  std::vector<std::string> ids() const;           // sorted, each once
  std::vector<std::string> ids_of_kind(gnc_kind kind) const;
  std::vector<const Plugin*> all() const;         // sorted by id, then file; duplicates included

  const std::vector<SkippedLibrary>& skipped() const { return skipped_; }
  const std::vector<std::filesystem::path>& folders() const { return folders_; }
  // For an "unknown plugin" message: the folders searched and the libraries skipped there.
  std::string search_summary() const;

 private:
  std::vector<Plugin> plugins_;
  std::vector<std::filesystem::path> folders_;
  std::vector<SkippedLibrary> skipped_;
  SkipHandler on_skip_;
};

// The default search path: the built-in folder next to the executable
// (<exe>/../lib/gnclab/plugins), then every folder of GNC_PLUGIN_PATH (':'-separated).
std::vector<std::filesystem::path> default_plugin_folders();

}  // namespace gnc::plugins
