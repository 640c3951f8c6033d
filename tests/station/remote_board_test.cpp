// The station's loop for a board that flies on its own, against a scripted board behind an
// in-memory link: what the board says and leaves unsaid decides what the station records and
// reports (a restart told by a hello, ticks going back without one, a stale ack, a lost
// configuration), each case in well under two seconds of wall time.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "core/link/messages.hpp"
#include "scratch.hpp"
#include "station/remote_board.hpp"

using namespace gnc;
using namespace std::chrono_literals;

namespace {

// What the scripted board does; shared by every connection the station opens.
struct Script {
  std::vector<uint32_t> ticks;                    // the telemetry it sends once configured, in order
  std::map<std::size_t, std::string> before;      // before ticks[i]: "hello" (it rebooted), "stale_stop_ack"
  bool acks_stop = true;
  bool ignores_first_configure = false;
  // what happened
  std::mutex mutex;
  std::size_t next = 0;
  int configures = 0, stops = 0, identifies = 0;
  bool done() {
    std::lock_guard lock(mutex);
    return next >= ticks.size();
  }
};

class ScriptedBoard final : public firmware::ByteStream {
 public:
  explicit ScriptedBoard(std::shared_ptr<Script> script) : s_(std::move(script)) {}

  void write(const uint8_t* data, std::size_t size) override {
    std::lock_guard lock(s_->mutex);
    for (std::size_t i = 0; i < size; ++i)
      if (reader_.push(data[i])) command(reader_.frame());
  }

  std::size_t read(uint8_t* data, std::size_t capacity, std::chrono::milliseconds) override {
    std::unique_lock lock(s_->mutex);
    if (out_.empty() && configured_ && s_->next < s_->ticks.size()) next_frame();
    if (out_.empty()) {
      lock.unlock();
      std::this_thread::sleep_for(1ms);
      return 0;
    }
    const std::size_t n = std::min(capacity, out_.size());
    std::copy_n(out_.begin(), n, data);
    out_.erase(out_.begin(), out_.begin() + long(n));
    return n;
  }
  std::string describe() const override { return "scripted board"; }

 private:
  template <class M>
  void send(const M& m) {
    uint8_t wire[link::max_wire];
    const std::size_t n = link::encode(m, wire, sizeof wire);
    out_.insert(out_.end(), wire, wire + n);
  }

  void identity(flight::FirmwareState state) {
    link::Hello hello;
    hello.board = uint8_t(link::BoardId::nano33ble);
    hello.state = state;
    hello.image_id = 0x5c0ffee5;
    hello.plugin_count = 1;
    hello.signal_count = 1;
    hello.rate_hz = 100;
    std::strcpy(hello.scenario, "scripted");
    send(hello);
    link::PluginInfo plugin;
    plugin.role = link::Role::controller;
    std::strcpy(plugin.slot, "controller");
    std::strcpy(plugin.id, "test.pd");
    send(plugin);
    link::SignalInfo signal;
    std::strcpy(signal.name, "controller.e_z");
    std::strcpy(signal.unit, "m");
    send(signal);
  }

  void command(const link::Frame& f) {
    switch (f.type) {
      case link::Type::identify:
        ++s_->identifies;
        identity(state_);
        return send(link::Ack{f.type, link::ack_status::accepted});
      case link::Type::configure_telemetry:
        if (s_->ignores_first_configure && ++s_->configures == 1) return;  // lost on the line
        if (!s_->ignores_first_configure) ++s_->configures;
        configured_ = true;
        return send(link::Ack{f.type, link::ack_status::accepted});
      case link::Type::stop:
        ++s_->stops;
        if (!s_->acks_stop) return;
        state_ = flight::FirmwareState::shutdown;
        send(link::Ack{f.type, link::ack_status::accepted});
        return telemetry(last_tick_ + 1);  // the motors off, reported
      default:
        return send(link::Ack{f.type, link::ack_status::accepted});
    }
  }

  void next_frame() {
    const std::size_t i = s_->next++;
    if (auto e = s_->before.find(i); e != s_->before.end()) {
      if (e->second == "hello") identity(flight::FirmwareState::boot);
      if (e->second == "stale_stop_ack") send(link::Ack{link::Type::stop, link::ack_status::accepted});
    }
    telemetry(s_->ticks[i]);
  }

  void telemetry(uint32_t tick) {
    link::Telemetry t;
    t.tick = tick;
    t.time_s = float(tick) / 100.0f;
    t.state = state_;
    t.signal_mask = 1;
    t.signals[0] = float(tick);
    last_tick_ = tick;
    send(t);
  }

  std::shared_ptr<Script> s_;
  link::FrameReader reader_;
  std::deque<uint8_t> out_;
  bool configured_ = false;
  flight::FirmwareState state_ = flight::FirmwareState::flying;
  uint32_t last_tick_ = 0;
};

struct Flight {
  station::RemoteResult result;
  station::LinkCounters link;
};

// The station over the scripted board until it sent every frame; then Ctrl-C.
Flight fly(const std::shared_ptr<Script>& script, const std::string& name) {
  station::RemoteOptions options;
  options.open = [script] { return std::make_unique<ScriptedBoard>(script); };
  options.link = "scripted";
  options.telemetry_every_ticks = 1;
  station::RemoteBoard board(options, test::scratch_folder() / name, [script] { return script->done(); });
  Flight f;
  f.result = board.run();
  f.link = board.hub().link_counters();
  return f;
}

std::vector<uint32_t> ticks(uint32_t from, uint32_t to) {
  std::vector<uint32_t> t;
  for (uint32_t k = from; k < to; ++k) t.push_back(k);
  return t;
}

}  // namespace

TEST_CASE("station: ticks going back after a hello are a restart, recorded apart; without one, a broken frame") {
  auto script = std::make_shared<Script>();
  script->ticks = ticks(100, 130);
  for (uint32_t k : ticks(110, 120)) script->ticks.push_back(k);  // back, no hello: dropped
  script->before[script->ticks.size()] = "hello";                 // the board reboots
  for (uint32_t k : ticks(0, 30)) script->ticks.push_back(k);
  const Flight f = fly(script, "restart");
  REQUIRE(f.result.recordings.size() == 2);
  CHECK(f.result.recordings[1].parent_path().filename() == "restart-2");
  CHECK(f.link.invalid == 10);  // the ten frames going back without a hello
  CHECK(f.result.telemetry.frames == 31);  // the second recording: 30 frames and the shutdown's
  CHECK(f.result.telemetry.missed == 0);
  CHECK(f.result.events.stop_acknowledged);
  CHECK(f.result.board_shut_down);
}

TEST_CASE("station: an ack of a stop never sent acknowledges nothing; the stop goes again until one comes") {
  auto script = std::make_shared<Script>();
  script->ticks = ticks(0, 20);
  script->before[0] = "stale_stop_ack";  // left in the line's buffer by an earlier station
  script->acks_stop = false;
  const Flight f = fly(script, "stale");
  CHECK(!f.result.events.stop_acknowledged);  // reported as such, not as a stop that worked
  CHECK(f.result.events.stop_sends >= 5);     // every 100 ms for the second the station waits
  CHECK(script->stops == int(f.result.events.stop_sends));
}

TEST_CASE("station: a telemetry configuration lost on the line is sent again until the board acks it") {
  auto script = std::make_shared<Script>();
  script->ticks = ticks(0, 20);
  script->ignores_first_configure = true;
  const Flight f = fly(script, "configure");
  CHECK(script->configures == 2);
  CHECK(f.result.recordings.size() == 1);
  CHECK(f.result.telemetry.frames == 21);
  CHECK(f.result.link_losses == 1);  // the link opened, but no frame for 20 periods: lost, then alive
}
