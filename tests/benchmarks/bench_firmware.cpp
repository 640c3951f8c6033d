// gnclab firmware benchmark: for each scenario, the nano33ble image's flash and RAM against its
// budget (256 KB, 64 KB), and the instructions per flight-computer step on the Cortex-M4F,
// flying processor-in-the-loop under QEMU with -icount shift=0 (one instruction per virtual
// nanosecond: the board's timer counts instructions). Mean and maximum over the flying ticks,
// against the target of 100,000 (20 % of the 8.4 ms period at 64 MHz, about one instruction per
// cycle). Figures, not assertions; needs the Arm toolchain and QEMU.
//   bench_firmware [--duration S] [SCENARIO...]   (default: the demo, Sim 3 and the out-of-tree
//   examples' scenario, whole flights; plugins from the built-in folder, the examples' folder
//   and GNC_PLUGIN_PATH)
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <ranges>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.hpp"
#include "firmware/board_computer.hpp"
#include "firmware/image_build.hpp"
#include "plugins/registry.hpp"
#include "run/simulation.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::vector<std::string> scenarios;
  double duration_s = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--duration" && i + 1 < argc) duration_s = std::stod(argv[++i]);
    else scenarios.push_back(arg);
  }
  if (scenarios.empty())
    scenarios = {GNCLAB_SOURCE_DIR "/scenarios/demo/hover_waypoints.toml",
                 GNCLAB_SOURCE_DIR "/scenarios/representative/sim3_full_lqr_waypoints.toml",
                 GNCLAB_SOURCE_DIR "/tests/firmware/scenarios/out_of_tree.toml"};
  try {
    gnc::plugins::Registry registry;
    registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
    registry.add_folder(GNCLAB_BENCH_PLUGIN_DIR);
    if (const char* path = std::getenv("GNC_PLUGIN_PATH"))
      for (const auto& folder : std::views::split(std::string_view(path), ':'))
        if (!folder.empty()) registry.add_folder(std::string(folder.begin(), folder.end()));
    fmt::print("nano33ble image size (budget 256 KiB flash, 64 KiB RAM) and instructions per flight "
               "step, Cortex-M4F (qemu-system-arm -M mps2-an386 -icount shift=0), target <= 100000\n");
    for (const std::string& file : scenarios) {
      gnc::scenario::Scenario sc = gnc::scenario::load_scenario(file, registry);
      if (duration_s > 0) sc.simulation.duration_s = duration_s;
      const fs::path out = fs::path("out") / "bench_firmware" / fs::path(file).stem();
      const gnc::firmware::BuiltImage nano =
          gnc::firmware::build_image(sc, gnc::firmware::Board::nano33ble, out / "nano33ble");
      fmt::print("  {}\n    plugins: {}\n    {}\n", sc.name, fmt::join(nano.generated.plugin_ids, ", "),
                 gnc::firmware::size_report(nano));
      const gnc::firmware::BuiltImage image =
          gnc::firmware::build_image(sc, gnc::firmware::Board::qemu_an386, out / "image");
      const auto start = std::chrono::steady_clock::now();
      const auto board = gnc::firmware::start_board(sc, image, out);
      const gnc::run::RunResult result = gnc::run::simulate(sc, nullptr, *board);
      const double wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const gnc::firmware::StepCost& cost = board->step_cost();
      fmt::print("    instructions per step: mean {:.0f}, max {} ({} flying ticks, {}, {:.1f} s of "
                 "flight in {:.1f} s)\n",
                 cost.mean_instructions, cost.max_instructions, cost.ticks,
                 gnc::run::status_name(result.status), result.end_time_s, wall_s);
    }
  } catch (const gnc::Error& e) {
    fmt::print(stderr, "bench_firmware: {}\n", e.what());
    return 1;
  }
  return 0;
}
