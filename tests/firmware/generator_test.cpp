// The static registry generated from a scenario: exactly its plugins, exact parameter values,
// a stable image id; each library's firmware archive found from its manifest, and a clear error
// for a missing, changed or stale one.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "common/error.hpp"
#include "firmware/generator.hpp"
#include "firmware/image_build.hpp"
#include "plugins/manifest.hpp"
#include "plugins/registry.hpp"
#include "scenario/scenario.hpp"
#include "scratch.hpp"
#include "test_plugins.hpp"

using namespace gnc;

namespace {

plugins::Registry builtin_registry() {
  plugins::Registry registry;
  registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
  return registry;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

TEST_CASE("firmware registry: the generated table holds exactly the scenario's plugins in core order") {
  plugins::Registry registry = builtin_registry();
  const scenario::Scenario sc =
      scenario::load_scenario(GNCLAB_SOURCE_DIR "/scenarios/faults/faulty_esc_free_flight.toml", registry);
  const firmware::GeneratedImage image = firmware::generate_image(sc);
  CHECK(image.plugin_ids == std::vector<std::string>{"gnclab.go_to_point", "gnclab.verbatim",
                                                     "gnclab.pid_cascaded", "gnclab.pid_inner"});
  CHECK(image.plugin_libraries ==
        std::vector<std::string>{"gnc_guidance", "gnc_estimators", "gnc_controllers", "gnc_controllers"});
  REQUIRE(image.libraries.size() == 3);
  CHECK(image.libraries[2].suffix == "gnc_controllers");
  CHECK(image.registry_template.find("link::Role::recovery_controller") != std::string::npos);
  CHECK(image.registry_template.find("\"recovery_controller\"") != std::string::npos);
  CHECK(image.registry_template.find("gnc_lqr") == std::string::npos);
  // SITL reaches the plugins through their libraries' entries; the Cortex-M4F image refers to
  // each selected descriptor alone, so the linker drops the libraries' other plugins.
  const std::vector<firmware::ImageArchive> sitl = firmware::find_archives(image, "host-sitl", "sitl");
  const std::string through_entries = firmware::registry_source(image, sitl);
  CHECK(count(through_entries, "extern \"C\" const gnc_plugin_entry gnclab_plugin_entry_") == 3);
  CHECK(count(through_entries, "{&gnclab_plugin_entry_") == 4);
  const std::string direct =
      firmware::registry_source(image, firmware::find_archives(image, "cortex-m4f", "qemu-an386"));
  CHECK(count(direct, "extern \"C\" const gnc_plugin_descriptor gnclab_plugin_") == 4);
  CHECK(count(direct, "{nullptr, &gnclab_plugin_") == 4);
  CHECK(direct.find("gnclab_plugin_gnc_controllers_1;  // gnclab.pid_cascaded") != std::string::npos);
  CHECK(direct.find("gnclab_plugin_entry_") == std::string::npos);
  CHECK(direct.find(fmt::format("0x{:08x}u", image.image_id)) != std::string::npos);  // one id for all boards
  // Only the libraries holding the selected plugins are linked into the image.
  const std::string cmake = firmware::plugins_cmake(sitl);
  CHECK(cmake.find("gnc_controllers.host-sitl.a") != std::string::npos);
  CHECK(cmake.find("gnc_estimators.host-sitl.a") != std::string::npos);
  CHECK(cmake.find("gnc_lqr") == std::string::npos);
  CHECK(cmake.find("eigen3") != std::string::npos);  // the flight core needs it
}

TEST_CASE("firmware registry: parameters and vehicle and flight settings are baked bit-exactly") {
  plugins::Registry registry = builtin_registry();
  const scenario::Scenario sc =
      scenario::load_scenario(GNCLAB_SOURCE_DIR "/scenarios/demo/hover_waypoints.toml", registry);
  const std::string& src = firmware::generate_image(sc).registry_template;
  CHECK(src.find("{0x1.999999999999ap-4, \"\", nullptr, 0, 0},  // radius_m") != std::string::npos);
  CHECK(src.find("{0x0p+0, \"hold\", nullptr, 0, 0},  // at_end") != std::string::npos);
  CHECK(src.find("{0x0p+0, \"\", plugin0_param0, 4, 3},  // waypoints_m") != std::string::npos);
  CHECK(src.find("-0x1p+0, 0x0p+0, 0x0p+0, -0x1p+0") != std::string::npos);  // waypoints rows
  // 0.588 kg as a float, and 119 Hz; the stop time -1 means never.
  CHECK(src.find(fmt::format("{{sizeof(gnc_vehicle), {:a}f,", 0.588f)) != std::string::npos);
  CHECK(src.find(".rate_hz = 0x1.dcp+6f") != std::string::npos);
  CHECK(src.find(".stop_at_s = -0x1p+0f") != std::string::npos);
  CHECK(src.find("alignas(") != std::string::npos);
  // Without [vehicle.esc]: the thesis's ESC profiles (398.55 g per command on motor 1).
  CHECK(src.find(fmt::format("{{{{{:a}f, ", 0.4455f)) != std::string::npos);
  CHECK(src.find(fmt::format("{:a}f", 398.55f)) != std::string::npos);
}

TEST_CASE("firmware registry: a scenario's [vehicle.esc] (gnclab bench fit) is baked into the image") {
  plugins::Registry registry = builtin_registry();
  const std::string text = R"([vehicle]
preset = "thesis-quad"
[vehicle.esc]
offset_g = [1.0, 2.0, 3.0, 4.0]
grams_per_command = [401.0, 402.0, 403.0, 404.0]
idle_command = 0.12
weakest_max_g = 241.5
[simulation]
duration_s = 6.0
[guidance]
plugin = "gnclab.go_to_point"
[controller]
plugin = "gnclab.pid_cascaded"
)";
  const auto file = gnc::test::scratch_file("esc.toml");
  std::ofstream(file) << text;
  const scenario::Scenario sc = scenario::load_scenario(file, registry);
  CHECK(sc.esc.grams_per_command[3] == 404.0f);
  const std::string& src = firmware::generate_image(sc).registry_template;
  const std::string expected = fmt::format(
      "{{{{{:a}f, {:a}f, {:a}f, {:a}f}}, {{{:a}f, {:a}f, {:a}f, {:a}f}}, {:a}f, {:a}f}}", 1.0f, 2.0f,
      3.0f, 4.0f, 401.0f, 402.0f, 403.0f, 404.0f, 0.12f, 241.5f);
  CHECK(src.find(expected) != std::string::npos);
}

TEST_CASE("firmware registry: the image id is the same for the same scenario and changes with it") {
  plugins::Registry registry = builtin_registry();
  const scenario::Scenario a =
      scenario::load_scenario(GNCLAB_SOURCE_DIR "/scenarios/demo/hover_waypoints.toml", registry);
  scenario::Scenario b = a;
  CHECK(firmware::generate_image(a).image_id == firmware::generate_image(b).image_id);
  b.controller.params[0].array[0] += 1e-9;  // one gain, one part in a billion
  CHECK(firmware::generate_image(a).image_id != firmware::generate_image(b).image_id);
  const firmware::GeneratedImage image = firmware::generate_image(a);
  CHECK(image.registry_template.find(fmt::format("0x{:08x}u", image.image_id)) != std::string::npos);
}

namespace {

// A copy of the built-in guidance and controller libraries (with manifests and archives) in a
// scratch folder, and a scenario selecting one plugin of each from there.
struct CopiedLibraries {
  std::filesystem::path folder = gnc::test::scratch_file("archives");
  plugins::Registry registry;
  std::filesystem::path scenario_file = folder / "scenario.toml";
  CopiedLibraries() {
    namespace fs = std::filesystem;
    fs::create_directories(folder);
    for (const fs::directory_entry& e : fs::directory_iterator(GNCLAB_BUILTIN_PLUGIN_DIR)) {
      const std::string name = e.path().filename().string();
      if (name.starts_with("gnc_guidance.") || name.starts_with("gnc_controllers."))
        fs::copy_file(e.path(), folder / name, fs::copy_options::overwrite_existing);
    }
    std::ofstream(scenario_file) << "[vehicle]\npreset = \"thesis-quad\"\n[simulation]\nduration_s = 6.0\n"
                                    "[guidance]\nplugin = "
                                    "\"gnclab.go_to_point\"\n[controller]\nplugin = \"gnclab.pid_cascaded\"\n";
    registry.add_folder(folder);
  }
  firmware::GeneratedImage image() { return firmware::generate_image(scenario::load_scenario(scenario_file, registry)); }
  void edit_manifest(const std::function<void(plugins::Manifest&)>& edit) {
    const auto file = folder / "gnc_controllers.manifest.json";
    plugins::Manifest m = plugins::read_manifest(file);
    edit(m);
    std::ofstream(file, std::ios::trunc) << plugins::to_json(m);
  }
};

}  // namespace

TEST_CASE("firmware registry: each library's archive for the board is found beside it, and a missing, "
          "changed or stale one is refused naming the plugin and where it was chosen") {
  CopiedLibraries copied;
  const auto archive = copied.folder / "gnc_controllers.host-sitl.a";
  const std::vector<firmware::ImageArchive> found = firmware::find_archives(copied.image(), "host-sitl", "sitl");
  REQUIRE(found.size() == 2);
  CHECK(found[1].file == archive);
  CHECK(found[1].compiler.starts_with("GNU "));

  SUBCASE("stale: built from other sources than the library") {
    copied.edit_manifest([](plugins::Manifest& m) { m.sources_sha256 = std::string(64, 'a'); });
    CHECK_THROWS_WITH_AS(firmware::find_archives(copied.image(), "host-sitl", "sitl"),
                         doctest::Contains(("scenario.toml:8:1: controller 'gnclab.pid_cascaded': its host-sitl "
                                            "archive " + archive.string() + " is stale").c_str()),
                         Error);
  }
  SUBCASE("none for the board") {
    copied.edit_manifest([](plugins::Manifest& m) {
      std::erase_if(m.targets, [](const plugins::ManifestTarget& t) { return t.target == "cortex-m4f"; });
    });
    CHECK_THROWS_WITH_AS(firmware::find_archives(copied.image(), "cortex-m4f", "nano33ble"),
                         doctest::Contains("controller 'gnclab.pid_cascaded' has no cortex-m4f archive, so it "
                                           "cannot go into a nano33ble image"),
                         Error);
  }
  SUBCASE("missing") {
    std::filesystem::remove(archive);
    CHECK_THROWS_WITH_AS(firmware::find_archives(copied.image(), "host-sitl", "sitl"),
                         doctest::Contains(("its host-sitl archive " + archive.string() + " is missing").c_str()), Error);
  }
  SUBCASE("changed since it was indexed") {
    std::ofstream(archive, std::ios::app) << "x";
    CHECK_THROWS_WITH_AS(firmware::find_archives(copied.image(), "host-sitl", "sitl"),
                         doctest::Contains("changed since it was indexed"), Error);
  }
}

TEST_CASE("firmware registry: every built-in library has current host-sitl and cortex-m4f archives") {
  for (const char* library : {"gnc_guidance", "gnc_controllers", "gnc_estimators", "gnc_lqr"}) {
    const plugins::Manifest m =
        plugins::read_manifest(std::filesystem::path(GNCLAB_BUILTIN_PLUGIN_DIR) / (std::string(library) + ".manifest.json"));
    for (const char* target : plugins::archive_targets) {
      const plugins::ManifestTarget* t = m.target(target);
      REQUIRE_MESSAGE(t, library, " ", target);
      CHECK(t->sources_sha256 == m.sources_sha256);
      CHECK(plugins::file_sha256(std::filesystem::path(GNCLAB_BUILTIN_PLUGIN_DIR) / t->file) == t->sha256);
    }
  }
}

TEST_CASE("firmware build: an archive built by another compiler than the image's is refused, naming both") {
  const auto file = gnc::test::scratch_file("compiler.txt");
  std::ofstream(file) << "C GNU 12.2.1\nCXX GNU 12.2.1\n";
  const firmware::ImageArchive same{"gnc_lqr", "/p/gnc_lqr.cortex-m4f.a", "GNU 12.2.1", {}, false};
  const firmware::ImageArchive other{"gnc_lqr", "/p/gnc_lqr.cortex-m4f.a", "Clang 14.0.6", {}, false};
  CHECK_NOTHROW(firmware::check_compilers({same}, file, "qemu-an386"));
  CHECK_THROWS_WITH_AS(firmware::check_compilers({same, other}, file, "qemu-an386"),
                       "/p/gnc_lqr.cortex-m4f.a: built by Clang 14.0.6, but the qemu-an386 image is built by "
                       "GNU 12.2.1; rebuild the plugin with the image's compiler (or build the image with the "
                       "plugin's)",
                       Error);
}
