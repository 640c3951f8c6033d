// The station's server over real loopback sockets (Boost.Beast's own client): the page and the
// WebSocket with the token and the station's Origin; 403 otherwise; one page controls; what a
// page sends is checked and bounded.
#include <doctest/doctest.h>

#include <utility>  // before Boost 1.74's asio/awaitable.hpp, which needs std::exchange
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <optional>

#include "station/hub.hpp"
#include "station/server.hpp"

using namespace gnc::station;
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

namespace {

const std::string token = "00112233445566778899aabbccddeeff";

BoardInfo info() {
  BoardInfo i;
  i.board = "sitl";
  i.scenario = "server test";
  i.plugins = {{0, "guidance", "guidance", "gnclab.waypoint"}, {1, "controller", "controller", "gnclab.pid"}};
  i.channels = {{"time_s", "s"}, {"truth.z", "m"}};
  return i;
}

struct Fixture {
  Fixture() = default;
  explicit Fixture(BoardInfo board) : hub(std::move(board), 64) {}
  Hub hub{info(), 64};
  Server server{hub, "127.0.0.1", 0, token};
  asio::io_context io;
  std::string host() const { return "127.0.0.1:" + std::to_string(server.port()); }

  // The first command of that kind a page's message brings to the hub (it arrives on the
  // server's thread), within 10 s.
  template <class T>
  std::optional<T> next_command(std::optional<T> Hub::Commands::*kind) {
    std::optional<T> got;
    for (int i = 0; i < 200 && !got; ++i) {
      hub.wait_for_command(Hub::Clock::now() + std::chrono::milliseconds(50));
      got = hub.take_commands().*kind;
    }
    return got;
  }

  http::response<http::string_body> get(const std::string& target, std::optional<std::string> origin = {},
                                        std::optional<std::string> host_header = {}) {
    tcp::socket socket(io);
    socket.connect({asio::ip::make_address("127.0.0.1"), server.port()});
    http::request<http::empty_body> request(http::verb::get, target, 11);
    request.set(http::field::host, host_header.value_or(host()));
    if (origin) request.set(http::field::origin, *origin);
    http::write(socket, request);
    beast::flat_buffer buffer;
    http::response<http::string_body> response;
    http::read(socket, buffer, response);
    return response;
  }

  // A page's WebSocket; throws when the upgrade is refused.
  std::unique_ptr<websocket::stream<tcp::socket>> page(const std::string& origin) {
    auto ws = std::make_unique<websocket::stream<tcp::socket>>(io);
    ws->next_layer().connect({asio::ip::make_address("127.0.0.1"), server.port()});
    ws->set_option(websocket::stream_base::decorator(
        [origin](websocket::request_type& r) { r.set(http::field::origin, origin); }));
    ws->handshake(host(), "/ws?token=" + token);
    return ws;
  }
  std::string origin() const { return "http://" + host(); }
};

json receive(websocket::stream<tcp::socket>& ws) {
  beast::flat_buffer buffer;
  ws.read(buffer);
  return json::parse(beast::buffers_to_string(buffer.data()));
}

// The next message of `type`, skipping the periodic updates.
json receive(websocket::stream<tcp::socket>& ws, const std::string& type) {
  for (int i = 0; i < 1000; ++i) {
    json m = receive(ws);
    if (m["type"] == type) return m;
  }
  FAIL("no '" << type << "' message in 1000");
  return {};
}

}  // namespace

TEST_CASE("station: the page is served with the token, inlined, and never to be framed") {
  Fixture f;
  const auto r = f.get("/?token=" + token);
  CHECK(r.result() == http::status::ok);
  CHECK(r.body().find("EMERGENCY STOP") != std::string::npos);
  CHECK(r.body().find("uPlot") != std::string::npos);
  CHECK(r.body().find("<script src") == std::string::npos);  // nothing fetched: works offline
  CHECK(r[http::field::content_type] == "text/html; charset=utf-8");
  CHECK(std::string(r["X-Frame-Options"]) == "DENY");
}

TEST_CASE("station: without the token, with a wrong one, another Origin or another Host: 403 saying why") {
  Fixture f;
  auto r = f.get("/");
  CHECK(r.result() == http::status::forbidden);
  CHECK(r.body().find("no token") != std::string::npos);
  r = f.get("/?token=ffffffffffffffffffffffffffffffff");
  CHECK(r.result() == http::status::forbidden);
  CHECK(r.body().find("wrong token") != std::string::npos);
  r = f.get("/?token=" + token, "http://evil.example");
  CHECK(r.result() == http::status::forbidden);
  CHECK(r.body().find("Origin") != std::string::npos);
  r = f.get("/?token=" + token, std::nullopt, "rebound.example:80");
  CHECK(r.result() == http::status::forbidden);
  CHECK(f.get("/other?token=" + token).result() == http::status::not_found);
}

TEST_CASE("station: a WebSocket from another Origin is refused") {
  Fixture f;
  CHECK_THROWS(f.page("http://evil.example"));
  CHECK_NOTHROW(f.page(f.origin()));
}

TEST_CASE("station: the first page controls, the second watches and cannot start, both can stop") {
  Fixture f;
  auto first = f.page(f.origin());
  const json hello1 = receive(*first, "hello");
  CHECK(hello1["control"] == true);
  CHECK(hello1["plugins"].size() == 2);
  auto second = f.page(f.origin());
  CHECK(receive(*second, "hello")["control"] == false);

  second->write(asio::buffer(std::string(R"({"type":"start"})")));
  CHECK(receive(*second, "error")["text"].get<std::string>().find("read-only") != std::string::npos);
  CHECK(!f.hub.take_commands().start);

  first->write(asio::buffer(std::string(R"({"type":"start"})")));
  second->write(asio::buffer(std::string(R"({"type":"stop"})")));
  // Both arrive (each on the server's thread); wait for them in the hub.
  Hub::Commands c;
  for (int i = 0; i < 200 && !(c.start && c.stop); ++i) {
    f.hub.wait_for_command(Hub::Clock::now() + std::chrono::milliseconds(50));
    const Hub::Commands got = f.hub.take_commands();
    c.start = c.start || got.start;
    c.stop = c.stop || got.stop;
  }
  CHECK(c.start);
  CHECK(c.stop);

  first->close(websocket::close_code::normal);
  CHECK(receive(*second, "role")["control"] == true);  // the watcher takes over
}

TEST_CASE("station: the controlling page chooses a controller by its plugin index; any other index or page is refused") {
  Fixture f;
  auto first = f.page(f.origin());
  receive(*first, "hello");
  auto second = f.page(f.origin());
  receive(*second, "hello");
  second->write(asio::buffer(std::string(R"({"type":"select_controller","index":1})")));
  CHECK(receive(*second, "error")["text"].get<std::string>().find("read-only") != std::string::npos);
  for (const char* bad : {R"({"type":"select_controller","index":0})", R"({"type":"select_controller","index":7})",
                          R"({"type":"select_controller","index":-1})", R"({"type":"select_controller"})"}) {
    first->write(asio::buffer(std::string(bad)));
    CHECK_MESSAGE(receive(*first, "error")["text"].get<std::string>().find("plugin index of one of the board's "
                                                                          "controllers") != std::string::npos, bad);
  }
  CHECK(!f.hub.take_commands().select_controller);
  first->write(asio::buffer(std::string(R"({"type":"select_controller","index":1})")));
  CHECK(f.next_command(&Hub::Commands::select_controller) == 1u);
}

TEST_CASE("station: the controlling page sets a free-running board's telemetry rate; a bad one or a lockstep board's is refused") {
  {
    Fixture lockstep;
    auto page = lockstep.page(lockstep.origin());
    receive(*page, "hello");
    page->write(asio::buffer(std::string(R"({"type":"configure_telemetry","every_ticks":2})")));
    CHECK(receive(*page, "error")["text"].get<std::string>().find("free-running") != std::string::npos);
  }
  BoardInfo remote = info();
  remote.link = "tcp 127.0.0.1:5760";
  Fixture f(remote);
  auto first = f.page(f.origin());
  CHECK(receive(*first, "hello")["link"] == "tcp 127.0.0.1:5760");
  auto second = f.page(f.origin());
  receive(*second, "hello");
  second->write(asio::buffer(std::string(R"({"type":"configure_telemetry","every_ticks":2})")));
  CHECK(receive(*second, "error")["text"].get<std::string>().find("read-only") != std::string::npos);
  for (const char* bad : {R"({"type":"configure_telemetry","every_ticks":0})",
                          R"({"type":"configure_telemetry","every_ticks":1001})",
                          R"({"type":"configure_telemetry","every_ticks":"2"})", R"({"type":"configure_telemetry"})"}) {
    first->write(asio::buffer(std::string(bad)));
    CHECK_MESSAGE(receive(*first, "error")["text"].get<std::string>().find("must be 1..1000") != std::string::npos, bad);
  }
  CHECK(!f.hub.take_commands().telemetry_every_ticks);
  first->write(asio::buffer(std::string(R"({"type":"configure_telemetry","every_ticks":6})")));
  CHECK(f.next_command(&Hub::Commands::telemetry_every_ticks) == 6u);
}

TEST_CASE("station: samples published by the flight arrive in the page's updates") {
  Fixture f;
  auto page = f.page(f.origin());
  receive(*page, "hello");
  for (int i = 0; i < 10; ++i) {
    const double row[2] = {i * 0.01, -1.0 - i};
    f.hub.publish(row);
  }
  std::size_t rows = 0;
  for (int i = 0; i < 100 && rows < 10; ++i) {
    const json u = receive(*page, "update");
    for (const json& r : u["rows"]) {
      CHECK(r[1].get<double>() == doctest::Approx(-1.0 - r[0].get<double>() * 100));
      ++rows;
    }
  }
  CHECK(rows == 10);
}

TEST_CASE("station: garbage and oversized messages from a page never reach the flight") {
  Fixture f;
  auto page = f.page(f.origin());
  receive(*page, "hello");
  page->write(asio::buffer(std::string("{not json")));
  CHECK(receive(*page, "error")["text"].get<std::string>().find("unknown message") != std::string::npos);
  page->write(asio::buffer(std::string(R"({"type":["stop"]})")));
  receive(*page, "error");
  CHECK(!f.hub.take_commands().stop);
  // Beyond max_page_message_bytes: the server closes that page, and serves the next.
  page->write(asio::buffer(std::string(Server::max_page_message_bytes + 1, 'x')));
  beast::flat_buffer buffer;
  beast::error_code ec;
  for (int i = 0; i < 1000 && !ec; ++i) page->read(buffer, ec), buffer.clear();
  CHECK(ec);
  CHECK(f.get("/?token=" + token).result() == http::status::ok);
}

TEST_CASE("station: a page that stops reading loses rows, counted, and never holds up the flight's publishing") {
  Fixture f;  // a ring of 64 rows
  auto page = f.page(f.origin());
  receive(*page, "hello");
  // The page reads nothing while the flight publishes far more than the ring holds: publish()
  // only copies into the ring, so this loop finishes whatever the page does.
  const int published = 20000;
  for (int i = 0; i < published; ++i) {
    const double row[2] = {i * 0.001, double(i)};
    f.hub.publish(row);
  }
  double newest = -1;
  uint64_t dropped = 0, received = 0;
  for (int i = 0; i < 1000 && newest < published - 1; ++i) {
    const json u = receive(*page, "update");
    dropped = u["status"]["link"]["points_dropped"].get<uint64_t>();
    for (const json& r : u["rows"]) newest = r[1].get<double>(), ++received;
  }
  CHECK(newest == published - 1);  // the page is back at the present
  CHECK(received <= 64);           // no more than the ring held
  CHECK(dropped == published - received);
}
