#include "firmware/uplink.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <optional>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include "common/error.hpp"
#include "core/link/messages.hpp"
#include "firmware/byte_stream.hpp"

namespace gnc::firmware {

namespace fs = std::filesystem;
namespace asio = boost::asio;
using boost::system::error_code;

namespace {

// Waits for `fd` to be readable; true when it is.
bool readable(int fd, std::chrono::milliseconds timeout) {
  pollfd p{fd, POLLIN, 0};
  int ready;
  do ready = ::poll(&p, 1, int(timeout.count()));
  while (ready < 0 && errno == EINTR);
  return ready > 0;
}

// A socket's send buffer holds a few hundred frames; a station that stops reading for longer
// than that loses frames, the board goes on.
class TcpUplink final : public Uplink {
 public:
  explicit TcpUplink(const std::string& host_port) : acceptor_(io_) {
    const HostPort hp = parse_host_port_allowing_zero(host_port);
    error_code ec;
    const asio::ip::address address = asio::ip::make_address(hp.host, ec);
    if (ec) throw Error(fmt::format("--tcp '{}': '{}' is not an IP address", host_port, hp.host));
    const asio::ip::tcp::endpoint endpoint(address, hp.port);
    acceptor_.open(endpoint.protocol(), ec);
    if (!ec) acceptor_.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) acceptor_.bind(endpoint, ec);
    if (!ec) acceptor_.listen(2, ec);
    if (!ec) acceptor_.non_blocking(true, ec);
    if (ec) throw Error(fmt::format("--tcp '{}': cannot listen: {}; choose another port", host_port, ec.message()));
    where_ = fmt::format("{}:{}", hp.host, acceptor_.local_endpoint().port());
  }

  std::size_t read(uint8_t* data, std::size_t capacity, std::chrono::milliseconds timeout) override {
    accept_waiting();
    if (!client_) {
      readable(acceptor_.native_handle(), timeout);
      accept_waiting();
      return 0;
    }
    if (!readable(client_->native_handle(), timeout)) return 0;
    error_code ec;
    const std::size_t n = client_->read_some(asio::buffer(data, capacity), ec);
    if (ec == asio::error::would_block) return 0;
    if (ec) client_.reset();  // gone: the next one may connect
    return ec ? 0 : n;
  }

  bool write(const uint8_t* data, std::size_t size) override {
    if (!client_) return false;
    error_code ec;
    // After a frame cut short, a delimiter first: the station's reader drops the broken frame
    // there instead of gluing it to this one (and losing both).
    if (broken_frame_) {
      const uint8_t delimiter = 0;
      if (client_->write_some(asio::buffer(&delimiter, 1), ec) != 1) return drop(ec);
      broken_frame_ = false;
    }
    // Non-blocking: the frame goes out whole, or what did not fit is lost.
    const std::size_t n = client_->write_some(asio::buffer(data, size), ec);
    if (n > 0 && n < size) broken_frame_ = true;
    return n == size || drop(ec);
  }

  std::string describe() const override { return where_; }
  bool connected() const override { return bool(client_); }

 private:
  bool drop(const error_code& ec) {
    if (ec && ec != asio::error::would_block) client_.reset();  // gone: the next one may connect
    return false;
  }

  static HostPort parse_host_port_allowing_zero(const std::string& text) {
    if (text.size() > 2 && text.ends_with(":0")) return {text.substr(0, text.size() - 2), 0};
    return parse_host_port(text, "--tcp");
  }

  void accept_waiting() {
    for (;;) {
      asio::ip::tcp::socket s(io_);
      error_code ec;
      acceptor_.accept(s, ec);
      if (ec) return;  // (would_block: none waiting)
      if (client_) {
        refuse(s);
        continue;
      }
      s.non_blocking(true, ec);
      s.set_option(asio::ip::tcp::no_delay(true), ec);
      keep_alive(s);  // a station whose host vanished frees the link within seconds
      client_.emplace(std::move(s));
      broken_frame_ = false;
    }
  }

  static void refuse(asio::ip::tcp::socket& s) {
    link::Text text;
    text.level = GNC_LOG_ERROR;
    std::snprintf(text.text, sizeof text.text, "this board's link is in use by another station");
    uint8_t wire[link::max_wire];
    const std::size_t n = link::encode(text, wire, sizeof wire);
    error_code ec;
    s.write_some(asio::buffer(wire, n), ec);
    s.close(ec);
  }

  asio::io_context io_;
  asio::ip::tcp::acceptor acceptor_;
  std::optional<asio::ip::tcp::socket> client_;
  bool broken_frame_ = false;
  std::string where_;
};

class PtyUplink final : public Uplink {
 public:
  explicit PtyUplink(const fs::path& link_path) : link_(link_path) {
    std::error_code ec;
    if (fs::exists(fs::symlink_status(link_path)) && !fs::is_symlink(fs::symlink_status(link_path)))
      throw Error(fmt::format("--pty '{}': the path exists and is not a link; choose another", link_path.string()));
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    const char* device = master_ >= 0 && ::grantpt(master_) == 0 && ::unlockpt(master_) == 0 ? ::ptsname(master_) : nullptr;
    if (!device) {
      const std::string why = std::strerror(errno);
      if (master_ >= 0) ::close(master_);
      throw Error(fmt::format("cannot create a pseudo-terminal: {}", why));
    }
    device_ = device;
    termios raw{};
    ::tcgetattr(master_, &raw);
    ::cfmakeraw(&raw);  // no echo, no line editing: the link's bytes pass as they are
    ::tcsetattr(master_, TCSANOW, &raw);
    fs::remove(link_path, ec);  // (a link: checked above)
    fs::create_symlink(device_, link_path, ec);
    if (ec) {
      ::close(master_);
      throw Error(fmt::format("--pty '{}': cannot create the link: {}", link_path.string(), ec.message()));
    }
  }
  ~PtyUplink() override {
    std::error_code ec;
    if (fs::read_symlink(link_, ec) == device_) fs::remove(link_, ec);
    ::close(master_);
  }

  std::size_t read(uint8_t* data, std::size_t capacity, std::chrono::milliseconds timeout) override {
    if (!readable(master_, timeout)) return 0;
    const ssize_t n = ::read(master_, data, capacity);
    if (n > 0) return std::size_t(n);
    // EIO: no one has the terminal open; poll says readable then, so wait here instead.
    if (n < 0 && errno == EIO && timeout.count() > 0) ::usleep(useconds_t(std::min<long>(timeout.count(), 20) * 1000));
    return 0;
  }

  bool write(const uint8_t* data, std::size_t size) override {
    // The terminal's buffer takes a few KB: beyond that (no reader), frames are dropped; after
    // one cut short, a delimiter first (as over TCP).
    if (broken_frame_) {
      const uint8_t delimiter = 0;
      if (::write(master_, &delimiter, 1) != 1) return false;
      broken_frame_ = false;
    }
    const ssize_t n = ::write(master_, data, size);
    if (n > 0 && n < ssize_t(size)) broken_frame_ = true;
    return n == ssize_t(size);
  }

  std::string describe() const override { return fmt::format("{} -> {}", link_.string(), device_.string()); }
  bool connected() const override { return true; }

 private:
  fs::path link_, device_;
  int master_ = -1;
  bool broken_frame_ = false;
};

}  // namespace

std::unique_ptr<Uplink> listen_tcp(const std::string& host_port) { return std::make_unique<TcpUplink>(host_port); }
std::unique_ptr<Uplink> open_pty(const fs::path& link_path) { return std::make_unique<PtyUplink>(link_path); }

}  // namespace gnc::firmware
