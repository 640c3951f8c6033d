#include "station/remote_board.hpp"

#include <algorithm>
#include <cstdio>
#include <fmt/format.h>
#include <thread>

#include "common/error.hpp"
#include "core/link/messages.hpp"
#include "firmware/board_link.hpp"
#include "firmware/link_budget.hpp"
#include "station/board_view.hpp"
#include "station/link_watch.hpp"

namespace gnc::station {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// Restarts recorded apart, at most: a broken board whose ticks keep going back must not fill the
// disk with folders; its backward frames beyond this are counted as invalid.
constexpr std::size_t max_recordings = 100;
constexpr int max_frames_a_pass = 64;
constexpr auto configure_resend_interval = 500ms;

bool same_board(const firmware::BoardIdentity& a, const firmware::BoardIdentity& b) {
  if (a.hello.image_id != b.hello.image_id || a.plugins.size() != b.plugins.size() || a.signal_names != b.signal_names)
    return false;
  for (std::size_t i = 0; i < a.plugins.size(); ++i)
    if (std::string(a.plugins[i].id) != b.plugins[i].id || std::string(a.plugins[i].slot) != b.plugins[i].slot) return false;
  return true;
}

}  // namespace

struct RemoteBoard::State {
  RemoteOptions options;
  fs::path out;
  std::function<bool()> interrupted;
  std::unique_ptr<firmware::BoardLink> link;
  firmware::BoardIdentity identity;
  std::unique_ptr<Hub> hub;
  std::unique_ptr<firmware::TelemetryLog> recording;
  RemoteResult result;
  uint32_t every_ticks = 1;
  std::size_t frame_bytes = 0;
  LinkWatch watch{1s, 20};
  StopResend stop{stop_resend_interval};
  Clock::time_point stop_first_sent{}, start_sent_at{}, interrupted_at{};
  bool start_sent = false, scripted_start_done = false, have_tick = false;
  bool configure_acked = false;
  bool restart_possible = false;  // a hello came since the last frame: ticks going back are a restart
  Clock::time_point configure_sent_at{};
  uint32_t last_tick = 0;
  double last_time_s = 0;
  flight::FirmwareState last_state = flight::FirmwareState::boot;
  std::optional<unsigned> requested_controller;
  double round_trip_ms = -1;
  uint64_t acks = 0, invalid = 0;
  Clock::time_point next_connect{};
  firmware::LinkCounts closed;  // of the links closed so far
  link::Telemetry telemetry, incoming;  // the last frame recorded; the one being decoded
  std::vector<double> row;

  // ---- connecting ----
  // One attempt: open, identify. False (and no link) when the board is not there or silent;
  // throws gnc::Error for what retrying will not fix (another board, another protocol).
  bool try_connect(std::string& why) {
    try {
      auto l = std::make_unique<firmware::BoardLink>(
          options.open(), firmware::LinkHandlers{[this](const link::Text& t) { on_text(t); },
                                                 [this](const link::Ack& a) { on_ack(a); }});
      // A stop waiting for its ack goes out before anything else: not after the identify.
      if (stop.requested() && !stop.is_acknowledged()) {
        l->send(link::Stop{});
        stop_sent(Clock::now());
      }
      l->send(link::Identify{});
      firmware::BoardIdentity id = l->identity(identify_timeout);
      link = std::move(l);
      restart_possible = true;  // a hello: the board may have restarted meanwhile
      if (hub && !same_board(identity, id))
        throw Error(fmt::format("another board answered on the {}: image {} ({}) where the station began with image "
                                "{} ({}); start a new station for it", options.link, Hub::fmt_hex(id.hello.image_id),
                                printable(id.hello.scenario), Hub::fmt_hex(identity.hello.image_id),
                                printable(identity.hello.scenario)));
      identity = std::move(id);
      return true;
    } catch (const firmware::LinkClosed& e) {  // not there (yet): retried
      why = e.what();
    } catch (const firmware::LinkSilent& e) {  // there, but not answering (yet): retried
      why = e.what();
    }
    link.reset();
    return false;
  }

  // Sent again every configure_resend_interval until the board acknowledges it: a board whose
  // configuration was lost would otherwise never send a frame.
  // How often the board sends a telemetry frame, at its flight rate.
  Clock::duration frame_period() const {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(every_ticks / identity.hello.rate_hz));
  }

  void configure_telemetry() {
    uint64_t mask = 0;
    for (std::size_t s = 0; s < std::min<std::size_t>(identity.signal_names.size(), 64); ++s) mask |= uint64_t(1) << s;
    configure_acked = false;
    configure_sent_at = Clock::now();
    send(link::ConfigureTelemetry{uint16_t(every_ticks), mask});
  }

  void first_connection() {
    std::string why;
    bool said = false;
    while (!try_connect(why)) {
      if (interrupted()) throw Error(fmt::format("interrupted while waiting for the board on the {}", options.link));
      if (!said) {
        fmt::print("waiting for the board on the {} ({}); Ctrl-C gives up\n", options.link, why);
        std::fflush(stdout);
        said = true;
      }
      std::this_thread::sleep_for(reconnect_interval);
    }
    const double rate_hz = identity.hello.rate_hz;
    const uint32_t signals = uint32_t(identity.signal_names.size());
    frame_bytes = link::telemetry_max_wire(signals);
    const double line = options.link_bytes_per_s > 0 ? options.link_bytes_per_s : firmware::nano33ble_baud / 10.0;
    every_ticks = std::clamp<uint32_t>(options.telemetry_every_ticks
                                           ? *options.telemetry_every_ticks
                                           : firmware::telemetry_budget(uint32_t(std::min(line * 10, 4e9)), rate_hz,
                                                                        signals).every_ticks,
                                       1, Hub::max_telemetry_every_ticks);
    watch = LinkWatch(frame_period(), options.lost_after_frames);
    const std::optional<firmware::Board> kind = firmware::board_of(identity.hello.board);
    BoardInfo info = board_info(identity, kind ? firmware::board_name(*kind) : "unknown");
    info.link = options.link;
    info.link_bytes_per_s = line;
    info.flight_rate_hz = rate_hz;
    info.start_at_tick = options.start_at_tick;
    hub = std::make_unique<Hub>(std::move(info), options.sample_capacity);
    row.resize(hub->info().channels.size());
    hub->update([&](LiveState& live, LinkCounters&) {
      live.active_controller = identity.hello.active_controller;
      live.state = flight::state_name(identity.hello.state);
      live.link_state = "alive";
      live.lost_after_s = std::chrono::duration<double>(watch.lost_after()).count();
      live.telemetry_every_ticks = every_ticks;
      live.telemetry_frame_bytes = frame_bytes;
    });
    open_recording(out);
    watch.connected(Clock::now());  // no frame within lost_after of connecting is a lost link too
    configure_telemetry();
    if (options.controller_slot) select_controller(controller_index(hub->info(), *options.controller_slot));
  }

  void open_recording(const fs::path& folder) {
    std::error_code ec;
    fs::create_directories(folder, ec);
    recording = std::make_unique<firmware::TelemetryLog>(folder / "log.ulg", identity.hello, identity.hello.rate_hz,
                                                        every_ticks, identity.signal_names, identity.signal_units);
    result.recordings.push_back(folder / "log.ulg");
  }

  void finish_recording() {
    if (!recording) return;
    result.telemetry = recording->counts();
    recording->finish();
    recording.reset();
  }

  // The link closed: reopen it every reconnect_interval; the same board goes on.
  void reconnect(Clock::time_point now) {
    if (now < next_connect) return;
    next_connect = now + reconnect_interval;
    std::string why;
    if (!try_connect(why)) return;
    ++result.reconnects;
    watch.connected(now);
    configure_telemetry();
    if (requested_controller && !start_sent) select_controller(*requested_controller);
    hub->update([&](LiveState& live, LinkCounters&) {
      live.reconnects = result.reconnects;
      live.link_state = "alive";
    });
    text("info", "station", fmt::format("reconnected to the board on the {}", options.link));
  }

  void link_closed(const std::string& why) {
    if (!link) return;
    const firmware::LinkCounts c = link->counts();
    closed.frames += c.frames;
    closed.bytes += c.bytes;
    closed.rejected += c.rejected;
    link.reset();
    next_connect = Clock::now() + reconnect_interval;
    hub->update([](LiveState& live, LinkCounters&) { live.link_state = "lost"; });
    text("warning", "station", fmt::format("link closed: {}; reconnecting every {} ms", why, reconnect_interval.count()));
  }

  template <class Message>
  bool send(const Message& m) {
    if (!link) return false;
    try {
      link->send(m);
      return true;
    } catch (const firmware::LinkClosed& e) {
      link_closed(e.what());
      return false;
    }
  }

  // ---- commands ----
  // (Sent again on a reconnection before start.)
  void select_controller(unsigned plugin) {
    requested_controller = plugin;
    if (!send(link::SelectController{uint8_t(plugin)}))
      text("warning", "station", "the controller choice goes to the board when the link is back");
  }

  void send_start() {
    if (!send(link::Start{})) return text("warning", "station", "start not sent: the link is down");
    start_sent = true;
    start_sent_at = Clock::now();
    result.events.start_sent_before_tick = last_tick + 1;
    hub->update([&](LiveState& live, LinkCounters&) {
      live.started = true;
      live.start_sent_before_tick = last_tick + 1;
    });
  }

  void begin_stop(const std::string& source) {
    if (stop.requested()) return;
    stop.request();
    result.events.stop_source = source;
    result.events.stop_sent_before_tick = last_tick + 1;  // the board's latest tick we know of, + 1
    result.events.stop_sent_at_s = last_time_s;
    stop_first_sent = Clock::now();
    text("warning", "station", fmt::format("emergency stop ({}) sent after telemetry tick {}", source, last_tick));
  }

  void handle_commands(Clock::time_point now) {
    if (interrupted() && !stop.requested()) begin_stop("Ctrl-C");
    const Hub::Commands c = hub->take_commands();
    if (c.stop) begin_stop(c.stop_source);
    if (c.select_controller) {
      if (start_sent) text("warning", "station", "the controller is chosen before start only");
      else select_controller(*c.select_controller);
    }
    if (c.telemetry_every_ticks && *c.telemetry_every_ticks != every_ticks) {
      every_ticks = *c.telemetry_every_ticks;
      recording->set_every_ticks(every_ticks);
      watch.set_frame_period(frame_period());
      configure_telemetry();
      hub->update([&](LiveState& live, LinkCounters&) {
        live.telemetry_every_ticks = every_ticks;
        live.lost_after_s = std::chrono::duration<double>(watch.lost_after()).count();
      });
    }
    if (c.start && !start_sent && !stop.requested()) send_start();
    if (stop.due(now) && send(link::Stop{})) stop_sent(now);
    if (link && !configure_acked && now - configure_sent_at >= configure_resend_interval) configure_telemetry();
  }

  void stop_sent(Clock::time_point now) {
    stop.sent(now);
    result.events.stop_sends = stop.sends();
    if (!hub) return;
    hub->update([&](LiveState& live, LinkCounters&) {
      live.stop_requested = true;
      live.stop_source = result.events.stop_source;
      live.stop_sent_before_tick = result.events.stop_sent_before_tick;
      live.stop_sends = stop.sends();
    });
  }

  // ---- frames ----
  void on_ack(const link::Ack& ack) {
    ++acks;
    const bool accepted = ack.status == link::ack_status::accepted;
    // (An ack of a stop this station never sent, left in a line's buffer, acknowledges nothing.)
    if (ack.command == link::Type::stop && accepted && stop.sends() > 0 && !stop.is_acknowledged()) {
      stop.acknowledged();
      result.events.stop_acknowledged = true;
      result.events.stop_acknowledged_before_tick = last_tick + 1;
      round_trip_ms = std::chrono::duration<double, std::milli>(Clock::now() - stop_first_sent).count();
      if (hub) hub->update([](LiveState& live, LinkCounters&) { live.stop_acknowledged = true; });
    } else if (ack.command == link::Type::select_controller && accepted && requested_controller && hub) {
      const PluginEntry& p = hub->info().plugins.at(*requested_controller);
      result.events.controller_slot = p.slot;
      hub->update([&](LiveState& live, LinkCounters&) { live.active_controller = p.index; });
      text("info", "station", fmt::format("the board flies with {} '{}'", p.slot, p.id));
    } else if (ack.command == link::Type::configure_telemetry && accepted) {
      configure_acked = true;
    } else if (ack.command == link::Type::start && accepted && start_sent) {
      round_trip_ms = std::chrono::duration<double, std::milli>(Clock::now() - start_sent_at).count();
    } else if (!accepted) {
      text("warning", "station", fmt::format("the board refused command 0x{:02x} (status {})", unsigned(ack.command), ack.status));
    }
  }

  void on_text(const link::Text& t) {
    const std::string who = t.plugin < identity.plugins.size()
                                ? fmt::format("{} '{}'", identity.plugins[t.plugin].slot, identity.plugins[t.plugin].id)
                                : std::string("board");
    text(level_name(t.level), who, t.text);
    if (t.level >= GNC_LOG_WARNING && !hub) fmt::print(stderr, "gnclab: board: {}\n", printable(t.text));
  }

  void text(std::string level, std::string who, std::string message) {
    // The station's own news (link lost, back, reconnected, the stop) on the terminal too.
    if (who == "station") {
      fmt::print("station: {}\n", message);
      std::fflush(stdout);
    }
    if (hub) hub->add_text(std::move(level), std::move(who), std::move(message), last_time_s);
  }

  void on_frame(const link::Frame& f, Clock::time_point now) {
    if (f.type == link::Type::hello) return on_hello(f);
    if (f.type != link::Type::telemetry) {
      if (f.type != link::Type::plugin_info && f.type != link::Type::signal_info) ++invalid;
      return;
    }
    link::Telemetry& t = incoming;
    if (!link::decode(f, t)) {  // (into its own buffer: a frame that fails leaves the last one whole)
      ++invalid;
      return;
    }
    if (have_tick && t.tick < last_tick) {
      // A restart shows itself with a hello first (the board's boot, or the identify of a
      // reconnection); ticks going back without one are a broken frame, not a new flight.
      if (!restart_possible || result.recordings.size() >= max_recordings) {
        ++invalid;
        return;
      }
      finish_recording();
      open_recording(out / fmt::format("restart-{}", result.recordings.size() + 1));
      text("warning", "station", fmt::format("the board restarted (tick {} after {}): recording into {}", t.tick,
                                             last_tick, result.recordings.back().string()));
      // The page may start the new flight (unless this station sent the emergency stop); a
      // scripted start was for the first one.
      start_sent = false;
      scripted_start_done = true;
    }
    restart_possible = false;
    telemetry = t;
    const bool was_lost = watch.update(now) == LinkWatch::State::lost;
    watch.frame(now);
    if (was_lost) {
      hub->update([](LiveState& live, LinkCounters&) { live.link_state = "alive"; });
      text("info", "station", "link back");
    }
    have_tick = true;
    last_tick = telemetry.tick;
    last_time_s = double(telemetry.tick) / identity.hello.rate_hz;
    last_state = telemetry.state;
    recording->record(telemetry, link->frame_wire_bytes());
    telemetry_row(telemetry, identity.hello.rate_hz, identity.signal_names.size(), row.data());
    hub->publish(row.data());
    if (options.start_at_tick && !scripted_start_done && !start_sent && !stop.requested() &&
        telemetry.tick >= *options.start_at_tick && telemetry.state == flight::FirmwareState::waiting_for_start)
      send_start();
  }

  // A hello outside the identify: the board booted again on a link that stayed open (a UART
  // through an adapter does not close when the board resets), or another board answered.
  void on_hello(const link::Frame& f) {
    link::Hello hello;
    if (!link::decode(f, hello)) {
      ++invalid;
      return;
    }
    if (hello.image_id != identity.hello.image_id)
      throw Error(fmt::format("another board answered on the {}: image {} where the station began with image {}; "
                              "start a new station for it", options.link, Hub::fmt_hex(hello.image_id),
                              Hub::fmt_hex(identity.hello.image_id)));
    restart_possible = true;
    // A board boots with its telemetry off: configure it again (and the controller, before start).
    if (hello.state == flight::FirmwareState::boot || hello.state == flight::FirmwareState::calibrating) {
      configure_telemetry();
      if (requested_controller && !start_sent) select_controller(*requested_controller);
    }
  }

  void publish_status(Clock::time_point now) {
    const LinkWatch::State before = watch.update(now);
    const uint64_t losses = watch.losses();
    if (before == LinkWatch::State::lost && losses > result.link_losses) {
      result.link_losses = losses;
      text("warning", "station", fmt::format("link lost: no frame for {} telemetry periods ({:.2f} s)",
                                             watch.lost_after_frames(),
                                             std::chrono::duration<double>(watch.lost_after()).count()));
    }
    const firmware::LinkCounts counts = link ? link->counts() : firmware::LinkCounts{};
    const firmware::TelemetryCounts t = recording ? recording->counts() : firmware::TelemetryCounts{};
    hub->update([&](LiveState& live, LinkCounters& l) {
      live.tick = last_tick;
      live.time_s = last_time_s;
      live.mode = have_tick ? flight::mode_name(telemetry.mode) : live.mode;
      live.state = have_tick ? flight::state_name(last_state) : live.state;
      if (before == LinkWatch::State::lost) live.link_state = "lost";
      live.link_losses = losses;
      live.telemetry_missed = t.missed;
      l.frames = closed.frames + counts.frames;
      l.bytes = closed.bytes + counts.bytes;
      l.rejected = closed.rejected + counts.rejected;
      if (link && counts.frames) l.last_frame = counts.last_frame;
      l.invalid = invalid;
      l.acks = acks;
      l.last_ack_round_trip_ms = round_trip_ms;
    });
  }
};

RemoteBoard::RemoteBoard(RemoteOptions options, fs::path out, std::function<bool()> interrupted)
    : s_(std::make_unique<State>()) {
  s_->options = std::move(options);
  s_->out = std::move(out);
  s_->interrupted = std::move(interrupted);
  s_->first_connection();
}

RemoteBoard::~RemoteBoard() = default;

Hub& RemoteBoard::hub() { return *s_->hub; }

RemoteResult RemoteBoard::run() {
  State& s = *s_;
  try {
    loop();
  } catch (...) {
    s.finish_recording();  // what arrived stays a complete log
    throw;
  }
  s.publish_status(Clock::now());
  s.finish_recording();
  s.result.interrupted = s.interrupted();
  s.result.board_shut_down = s.have_tick && s.last_state == flight::FirmwareState::shutdown;
  s.result.link_losses = s.watch.losses();
  return s.result;
}

void RemoteBoard::loop() {
  State& s = *s_;
  Clock::time_point last_status{};
  for (;;) {
    const Clock::time_point now = Clock::now();
    s.handle_commands(now);
    if (s.interrupted()) {
      // Ends once the board's telemetry shows its motors off (shutdown), so the recording
      // holds it; or after 1 s without (a board that stopped talking).
      if (s.interrupted_at == Clock::time_point{}) s.interrupted_at = now;
      if ((s.stop.is_acknowledged() && s.last_state == flight::FirmwareState::shutdown) || now - s.interrupted_at > 1s)
        break;
    }
    if (s.options.exit_when_done && s.have_tick && s.last_state == flight::FirmwareState::shutdown &&
        (!s.stop.requested() || s.stop.is_acknowledged()))
      break;
    if (!s.link) {
      s.reconnect(now);
      if (!s.link) s.hub->wait_for_command(now + 20ms);
    } else {
      try {
        // Every frame waiting, then the page's commands again: a stop never waits behind a burst.
        // At most max_frames_a_pass, then the page's commands again: a stop never waits behind
        // a flood; a wait of 5 ms at most, for a stop from the page. (A command sent while
        // handling a frame may find the link closed: it is gone then.)
        for (int n = 0; n < max_frames_a_pass && s.link; ++n) {
          const link::Frame* f = s.link->poll(n == 0 ? 5ms : 0ms);
          if (!f) break;
          s.on_frame(*f, Clock::now());
        }
      } catch (const firmware::LinkClosed& e) {
        s.link_closed(e.what());
      }
    }
    if (now - last_status >= 50ms) {
      s.publish_status(now);
      last_status = now;
    }
  }
}

}  // namespace gnc::station
