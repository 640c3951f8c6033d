// The station's web server: HTTP for the page, a WebSocket for live data and commands
// (Boost.Beast over Boost.Asio), on one thread of its own. Every request and upgrade is checked
// against the run's token, the Host and the Origin (access.hpp) and refused with 403 otherwise.
// The first page connected controls (start); the others watch, read-only (any page may send the
// emergency stop: whoever sees trouble must be able to stop). Each page gets, every 50 ms, one
// message with the state, link health, the samples since its last message (at most a bounded
// batch: a slow page skips rows, counted, and never holds up the flight) and new board texts.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "station/hub.hpp"

namespace gnc::station {

// Throws gnc::Error unless `address` is an IP address to listen on (checked before a flight
// starts, so a typo costs no image build).
void check_listen_address(const std::string& address);

class Server {
 public:
  // Binds `address`:`port` (port 0: a free one) and starts serving on its own thread. Throws
  // gnc::Error when the address is not an IP address or cannot be bound.
  Server(Hub& hub, const std::string& address, uint16_t port, std::string token);
  ~Server();  // stops serving and joins the thread
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  uint16_t port() const;
  std::string url() const;  // http://ADDRESS:PORT/?token=TOKEN

  static constexpr std::size_t max_rows_per_message = 1000;
  static constexpr std::size_t max_request_bytes = 8192;  // header; requests carry no body
  static constexpr std::size_t max_page_message_bytes = 4096;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace gnc::station
