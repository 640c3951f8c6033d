// The host's side of the link with a board that misbehaves (fake_board.cpp in place of the
// image): a flood of warnings is bounded, and a poisoned motor frame stops the run with a
// clear reason instead of being flown or waited on.
#include <cstdlib>
#include <doctest/doctest.h>
#include <fmt/format.h>
#include <limits>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "firmware/board_computer.hpp"
#include "firmware/generator.hpp"
#include "plugins/registry.hpp"
#include "scenario/scenario.hpp"
#include "scratch.hpp"

using namespace gnc;

namespace {

struct FakeBoardRun {
  plugins::Registry registry;
  scenario::Scenario scenario;
  firmware::BuiltImage image;
  std::unique_ptr<firmware::BoardComputer> board;
  gnc_sensors sensors{};
  gnc_state truth{};

  explicit FakeBoardRun(const char* mode) : registry(builtin()), scenario(demo(registry)) {
    image = {firmware::Board::sitl, GNCLAB_FAKE_BOARD, std::nullopt,
             firmware::generate_image(scenario), {}};
    const std::string config = fmt::format("{:08x} {} {}", image.generated.image_id,
                                           image.generated.plugin_ids.size(), mode);
    ::setenv("GNC_FAKE_BOARD", config.c_str(), 1);
    board = firmware::start_board(scenario, image, test::scratch_file(mode));
    sensors.struct_size = sizeof sensors;
  }
  void step(uint32_t tick) {
    flight::TickOutput out;
    board->step({tick, float(tick) / 119.0f, &sensors, &truth}, out);
  }
  static plugins::Registry builtin() {
    plugins::Registry r;
    r.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
    return r;
  }
  static scenario::Scenario demo(plugins::Registry& r) {
    return scenario::load_scenario(GNCLAB_SOURCE_DIR "/scenarios/demo/hover_waypoints.toml", r);
  }
};

}  // namespace

TEST_CASE("firmware host link: a board's flood of warnings keeps 20 per plugin and counts the rest") {
  FakeBoardRun run("flood");
  for (uint32_t tick = 0; tick < 3; ++tick) run.step(tick);  // 3000 warnings from plugin 0
  const std::vector<std::string> warnings = run.board->warnings();
  REQUIRE(warnings.size() == 21);
  CHECK(warnings[0].find("warning 0 of tick 0") != std::string::npos);
  CHECK(warnings[19].find("warning 19 of tick 0") != std::string::npos);
  CHECK(warnings[20].find("2980 more messages not shown") != std::string::npos);
}

TEST_CASE("firmware host link: a motor frame with a NaN stops the run naming the tick") {
  FakeBoardRun run("poison");
  try {
    run.step(0);
    FAIL("a NaN motor thrust was accepted");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("motor frame for tick 0 was rejected") != std::string::npos);
  }
}

TEST_CASE("firmware host link: a simulated reading the link cannot carry stops the run, never sent") {
  FakeBoardRun run("flood");
  run.sensors.gyro_B_rad_s.value[0] = std::numeric_limits<float>::infinity();
  try {
    run.step(0);
    FAIL("an infinite gyro reading was sent");
  } catch (const Error& e) {
    CHECK(std::string(e.what()).find("beyond what the link carries") != std::string::npos);
  }
}
