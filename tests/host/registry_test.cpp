// Plugin discovery and the ABI checks, on real libraries built for the purpose.
#include <doctest/doctest.h>
#include <algorithm>
#include <string>

#include <sys/stat.h>

#include "common/error.hpp"
#include "plugins/registry.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using gnc::plugins::Registry;

namespace {
const fs::path fixtures = GNCLAB_FIXTURES_DIR;

// Why the folder's first library was skipped, or the folder's own error.
std::string error_of(const fs::path& folder) {
  Registry registry;
  try {
    registry.add_folder(folder);
  } catch (const gnc::Error& e) {
    return e.what();
  }
  return registry.skipped().empty() ? "" : registry.skipped().front().reason;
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
  const std::string e = error_of(folder);  // a blocking open would hang here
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
  const std::string e = error_of(fixtures / "no_such_folder");
  CHECK(e.find("no_such_folder' does not exist") != std::string::npos);
}

TEST_CASE("a library the loader cannot load is refused with the loader's own message") {
  const std::string e = error_of(fixtures / "unresolved");
  CHECK(e.find("unresolved.so: failed to load") != std::string::npos);
  CHECK(e.find("gnclab_fixture_missing_function") != std::string::npos);  // dlerror's text
}
