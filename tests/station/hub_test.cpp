// The hub between the flight loop and the pages: commands reach the flight, texts are bounded,
// the status carries the link's health.
#include <doctest/doctest.h>

#include <thread>

#include "station/hub.hpp"

using namespace gnc::station;
using namespace std::chrono_literals;

namespace {
BoardInfo two_channels() {
  BoardInfo info;
  info.board = "sitl";
  info.scenario = "test";
  info.image_id = 0xabc;
  info.plugins = {{0, "guidance", "guidance", "gnclab.hold"}};
  info.channels = {{"time_s", "s"}, {"truth.z", "m"}};
  return info;
}
}  // namespace

TEST_CASE("station: a stop from a page reaches the flight loop once, with its source") {
  Hub hub(two_channels(), 16);
  hub.request_stop("page");
  hub.request_stop("Ctrl-C");  // the first source is kept
  const Hub::Commands c = hub.take_commands();
  CHECK(c.stop);
  CHECK(c.stop_source == "page");
  CHECK(!c.start);
  CHECK(!hub.take_commands().stop);
}

TEST_CASE("station: a waiting flight loop wakes for a command from another thread") {
  Hub hub(two_channels(), 16);
  std::thread page([&] { hub.request_start(); });
  // Generous: the wait returns on the command, long before this.
  CHECK(hub.wait_for_command(Hub::Clock::now() + 60s));
  page.join();
  CHECK(hub.take_commands().start);
}

TEST_CASE("station: the hello names the board's plugins and channels, the image id in hex") {
  const nlohmann::json h = Hub(two_channels(), 16).hello_json();
  CHECK(h["image_id"] == "00000abc");
  CHECK(h["plugins"][0]["id"] == "gnclab.hold");
  CHECK(h["channels"][1]["name"] == "truth.z");
  CHECK(h["start_at_tick"].is_null());
}

TEST_CASE("station: the hub keeps the latest texts only") {
  Hub hub(two_channels(), 16);
  for (std::size_t i = 0; i < Hub::kept_texts + 10; ++i) hub.add_text("info", "board", std::to_string(i), 0);
  nlohmann::json texts = nlohmann::json::array();
  CHECK(hub.texts(0, texts) == Hub::kept_texts + 10);
  CHECK(texts.size() == Hub::kept_texts);
  CHECK(texts[0]["text"] == "10");
}

TEST_CASE("station: the status counts frames per second between two calls") {
  Hub hub(two_channels(), 16);
  Hub::RateMemo memo;
  hub.status_json(memo, 0);
  hub.update([](LiveState&, LinkCounters& link) { link.frames = 1000; link.rejected = 3; });
  const nlohmann::json s = hub.status_json(memo, 7);
  CHECK(s["link"]["frames"] == 1000);
  CHECK(s["link"]["rejected"] == 3);
  CHECK(s["link"]["points_dropped"] == 7);
  CHECK(s["link"]["frames_per_s"].get<double>() > 0);
}
