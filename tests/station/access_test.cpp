// The station's access rule: the run's token on every request, a Host naming the station, and
// an Origin (always on a WebSocket) that is the station's own page.
#include <doctest/doctest.h>

#include "station/access.hpp"

using namespace gnc::station;

namespace {
const Access loopback{"0123456789abcdef0123456789abcdef", {"127.0.0.1:8080", "localhost:8080"}};
const std::string page = "/?token=0123456789abcdef0123456789abcdef";
const std::string ws = "/ws?token=0123456789abcdef0123456789abcdef";
}  // namespace

TEST_CASE("station: a token is 32 hex digits, another one each time") {
  const std::string a = random_token(), b = random_token();
  CHECK(a.size() == 32);
  CHECK(a.find_first_not_of("0123456789abcdef") == std::string::npos);
  CHECK(a != b);  // 2^-128 to fail
}

TEST_CASE("station: query values and paths of request targets") {
  CHECK(query_value("/ws?token=abc", "token") == "abc");
  CHECK(query_value("/?x=1&token=abc&y", "token") == "abc");
  CHECK(query_value("/?tokens=abc", "token") == std::nullopt);
  CHECK(query_value("/", "token") == std::nullopt);
  CHECK(query_value("/?token", "token") == "");
  CHECK(path_of("/ws?token=abc") == "/ws");
  CHECK(path_of("/") == "/");
}

TEST_CASE("station: the page with the right token and Host is served, without an Origin as browsers navigate") {
  CHECK(refusal(loopback, page, "127.0.0.1:8080", std::nullopt, false).empty());
  CHECK(refusal(loopback, page, "localhost:8080", std::nullopt, false).empty());
  CHECK(refusal(loopback, page, "127.0.0.1:8080", "http://127.0.0.1:8080", false).empty());
}

TEST_CASE("station: a missing or wrong token is refused, saying which") {
  CHECK(refusal(loopback, "/", "127.0.0.1:8080", std::nullopt, false).starts_with("no token"));
  CHECK(refusal(loopback, "/?token=0123456789abcdef0123456789abcdee", "127.0.0.1:8080", std::nullopt, false)
            .starts_with("wrong token"));
  CHECK(refusal(loopback, "/?token=0123", "127.0.0.1:8080", std::nullopt, false).starts_with("wrong token"));
}

TEST_CASE("station: another site's page is refused, even with the token") {
  CHECK(refusal(loopback, page, "127.0.0.1:8080", "http://evil.example", false).find("Origin") != std::string::npos);
  CHECK(refusal(loopback, ws, "127.0.0.1:8080", "http://evil.example", true).find("Origin") != std::string::npos);
  CHECK(refusal(loopback, ws, "127.0.0.1:8080", "null", true).find("Origin") != std::string::npos);
}

TEST_CASE("station: a WebSocket needs an Origin, the station's own") {
  CHECK(refusal(loopback, ws, "127.0.0.1:8080", "http://127.0.0.1:8080", true).empty());
  CHECK(refusal(loopback, ws, "127.0.0.1:8080", std::nullopt, true).find("without an Origin") != std::string::npos);
}

TEST_CASE("station: a Host that does not name the station is refused (DNS rebinding)") {
  CHECK(refusal(loopback, page, "attacker.example:8080", std::nullopt, false).find("Host") != std::string::npos);
  CHECK(refusal(loopback, page, "127.0.0.1:8081", std::nullopt, false).find("Host") != std::string::npos);
}

TEST_CASE("station: on a wildcard address any Host goes, but the Origin must still be the Host's") {
  const Access any{loopback.token, {}};
  CHECK(refusal(any, ws, "192.0.2.7:8080", "http://192.0.2.7:8080", true).empty());
  CHECK(!refusal(any, ws, "192.0.2.7:8080", "http://127.0.0.1:8080", true).empty());
}
