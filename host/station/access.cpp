#include "station/access.hpp"

#include <algorithm>
#include <cstdint>
#include <fmt/format.h>
#include <random>

namespace gnc::station {

std::string random_token() {
  std::random_device device;
  std::string token;
  for (int i = 0; i < 4; ++i) token += fmt::format("{:08x}", uint32_t(device()));
  return token;
}

std::string_view path_of(std::string_view target) { return target.substr(0, target.find('?')); }

std::optional<std::string_view> query_value(std::string_view target, std::string_view key) {
  const std::size_t question = target.find('?');
  if (question == std::string_view::npos) return std::nullopt;
  std::string_view query = target.substr(question + 1);
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const std::size_t eq = pair.find('=');
    if (pair.substr(0, eq) == key) return eq == std::string_view::npos ? std::string_view{} : pair.substr(eq + 1);
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

namespace {

// Compares without stopping at the first difference, so the time taken tells nothing about how
// much of a guess was right.
bool same_secret(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

}  // namespace

std::string refusal(const Access& access, std::string_view target, std::string_view host,
                    std::optional<std::string_view> origin, bool websocket) {
  if (!access.hosts.empty() &&
      std::find(access.hosts.begin(), access.hosts.end(), host) == access.hosts.end())
    return fmt::format("the Host header '{}' does not name this station; open the URL gnclab "
                       "station printed", host.substr(0, 100));
  const std::optional<std::string_view> token = query_value(target, "token");
  if (!token) return "no token: open the URL gnclab station printed (it ends with ?token=...)";
  if (!same_secret(*token, access.token))
    return "wrong token: open the URL this run of gnclab station printed (each run has its own)";
  if (websocket && !origin)
    return "a WebSocket without an Origin header: only the station's own page may connect";
  if (origin && *origin != fmt::format("http://{}", host))
    return fmt::format("the Origin '{}' is not this station's page: only the page gnclab station "
                       "serves may use it", origin->substr(0, 100));
  return {};
}

}  // namespace gnc::station
