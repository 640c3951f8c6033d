// Plugin discovery and the ABI checks, on real libraries built for the purpose.
#include <doctest/doctest.h>
#include <algorithm>
#include <string>

#include <cstdlib>
#include <sys/stat.h>

#include <fstream>

#include "common/error.hpp"
#include "common/text_file.hpp"
#include "plugins/registry.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using gnc::plugins::Registry;

namespace {
const fs::path fixtures = GNCLAB_FIXTURES_DIR;

// Why indexing the folder's first library fails (what `gnclab plugins index` says), or the
// folder's own error.
std::string error_of(const fs::path& folder) {
  try {
    for (const fs::directory_entry& e : fs::directory_iterator(folder))
      if (e.path().extension() == ".so") gnc::plugins::inspect_library(e.path());
  } catch (const gnc::Error& e) {
    return e.what();
  }
  return "";
}

// Why adding the folder skipped its first library ("" when nothing was skipped).
std::string skip_reason(const fs::path& folder) {
  Registry registry;
  registry.add_folder(folder);
  return registry.skipped().empty() ? "" : registry.skipped().front().reason;
}

// A copy of the faulty fixture's library and manifest in a folder of the test's own.
fs::path copy_of_faulty(const char* name) {
  const fs::path folder = gnc::test::scratch_file(name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  for (const char* file : {"faulty.so", "faulty.manifest.json"})
    fs::copy_file(fixtures / "faulty" / file, folder / file);
  return folder;
}
}  // namespace

TEST_CASE("the built-in folder holds every built-in plugin, of the right kind") {
  Registry registry;
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  const struct { const char* id; gnc_kind kind; } expected[] = {
      {"gnclab.go_to_point", GNC_KIND_GUIDANCE},     {"gnclab.setpoint_schedule", GNC_KIND_GUIDANCE},
      {"gnclab.waypoint", GNC_KIND_GUIDANCE},        {"gnclab.pid_inner", GNC_KIND_CONTROLLER},
      {"gnclab.pid_cascaded", GNC_KIND_CONTROLLER},  {"gnclab.open_loop", GNC_KIND_CONTROLLER},
      {"gnclab.verbatim", GNC_KIND_ESTIMATOR}};
  for (const auto& e : expected) {
    CAPTURE(e.id);
    const gnc::plugins::Plugin* p = registry.find(e.id);
    REQUIRE(p != nullptr);
    CHECK(p->descriptor->kind == e.kind);
    CHECK(p->file.extension() == ".so");
  }
  // Several plugins share one library: the three guidance plugins come from one file.
  CHECK(registry.find("gnclab.waypoint")->file == registry.find("gnclab.go_to_point")->file);
  const std::vector<std::string> estimators = registry.ids_of_kind(GNC_KIND_ESTIMATOR);
  CHECK(std::find(estimators.begin(), estimators.end(), "gnclab.verbatim") != estimators.end());
}

TEST_CASE("adding the same folder twice is harmless") {
  Registry registry;
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  const std::size_t count = registry.all().size();
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  CHECK(registry.all().size() == count);
}

TEST_CASE("a library of another ABI major is skipped, naming the file and both versions") {
  const std::string e = error_of(fixtures / "wrong_abi");
  CHECK(e.find("wrong_abi.so") != std::string::npos);
  CHECK(e.find("plugin ABI 99.0") != std::string::npos);
  CHECK(e.find("host's ABI 1.1") != std::string::npos);
  CHECK(e.find("upgrade gnclab to one with ABI 99.0 or later") != std::string::npos);  // a newer major
}

TEST_CASE("a library of a newer minor than the host's says to upgrade gnclab, not to rebuild") {
  const std::string e = error_of(fixtures / "newer_minor");
  CHECK(e.find("newer_minor.so: plugin ABI 1.2 is not compatible with this host's ABI 1.1") != std::string::npos);
  CHECK(e.find("the plugin is newer: upgrade gnclab to one with ABI 1.2 or later") != std::string::npos);
  CHECK(e.find("rebuild") == std::string::npos);
}

TEST_CASE("a shared library without the entry symbol is 'not a gnclab plugin'") {
  const std::string e = error_of(fixtures / "not_a_plugin");
  CHECK(e.find("not_a_plugin.so: not a gnclab plugin") != std::string::npos);
}

TEST_CASE("a file that is not a shared library is skipped, saying what it is") {
  const std::string e = error_of(fixtures / "not_a_library");
  CHECK(e.find("notes.so: not a shared library (not an ELF file: it starts with \"this\")") != std::string::npos);
}

TEST_CASE("two libraries with the same plugin id: both listed, an error only when it is selected") {
  Registry registry;
  registry.add_folder(fixtures / "duplicates");
  CHECK(registry.skipped().empty());
  CHECK(registry.all().size() == 2);
  CHECK(registry.ids() == std::vector<std::string>{"test.duplicate"});
  try {
    registry.find("test.duplicate");
    FAIL("no error");
  } catch (const gnc::Error& error) {
    const std::string e = error.what();
    CHECK(e.find("duplicate plugin id 'test.duplicate'") != std::string::npos);
    CHECK(e.find("duplicate_one.so") != std::string::npos);
    CHECK(e.find("duplicate_two.so") != std::string::npos);
  }
}

TEST_CASE("a library that cannot be used is skipped with its reason and disables nothing else") {
  Registry registry;
  std::vector<std::string> warned;
  registry.on_skip([&](const gnc::plugins::SkippedLibrary& s) { warned.push_back(s.reason); });
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  const std::size_t builtins = registry.all().size();
  for (const char* folder : {"wrong_abi", "not_a_library", "not_a_plugin", "unresolved", "bad_spec_1"})
    registry.add_folder(fixtures / folder);
  CHECK(registry.all().size() == builtins);
  CHECK(registry.find("gnclab.waypoint") != nullptr);
  REQUIRE(warned.size() == 5);
  CHECK(registry.skipped().size() == 5);
  const std::string summary = registry.search_summary();
  CHECK(summary.find("skipped 5 unusable libraries there (wrong_abi.so, notes.so, not_a_plugin.so, "
                     "unresolved.so, bad_spec_1.so)") != std::string::npos);
  CHECK(summary.find(std::string(GNCLAB_BUILTIN_PLUGIN_DIR)) != std::string::npos);
}

TEST_CASE("only regular files are opened: a FIFO named x.so is skipped, never read") {
  const fs::path folder = gnc::test::scratch_file("fifo_plugins");
  fs::create_directories(folder);
  REQUIRE(::mkfifo((folder / "x.so").c_str(), 0600) == 0);
  const std::string e = skip_reason(folder);  // a blocking open would hang here
  CHECK(e.find("x.so: not a regular file") != std::string::npos);
}

TEST_CASE("parameter specs are validated at load, naming the library, the plugin and the parameter") {
  const std::string null_unit = error_of(fixtures / "bad_spec_1");
  CHECK(null_unit.find("bad_spec_1.so: plugin #0 'test.bad_spec': parameter 'gain': unit is NULL") != std::string::npos);
  CHECK(error_of(fixtures / "bad_spec_2").find("parameter 'gain': default 20 is outside [0, 10]") != std::string::npos);
  CHECK(error_of(fixtures / "bad_spec_3").find("parameter 'Gain': the name must match [a-z][a-z0-9_]{0,31}") !=
        std::string::npos);
}

TEST_CASE("a plugin folder that does not exist is an error naming it") {
  std::string e;
  try {
    Registry().add_folder(fixtures / "no_such_folder");
  } catch (const gnc::Error& error) {
    e = error.what();
  }
  CHECK(e.find("no_such_folder' does not exist") != std::string::npos);
}

TEST_CASE("a library the loader cannot load is refused with the loader's own message") {
  const std::string e = error_of(fixtures / "unresolved");
  CHECK(e.find("unresolved.so: failed to load") != std::string::npos);
  CHECK(e.find("gnclab_fixture_missing_function") != std::string::npos);  // dlerror's text
}

TEST_CASE("a folder is indexed from the manifests: a library is loaded only when its plugin is asked for") {
  Registry registry;
  registry.add_folder(copy_of_faulty("indexed_plugins"));
  CHECK(registry.skipped().empty());
  const std::vector<std::string> ids = registry.ids();
  CHECK(std::find(ids.begin(), ids.end(), "test.nan_after_1s") != ids.end());
  CHECK(registry.loaded_libraries().empty());  // listing ids ran none of its code
  const gnc::plugins::Plugin* p = registry.find("test.nan_after_1s");
  REQUIRE(p != nullptr);
  CHECK(std::string(p->descriptor->id) == "test.nan_after_1s");
  REQUIRE(registry.loaded_libraries().size() == 1);
  CHECK(registry.loaded_libraries().front().filename() == "faulty.so");
}

TEST_CASE("a library without a manifest is skipped, saying how to index it") {
  const fs::path folder = copy_of_faulty("unindexed_plugins");
  fs::remove(folder / "faulty.manifest.json");
  const std::string e = skip_reason(folder);
  CHECK(e.find("faulty.so: no manifest (faulty.manifest.json); gnclab loads only indexed libraries: run "
               "`gnclab plugins index ") != std::string::npos);
}

TEST_CASE("a library changed since it was indexed is skipped as stale") {
  const fs::path folder = copy_of_faulty("stale_plugins");
  std::ofstream(folder / "faulty.so", std::ios::app) << '\0';
  CHECK(skip_reason(folder).find("faulty.so: changed since it was indexed (its SHA-256 is not the one "
                                 "faulty.manifest.json records)") != std::string::npos);
}

TEST_CASE("a manifest that lists what its library does not provide is refused when the plugin is selected") {
  const fs::path folder = copy_of_faulty("lying_manifest");
  const fs::path manifest = folder / "faulty.manifest.json";
  std::string text = *gnc::read_text_file(manifest);
  const std::string id = "test.nan_after_1s";
  text.replace(text.find(id), id.size(), "test.not_there");
  gnc::write_text_file(manifest, text);
  Registry registry;
  registry.add_folder(folder);
  CHECK_THROWS_WITH_AS(registry.find("test.not_there"),
                       doctest::Contains("does not provide what its manifest lists (controller 'test.not_there'"),
                       gnc::Error);
}

TEST_CASE("inspect_library records the plugins, the ABI and the library's SHA-256") {
  const gnc::plugins::Manifest m = gnc::plugins::inspect_library(fixtures / "faulty" / "faulty.so");
  CHECK(m.abi_major == GNC_ABI_MAJOR);
  CHECK(m.abi_minor == GNC_ABI_MINOR);
  REQUIRE(m.target("host") != nullptr);
  CHECK(m.target("host")->sha256 == gnc::plugins::file_sha256(fixtures / "faulty" / "faulty.so"));
  CHECK(m.target("host")->sha256.size() == 64);
  // What the build wrote beside it says the same, and reads back whole.
  const gnc::plugins::Manifest built = gnc::plugins::read_manifest(fixtures / "faulty" / "faulty.manifest.json");
  CHECK(built.target("host")->sha256 == m.target("host")->sha256);
  CHECK(built.plugins.size() == m.plugins.size());
  CHECK(built.sources_sha256.size() == 64);  // gnc_add_plugin gave its sources
  CHECK(gnc::plugins::to_json(gnc::plugins::read_manifest(fixtures / "faulty" / "faulty.manifest.json")) ==
        *gnc::read_text_file(fixtures / "faulty" / "faulty.manifest.json"));
}

TEST_CASE("SHA-256 is the standard one") {
  const fs::path file = gnc::test::scratch_file("abc.txt");
  gnc::write_text_file(file, "abc");
  CHECK(gnc::plugins::file_sha256(file) == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST_CASE("world-writable plugin libraries and folders are refused unless allowed") {
  const fs::path folder = copy_of_faulty("world_writable_library");
  fs::permissions(folder / "faulty.so", fs::perms::others_write, fs::perm_options::add);
  CHECK(skip_reason(folder).find("faulty.so: the library is world-writable") != std::string::npos);
  ::setenv("GNCLAB_ALLOW_WORLD_WRITABLE_PLUGINS", "1", 1);
  CHECK(skip_reason(folder).empty());
  ::unsetenv("GNCLAB_ALLOW_WORLD_WRITABLE_PLUGINS");

  const fs::path open_folder = copy_of_faulty("world_writable_folder");
  fs::permissions(open_folder, fs::perms::others_write, fs::perm_options::add);
  Registry registry;
  registry.add_folder(open_folder);
  REQUIRE(registry.skipped().size() == 1);
  CHECK(registry.skipped().front().reason.find("the plugin folder is world-writable") != std::string::npos);
  CHECK(registry.ids().empty());
}
