#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/json.hpp"
#include "common/text_file.hpp"
#include "plugins/manifest.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

namespace gnc::cli {

namespace fs = std::filesystem;

namespace {

// The version of --json's layout (CHANGELOG.md).
constexpr int plugins_schema_version = 1;

const char* type_name(gnc_param_type type) {
  switch (type) {
    case GNC_PARAM_REAL: return "real";
    case GNC_PARAM_INT: return "int";
    case GNC_PARAM_BOOL: return "bool";
    case GNC_PARAM_STRING: return "string";
    case GNC_PARAM_REAL_ARRAY: return "real-array";
    case GNC_PARAM_MATRIX: return "matrix";
    default: return "?";
  }
}

std::string shape(const gnc_param_spec& p) {
  auto dim = [](uint32_t n) { return n ? std::to_string(n) : std::string("N"); };
  if (p.type == GNC_PARAM_REAL_ARRAY) return fmt::format("[{}]", dim(p.cols));
  if (p.type == GNC_PARAM_MATRIX) return fmt::format("[{}x{}]", dim(p.rows), dim(p.cols));
  return "";
}

std::string default_text(const gnc_param_spec& p) {
  switch (p.type) {
    case GNC_PARAM_BOOL: return p.default_number != 0 ? "true" : "false";
    case GNC_PARAM_STRING:
      return fmt::format("\"{}\"", p.default_string ? p.default_string : "");
    case GNC_PARAM_REAL_ARRAY:
    case GNC_PARAM_MATRIX: {
      std::vector<std::string> rows;
      for (uint32_t r = 0; r < p.default_rows; ++r) {
        std::vector<std::string> cells;
        for (uint32_t c = 0; c < p.default_cols; ++c)
          cells.push_back(fmt::format("{}", p.default_array[r * p.default_cols + c]));
        rows.push_back(fmt::format("[{}]", fmt::join(cells, ", ")));
      }
      if (p.type == GNC_PARAM_REAL_ARRAY) return rows.empty() ? "[]" : rows[0];
      return fmt::format("[{}]", fmt::join(rows, ", "));
    }
    default: return fmt::format("{}", p.default_number);
  }
}

std::string range_text(const gnc_param_spec& p) {
  if (p.type == GNC_PARAM_BOOL) return "";
  if (p.type == GNC_PARAM_STRING) return p.choices ? fmt::format("one of {}", p.choices) : "";
  // A bound a plugin wrote as a float (its float pi) reads as that float, not as the double
  // carrying it (3.1415927, not 3.1415927410125732).
  auto bound = [](double v) {
    if (std::isinf(v)) return std::string(v < 0 ? "-inf" : "inf");
    return double(float(v)) == v ? fmt::format("{}", float(v)) : fmt::format("{}", v);
  };
  return fmt::format("[{}, {}]", bound(p.min_value), bound(p.max_value));
}

void print_text(const std::vector<const plugins::Plugin*>& all) {
  for (const plugins::Plugin* plugin : all) {
    const gnc_plugin_descriptor& d = *plugin->descriptor;
    fmt::print("{}  ({} {}, version {}, ABI {}.{})\n  {}\n  file: {}\n", d.id, plugins::kind_name(d.kind),
               d.name, d.version, GNC_ABI_MAJOR, plugin->abi_minor, d.description, plugin->file.string());
    if (d.kind == GNC_KIND_ESTIMATOR) {
      const char* fields[] = {"x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "p", "q", "r"};
      std::vector<std::string> written;
      for (int i = 0; i < GNC_STATE_COUNT; ++i)
        if (d.writes_state & GNC_STATE_BIT(i)) written.emplace_back(fields[i]);
      fmt::print("  writes: {}\n", fmt::join(written, ", "));
    }
    for (uint32_t i = 0; i < d.param_count; ++i) {
      const gnc_param_spec& p = d.params[i];
      fmt::print("    {:<22} {:<12} = {}{}{}\n", p.name, fmt::format("{}{}", type_name(p.type), shape(p)),
                 default_text(p), p.unit && *p.unit ? fmt::format(" {}", p.unit) : "",
                 range_text(p).empty() ? "" : fmt::format("  {}", range_text(p)));
      fmt::print("    {:<22} {}\n", "", p.help ? p.help : "");
    }
    fmt::print("\n");
  }
}

// The parameter's default as JSON: numbers under the JSON rule, arrays and matrices as arrays.
json::Json default_json(const gnc_param_spec& p) {
  switch (p.type) {
    case GNC_PARAM_BOOL: return p.default_number != 0;
    case GNC_PARAM_STRING: return p.default_string ? p.default_string : "";
    case GNC_PARAM_INT: return int64_t(p.default_number);
    case GNC_PARAM_REAL_ARRAY:
    case GNC_PARAM_MATRIX: {
      json::Json rows = json::Json::array();
      for (uint32_t r = 0; r < p.default_rows; ++r) {
        json::Json cells = json::Json::array();
        for (uint32_t c = 0; c < p.default_cols; ++c) cells.push_back(json::number(p.default_array[r * p.default_cols + c]));
        rows.push_back(std::move(cells));
      }
      if (p.type == GNC_PARAM_REAL_ARRAY) return rows.empty() ? json::Json::array() : rows[0];
      return rows;
    }
    default: return json::number(p.default_number);
  }
}

// The library's manifest (nullopt for a plugin compiled into gnclab or a library loaded without
// one): its hashes go into the listing.
std::optional<plugins::Manifest> manifest_of(const plugins::Plugin& plugin) {
  if (!plugin.library) return std::nullopt;
  try {
    return plugins::read_manifest(plugins::manifest_path(plugin.file));
  } catch (const Error&) {
    return std::nullopt;
  }
}

void print_json(const std::vector<const plugins::Plugin*>& all) {
  json::Json plugins = json::Json::array();
  for (const plugins::Plugin* plugin : all) {
    const gnc_plugin_descriptor& d = *plugin->descriptor;
    json::Json params = json::Json::array();
    for (uint32_t i = 0; i < d.param_count; ++i) {
      const gnc_param_spec& p = d.params[i];
      params.push_back({{"name", p.name},
                        {"type", type_name(p.type)},
                        {"rows", p.rows},
                        {"cols", p.cols},
                        {"default", default_json(p)},
                        {"unit", p.unit ? p.unit : ""},
                        {"min", json::number(p.min_value)},
                        {"max", json::number(p.max_value)},
                        {"choices", p.choices ? json::Json(p.choices) : json::Json()},
                        {"help", p.help ? p.help : ""}});
    }
    const std::optional<plugins::Manifest> manifest = manifest_of(*plugin);
    const plugins::ManifestTarget* host = manifest ? manifest->target("host") : nullptr;
    plugins.push_back({{"id", d.id},
                       {"kind", plugins::kind_name(d.kind)},
                       {"name", d.name},
                       {"version", d.version},
                       {"description", d.description},
                       {"file", plugin->file.string()},
                       {"abi", fmt::format("{}.{}", GNC_ABI_MAJOR, plugin->abi_minor)},
                       {"library_sha256", host ? host->sha256 : ""},
                       {"sources_sha256", manifest ? manifest->sources_sha256 : ""},
                       {"writes_state", d.writes_state},
                       {"parameters", std::move(params)}});
  }
  fmt::print("{}", json::dump({{"schema_version", plugins_schema_version}, {"plugins", std::move(plugins)}}));
}

}  // namespace

struct IndexArgs {
  std::vector<fs::path> paths;
  std::vector<fs::path> sources;
  std::string flags;
  std::string archive;  // TARGET=FILE
  std::string compiler;
  uint32_t plugin_symbols = 0;
};

// The archive targets of the manifest `library` had (an unreadable or missing one has none):
// indexing the library again keeps them, each with the sources hash it was built from, so an
// archive not rebuilt with the library shows as stale.
std::vector<plugins::ManifestTarget> kept_archives(const fs::path& library) {
  std::vector<plugins::ManifestTarget> kept;
  std::error_code ec;
  if (!fs::exists(plugins::manifest_path(library), ec)) return kept;
  try {
    for (plugins::ManifestTarget& t : plugins::read_manifest(plugins::manifest_path(library)).targets)
      if (t.target != "host") kept.push_back(std::move(t));
  } catch (const Error&) {
  }
  return kept;
}

// `--archive TARGET=FILE`: records a firmware archive of `library` in its manifest (written by
// indexing the library first), without loading anything.
int index_archive(const fs::path& library, const IndexArgs& a) {
  const std::size_t equals = a.archive.find('=');
  const std::string target = a.archive.substr(0, equals);
  if (equals == std::string::npos ||
      std::find(std::begin(plugins::archive_targets), std::end(plugins::archive_targets), target) ==
          std::end(plugins::archive_targets))
    throw UsageError{fmt::format("--archive '{}': expected TARGET=FILE with TARGET one of {}", a.archive,
                                 fmt::join(plugins::archive_targets, ", "))};
  const fs::path archive = a.archive.substr(equals + 1);
  std::error_code ec;
  if (!fs::equivalent(fs::absolute(archive).parent_path(), fs::absolute(library).parent_path(), ec))
    throw Error(fmt::format("--archive: '{}' is not beside '{}'; a library's archives live in its folder",
                            archive.string(), library.string()));
  if (a.sources.empty() || a.compiler.empty())
    throw UsageError{"--archive needs --sources, --flags and --compiler: what the archive was built from"};
  const fs::path file = plugins::manifest_path(library);
  plugins::Manifest m = plugins::read_manifest(file);
  std::erase_if(m.targets, [&](const plugins::ManifestTarget& t) { return t.target == target; });
  if (a.plugin_symbols != 0 && a.plugin_symbols != m.plugins.size())
    throw Error(fmt::format("--plugin-symbols {}: {} lists {} plugins; the archive must give each one a symbol, or none",
                            a.plugin_symbols, file.string(), m.plugins.size()));
  m.targets.push_back({target, archive.filename().string(), plugins::file_sha256(archive),
                       plugins::sources_sha256(a.sources, a.flags), a.compiler, a.plugin_symbols});
  write_text_file(file, plugins::to_json(m));
  fmt::print("indexed {}: {} archive {}\n", library.string(), target, archive.filename().string());
  return exit_codes::ok;
}

// Loads each library named (or each *.so in each folder named), checks it as the host does,
// and writes its manifest beside it; a library that fails is named and loses any manifest it
// had, and the others are indexed all the same.
int index_command(const IndexArgs& a) {
  std::vector<fs::path> libraries;
  std::error_code ec;
  for (const fs::path& path : a.paths) {
    if (fs::is_directory(path, ec)) {
      const std::vector<fs::path> found = plugins::library_files(path);
      libraries.insert(libraries.end(), found.begin(), found.end());
    } else if (fs::exists(path, ec)) {
      libraries.push_back(path);
    } else {
      throw Error(fmt::format("'{}' does not exist; give plugin libraries (.so) or folders holding them",
                              path.string()));
    }
  }
  if ((!a.sources.empty() || !a.archive.empty()) && libraries.size() != 1)
    throw UsageError{"--sources and --archive describe one library: give exactly one library file with them"};
  if (!a.archive.empty()) return index_archive(libraries.front(), a);
  const std::string sources = a.sources.empty() ? "" : plugins::sources_sha256(a.sources, a.flags);
  int failed = 0;
  for (const fs::path& library : libraries) {
    try {
      plugins::Manifest m = plugins::inspect_library(library, sources);
      for (plugins::ManifestTarget& t : kept_archives(library)) m.targets.push_back(std::move(t));
      write_text_file(plugins::manifest_path(library), plugins::to_json(m));
      std::vector<std::string> ids;
      for (const plugins::ManifestPlugin& p : m.plugins) ids.push_back(p.id);
      fmt::print("indexed {}: {}\n", library.string(), fmt::join(ids, ", "));
    } catch (const Error& e) {
      fs::remove(plugins::manifest_path(library), ec);  // no manifest vouches for a library that fails
      fmt::print(stderr, "gnclab: error: {}\n", e.what());
      ++failed;
    }
  }
  if (failed && libraries.size() > 1)
    fmt::print(stderr, "gnclab: {} of {} libraries not indexed (see above); the rest were\n", failed,
               libraries.size());
  return failed ? exit_codes::error : exit_codes::ok;
}

Action add_plugins_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("plugins", "list every plugin found, with its parameters");
  cmd->footer(
      "Lists every plugin found (built-in folder, GNC_PLUGIN_PATH): id, kind, version, file, and each\n"
      "parameter with its type, default, unit, range and help. Only indexed libraries are used:\n"
      "`gnclab plugins index` writes the manifest that indexes one (gnc_add_plugin() runs it).");
  auto as_json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *as_json, "the same as JSON: {\"schema_version\": N, \"plugins\": [...]}");

  CLI::App* index = cmd->add_subcommand("index", "check plugin libraries and write the manifest beside each");
  index->footer(
      "Loads each library (this runs its code: index only libraries you trust), checks its ABI, layout\n"
      "and descriptors as gnclab does, and writes <name>.manifest.json beside <name>.so: the plugins\n"
      "it provides, its ABI and the SHA-256 of the library (and, with --sources, of its sources and\n"
      "flags). gnclab then finds the library's plugins without loading it, and loads it only when a\n"
      "scenario selects one of them. Index again after rebuilding a library by hand; gnc_add_plugin()\n"
      "does it after every build. Exit code 1 when a library could not be indexed (it is named).");
  auto i = std::make_shared<IndexArgs>();
  index->add_option("PATH", i->paths, "plugin libraries (.so), or folders of them")->required();
  index->add_option("--sources", i->sources, "the library's source files, for the manifest's sources_sha256")
      ->type_name("FILE...");
  index->add_option("--flags", i->flags, "the compiler and flags the sources were built with (with --sources)")
      ->type_name("TEXT");
  index->add_option("--archive", i->archive,
                    "record a firmware archive of the library instead (gnc_add_plugin() does): "
                    "host-sitl=FILE or cortex-m4f=FILE, with --sources, --flags and --compiler")
      ->type_name("TARGET=FILE");
  index->add_option("--plugin-symbols", i->plugin_symbols,
                    "with --archive: how many plugins it gives a symbol gnclab_plugin_<library>_<i> (0: none)")
      ->type_name("N");
  index->add_option("--compiler", i->compiler, "the compiler that built the --archive, e.g. \"GNU 12.2.1\"")
      ->type_name("TEXT");

  return [as_json, i, index] {
    if (index->parsed()) return index_command(*i);
    const plugins::Registry registry = default_registry();
    const std::vector<const plugins::Plugin*> all = registry.all();
    if (*as_json) print_json(all);
    else print_text(all);
    return exit_codes::ok;
  };
}

}  // namespace gnc::cli
