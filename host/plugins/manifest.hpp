// A plugin library's manifest: the JSON file beside `<name>.so` that says what the library
// provides, so the host can index a folder without executing any library's code and load only
// the libraries that provide the plugins a scenario selects. `gnclab plugins index` writes it
// (gnc_add_plugin() runs that after each build, and again on the installed file); the host
// trusts it only while the library's SHA-256 is the one recorded.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gnclab/plugin_api.h"

namespace gnc::plugins {

// The version of the manifest's layout (CHANGELOG.md); a reader refuses any other.
inline constexpr int manifest_schema_version = 1;

struct ManifestPlugin {
  std::string id;
  gnc_kind kind = 0;
  std::string name, version, description;
};

// One build of the plugins' sources: `host` is the library itself; the firmware archives
// (`host-sitl`, `cortex-m4f`: gnc_add_plugin) are further targets.
struct ManifestTarget {
  std::string target;  // "host", "host-sitl", "cortex-m4f"
  std::string file;    // beside the manifest
  std::string sha256;  // of the file's bytes, lower-case hex
  // Archives only: Manifest::sources_sha256 as it was when the archive was built (an archive
  // whose hash is not the manifest's is stale), and the compiler that built it ("GNU 12.2.1").
  std::string sources_sha256, compiler;
  // How many plugins the archive gives a symbol of their own, gnclab_plugin_<library>_<i> for
  // Manifest::plugins[i] (0: reach them through the entry, gnclab_plugin_entry_<library>).
  uint32_t plugin_symbols = 0;
};

// The firmware archive targets, and the one a board links.
inline constexpr const char* archive_targets[] = {"host-sitl", "cortex-m4f"};

struct Manifest {
  std::string gnclab_version;  // of the gnclab that wrote it
  uint32_t abi_major = 0, abi_minor = 0;
  gnc_abi_layout layout{};
  std::vector<ManifestPlugin> plugins;
  // SHA-256 of the sources gnc_add_plugin() was given and of the compiler and flags (what makes
  // a build stale); empty when the library was indexed by hand.
  std::string sources_sha256;
  std::vector<ManifestTarget> targets;

  const ManifestTarget* target(std::string_view name) const;
};

// `<folder>/<stem>.manifest.json` for `<folder>/<stem>.so`.
std::filesystem::path manifest_path(const std::filesystem::path& library);

std::string to_json(const Manifest& manifest);
// Throws gnc::Error "<file>: line L, column C: ..." or "<file>: <member>: ..." for a file that
// is not a manifest of this schema version.
Manifest read_manifest(const std::filesystem::path& file);

// SHA-256 of a file's bytes (lower-case hex); throws gnc::Error naming the file.
std::string file_sha256(const std::filesystem::path& file);
// SHA-256 over each file's name and bytes, in the order given, then `flags`.
std::string sources_sha256(const std::vector<std::filesystem::path>& sources, const std::string& flags);

}  // namespace gnc::plugins
