#include "station/server.hpp"

#include <utility>  // before Boost 1.74's asio/awaitable.hpp, which needs std::exchange
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cmath>
#include <fmt/format.h>
#include <list>
#include <optional>
#include <thread>

#include "common/error.hpp"
#include "station/access.hpp"
#include "station/page.hpp"

namespace gnc::station {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;
using namespace std::chrono_literals;

namespace {

constexpr auto update_period = 50ms;
constexpr auto request_timeout = 30s;
// A new page sees the flight's last seconds at once (20 s at 119 Hz).
constexpr uint64_t history_rows = 2400;

// JSON text of anything the board said: invalid UTF-8 is replaced, never thrown.
std::string dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

class PageSession;

}  // namespace

struct Server::State {
  Hub& hub;
  Access access;
  std::string address;
  // Declared before the io_context: the sessions it destroys last still find it.
  std::list<std::weak_ptr<PageSession>> pages;  // in connection order: the first controls
  bool stopping = false;
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  uint16_t port = 0;
  std::thread thread;

  State(Hub& h, std::string t) : hub(h), access{std::move(t), {}} {}
  void accept();
  void opened(const std::shared_ptr<PageSession>& page);
  bool controls(const PageSession* page);
  void closed();
  void prune() {
    pages.remove_if([](const std::weak_ptr<PageSession>& p) { return p.expired(); });
  }
};

namespace {

class PageSession : public std::enable_shared_from_this<PageSession> {
 public:
  PageSession(tcp::socket socket, Server::State& server)
      : ws_(std::move(socket)), server_(server), timer_(ws_.get_executor()) {}

  void accept(http::request<http::string_body> request) {
    ws_.read_message_max(Server::max_page_message_bytes);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->opened();
    });
  }

  void promoted() {  // the controlling page left: this one controls now
    queue(dump({{"type", "role"}, {"control", true}}));
  }

  ~PageSession() { server_.closed(); }

 private:
  void opened() {
    const uint64_t next = server_.hub.samples(~uint64_t(0), 0, scratch_).next;
    next_sample_ = next > history_rows ? next - history_rows : 0;
    server_.opened(shared_from_this());
    json hello = server_.hub.hello_json();
    hello["control"] = server_.controls(this);
    queue(dump(hello));
    read();
    tick();
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close();
      self->on_message();
      self->read();
    });
  }

  // A page's message: {"type": "start"}, {"type": "stop"}, {"type": "select_controller",
  // "index": N} (a controller's plugin index, before flight) or {"type": "configure_telemetry",
  // "every_ticks": N} (a free-running board); anything else is answered with an error message,
  // never trusted further.
  void on_message() {
    const std::string text = beast::buffers_to_string(in_.data());
    in_.consume(in_.size());
    const json m = json::parse(text, nullptr, false);
    const std::string type = m.is_object() && m.contains("type") && m["type"].is_string() ? m["type"].get<std::string>() : "";
    if (type == "stop") {
      server_.hub.request_stop("page");
    } else if (type == "start") {
      if (server_.controls(this)) server_.hub.request_start();
      else queue(dump({{"type", "error"}, {"text", "this page is read-only: another page controls the flight"}}));
    } else if (type == "select_controller") {
      const bool has_index = m.contains("index") && m["index"].is_number_unsigned() && m["index"].get<uint64_t>() < 256;
      if (!server_.controls(this))
        queue(dump({{"type", "error"}, {"text", "this page is read-only: another page controls the flight"}}));
      else if (!has_index || !server_.hub.request_select_controller(m["index"].get<unsigned>()))
        queue(dump({{"type", "error"}, {"text", "select_controller: \"index\" must be the plugin index of one of "
                                                 "the board's controllers (its hello lists them)"}}));
    } else if (type == "configure_telemetry") {
      const bool has_every = m.contains("every_ticks") && m["every_ticks"].is_number_unsigned() &&
                             m["every_ticks"].get<uint64_t>() <= Hub::max_telemetry_every_ticks;
      if (!server_.controls(this))
        queue(dump({{"type", "error"}, {"text", "this page is read-only: another page controls the flight"}}));
      else if (!has_every || !server_.hub.request_telemetry(m["every_ticks"].get<uint32_t>()))
        queue(dump({{"type", "error"}, {"text", fmt::format("configure_telemetry: \"every_ticks\" must be 1..{}, and "
                                                            "the board free-running (a lockstep board sends every tick)",
                                                            Hub::max_telemetry_every_ticks)}}));
    } else {
      queue(dump({{"type", "error"}, {"text", "unknown message: the page sends {\"type\": \"start\"}, {\"type\": "
                                               "\"stop\"}, {\"type\": \"select_controller\", \"index\": N} or "
                                               "{\"type\": \"configure_telemetry\", \"every_ticks\": N}"}}));
    }
  }

  void tick() {
    timer_.expires_after(update_period);
    timer_.async_wait([self = shared_from_this()](beast::error_code ec) {
      if (ec || self->closed_) return;
      if (!self->writing_ && self->pending_.empty()) self->queue(self->update());
      self->tick();
    });
  }

  // The state, link health, new samples and new texts, as one message.
  std::string update() {
    scratch_.clear();
    const SampleRing::Read r = server_.hub.samples(next_sample_, Server::max_rows_per_message, scratch_);
    next_sample_ = r.next;
    dropped_ += r.dropped;
    const json status = server_.hub.status_json(rates_, dropped_);
    json texts = json::array();
    next_text_ = server_.hub.texts(next_text_, texts);
    std::string out = R"({"type":"update","status":)" + dump(status) + R"(,"texts":)" + dump(texts) + R"(,"rows":[)";
    const std::size_t width = server_.hub.info().channels.size();
    for (std::size_t i = 0; i < r.rows; ++i) {
      out += i ? ",[" : "[";
      for (std::size_t k = 0; k < width; ++k) {
        const double v = scratch_[i * width + k];
        if (k) out += ',';
        if (std::isfinite(v)) fmt::format_to(std::back_inserter(out), "{}", v);
        else out += "null";
      }
      out += ']';
    }
    out += "]}";
    return out;
  }

  void queue(std::string message) {
    // A page that sends without reading gets no more than a few replies queued.
    if (pending_.size() >= max_pending) return;
    pending_.push_back(std::move(message));
    if (!writing_) write();
  }

  void write() {
    if (pending_.empty() || closed_) return;
    writing_ = true;
    ws_.text(true);
    ws_.async_write(asio::buffer(pending_.front()), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (ec) return self->close();
      self->pending_.erase(self->pending_.begin());
      self->write();
    });
  }

  void close() {
    closed_ = true;
    timer_.cancel();
  }

  static constexpr std::size_t max_pending = 16;
  websocket::stream<beast::tcp_stream> ws_;
  Server::State& server_;
  asio::steady_timer timer_;
  beast::flat_buffer in_;
  std::vector<std::string> pending_;  // hello, role and error replies, then one update at a time
  bool writing_ = false, closed_ = false;
  uint64_t next_sample_ = 0, next_text_ = 0, dropped_ = 0;
  Hub::RateMemo rates_;
  std::vector<double> scratch_;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, Server::State& server) : stream_(std::move(socket)), server_(server) {}

  void run() {
    parser_.emplace();
    parser_->header_limit(Server::max_request_bytes);
    parser_->body_limit(1024);
    stream_.expires_after(request_timeout);
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (!ec) self->on_request();
    });
  }

 private:
  void on_request() {
    http::request<http::string_body> request = parser_->release();
    const std::string_view target(request.target().data(), request.target().size());
    const std::string_view host(request[http::field::host].data(), request[http::field::host].size());
    std::optional<std::string_view> origin;
    if (const auto o = request.find(http::field::origin); o != request.end())
      origin = std::string_view(o->value().data(), o->value().size());
    const bool upgrade = websocket::is_upgrade(request);
    const std::string refused = refusal(server_.access, target, host, origin, upgrade);
    if (!refused.empty()) return respond(http::status::forbidden, "text/plain; charset=utf-8", "403 forbidden: " + refused + "\n", host);
    const std::string_view path = path_of(target);
    if (upgrade && path == "/ws") {
      stream_.expires_never();
      std::make_shared<PageSession>(stream_.release_socket(), server_)->accept(std::move(request));
      return;
    }
    if (request.method() != http::verb::get)
      return respond(http::status::method_not_allowed, "text/plain; charset=utf-8", "405: the station serves GET only\n", host);
    if (path != "/")
      return respond(http::status::not_found, "text/plain; charset=utf-8", "404: the station serves / and /ws only\n", host);
    respond(http::status::ok, "text/html; charset=utf-8", page_html(), host);
  }

  void respond(http::status status, const char* type, std::string body, std::string_view host) {
    auto response = std::make_shared<http::response<http::string_body>>(status, 11);
    response->set(http::field::server, "gnclab station");
    response->set(http::field::content_type, type);
    response->set(http::field::cache_control, "no-store");
    // The token is in the URL: never hand it to another site; no framing (clickjacking of the
    // start button); nothing but the page's own inline script and its own WebSocket.
    response->set("Referrer-Policy", "no-referrer");
    response->set("X-Frame-Options", "DENY");
    response->set("X-Content-Type-Options", "nosniff");
    response->set("Content-Security-Policy",
                  fmt::format("default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
                              "img-src data: blob:; connect-src ws://{}; frame-ancestors 'none'",
                              host.substr(0, 200)));
    response->body() = std::move(body);
    response->keep_alive(false);
    response->prepare_payload();
    http::async_write(stream_, *response, [self = shared_from_this(), response](beast::error_code, std::size_t) {
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  beast::tcp_stream stream_;
  Server::State& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

}  // namespace

void Server::State::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) std::make_shared<HttpSession>(std::move(socket), *this)->run();
    accept();
  });
}

void Server::State::opened(const std::shared_ptr<PageSession>& page) {
  prune();
  pages.push_back(page);
}

bool Server::State::controls(const PageSession* page) {
  prune();
  return !pages.empty() && pages.front().lock().get() == page;
}

void Server::State::closed() {
  if (stopping) return;
  const bool controller_left = !pages.empty() && pages.front().expired();
  prune();
  if (controller_left && !pages.empty())
    if (auto next = pages.front().lock()) next->promoted();
}

void check_listen_address(const std::string& address) {
  beast::error_code ec;
  asio::ip::make_address(address, ec);
  if (ec)
    throw Error(fmt::format("--listen '{}' is not an IP address (e.g. 127.0.0.1, or 0.0.0.0 for "
                            "every interface)", address));
}

Server::Server(Hub& hub, const std::string& address, uint16_t port, std::string token)
    : state_(std::make_unique<State>(hub, std::move(token))) {
  check_listen_address(address);
  beast::error_code ec;
  const asio::ip::address ip = asio::ip::make_address(address, ec);
  const tcp::endpoint endpoint(ip, port);
  state_->acceptor.open(endpoint.protocol(), ec);
  if (!ec) state_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) state_->acceptor.bind(endpoint, ec);
  if (!ec) state_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw Error(fmt::format("cannot listen on {}:{}: {}; choose another port with --port N (or 0 "
                            "for a free one)", address, port, ec.message()));
  state_->port = state_->acceptor.local_endpoint().port();
  state_->address = ip.is_v6() ? fmt::format("[{}]", ip.to_string()) : ip.to_string();
  if (!ip.is_unspecified()) {
    state_->access.hosts.push_back(fmt::format("{}:{}", state_->address, state_->port));
    if (ip.is_loopback()) state_->access.hosts.push_back(fmt::format("localhost:{}", state_->port));
  }
  state_->accept();
  state_->thread = std::thread([s = state_.get()] { s->io.run(); });
}

Server::~Server() {
  state_->stopping = true;
  state_->io.stop();
  if (state_->thread.joinable()) state_->thread.join();
}

uint16_t Server::port() const { return state_->port; }

std::string Server::url() const {
  return fmt::format("http://{}:{}/?token={}", state_->address, state_->port, state_->access.token);
}

}  // namespace gnc::station
