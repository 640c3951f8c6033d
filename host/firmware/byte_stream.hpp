// A board's link as a byte stream: the SITL program's or QEMU's pipes (process.hpp), a serial
// port (a real board, or a pty), or a TCP connection (a board bridged to the network).
// Everything read from it is untrusted: the link's framing and decoders check it.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include <boost/asio/ip/tcp.hpp>

#include "common/error.hpp"

namespace gnc::firmware {

// The other end went away (the process exited, the device vanished, the peer closed the
// connection): a station may reconnect; a lockstep flight cannot go on.
struct LinkClosed : Error {
  using Error::Error;
};

class ByteStream {
 public:
  virtual ~ByteStream() = default;
  // Sends everything or throws LinkClosed.
  virtual void write(const uint8_t* data, std::size_t size) = 0;
  // Waits up to `timeout` for bytes; returns how many were read, 0 on timeout. Throws
  // LinkClosed when the other end is gone.
  virtual std::size_t read(uint8_t* data, std::size_t capacity, std::chrono::milliseconds timeout) = 0;
  // What it is, for messages ("serial /dev/ttyACM0 at 115200 baud", "tcp 10.0.0.2:5760").
  virtual std::string describe() const = 0;
};

// Opens `device` at `baud` (8N1, no flow control) and holds an exclusive lock on it, so a
// second station on the same device is refused. Throws gnc::Error naming the device and what
// to do: it does not exist, no permission, in use, a baud the port refuses.
std::unique_ptr<ByteStream> open_serial(const std::string& device, uint32_t baud);

// Looks `host_port` up ("HOST:PORT", HOST a name or an address; [v6]:PORT) and connects, each
// within `timeout`. Throws gnc::Error when it is malformed; LinkClosed when the name does not
// resolve or nothing answers.
std::unique_ptr<ByteStream> connect_tcp(const std::string& host_port, std::chrono::milliseconds timeout);

// TCP keepalive probing after 2 s idle, every 1 s, 3 probes: a vanished peer ends the
// connection in about 5 s.
void keep_alive(boost::asio::ip::tcp::socket& socket);

// Splits "HOST:PORT" (and "[v6]:PORT"); throws gnc::Error naming `what` when malformed.
struct HostPort {
  std::string host;
  uint16_t port = 0;
};
HostPort parse_host_port(const std::string& text, const char* what);

}  // namespace gnc::firmware
