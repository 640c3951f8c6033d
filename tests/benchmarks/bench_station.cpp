// gnclab station benchmark: what the ground station sustains with the demo's SITL board, and how
// fast its emergency stop acts. Figures, not assertions.
//   1. Throughput: the whole demo (60 s) unpaced (--rate 1e6) with one page attached over a real
//      loopback WebSocket reading everything: link frames/s and bytes/s, the same per flight tick
//      (so at the flight rate in real time), and what reached the page (rows/s, bytes/s, rows
//      dropped: the page is allowed to fall behind, the flight is not).
//   2. Stop latency, at real time (--rate 1): the stop requested as from the page 1 s after
//      take-off; the wall time to the board's ack, and the flight ticks from the stop to motor
//      commands of 0 (from the station's own samples of the board's motor frames).
//   3. A board that flies on its own (gnclab station --connect to gnclab firmware bridge, in
//      this process over loopback TCP, the line unlimited): the telemetry the station sustains
//      with every channel in every tick's frame, at real time and faster, frames missed; and the
//      emergency stop's round trip to the board's ack through the bridge, SITL and PIL (QEMU).
//   bench_station [--repeat N]   (stop measurements, default 3; about 7 s of wall time each)
#include <utility>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <fmt/format.h>
#include <thread>

#include "common/error.hpp"
#include "firmware/image_build.hpp"
#include "plugins/registry.hpp"
#include "run/log_files.hpp"
#include "run/simulation.hpp"
#include "firmware/bridge.hpp"
#include "station/remote_board.hpp"
#include "station/server.hpp"
#include "station/station_board.hpp"

namespace fs = std::filesystem;
namespace asio = boost::asio;
namespace beast = boost::beast;
using Clock = std::chrono::steady_clock;
using namespace gnc;
using namespace std::chrono_literals;

namespace {

const std::string token = "0123456789abcdef0123456789abcdef";

struct PageCount {
  std::atomic<uint64_t> messages{0}, bytes{0}, rows{0};
  std::atomic<bool> done{false};
};

// A page over a real WebSocket, reading until the server goes away or `done`.
void read_page(uint16_t port, PageCount& count) {
  asio::io_context io;
  beast::websocket::stream<asio::ip::tcp::socket> ws(io);
  ws.next_layer().connect({asio::ip::make_address("127.0.0.1"), port});
  const std::string host = fmt::format("127.0.0.1:{}", port);
  ws.set_option(beast::websocket::stream_base::decorator(
      [&](beast::websocket::request_type& r) { r.set(beast::http::field::origin, "http://" + host); }));
  ws.handshake(host, "/ws?token=" + token);
  beast::flat_buffer buffer;
  while (!count.done) {
    beast::error_code ec;
    ws.read(buffer, ec);
    if (ec) return;
    const std::string text = beast::buffers_to_string(buffer.data());
    buffer.clear();
    ++count.messages;
    count.bytes += text.size();
    // Rows are the arrays inside "rows":[...]: count their openings.
    const std::size_t at = text.find("\"rows\":[");
    if (at != std::string::npos) count.rows += uint64_t(std::count(text.begin() + long(at) + 8, text.end(), '['));
  }
}

station::LinkCounters link_of(station::Hub& hub) {
  station::LinkCounters link;
  hub.update([&](station::LiveState&, station::LinkCounters& l) { link = l; });
  return link;
}

void throughput(const scenario::Scenario& sc, const firmware::BuiltImage& image, const fs::path& out) {
  station::FlightOptions options;
  options.rate = 1e6;
  options.start_at_tick = 0;
  auto board = station::StationBoard::start(sc, image, out, options, [] { return false; });
  const run::RunLogFiles logs(sc, out, sc.output.log);
  auto server = std::make_unique<station::Server>(board->hub(), "127.0.0.1", 0, token);
  PageCount page;
  std::thread reader([&, port = server->port()] { read_page(port, page); });
  std::this_thread::sleep_for(200ms);  // the page connected and got its hello
  const auto start = Clock::now();
  const run::RunResult result = run::simulate(sc, logs.logs(), *board);
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::this_thread::sleep_for(200ms);  // the page's last update
  page.done = true;
  const station::LinkCounters link = link_of(board->hub());
  const double per_tick_bytes = double(link.bytes) / result.ticks;
  fmt::print("throughput, the demo's {} s unpaced ({} flight ticks, {}): {:.3f} s wall, {:.0f}x real time\n",
             sc.simulation.duration_s, result.ticks, run::status_name(result.status), wall_s,
             result.end_time_s / wall_s);
  fmt::print("  link from the board: {:.0f} frames/s, {:.0f} bytes/s ({} frames, {} bytes; {} rejected, {} invalid)\n",
             double(link.frames) / wall_s, double(link.bytes) / wall_s, link.frames, link.bytes, link.rejected,
             link.invalid);
  fmt::print("  per flight tick {:.2f} frames, {:.0f} bytes: at the flight rate ({} Hz, real time) {:.0f} frames/s, "
             "{:.0f} bytes/s\n", double(link.frames) / result.ticks, per_tick_bytes, sc.flight.rate_hz,
             double(link.frames) / result.ticks * sc.flight.rate_hz, per_tick_bytes * sc.flight.rate_hz);
  fmt::print("  the page ({} channels a row): {} messages, {:.0f} rows/s, {:.0f} bytes/s; {} of {} rows reached it "
             "(the rest skipped: a page may fall behind, the flight never waits)\n",
             board->hub().info().channels.size(), page.messages.load(), double(page.rows) / wall_s,
             double(page.bytes) / wall_s, page.rows.load(), result.ticks);
  server.reset();  // closes the page's socket: the reader ends
  reader.join();
}

void stop_latency(const scenario::Scenario& base, const firmware::BuiltImage& image, const fs::path& out, int repeat) {
  scenario::Scenario sc = base;
  sc.simulation.duration_s = 7.0;
  const double stop_at_s = 6.0;  // take-off at 5 s (after calibration), one second of flight
  std::vector<double> ack_ms;
  for (int r = 0; r < repeat; ++r) {
    station::FlightOptions options;
    options.rate = 1;
    options.start_at_tick = 0;
    auto board = station::StationBoard::start(sc, image, out, options, [] { return false; });
    const run::RunLogFiles logs(sc, out, sc.output.log);
    station::Hub& hub = board->hub();
    std::atomic<double> latency_ms{-1};
    std::thread page([&] {
      while (hub.live().time_s < stop_at_s && !hub.live().ended) std::this_thread::sleep_for(1ms);
      const auto asked = Clock::now();
      hub.request_stop("bench");
      while (!hub.live().stop_acknowledged && !hub.live().ended) std::this_thread::sleep_for(100us);
      latency_ms = std::chrono::duration<double, std::milli>(Clock::now() - asked).count();
    });
    const run::RunResult result = run::simulate(sc, logs.logs(), *board);
    hub.update([](station::LiveState& live, station::LinkCounters&) { live.ended = true; });
    page.join();
    const station::StationEvents events = board->events();
    // The station's samples of the board's motor frames: the first tick at or after the stop
    // with every motor command at 0.
    const auto& channels = hub.info().channels;
    const auto column = [&](const std::string& name) {
      return std::size_t(std::find_if(channels.begin(), channels.end(), [&](const auto& c) { return c.name == name; }) -
                         channels.begin());
    };
    const std::size_t tick_col = column("tick"), motor_col = column("motor1.thrust_N"), width = channels.size();
    std::vector<double> rows;
    hub.samples(0, 1 << 20, rows);
    std::optional<uint32_t> zero_tick;
    for (std::size_t i = 0; i * width < rows.size() && events.stop_sent_before_tick; ++i) {
      const double* row = &rows[i * width];
      if (row[tick_col] < *events.stop_sent_before_tick) continue;
      if (row[motor_col] == 0 && row[motor_col + 1] == 0 && row[motor_col + 2] == 0 && row[motor_col + 3] == 0) {
        zero_tick = uint32_t(row[tick_col]);
        break;
      }
    }
    ack_ms.push_back(latency_ms);
    fmt::print("stop {}: requested at t = {:.3f} s, sent before tick {}, acknowledged {:.3f} ms (wall) after the "
               "request; motor commands 0 at tick {} ({} ticks after the stop); flight {}\n", r + 1,
               events.stop_sent_at_s.value_or(-1), events.stop_sent_before_tick.value_or(0), latency_ms.load(),
               zero_tick ? fmt::format("{}", *zero_tick) : "never",
               zero_tick ? fmt::format("{}", int64_t(*zero_tick) - int64_t(*events.stop_sent_before_tick)) : "-",
               run::status_name(result.status));
  }
  std::sort(ack_ms.begin(), ack_ms.end());
  fmt::print("stop latency at real time, request to the board's ack: median {:.3f} ms, max {:.3f} ms over {} stops "
             "(a flight tick is {:.1f} ms)\n", ack_ms[ack_ms.size() / 2], ack_ms.back(), ack_ms.size(),
             1000.0 / base.flight.rate_hz);
}

// The board behind an in-process bridge at `rate`, the station connected over TCP with
// telemetry every tick; the stop sent 2 s after take-off.
void free_running(const scenario::Scenario& base, const firmware::BuiltImage& image, const fs::path& out,
                  const char* label, double rate, double duration_s = 9.0) {
  scenario::Scenario sc = base;
  sc.simulation.duration_s = duration_s;
  const double stop_at_s = duration_s - 2.0;
  const auto uplink = firmware::listen_tcp("127.0.0.1:0");
  const auto board = firmware::start_bridge(sc, image, out / "bridge", *uplink, {rate, 0, 1024});
  std::thread flight([&] {
    const run::RunLogFiles logs(sc, out / "bridge", sc.output.log);
    run::simulate(sc, logs.logs(), *board);
  });
  station::RemoteOptions options;
  const std::string where = uplink->describe();
  options.open = [where] { return firmware::connect_tcp(where, 2s); };
  options.link = "tcp " + where;
  options.link_bytes_per_s = 1e9;  // unlimited: every tick's frame
  options.telemetry_every_ticks = 1;
  options.start_at_tick = 0;
  std::atomic<station::Hub*> hub{nullptr};
  Clock::time_point stopped{};
  station::RemoteBoard station(options, out / "station", [&] {
    station::Hub* h = hub.load();
    if (!h) return false;
    const station::LiveState live = h->live();
    if (live.time_s < stop_at_s) return false;
    if (stopped == Clock::time_point{}) stopped = Clock::now();
    return true;
  });
  hub = &station.hub();
  const Clock::time_point first = Clock::now();  // connected: the board's frames from here on
  const station::RemoteResult r = station.run();
  const station::LinkCounters link = station.hub().link_counters();
  flight.join();
  const double wall_s = std::chrono::duration<double>(stopped - first).count();
  const double frames_per_s = double(r.telemetry.frames) / wall_s;
  fmt::print("free-running {} board at rate {:g}x, telemetry every tick ({} channels): {:.0f} frames/s, {:.1f} KB/s "
             "({} frames, {} missed, {} rejected; {}); {}\n",
             label, rate, station.hub().info().channels.size(), frames_per_s,
             double(r.telemetry.bytes) / wall_s / 1000, r.telemetry.frames, r.telemetry.missed, link.rejected,
             rate > 1000 ? std::string("unpaced: the bridge's lockstep flight is the limit")
                         : fmt::format("the board sends {:.0f} frames/s", sc.flight.rate_hz * rate),
             r.events.stop_acknowledged
                 ? fmt::format("stop acknowledged {:.3f} ms after it was sent", link.last_ack_round_trip_ms)
                 : std::string("the flight ended before the stop's ack came back (unpaced: not a latency)"));
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
  try {
    plugins::Registry registry;
    registry.add_folder(GNCLAB_BUILTIN_PLUGIN_DIR);
    const scenario::Scenario sc =
        scenario::load_scenario(GNCLAB_SOURCE_DIR "/scenarios/demo/hover_waypoints.toml", registry);
    const fs::path out = fs::path("out") / "bench_station";
    fmt::print("building the demo's sitl image in {} ...\n", (out / "image").string());
    std::fflush(stdout);
    const firmware::BuiltImage image = firmware::build_image(sc, firmware::Board::sitl, out / "image");
    throughput(sc, image, out / "throughput");
    stop_latency(sc, image, out / "stop", repeat);
    for (double rate : {1.0, 10.0}) free_running(sc, image, out / "free_running", "sitl", rate);
    // Unpaced: as fast as the bridge flies it; what the station cannot take is missed.
    free_running(sc, image, out / "free_running", "sitl", 1e6, 60.0);
    fmt::print("building the demo's qemu-an386 image in {} ...\n", (out / "pil-image").string());
    std::fflush(stdout);
    const firmware::BuiltImage pil = firmware::build_image(sc, firmware::Board::qemu_an386, out / "pil-image");
    free_running(sc, pil, out / "free_running_pil", "qemu-an386", 0.5);  // QEMU carries ~80 ticks/s
  } catch (const Error& e) {
    fmt::print(stderr, "bench_station: {}\n", e.what());
    return 1;
  }
  return 0;
}
