// The static registry generated from a scenario: exactly its plugins, exact parameter values,
// a stable image id, and a clear error for a plugin without a static build.
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.hpp"
#include "firmware/generator.hpp"
#include "firmware/static_catalog.hpp"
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
  CHECK(image.plugin_symbols[2] == "gnc_plugin_descriptor_PidCascaded");
  const std::string& src = image.registry_source;
  CHECK(count(src, "extern \"C\" const gnc_plugin_descriptor ") == 4);
  CHECK(count(src, "&gnc_plugin_descriptor_") == 4);
  CHECK(src.find("link::Role::recovery_controller") != std::string::npos);
  CHECK(src.find("\"recovery_controller\"") != std::string::npos);
  CHECK(src.find("gnc_plugin_descriptor_Waypoint") == std::string::npos);
  // Only the libraries holding the selected plugins are compiled into the image.
  CHECK(image.plugins_cmake.find("pid_cascaded.cpp") != std::string::npos);
  CHECK(image.plugins_cmake.find("verbatim.cpp") != std::string::npos);
  CHECK(image.plugins_cmake.find("riccati.cpp") == std::string::npos);
  CHECK(image.plugins_cmake.find("eigen3") != std::string::npos);  // the flight core needs it
}

TEST_CASE("firmware registry: parameters and vehicle and flight settings are baked bit-exactly") {
  plugins::Registry registry = builtin_registry();
  const scenario::Scenario sc =
      scenario::load_scenario(GNCLAB_SOURCE_DIR "/scenarios/demo/hover_waypoints.toml", registry);
  const std::string& src = firmware::generate_image(sc).registry_source;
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
  const std::string& src = firmware::generate_image(sc).registry_source;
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
  CHECK(image.registry_source.find(fmt::format("0x{:08x}u", image.image_id)) != std::string::npos);
}

TEST_CASE("firmware registry: a plugin without a static build is an error naming it and where it was chosen") {
  plugins::Registry registry = builtin_registry();
  registry.add_static(&gnc_plugin_descriptor_TestTrim, "the test program");
  const scenario::Scenario sc = scenario::load_scenario(
      GNCLAB_SOURCE_DIR "/tests/firmware/scenarios/no_static_build.toml", registry);
  CHECK_THROWS_WITH_AS(firmware::generate_image(sc),
                       doctest::Contains("no_static_build.toml:13:1: controller 'test.trim' has no "
                                         "static build"),
                       Error);
}

TEST_CASE("firmware registry: every built-in plugin has a static build in the catalog") {
  plugins::Registry registry = builtin_registry();
  for (const plugins::Plugin* p : registry.all()) {
    const firmware::CatalogPlugin* s = firmware::find_static_plugin(p->descriptor->id);
    REQUIRE_MESSAGE(s, p->descriptor->id);
    CHECK(s->descriptor->param_count == p->descriptor->param_count);
    CHECK(s->descriptor->kind == p->descriptor->kind);
  }
}
