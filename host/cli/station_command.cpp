// gnclab station: a ground station in the browser for a board in the simulator's loop (SITL),
// paced to the wall clock; start and emergency stop from the page, recorded as
// gnclab firmware sitl records a flight.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <optional>
#include <thread>

#include "cli/commands.hpp"
#include "common/error.hpp"
#include "common/text_file.hpp"
#include "compare/interrupt.hpp"
#include "firmware/image_build.hpp"
#include "run/log_files.hpp"
#include "run/simulation.hpp"
#include "scenario/scenario.hpp"
#include "station/access.hpp"
#include "station/events_file.hpp"
#include "station/server.hpp"
#include "station/board_view.hpp"
#include "station/remote_board.hpp"
#include "station/station_board.hpp"
#include "firmware/byte_stream.hpp"
#include "firmware/link_budget.hpp"

namespace gnc::cli {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr const char* station_footer = R"(Builds the SITL (--sitl) or qemu-an386 (--pil) image of SCENARIO into DIR/image (or flies the one --image names), starts
it and serves a page at the printed URL: link health, the board's hello, live plots of any
telemetry field or plugin signal, start (with a confirmation) and an EMERGENCY STOP (no
confirmation; also the space or escape key). The flight runs in lockstep with the simulator,
paced to the wall clock (--rate); after calibration it waits, simulated time standing still,
for start from the page (or --start-at-tick). The emergency stop goes to the board at once and
again each tick until it acknowledges; Ctrl-C sends it too before the station exits. After an
acknowledged stop the rest of the flight runs unpaced, so the recording completes.

Security: the server listens on 127.0.0.1 (other interfaces only with --listen) and refuses
(403) every request without the run's random token, with a Host that does not name it, or from
a page of another origin. The first page opened controls; others are read-only (they can still
stop).

Writes DIR/log.ulg, DIR/metrics.json and DIR/board.log as gnclab firmware sitl does, and
DIR/station.json (the start and stop ticks); default DIR: out/<scenario>-station.
Exit codes: 0 success, 1 bad input or a failed build, 2 bad command line, 3 the flight ended
early (a crash after an emergency stop in the air included), 130 Ctrl-C during the flight
(143 SIGTERM, which also sends the stop).

A board that flies on its own: --serial DEVICE [--baud N] (a real board; 8N1; a second station
on the device is refused) or --connect HOST:PORT (a board bridged to TCP, e.g. by gnclab
firmware bridge). The station asks the board what it is (identify), sets its telemetry to the
fewest ticks the line carries (--telemetry N, or the page, to choose), records every frame into
DIR/log.ulg (default DIR: out/station) and plots it; start, the controller choice and the stop
go to the board (the stop again every 100 ms until acknowledged). "Link lost" after
--lost-after N telemetry periods without a frame; a closed link is reopened every 0.5 s; a
board that restarted is recorded into DIR/restart-<n>/log.ulg. Exit code 3: a stop the board
never acknowledged.)";

namespace {

struct StationArgs {
  fs::path scenario, output;
  firmware::Board board = firmware::Board::sitl;
  std::optional<std::string> variant;
  std::optional<uint64_t> seed;
  std::optional<double> duration_s;
  std::optional<fs::path> image;
  double rate = 1;
  uint16_t port = 0;
  std::string listen = "127.0.0.1";
  std::optional<uint32_t> start_at_tick;
  std::optional<std::string> controller;
  bool exit_when_done = false;
  // a free-running board
  std::optional<std::string> serial, connect;
  uint32_t baud = firmware::nano33ble_baud;
  std::optional<uint32_t> telemetry;
  uint32_t lost_after = 20;
};

// The board (the SITL program or QEMU) inherits an ignored SIGINT: Ctrl-C on the terminal reaches the whole process
// group, and the board must live to receive the emergency stop.
std::unique_ptr<station::StationBoard> start_board_ignoring_ctrl_c(
    const scenario::Scenario& sc, const firmware::BuiltImage& image, const fs::path& out,
    const station::FlightOptions& options, std::function<bool()> interrupted) {
  struct sigaction ignore {}, previous {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGINT, &ignore, &previous);
  try {
    auto board = station::StationBoard::start(sc, image, out, options, std::move(interrupted));
    sigaction(SIGINT, &previous, nullptr);
    return board;
  } catch (...) {
    sigaction(SIGINT, &previous, nullptr);
    throw;
  }
}

int station_main(const StationArgs& a) {
  station::check_listen_address(a.listen);
  plugins::Registry registry = default_registry();
  const OneRun one = select_run(a.scenario, a.variant, a.seed, registry);
  print_scenario_warnings(one.scenario);
  scenario::Scenario sc = one.scenario;
  if (a.duration_s) sc.simulation.duration_s = *a.duration_s;
  fs::path out = a.output;
  if (out.empty()) {
    out = fs::path("out") / (a.scenario.stem().string() + "-station");
    if (!one.variant_folder.empty()) out /= one.variant_folder;
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error(fmt::format("cannot create the output folder '{}': {}; choose another with -o", out.string(), ec.message()));
  fs::remove(out / "metrics.json", ec);
  fs::remove(out / "station.json", ec);
  write_text_file(out / "scenario.toml", sc.text);
  const char* board_name = firmware::board_name(a.board);
  const firmware::BuiltImage image = [&] {
    if (a.image) return firmware::prebuilt_image(sc, a.board, *a.image);
    // As gnclab firmware sitl|pil: a first build takes a while on a small machine, so say so.
    fmt::print("building the {} image in {} (its log: {}) ...\n", board_name, (out / "image").string(),
               (out / "image" / fmt::format("build-{}.log", board_name)).string());
    std::fflush(stdout);
    return firmware::build_image(sc, a.board, out / "image");
  }();

  std::unique_ptr<compare::InterruptRequests> interrupts;
  auto interrupted = [&interrupts] { return interrupts && interrupts->signal() != 0; };
  station::FlightOptions options;
  options.rate = a.rate;
  options.start_at_tick = a.start_at_tick;
  options.controller_slot = a.controller;
  const std::unique_ptr<station::StationBoard> board = start_board_ignoring_ctrl_c(sc, image, out, options, interrupted);
  interrupts = std::make_unique<compare::InterruptRequests>();
  const run::RunLogFiles logs(sc, out, sc.output.log, one.variant);

  station::Server server(board->hub(), a.listen, a.port, station::random_token());
  fmt::print("gnclab station: {} on the {} board ({} plugins), rate {}x; open\n  {}\n", sc.name, board_name,
             board->hub().info().plugins.size(), a.rate, server.url());
  if (!a.start_at_tick) fmt::print("the flight waits for start on the page after calibration; Ctrl-C sends the emergency stop\n");
  std::fflush(stdout);

  const run::RunResult result = run::simulate(sc, logs.logs(), *board);
  const bool stopped_by_ctrl_c = interrupted();
  if (stopped_by_ctrl_c) board->stop_now("Ctrl-C");
  const station::StationEvents events = board->events();
  const std::string summary = fmt::format("{} after {:.3f} s ({} flight ticks){}", run::status_name(result.status),
                                          result.end_time_s, result.ticks,
                                          events.stop_sent_before_tick
                                              ? fmt::format("; emergency stop ({}) before tick {}", events.stop_source,
                                                            *events.stop_sent_before_tick)
                                              : "");
  board->hub().update([&](station::LiveState& live, station::LinkCounters&) {
    live.ended = true;
    live.end_summary = summary;
  });
  write_metrics_json(out / "metrics.json", sc, result, a.board == firmware::Board::sitl ? "sitl" : "pil");
  station::write_events_file(out / "station.json", events, board->hub().live(), board->hub().link_counters(),
                             board->hub().info());
  fmt::print("{} (station): {}\n", sc.name, summary);
  for (const std::string& w : board->warnings()) fmt::print(stderr, "gnclab: warning: {}\n", station::printable(w));
  fmt::print("wrote {}\n", out.string());
  std::fflush(stdout);
  if (a.exit_when_done) std::this_thread::sleep_for(1s);  // the pages' last update shows the end
  if (!a.exit_when_done && !stopped_by_ctrl_c) {
    fmt::print("the flight is over; the page stays up until Ctrl-C\n");
    std::fflush(stdout);
    while (!interrupted()) std::this_thread::sleep_for(50ms);
    board->stop_now("Ctrl-C");
  }
  if (stopped_by_ctrl_c) return 128 + interrupts->signal();  // 130 for Ctrl-C, 143 for SIGTERM
  if (result.status != run::RunStatus::completed) {
    fmt::print(stderr, "gnclab: the flight ended early: {}\n", result.message);
    return exit_codes::run_stopped;
  }
  return exit_codes::ok;
}

// A board that flies on its own: a serial port or a TCP bridge.
int remote_main(const StationArgs& a) {
  station::check_listen_address(a.listen);
  const fs::path out = !a.output.empty() ? a.output : fs::path("out") / "station";
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw Error(fmt::format("cannot create the output folder '{}': {}; choose another with -o", out.string(), ec.message()));
  fs::remove(out / "station.json", ec);
  station::RemoteOptions options;
  if (a.serial) {
    // Opened once here: a missing device or one in use is the user's to fix, not to retry.
    auto first = std::make_shared<std::unique_ptr<firmware::ByteStream>>(firmware::open_serial(*a.serial, a.baud));
    options.open = [first, device = *a.serial, baud = a.baud]() -> std::unique_ptr<firmware::ByteStream> {
      if (*first) return std::move(*first);
      try {
        return firmware::open_serial(device, baud);
      } catch (const Error& e) {
        throw firmware::LinkClosed(e.what());  // unplugged: retried until it is back
      }
    };
    options.link = fmt::format("serial {} at {} baud", *a.serial, a.baud);
    options.link_bytes_per_s = a.baud / 10.0;
  } else {
    firmware::parse_host_port(*a.connect, "--connect");
    options.open = [where = *a.connect] { return firmware::connect_tcp(where, 2s); };
    options.link = "tcp " + *a.connect;
  }
  options.telemetry_every_ticks = a.telemetry;
  options.start_at_tick = a.start_at_tick;
  options.controller_slot = a.controller;
  options.exit_when_done = a.exit_when_done;
  options.lost_after_frames = a.lost_after;
  compare::InterruptRequests interrupts;
  auto interrupted = [&interrupts] { return interrupts.signal() != 0; };
  station::RemoteBoard board(options, out, interrupted);
  const station::Hub& hub = board.hub();
  const station::LiveState at_start = hub.live();
  station::Server server(board.hub(), a.listen, a.port, station::random_token());
  const std::string scenario_name = station::printable(hub.info().scenario);  // the board's word
  fmt::print("gnclab station: {} on the {} board over the {} ({} plugins), telemetry every {} ticks; open\n  {}\n",
             scenario_name, hub.info().board, options.link, hub.info().plugins.size(),
             at_start.telemetry_every_ticks, server.url());
  fmt::print("the board flies on its own: start it from the page{}; Ctrl-C sends the emergency stop\n",
             a.start_at_tick ? fmt::format(" (or at tick {})", *a.start_at_tick) : "");
  std::fflush(stdout);
  const station::RemoteResult r = board.run();
  const station::LiveState live = hub.live();
  const std::string summary = fmt::format(
      "board {} at tick {}; telemetry {} frames, {} missed; link lost {}x, reconnected {}x{}", live.state, live.tick,
      r.telemetry.frames, r.telemetry.missed, r.link_losses, r.reconnects,
      r.events.stop_sends ? fmt::format("; emergency stop ({}) {}", r.events.stop_source,
                                        r.events.stop_acknowledged ? "acknowledged" : "NOT acknowledged")
                          : "");
  board.hub().update([&](station::LiveState& l, station::LinkCounters&) {
    l.ended = true;
    l.end_summary = summary;
  });
  station::write_events_file(out / "station.json", r.events, live, hub.link_counters(), hub.info());
  fmt::print("{} (station): {}\n", scenario_name, summary);
  for (const fs::path& rec : r.recordings) fmt::print("wrote {}\n", rec.string());
  std::fflush(stdout);
  if (a.exit_when_done) std::this_thread::sleep_for(1s);  // the pages' last update shows the end
  // Before anything else: a stop the board never confirmed (also after Ctrl-C, or with the
  // link down so that it never went out).
  const bool unconfirmed_stop = !r.events.stop_source.empty() && !r.events.stop_acknowledged;
  if (unconfirmed_stop)
    fmt::print(stderr, "gnclab: the board did not acknowledge the emergency stop ({}): check it is powered off\n",
               r.events.stop_sends ? fmt::format("sent {}x", r.events.stop_sends) : "the link was down: never sent");
  if (r.interrupted) return 128 + interrupts.signal();
  return unconfirmed_stop ? exit_codes::run_stopped : exit_codes::ok;
}

}  // namespace

Action add_station_command(CLI::App& gnclab) {
  CLI::App* cmd = gnclab.add_subcommand("station", "ground station in the browser: live telemetry, start, emergency stop, recording");
  auto a = std::make_shared<StationArgs>();
  CLI::Option* sitl = cmd->add_option("--sitl", a->scenario, "fly SCENARIO's SITL image in the simulator's loop")
                          ->type_name("SCENARIO");
  auto pil_scenario = std::make_shared<fs::path>();
  CLI::Option* pil = cmd->add_option("--pil", *pil_scenario,
                                     "fly SCENARIO's qemu-an386 image under QEMU in the simulator's loop (processor "
                                     "in the loop: the Cortex-M4F code; QEMU carries about 80 ticks a second)")
                         ->type_name("SCENARIO")
                         ->excludes(sitl);
  cmd->add_option("-o,--output", a->output, "output folder")->type_name("DIR");
  cmd->add_option("--variant", a->variant, "a [[variant]] of a compare file, as gnclab run takes it")->type_name("NAME");
  cmd->add_option("--seed", a->seed, "that seed's run, its dispersion draw included (default: the first)")
      ->type_name("N")
      ->check(non_negative_integer);
  cmd->add_option("--duration", a->duration_s, "fly only the first S seconds")
      ->type_name("S")
      ->check(seconds_up_to(scenario::max_duration_s));
  cmd->add_option("--image", a->image, "fly the image built before in IMAGE_DIR (gnclab firmware build -o IMAGE_DIR)")
      ->type_name("IMAGE_DIR");
  cmd->add_option("--rate", a->rate, "simulated seconds per wall second (default 1: real time)")
      ->type_name("R")
      ->check(pacing_rate);
  cmd->add_option("--port", a->port, "TCP port to serve on (default 0: a free one)")->type_name("N");
  cmd->add_option("--listen", a->listen, "address to listen on (default 127.0.0.1; 0.0.0.0: every interface)")
      ->type_name("ADDR");
  cmd->add_option("--start-at-tick", a->start_at_tick, "send start before flight tick N instead of waiting for the page")
      ->type_name("N")
      ->check(CLI::Range(uint32_t(0), uint32_t(1) << 31));
  cmd->add_option("--controller", a->controller, "fly with the controller in SLOT (controller or recovery_controller) "
                                                 "instead of the page's choice: selected on the board before flight")
      ->type_name("SLOT");
  cmd->add_flag("--exit-when-done", a->exit_when_done, "exit when the flight ends (a free-running board: when it reports "
                                                       "shutdown) instead of serving the page until Ctrl-C");
  CLI::Option* serial = cmd->add_option("--serial", a->serial, "a board that flies on its own, on serial DEVICE")
                            ->type_name("DEVICE")
                            ->excludes(sitl)
                            ->excludes(pil);
  cmd->add_option("--baud", a->baud, fmt::format("the serial line's speed (default {}, the nano33ble's)", firmware::nano33ble_baud))
      ->type_name("N")
      ->check(CLI::Range(1200, 10000000));
  CLI::Option* connect = cmd->add_option("--connect", a->connect, "a board that flies on its own, bridged to TCP at HOST:PORT "
                                                                  "(gnclab firmware bridge, or a serial-to-TCP bridge)")
                             ->type_name("HOST:PORT")
                             ->excludes(sitl)
                             ->excludes(pil)
                             ->excludes(serial);
  cmd->add_option("--telemetry", a->telemetry, "a free-running board's telemetry: one frame every N flight ticks "
                                               "(default: the fewest the line carries in 75 % of its bytes)")
      ->type_name("N")
      ->check(CLI::Range(1u, station::Hub::max_telemetry_every_ticks));
  cmd->add_option("--lost-after", a->lost_after, "a free-running board's link is lost after N telemetry periods "
                                                 "without a frame (default 20)")
      ->type_name("N")
      ->check(CLI::Range(2, 100000));
  cmd->footer(station_footer);
  return [a, cmd, sitl, pil, pil_scenario, serial, connect] {
    // What belongs to one kind of board is refused with the other, never ignored.
    const bool free_running = *serial || *connect;
    for (const char* lockstep_only : {"--variant", "--seed", "--duration", "--image", "--rate"})
      if (free_running && cmd->count(lockstep_only))
        throw UsageError{fmt::format("{} is for a board in the simulator's loop (--sitl, --pil): a board on --serial "
                                     "or --connect flies its own image", lockstep_only)};
    for (const char* free_only : {"--telemetry", "--lost-after"})
      if (!free_running && cmd->count(free_only))
        throw UsageError{fmt::format("{} is for a board that flies on its own (--serial, --connect): a board in the "
                                     "simulator's loop sends every tick", free_only)};
    if (cmd->count("--baud") && !*serial) throw UsageError{"--baud is the serial line's speed: give --serial DEVICE"};
    if (free_running) return remote_main(*a);
    if (!*sitl && !*pil)
      throw UsageError{"give the board: --sitl SCENARIO, --pil SCENARIO, --serial DEVICE or --connect HOST:PORT"};
    if (*pil) {
      a->scenario = *pil_scenario;
      a->board = firmware::Board::qemu_an386;
    }
    return station_main(*a);
  };
}

}  // namespace gnc::cli
