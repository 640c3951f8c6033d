// The ground's end of a bridged board (bridge.hpp), as a real board's UART looks to a ground
// station: a TCP listener that serves one station at a time, or a pseudo-terminal the station
// opens as a serial port. Never blocks the flight: reads take what is there, and what the
// ground does not take fast enough is dropped, as a UART's transmit buffer drops it.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

namespace gnc::firmware {

class Uplink {
 public:
  virtual ~Uplink() = default;
  // Waits up to `timeout` for bytes from the ground; 0 when none came (or no one is there).
  virtual std::size_t read(uint8_t* data, std::size_t capacity, std::chrono::milliseconds timeout) = 0;
  // Sends one whole frame; false when it was dropped (no one connected, or the ground is slow).
  virtual bool write(const uint8_t* data, std::size_t size) = 0;
  // Where a station connects ("127.0.0.1:5760", "/tmp/board -> /dev/pts/3").
  virtual std::string describe() const = 0;
  // Whether a station is connected now (a pty: unknown, true).
  virtual bool connected() const = 0;
};

// Listens on `host_port` ("ADDR:PORT"; port 0 picks a free one, describe() names it). A second
// station while one is connected gets a text frame saying why and is closed. Throws gnc::Error
// when it cannot listen.
std::unique_ptr<Uplink> listen_tcp(const std::string& host_port);

// Creates a pseudo-terminal in raw mode and makes `link_path` a symbolic link to its device
// (replacing a link, never another file). Throws gnc::Error when it cannot.
std::unique_ptr<Uplink> open_pty(const std::filesystem::path& link_path);

}  // namespace gnc::firmware
