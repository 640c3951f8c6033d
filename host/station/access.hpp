// Who may talk to the station. Any page open in the user's browser can reach a loopback port,
// so every HTTP request and WebSocket upgrade must carry the run's random token, and a request
// from a page (an Origin header) must come from the station's own page; the Host header must
// name the station itself (against DNS rebinding). Pure logic: no sockets.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace gnc::station {

// 128 random bits (std::random_device, the kernel's generator) as 32 lowercase hex digits.
std::string random_token();

// The value of `key` in the query of a request target ("/ws?token=abc" -> "abc"), undecoded;
// none when absent.
std::optional<std::string_view> query_value(std::string_view target, std::string_view key);
// The target without its query ("/ws?token=abc" -> "/ws").
std::string_view path_of(std::string_view target);

struct Access {
  std::string token;
  // The Host values that name the station, e.g. "127.0.0.1:8080", "localhost:8080"; empty:
  // any Host (a wildcard --listen address, where the name the client uses is not known).
  std::vector<std::string> hosts;
};

// Why a request is refused (one sentence for the 403 body), or empty when it is allowed.
// `origin`: the Origin header when present. A WebSocket upgrade must carry one (browsers always
// send it); it must be "http://" + the request's Host.
std::string refusal(const Access& access, std::string_view target, std::string_view host,
                    std::optional<std::string_view> origin, bool websocket);

}  // namespace gnc::station
