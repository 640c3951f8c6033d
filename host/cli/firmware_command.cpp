// gnclab firmware: build a scenario's firmware image for a board, fly it in the loop.
#include <filesystem>
#include <fmt/format.h>
#include <optional>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "firmware/board_computer.hpp"
#include "firmware/image_build.hpp"
#include "run/csv_log.hpp"
#include "run/simulation.hpp"
#include "scenario/scenario.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

const char* const firmware_help = R"(usage: gnclab firmware build SCENARIO --board BOARD [-o DIR]
       gnclab firmware sitl SCENARIO [-o DIR] [--duration S]
       gnclab firmware pil SCENARIO [-o DIR] [--duration S]

build  compiles the plugins SCENARIO selects, with its resolved parameters, vehicle and flight
       settings baked in as constant data, into a firmware image for BOARD:
         sitl        the firmware as a host program (software in the loop)
         qemu-an386  Cortex-M4F image for qemu-system-arm -M mps2-an386
         nano33ble   Cortex-M4F image for the Arduino Nano 33 BLE (nRF52840)
       Writes DIR/generated (registry.cpp, plugins.cmake), DIR/build-BOARD (the build tree,
       with the image) and, for Cortex-M4F boards, DIR/size-BOARD.txt: flash and RAM, checked
       against the nano33ble budget (256 KB flash, 64 KB RAM). Default DIR: out/<scenario>/firmware.
sitl   builds the sitl image and flies SCENARIO with it in the simulator's loop, in lockstep.
pil    builds the qemu-an386 image and flies SCENARIO with it under QEMU in the loop
       (processor in the loop); prints the instructions per flight step.
       Both write DIR/log.csv (the same columns as gnclab run) and DIR/board.log; default DIR:
       out/<scenario>-sitl or out/<scenario>-pil. --duration S flies only the first S seconds.
Exit codes: 0 success, 1 bad input, a failed build or an image over its budget, 2 bad command
line, 3 the flight ended early.
)";

namespace {

struct FirmwareArgs {
  std::string action;
  fs::path scenario, output;
  std::optional<firmware::Board> board;
  std::optional<double> duration_s;
};

FirmwareArgs parse(const Args& args) {
  FirmwareArgs a;
  auto value = [&](std::size_t& i) -> const std::string& {
    if (i + 1 >= args.size()) throw UsageError{fmt::format("{} needs a value", args[i])};
    return args[++i];
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "-o" || arg == "--output") {
      a.output = value(i);
    } else if (arg == "--board") {
      const std::string& name = value(i);
      a.board = firmware::board_from_name(name);
      if (!a.board)
        throw UsageError{fmt::format("unknown board '{}' (sitl, qemu-an386, nano33ble)", name)};
    } else if (arg == "--duration") {
      const std::string& text = value(i);
      char* end = nullptr;
      const double d = std::strtod(text.c_str(), &end);
      // At most an hour, the scenarios' own bound on duration_s (scenarios/README.md): inf, nan
      // and 1e308 would fly until the disk fills.
      if (*end || !(d > 0 && d <= 3600))
        throw UsageError{fmt::format("--duration needs seconds in (0, 3600], got '{}'", text)};
      a.duration_s = d;
    } else if (arg.starts_with("-")) {
      throw UsageError{fmt::format("unknown option '{}'", arg)};
    } else if (a.action.empty()) {
      a.action = arg;
    } else if (a.scenario.empty()) {
      a.scenario = arg;
    } else {
      throw UsageError{fmt::format("one scenario expected, got a second: '{}'", arg)};
    }
  }
  if (a.action != "build" && a.action != "sitl" && a.action != "pil")
    throw UsageError{a.action.empty() ? "missing the action: build, sitl or pil"
                                      : fmt::format("unknown action '{}' (build, sitl, pil)", a.action)};
  if (a.scenario.empty()) throw UsageError{"missing SCENARIO"};
  if (a.action == "build" && !a.board) throw UsageError{"build needs --board BOARD"};
  if (a.action != "build" && a.board) throw UsageError{fmt::format("{} chooses its own board", a.action)};
  if (a.action == "build" && a.duration_s) throw UsageError{"--duration is for sitl and pil"};
  return a;
}

int build(const FirmwareArgs& a, const scenario::Scenario& sc) {
  const fs::path out = a.output.empty() ? fs::path("out") / a.scenario.stem() / "firmware" : a.output;
  const firmware::BuiltImage image = firmware::build_image(sc, *a.board, out);
  fmt::print("{}: built {} image {}\n", sc.name, firmware::board_name(*a.board), image.executable.string());
  for (std::size_t i = 0; i < image.generated.plugin_ids.size(); ++i)
    fmt::print("  {} ({})\n", image.generated.plugin_ids[i], image.generated.plugin_symbols[i]);
  fmt::print("{}\n", firmware::size_report(image));
  if (!firmware::within_budget(image))
    throw Error(fmt::format("the {} image is over its budget: {}", firmware::board_name(*a.board),
                            firmware::size_report(image)));
  return exit_codes::ok;
}

int fly(const FirmwareArgs& a, scenario::Scenario sc) {
  const bool pil = a.action == "pil";
  const fs::path out = a.output.empty() ? fs::path("out") / (a.scenario.stem().string() + "-" + a.action)
                                        : a.output;
  if (a.duration_s) sc.simulation.duration_s = *a.duration_s;
  const firmware::BuiltImage image =
      firmware::build_image(sc, pil ? firmware::Board::qemu_an386 : firmware::Board::sitl, out / "image");
  const std::unique_ptr<firmware::BoardComputer> board = firmware::start_board(sc, image, out);
  std::unique_ptr<run::CsvLog> log;
  if (sc.output.log) log = std::make_unique<run::CsvLog>(out / "log.csv");
  const run::RunResult result = run::simulate(sc, log.get(), *board);
  fmt::print("{} ({}): {} after {:.3f} s ({} flight ticks)\n", sc.name, a.action,
             run::status_name(result.status), result.end_time_s, result.ticks);
  for (const std::string& w : board->warnings()) fmt::print(stderr, "gnclab: warning: {}\n", w);
  for (const std::string& note : board->notes()) fmt::print("board: {}\n", note);
  if (pil) {
    const firmware::StepCost& cost = board->step_cost();
    fmt::print("instructions per flight step (QEMU -icount, {} flying ticks): mean {:.0f}, max {}\n",
               cost.ticks, cost.mean_instructions, cost.max_instructions);
  }
  fmt::print("wrote {}\n", out.string());
  if (result.status != run::RunStatus::completed) {
    fmt::print(stderr, "gnclab: the flight ended early: {}\n", result.message);
    return exit_codes::run_stopped;
  }
  return exit_codes::ok;
}

}  // namespace

int firmware_command(const Args& args) {
  const FirmwareArgs a = parse(args);
  plugins::Registry registry = default_registry();
  const scenario::Scenario sc = scenario::load_scenario(a.scenario, registry);
  for (const std::string& w : sc.warnings)
    fmt::print(stderr, "gnclab: warning: {}: {}\n", sc.file.string(), w);
  return a.action == "build" ? build(a, sc) : fly(a, sc);
}

}  // namespace gnc::cli
