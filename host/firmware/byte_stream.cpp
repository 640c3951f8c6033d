#include "firmware/byte_stream.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/write.hpp>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fmt/format.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/file.h>
#include <sys/socket.h>

namespace gnc::firmware {

namespace asio = boost::asio;
using boost::system::error_code;

namespace {

// Runs one asynchronous operation on `io` for at most `timeout`; cancels it when it did not
// finish. `start(done)` starts it, its handler calls done(ec, n).
template <class Stream, class Start>
std::pair<error_code, std::size_t> run_with_timeout(asio::io_context& io, Stream& stream,
                                                    std::chrono::milliseconds timeout, Start&& start) {
  error_code result = asio::error::timed_out;
  std::size_t got = 0;
  bool finished = false;
  io.restart();
  start([&](const error_code& ec, std::size_t n) {
    finished = true;
    result = ec;
    got = n;
  });
  if (timeout.count() > 0) io.run_for(timeout);
  else io.poll();
  if (!finished) {
    stream.cancel();
    io.restart();
    io.run();  // the handler runs with operation_aborted (or its own result, if it raced)
    if (result == asio::error::operation_aborted) result = asio::error::timed_out;
  }
  return {result, got};
}

template <class Stream>
class AsioStream final : public ByteStream {
 public:
  AsioStream(std::unique_ptr<asio::io_context> io, Stream stream, std::string description)
      : io_(std::move(io)), stream_(std::move(stream)), description_(std::move(description)) {}

  void write(const uint8_t* data, std::size_t size) override {
    error_code ec;
    asio::write(stream_, asio::buffer(data, size), ec);
    if (ec) throw LinkClosed(fmt::format("{}: cannot send: {}", description_, ec.message()));
  }

  std::size_t read(uint8_t* data, std::size_t capacity, std::chrono::milliseconds timeout) override {
    const auto [ec, n] = run_with_timeout(*io_, stream_, timeout, [&](auto done) {
      stream_.async_read_some(asio::buffer(data, capacity), done);
    });
    if (ec == asio::error::timed_out) return n;
    if (ec) throw LinkClosed(fmt::format("{}: {}", description_, ec == asio::error::eof ? "closed by the other end" : ec.message()));
    return n;
  }

  std::string describe() const override { return description_; }

 private:
  std::unique_ptr<asio::io_context> io_;  // first: the stream is bound to it
  Stream stream_;
  std::string description_;
};

}  // namespace

void keep_alive(asio::ip::tcp::socket& socket) {
  // A peer whose host vanished (no FIN, no RST) is found within about 5 s instead of TCP's
  // default of two hours: the station then reconnects, the bridge takes the next station.
  error_code ec;
  socket.set_option(asio::socket_base::keep_alive(true), ec);
  const int fd = socket.native_handle();
  const int idle_s = 2, interval_s = 1, probes = 3;
  ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPIDLE, &idle_s, sizeof idle_s);
  ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPINTVL, &interval_s, sizeof interval_s);
  ::setsockopt(fd, IPPROTO_TCP, TCP_KEEPCNT, &probes, sizeof probes);
}

std::unique_ptr<ByteStream> open_serial(const std::string& device, uint32_t baud) {
  auto io = std::make_unique<asio::io_context>();
  asio::serial_port port(*io);
  error_code ec;
  port.open(device, ec);
  if (ec)
    throw Error(fmt::format("cannot open the serial device '{}': {}{}", device, ec.message(),
                            ec == boost::system::errc::permission_denied
                                ? " (add yourself to the 'dialout' group: sudo usermod -aG dialout $USER, then log in again)"
                                : ec == boost::system::errc::no_such_file_or_directory
                                      ? " (is the board plugged in? ls /dev/ttyACM* /dev/ttyUSB* lists the ports)"
                                      : ""));
  // Advisory, but every gnclab station takes it: two stations on one board would both command it.
  if (::flock(port.native_handle(), LOCK_EX | LOCK_NB) != 0)
    throw Error(fmt::format("the serial device '{}' is in use by another program (another gnclab station?): "
                            "close that one first{}", device,
                            errno == EWOULDBLOCK ? "" : fmt::format(" ({})", std::strerror(errno))));
  using base = asio::serial_port_base;
  port.set_option(base::baud_rate(baud), ec);
  if (ec) throw Error(fmt::format("the serial device '{}' refuses {} baud: {}; give a standard rate (115200)", device, baud, ec.message()));
  port.set_option(base::character_size(8), ec);
  if (!ec) port.set_option(base::parity(base::parity::none), ec);
  if (!ec) port.set_option(base::stop_bits(base::stop_bits::one), ec);
  if (!ec) port.set_option(base::flow_control(base::flow_control::none), ec);
  if (ec) throw Error(fmt::format("cannot set the serial device '{}' to 8N1: {}", device, ec.message()));
  return std::make_unique<AsioStream<asio::serial_port>>(std::move(io), std::move(port),
                                                          fmt::format("serial {} at {} baud", device, baud));
}

HostPort parse_host_port(const std::string& text, const char* what) {
  const std::size_t colon = text.rfind(':');
  HostPort hp;
  if (colon != std::string::npos && colon > 0) {
    hp.host = text.substr(0, colon);
    if (hp.host.size() > 2 && hp.host.front() == '[' && hp.host.back() == ']') hp.host = hp.host.substr(1, hp.host.size() - 2);
    const char* first = text.data() + colon + 1;
    const char* last = text.data() + text.size();
    unsigned port = 0;
    const auto [end, ec] = std::from_chars(first, last, port);
    if (ec == std::errc{} && end == last && first != last && port >= 1 && port <= 65535) {
      hp.port = uint16_t(port);
      return hp;
    }
  }
  throw Error(fmt::format("{} '{}': give HOST:PORT, e.g. 127.0.0.1:5760 (a port 1..65535)", what, text));
}

std::unique_ptr<ByteStream> connect_tcp(const std::string& host_port, std::chrono::milliseconds timeout) {
  const HostPort hp = parse_host_port(host_port, "--connect");
  auto io = std::make_unique<asio::io_context>();
  asio::ip::tcp::resolver resolver(*io);
  asio::ip::tcp::resolver::results_type endpoints;
  const auto [resolved, unused_size] = run_with_timeout(*io, resolver, timeout, [&](auto done) {
    resolver.async_resolve(hp.host, std::to_string(hp.port),
                           [&endpoints, done](const error_code& e, asio::ip::tcp::resolver::results_type r) {
                             endpoints = std::move(r);
                             done(e, 0);
                           });
  });
  // (Not the user's to fix by another command line: a name server away for a while, as the
  // network the board is on. Retried like a board that does not answer.)
  if (resolved)
    throw LinkClosed(fmt::format("tcp {}: cannot resolve '{}': {}", host_port, hp.host, resolved.message()));
  error_code ec;
  asio::ip::tcp::socket socket(*io);
  const auto [result, unused] = run_with_timeout(*io, socket, timeout, [&](auto done) {
    asio::async_connect(socket, endpoints, [done](const error_code& e, const asio::ip::tcp::endpoint&) { done(e, 0); });
  });
  if (result) throw LinkClosed(fmt::format("tcp {}: cannot connect: {}", host_port, result.message()));
  socket.set_option(asio::ip::tcp::no_delay(true), ec);  // a stop goes out at once
  keep_alive(socket);
  return std::make_unique<AsioStream<asio::ip::tcp::socket>>(std::move(io), std::move(socket), "tcp " + host_port);
}

}  // namespace gnc::firmware
