// gnclab firmware: build a scenario's firmware image for a board, fly it in the loop.
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <optional>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/text_file.hpp"
#include "firmware/board_computer.hpp"
#include "firmware/bridge.hpp"
#include "firmware/image_build.hpp"
#include "run/flight_computer.hpp"
#include "run/log_files.hpp"
#include "run/simulation.hpp"
#include "scenario/scenario.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;

constexpr const char* build_description = R"(Compiles the plugins SCENARIO selects, with its resolved parameters, vehicle and flight
settings baked in as constant data, into a firmware image for BOARD:
  sitl        the firmware as a host program (software in the loop)
  qemu-an386  Cortex-M4F image for qemu-system-arm -M mps2-an386
  nano33ble   Cortex-M4F image for the Arduino Nano 33 BLE (nRF52840)
Writes DIR/generated (registry.cpp, plugins.cmake), DIR/build-BOARD (the build tree, with the
image) and, for Cortex-M4F boards, DIR/size-BOARD.txt: flash and RAM, checked against the
nano33ble budget (256 KB flash, 64 KB RAM). Default DIR: out/<scenario>/firmware.)";

constexpr const char* fly_footer = R"(Writes DIR/log.ulg (the same topics as gnclab run), DIR/metrics.json (as gnclab run's,
"flown_by" naming the board) and DIR/board.log; default DIR: out/<scenario>-sitl or
out/<scenario>-pil. Builds the image into DIR/image first, unless --image names one built
before (by `gnclab firmware build -o IMAGE_DIR`, here or on another machine): its baked
scenario fingerprint must be SCENARIO's, or the flight is refused.
Exit codes: 0 success, 1 bad input, a failed build or an image over its budget, 2 bad command
line, 3 the flight ended early.)";

constexpr const char* bridge_footer = R"(Flies SCENARIO with its sitl (or --board qemu-an386) image in the simulator's loop, paced to
the wall clock (--rate), and bridges the board's link to a ground station as a real board's
serial line would carry it: over TCP (--tcp ADDR:PORT; port 0 picks one; one station at a
time) or a pseudo-terminal (--pty PATH: PATH becomes a link to its device). The station sees
the board's hello (after it sends identify), telemetry, text and acks; its start, stop,
select_controller, configure_telemetry and identify reach the board; sensor frames from the
ground are refused. --baud limits the line as a UART would (8N1, a 1 KB transmit buffer;
frames beyond it dropped whole). The board waits for start from the station after calibration;
the flight ends at the scenario's duration, with or without a station.
  gnclab firmware bridge scenarios/demo/hover_waypoints.toml --tcp 127.0.0.1:5760
  gnclab station --connect 127.0.0.1:5760
Writes DIR/log.ulg (every tick, as gnclab firmware sitl), DIR/metrics.json and DIR/board.log;
default DIR: out/<scenario>-bridge.)";


namespace {

struct FirmwareArgs {
  std::string action;
  fs::path scenario, output;
  std::optional<std::string> variant;
  std::optional<uint64_t> seed;
  std::optional<firmware::Board> board;
  std::optional<double> duration_s;
  std::optional<fs::path> image;
  firmware::BoardOptions board_options;
  // bridge
  std::optional<std::string> tcp;
  std::optional<fs::path> pty;
  firmware::BridgeOptions bridge;
};

// The folder name a scenario's outputs go under: the file's stem, and the variant's folder.
fs::path default_folder(const FirmwareArgs& a, const OneRun& one, const std::string& suffix) {
  const fs::path base = fs::path("out") / (a.scenario.stem().string() + suffix);
  return one.variant_folder.empty() ? base : base / one.variant_folder;
}

firmware::BuiltImage build_with_progress(const scenario::Scenario& sc, firmware::Board board, const fs::path& folder) {
  // A first build takes a minute on a small machine: say so rather than stay silent.
  fmt::print("building the {} image in {} (its log: {}) ...\n", firmware::board_name(board),
             folder.string(), (folder / fmt::format("build-{}.log", firmware::board_name(board))).string());
  std::fflush(stdout);
  return firmware::build_image(sc, board, folder);
}

int build(const FirmwareArgs& a, const OneRun& one) {
  const scenario::Scenario& sc = one.scenario;
  const fs::path out = a.output.empty() ? default_folder(a, one, "") / "firmware" : a.output;
  const firmware::BuiltImage image = build_with_progress(sc, *a.board, out);
  fmt::print("{}: built {} image {}\n", sc.name, firmware::board_name(*a.board), image.executable.string());
  for (std::size_t i = 0; i < image.generated.plugin_ids.size(); ++i)
    fmt::print("  {} ({})\n", image.generated.plugin_ids[i], image.generated.plugin_libraries[i]);
  for (const firmware::ImageArchive& archive : image.archives)
    fmt::print("  linked {} ({})\n", archive.file.string(), archive.compiler);
  fmt::print("{}\n", firmware::size_report(image));
  if (!firmware::within_budget(image))
    throw Error(fmt::format("the {} image is over its budget: {}", firmware::board_name(*a.board),
                            firmware::size_report(image)));
  return exit_codes::ok;
}

int fly(const FirmwareArgs& a, const OneRun& one) {
  scenario::Scenario sc = one.scenario;
  const bool pil = a.action == "pil";
  const firmware::Board board_kind = pil ? firmware::Board::qemu_an386 : firmware::Board::sitl;
  const fs::path out = a.output.empty() ? default_folder(a, one, "-" + a.action) : a.output;
  if (a.duration_s) sc.simulation.duration_s = *a.duration_s;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error(fmt::format("cannot create the output folder '{}': {}; choose another with -o", out.string(), ec.message()));
  fs::remove(out / "metrics.json", ec);  // never an earlier flight's beside this one's log
  write_text_file(out / "scenario.toml", sc.text);  // what gnclab report shows
  const firmware::BuiltImage image = a.image ? firmware::prebuilt_image(sc, board_kind, *a.image)
                                             : build_with_progress(sc, board_kind, out / "image");
  const std::unique_ptr<firmware::BoardComputer> board = firmware::start_board(sc, image, out, a.board_options);
  const run::RunLogFiles logs(sc, out, sc.output.log, one.variant);
  const run::RunResult result = run::simulate(sc, logs.logs(), *board);
  fmt::print("{} ({}): {} after {:.3f} s ({} flight ticks)\n", sc.name, a.action,
             run::status_name(result.status), result.end_time_s, result.ticks);
  for (const std::string& w : board->warnings()) fmt::print(stderr, "gnclab: warning: {}\n", w);
  for (const std::string& note : board->notes()) fmt::print("board: {}\n", note);
  if (pil) {
    const firmware::StepCost& cost = board->step_cost();
    fmt::print("instructions per flight step (QEMU -icount, {} flying ticks): mean {:.0f}, max {}\n",
               cost.ticks, cost.mean_instructions, cost.max_instructions);
  }
  if (const std::optional<firmware::TelemetryReport> t = board->finish_telemetry()) {
    const double rate_hz = run::flight_config(sc).rate_hz;
    const double bytes_per_s = double(t->frame_bytes) * rate_hz / t->every_ticks;
    fmt::print("telemetry: every {} flight ticks ({:.1f} Hz), frames of at most {} B: {:.1f} KB/s{}; {} frames "
               "received, {} missed, {} rejected: {}\n",
               t->every_ticks, rate_hz / t->every_ticks, t->frame_bytes, bytes_per_s / 1000,
               t->budget_bytes_per_s > 0
                   ? fmt::format(" of the nano33ble UART's {:.1f} KB/s ({:.0f} %)", t->budget_bytes_per_s / 1000,
                                 100 * bytes_per_s / t->budget_bytes_per_s)
                   : "",
               t->counts.frames, t->counts.missed, t->rejected, (out / "telemetry.ulg").string());
  }
  write_metrics_json(out / "metrics.json", sc, result, a.action);
  fmt::print("wrote {}\n", out.string());
  if (result.status != run::RunStatus::completed) {
    fmt::print(stderr, "gnclab: the flight ended early: {}\n", result.message);
    return exit_codes::run_stopped;
  }
  return exit_codes::ok;
}


int bridge(const FirmwareArgs& a, const OneRun& one) {
  scenario::Scenario sc = one.scenario;
  if (a.duration_s) sc.simulation.duration_s = *a.duration_s;
  const fs::path out = a.output.empty() ? default_folder(a, one, "-bridge") : a.output;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error(fmt::format("cannot create the output folder '{}': {}; choose another with -o", out.string(), ec.message()));
  fs::remove(out / "metrics.json", ec);
  write_text_file(out / "scenario.toml", sc.text);
  const firmware::Board board_kind = a.board.value_or(firmware::Board::sitl);
  const std::unique_ptr<firmware::Uplink> uplink = a.tcp ? firmware::listen_tcp(*a.tcp) : firmware::open_pty(*a.pty);
  const firmware::BuiltImage image = a.image ? firmware::prebuilt_image(sc, board_kind, *a.image)
                                             : build_with_progress(sc, board_kind, out / "image");
  const std::unique_ptr<firmware::BridgedBoard> board = firmware::start_bridge(sc, image, out, *uplink, a.bridge);
  const run::RunLogFiles logs(sc, out, sc.output.log, one.variant);
  // Tests and scripts read the address from this line.
  fmt::print("gnclab firmware bridge: {} on the {} board, rate {}x{}, link at {}\n", sc.name,
             firmware::board_name(board_kind), a.bridge.rate,
             a.bridge.baud ? fmt::format(", {} baud", a.bridge.baud) : "", uplink->describe());
  std::fflush(stdout);
  const run::RunResult result = run::simulate(sc, logs.logs(), *board);
  const firmware::BridgeCounts c = board->counts();
  fmt::print("{} (bridge): {} after {:.3f} s ({} flight ticks); to the ground {} frames, {} dropped; {} commands "
             "from it, {} refused\n", sc.name, run::status_name(result.status), result.end_time_s, result.ticks,
             c.frames_up, c.frames_dropped, c.commands, c.refused);
  write_metrics_json(out / "metrics.json", sc, result, board_kind == firmware::Board::sitl ? "sitl" : "pil");
  fmt::print("wrote {}\n", out.string());
  if (result.status != run::RunStatus::completed) {
    fmt::print(stderr, "gnclab: the flight ended early: {}\n", result.message);
    return exit_codes::run_stopped;
  }
  return exit_codes::ok;
}

int firmware(const FirmwareArgs& a) {
  plugins::Registry registry = default_registry();
  const OneRun one = select_run(a.scenario, a.variant, a.seed, registry);
  print_scenario_warnings(one.scenario);
  if (a.action == "bridge") return bridge(a, one);
  return a.action == "build" ? build(a, one) : fly(a, one);
}

}  // namespace

Action add_firmware_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("firmware", "firmware image of a scenario for a board; fly it in the loop");
  cmd->require_subcommand(1);
  auto a = std::make_shared<FirmwareArgs>();
  auto add_common = [&](CLI::App* action) {
    action->add_option("SCENARIO", a->scenario, "the scenario file (.toml)")->required();
    action->add_option("-o,--output", a->output, "output folder")->type_name("DIR");
    action->add_option("--variant", a->variant, "a [[variant]] of a compare file, as gnclab run takes it")
        ->type_name("NAME");
    action->add_option("--seed", a->seed, "that seed's run, its dispersion draw included (default: the first)")
        ->type_name("N")
        ->check(non_negative_integer);
  };
  CLI::App* build = cmd->add_subcommand("build", "build the image for BOARD");
  build->footer(build_description);
  add_common(build);
  auto board = std::make_shared<std::string>();
  build->add_option("--board", *board, "sitl, qemu-an386 or nano33ble")
      ->type_name("BOARD")
      ->required()
      ->check(CLI::Validator(
          [](std::string& name) -> std::string {
            return firmware::board_from_name(name) ? "" : fmt::format("unknown board '{}' (sitl, qemu-an386, nano33ble)", name);
          },
          "", "board"));
  const std::pair<const char*, const char*> flights[] = {
      {"sitl", "build the sitl image and fly SCENARIO with it in the simulator's loop, in lockstep"},
      {"pil", "build the qemu-an386 image and fly SCENARIO with it under QEMU in the loop (processor in "
              "the loop); prints the instructions per flight step"}};
  for (const auto& [name, what] : flights) {
    CLI::App* fly = cmd->add_subcommand(name, what);
    add_common(fly);
    fly->add_option("--duration", a->duration_s, "fly only the first S seconds")
        ->type_name("S")
        ->check(seconds_up_to(scenario::max_duration_s));  // a scenario's own bound
    fly->add_option("--image", a->image, "fly the image built before in IMAGE_DIR (gnclab firmware build -o "
                                         "IMAGE_DIR), or that executable, instead of building one")
        ->type_name("IMAGE_DIR");
    fly->add_option("--telemetry", a->board_options.telemetry_every_ticks,
                    "also record the board's telemetry, one frame every N flight ticks, as a host that does "
                    "not fly it in lockstep receives it: DIR/telemetry.ulg")
        ->type_name("N")
        ->check(CLI::Range(1, 65535));
    fly->add_flag("--telemetry-budget", a->board_options.telemetry_within_budget,
                  "the same at the decimation the nano33ble's 115200-baud UART allows for the board's signals");
    fly->footer(fly_footer);
  }
  CLI::App* bridge = cmd->add_subcommand("bridge", "fly SCENARIO's image in the simulator's loop, paced to the wall "
                                                   "clock, its link to a ground station over TCP or a pseudo-terminal");
  add_common(bridge);
  auto bridge_board = std::make_shared<std::string>("sitl");
  bridge->add_option("--board", *bridge_board, "sitl (default) or qemu-an386")
      ->type_name("BOARD")
      ->check(CLI::IsMember({"sitl", "qemu-an386"}));
  CLI::Option* tcp = bridge->add_option("--tcp", a->tcp, "serve the board's link on ADDR:PORT (port 0: a free one)")
                         ->type_name("ADDR:PORT");
  bridge->add_option("--pty", a->pty, "serve it on a pseudo-terminal, PATH a link to its device")
      ->type_name("PATH")
      ->excludes(tcp);
  bridge->add_option("--rate", a->bridge.rate, "simulated seconds per wall second (default 1: real time)")
      ->type_name("R")
      ->check(pacing_rate);
  bridge->add_option("--baud", a->bridge.baud, "limit the line to N baud as a UART (default: unlimited)")
      ->type_name("N")
      ->check(CLI::Range(1200, 10000000));
  bridge->add_option("--duration", a->duration_s, "fly only the first S seconds")
      ->type_name("S")
      ->check(seconds_up_to(scenario::max_duration_s));
  bridge->add_option("--image", a->image, "fly the image built before in IMAGE_DIR")->type_name("IMAGE_DIR");
  bridge->footer(bridge_footer);
  return [a, cmd, board, bridge_board] {
    a->action = cmd->get_subcommands().front()->get_name();
    if (a->action == "build") a->board = firmware::board_from_name(*board);
    if (a->action == "bridge") {
      if (!a->tcp && !a->pty) throw UsageError{"gnclab firmware bridge: give where the link goes: --tcp ADDR:PORT or --pty PATH"};
      a->board = firmware::board_from_name(*bridge_board);
    }
    return firmware(*a);
  };
}

}  // namespace gnc::cli
