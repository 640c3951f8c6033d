#include "station/station_board.hpp"

#include <algorithm>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>

#include "common/error.hpp"
#include "core/link/messages.hpp"
#include "firmware/lockstep.hpp"
#include "firmware/pacer.hpp"
#include "station/board_view.hpp"

namespace gnc::station {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

constexpr std::size_t kept_warnings = 20;  // of the board's warnings, for the run's summary
// How often a wait (a hold for start, pacing) looks at Ctrl-C, which cannot wake a condition
// variable from a signal handler.
constexpr auto interrupt_poll = 20ms;

class LinkStation final : public StationBoard {
 public:
  LinkStation(const scenario::Scenario& sc, const firmware::BuiltImage& image, const fs::path& logs,
              const FlightOptions& options, std::function<bool()> interrupted)
      : scenario_(sc),
        options_(options),
        interrupted_(std::move(interrupted)),
        pacer_(options.rate),
        lockstep_(sc, image, logs,
                  {[this](const link::Text& text) { on_text(text); }, [this](const link::Ack& ack) { on_ack(ack); }}) {
    boot(image);
    if (options.controller_slot) select_controller(controller_index(hub_->info(), *options.controller_slot));
  }

  Hub& hub() override { return *hub_; }
  StationEvents events() const override { return events_; }

  void stop_now(const std::string& source) override {
    if (events_.stop_acknowledged) return;
    begin_stop(source, last_tick_ + 1);
    // The flight is over: nothing else reads the link, so wait here (briefly) for the ack.
    try {
      const auto deadline = Clock::now() + 1s;
      while (!events_.stop_acknowledged && Clock::now() < deadline) lockstep_.link().poll(50ms);
    } catch (const Error&) {
      // The board is gone: its motors are off with it.
    }
  }

  flight::TickResult step(const flight::TickInput& in, flight::TickOutput& out) override {
    handle_commands(in.tick);
    if (!options_.start_at_tick && !start_sent_ && !stop_requested_ &&
        last_state_ == flight::FirmwareState::waiting_for_start)
      hold_for_start(in);
    if (options_.start_at_tick && !start_sent_ && !stop_requested_ && in.tick >= *options_.start_at_tick)
      send_start(in.tick);
    pace(in);
    // Again before each later tick until the board acknowledges it (its ack comes back with the
    // tick's motor frame).
    if (stop_requested_ && !events_.stop_acknowledged && last_stop_send_tick_ != in.tick) send_stop(in.tick);

    // (Frames other than the motor frame between ticks: the board sends none unasked.)
    const flight::TickResult result = lockstep_.tick(in, out, [this](const link::Frame&) { ++unexpected_; });
    const link::MotorFrame& m = lockstep_.motors();
    last_state_ = m.state;
    last_tick_ = in.tick;
    publish(in, m);
    return result;
  }

  std::string describe_fault(const flight::TickResult& fault) const override {
    return lockstep_.describe_fault(fault);
  }

  std::vector<std::string> warnings() const override { return warnings_; }
  const run::SignalTable& signals() const override { return lockstep_.signals(); }
  uint32_t estimated_fields() const override { return lockstep_.identity().hello.estimated_fields; }
  // The station's own events go into the log as messages: the emergency stop and its tick.
  std::size_t message_count() const override { return station_messages_.size(); }
  std::vector<PluginMessage> messages() const override { return station_messages_; }

 private:
  // ---- commands ----
  void handle_commands(uint32_t tick) {
    if (interrupted_() && !stop_requested_) begin_stop("Ctrl-C", tick);
    if (!hub_) return;
    const Hub::Commands c = hub_->take_commands();
    if (c.stop) begin_stop(c.stop_source, tick);
    if (c.select_controller) {
      if (start_sent_) text_to_hub("warning", "station", "the controller is chosen before start only");
      else select_controller(*c.select_controller);
    }
    if (c.start && !start_sent_ && !stop_requested_) send_start(tick);
  }

  // The board acks it (or refuses: not a controller, already flying) with the next frames.
  void select_controller(unsigned plugin) {
    requested_controller_ = plugin;
    lockstep_.link().send(link::SelectController{uint8_t(plugin)});
  }

  void send_start(uint32_t tick) {
    lockstep_.link().send(link::Start{});
    start_sent_ = true;
    start_sent_at_ = Clock::now();
    events_.start_sent_before_tick = tick;
    hub_->update([&](LiveState& live, LinkCounters&) {
      live.started = true;
      live.start_sent_before_tick = tick;
    });
  }

  void begin_stop(const std::string& source, uint32_t tick) {
    if (stop_requested_) return;
    stop_requested_ = true;
    events_.stop_source = source;
    send_stop(tick);
    station_messages_.push_back({GNC_LOG_WARNING, float(last_time_s_), "station",
                                 fmt::format("emergency stop ({}) sent before flight tick {}", source, tick)});
  }

  void send_stop(uint32_t tick) {
    lockstep_.link().send(link::Stop{});
    last_stop_send_tick_ = tick;
    if (!events_.stop_sends++) {
      events_.stop_sent_before_tick = tick;
      events_.stop_sent_at_s = last_time_s_;
      stop_sent_at_ = Clock::now();
    }
    hub_->update([&](LiveState& live, LinkCounters&) {
      live.stop_requested = true;
      live.stop_source = events_.stop_source;
      live.stop_sent_before_tick = events_.stop_sent_before_tick;
      live.stop_sends = events_.stop_sends;
    });
  }

  // Lockstep: simulated time stands still until start (or stop, or Ctrl-C).
  void hold_for_start(const flight::TickInput& in) {
    hub_->update([](LiveState& live, LinkCounters&) { live.held = true; });
    // On the terminal too: the one who started the station sees why nothing moves.
    fmt::print("calibrated at t = {:.2f} s (tick {}): holding for start on the page\n", in.time_s, in.tick);
    std::fflush(stdout);
    while (!start_sent_ && !stop_requested_) {
      hub_->wait_for_command(Clock::now() + interrupt_poll);
      handle_commands(in.tick);
    }
    hub_->update([](LiveState& live, LinkCounters&) { live.held = false; });
    pacer_.resume(in.time_s, Clock::now());
  }

  // Waits until the tick is due on the wall clock; a stop pressed meanwhile goes out at once.
  // After an acknowledged stop the flight's rest runs unpaced: the recording completes at once.
  void pace(const flight::TickInput& in) {
    if (events_.stop_acknowledged) return;
    const Clock::time_point due = pacer_.due(in.time_s, Clock::now());
    while (Clock::now() < due && !stop_requested_) {
      hub_->wait_for_command(std::min(due, Clock::now() + interrupt_poll));
      handle_commands(in.tick);
    }
  }

  // ---- link ----
  void on_ack(const link::Ack& ack) {
    ++acks_;
    const bool accepted = ack.status == link::ack_status::accepted;
    if (ack.command == link::Type::stop && accepted && !events_.stop_acknowledged) {
      events_.stop_acknowledged = true;
      events_.stop_acknowledged_before_tick = last_tick_ + 1;
      round_trip_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - stop_sent_at_).count();
      if (hub_) hub_->update([](LiveState& live, LinkCounters&) { live.stop_acknowledged = true; });
    } else if (ack.command == link::Type::select_controller && accepted && requested_controller_) {
      const PluginEntry& p = hub_->info().plugins.at(*requested_controller_);
      events_.controller_slot = p.slot;
      hub_->update([&](LiveState& live, LinkCounters&) { live.active_controller = p.index; });
      text_to_hub("info", "station", fmt::format("the board flies with {} '{}'", p.slot, p.id));
      station_messages_.push_back({GNC_LOG_INFO, float(last_time_s_), "station",
                                   fmt::format("controller {} '{}' selected before flight", p.slot, p.id)});
    } else if (ack.command == link::Type::start && accepted) {
      round_trip_ms_ = std::chrono::duration<double, std::milli>(Clock::now() - start_sent_at_).count();
    } else if (!accepted) {
      text_to_hub("warning", "station",
                  fmt::format("the board refused command 0x{:02x} (status {})", unsigned(ack.command), ack.status));
    }
  }

  void on_text(const link::Text& text) {
    const std::string who =
        text.plugin < lockstep_.choices().size() ? lockstep_.plugin_name(text.plugin) : std::string("board");
    if (text.level >= GNC_LOG_WARNING && warnings_.size() < kept_warnings)
      warnings_.push_back(fmt::format("{}: {}", who, text.text));
    text_to_hub(level_name(text.level), who, text.text);
  }

  void text_to_hub(std::string level, std::string who, std::string text) {
    if (hub_) hub_->add_text(std::move(level), std::move(who), std::move(text), last_time_s_);
    else early_texts_.push_back({0, std::move(level), std::move(who), std::move(text), 0});
  }

  void boot(const firmware::BuiltImage& image) {
    const firmware::BoardIdentity& id = lockstep_.boot(image);
    BoardInfo info = board_info(id, firmware::board_name(image.board));
    info.rate = options_.rate;
    info.duration_s = scenario_.simulation.duration_s;
    info.flight_rate_hz = scenario_.flight.rate_hz;
    info.start_at_tick = options_.start_at_tick;
    hub_ = std::make_unique<Hub>(std::move(info), options_.sample_capacity);
    hub_->update([&](LiveState& live, LinkCounters&) { live.active_controller = id.hello.active_controller; });
    for (TextMessage& t : early_texts_) hub_->add_text(t.level, t.who, t.text, 0);
    early_texts_.clear();
    row_.resize(hub_->info().channels.size());
  }

  void publish(const flight::TickInput& in, const link::MotorFrame& m) {
    last_time_s_ = in.time_s;
    double* r = row_.data();
    *r++ = in.time_s;
    *r++ = in.tick;
    *r++ = double(int(m.mode));
    *r++ = double(int(m.state));
    put_state(r, *in.truth);
    put_state(r, m.estimate);
    put_state(r, m.reference);
    *r++ = m.command.thrust_N;
    for (float v : m.command.moment_B_N_m) *r++ = v;
    for (float v : m.motor_thrust_N) *r++ = v;
    for (uint16_t v : m.pulse_us) *r++ = v;
    for (float v : lockstep_.signals().values) *r++ = v;
    hub_->publish(row_.data());
    const firmware::LinkCounts counts = lockstep_.link().counts();
    const uint64_t late = pacer_.late();
    hub_->update([&](LiveState& live, LinkCounters& link) {
      live.tick = in.tick;
      live.time_s = in.time_s;
      live.mode = flight::mode_name(m.mode);
      live.state = flight::state_name(m.state);
      live.pacing_late = late;
      link.frames = counts.frames;
      link.bytes = counts.bytes;
      link.rejected = counts.rejected;
      link.invalid = unexpected_;
      link.acks = acks_;
      link.last_ack_round_trip_ms = round_trip_ms_;
      link.last_frame = counts.last_frame;
    });
  }

  const scenario::Scenario& scenario_;
  const FlightOptions options_;
  std::function<bool()> interrupted_;
  firmware::Pacer pacer_;
  std::unique_ptr<Hub> hub_;
  std::vector<std::string> warnings_;
  std::vector<TextMessage> early_texts_;
  std::vector<PluginMessage> station_messages_;
  StationEvents events_;
  bool start_sent_ = false, stop_requested_ = false;
  std::optional<uint32_t> last_stop_send_tick_;
  Clock::time_point start_sent_at_{}, stop_sent_at_{};
  double round_trip_ms_ = -1;
  flight::FirmwareState last_state_ = flight::FirmwareState::boot;
  uint32_t last_tick_ = 0;
  double last_time_s_ = 0;
  std::vector<double> row_;
  std::optional<unsigned> requested_controller_;
  uint64_t unexpected_ = 0, acks_ = 0;  // frames that are not motor frames (or do not decode); acks
  firmware::Lockstep lockstep_;  // last: its handlers use the members above
};

}  // namespace

std::unique_ptr<StationBoard> StationBoard::start(const scenario::Scenario& scenario,
                                                  const firmware::BuiltImage& image,
                                                  const fs::path& log_folder, const FlightOptions& options,
                                                  std::function<bool()> interrupted) {
  return std::make_unique<LinkStation>(scenario, image, log_folder, options, std::move(interrupted));
}

}  // namespace gnc::station
