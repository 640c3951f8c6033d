#include "station/station_board.hpp"

#include <algorithm>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>

#include "common/error.hpp"
#include "core/link/messages.hpp"
#include "firmware/board_link.hpp"
#include "station/pacer.hpp"

namespace gnc::station {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

// As firmware/board_computer.cpp: a tick is answered at once unless the machine is stalled.
constexpr auto tick_timeout = 30s;
constexpr std::size_t kept_warnings = 20;  // of the board's warnings, for the run's summary
// How often a wait (a hold for start, pacing) looks at Ctrl-C, which cannot wake a condition
// variable from a signal handler.
constexpr auto interrupt_poll = 20ms;

const char* role_name(link::Role role) {
  switch (role) {
    case link::Role::guidance: return "guidance";
    case link::Role::navigation: return "navigation";
    case link::Role::controller: return "controller";
    case link::Role::recovery_controller: return "recovery_controller";
  }
  return "unknown";
}

const char* level_name(int level) {
  return level >= GNC_LOG_ERROR ? "error" : level >= GNC_LOG_WARNING ? "warning" : "info";
}

// The numbers of one sample row, in order (station.js and the tests name them so).
std::vector<Channel> sample_channels(const std::vector<Channel>& signals) {
  std::vector<Channel> c = {{"time_s", "s"}, {"tick", ""}, {"mode", ""}, {"state", ""}};
  const char* state[] = {"x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "p", "q", "r"};
  const char* unit[] = {"m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"};
  for (const char* group : {"truth", "estimate", "reference"})
    for (int i = 0; i < 12; ++i) c.push_back({fmt::format("{}.{}", group, state[i]), unit[i]});
  for (const char* w : {"command.thrust_N", "command.tau_phi_N_m", "command.tau_theta_N_m", "command.tau_psi_N_m"})
    c.push_back({w, std::string_view(w).ends_with("_N") ? "N" : "N m"});
  for (int i = 1; i <= 4; ++i) c.push_back({fmt::format("motor{}.thrust_N", i), "N"});
  for (int i = 1; i <= 4; ++i) c.push_back({fmt::format("motor{}.pulse_us", i), "us"});
  for (const Channel& s : signals) c.push_back({"signal." + s.name, s.unit});
  return c;
}

void put_state(double*& r, const gnc_state& s) {
  for (float v : s.pos_I_m) *r++ = v;
  for (float v : s.euler_rad) *r++ = v;
  for (float v : s.vel_I_m_s) *r++ = v;
  for (float v : s.omega_B_rad_s) *r++ = v;
}

class LinkStation final : public StationBoard {
 public:
  LinkStation(const scenario::Scenario& sc, const firmware::BuiltImage& image, const fs::path& logs,
              const FlightOptions& options, std::function<bool()> interrupted)
      : scenario_(sc),
        options_(options),
        interrupted_(std::move(interrupted)),
        pacer_(options.rate),
        feedback_truth_(sc.simulation.feedback == scenario::Feedback::truth),
        calibration_s_(run::flight_config(sc).calibration_s) {
    for (const scenario::PluginChoice* c : choices()) slots_.push_back({c->plugin->descriptor, nullptr, 0, false});
    last_message_.resize(slots_.size());
    link_ = std::make_unique<firmware::BoardLink>(
        image, logs,
        firmware::LinkHandlers{[this](const link::Text& text) { on_text(text); },
                               [this](const link::Ack& ack) { on_ack(ack); }});
    boot(image);
    if (options.controller_slot) {
      const auto chosen = std::find_if(hub_->info().plugins.begin(), hub_->info().plugins.end(), [&](const PluginEntry& p) {
        return p.slot == *options.controller_slot && (p.role == "controller" || p.role == "recovery_controller");
      });
      if (chosen == hub_->info().plugins.end())
        throw Error(fmt::format("--controller '{}': the image has no controller in that slot; its controllers are in "
                                "'controller'{}", *options.controller_slot,
                                scenario_.recovery_controller ? " and 'recovery_controller'" : ""));
      select_controller(chosen->index);
    }
  }

  Hub& hub() override { return *hub_; }
  StationEvents events() const override { return events_; }

  void stop_now(const std::string& source) override {
    if (events_.stop_acknowledged) return;
    begin_stop(source, last_tick_ + 1);
    // The flight is over: nothing else reads the link, so wait here (briefly) for the ack.
    try {
      const auto deadline = Clock::now() + 1s;
      while (!events_.stop_acknowledged && Clock::now() < deadline) link_->poll(50ms);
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

    link::SensorFrame frame;
    frame.tick = in.tick;
    frame.time_s = in.time_s;
    frame.sensors = *in.sensors;
    frame.has_truth = feedback_truth_ && in.time_s >= calibration_s_;
    if (frame.has_truth) frame.truth = *in.truth;
    if (!send(frame))
      throw Error(fmt::format("t = {:.4f} s: the simulated sensor readings or truth hold a NaN or a "
                              "value beyond what the link carries (firmware/core/link/"
                              "messages.hpp limits); the run was stopped", in.time_s));
    const link::MotorFrame& m = wait_for_motors(in.tick);
    out.mode = m.mode;
    out.estimate = m.estimate;
    out.reference = m.reference;
    out.command = m.command;
    for (int i = 0; i < 4; ++i) out.motor_thrust_N[i] = m.motor_thrust_N[i];
    out.saturated = m.saturated;
    for (std::size_t s = 0; s < signals_.values.size() && s < m.signal_count; ++s) signals_.values[s] = m.signals[s];
    last_state_ = m.state;
    last_tick_ = in.tick;
    publish(in, m);
    if (m.fault == flight::Fault::none) return {};
    const flight::PluginSlot* slot = m.fault_plugin < slots_.size() ? &slots_[m.fault_plugin] : nullptr;
    if (!slot) throw Error(fmt::format("the board reported a fault at tick {} without naming the plugin", in.tick));
    return {m.fault, slot};
  }

  std::string describe_fault(const flight::TickResult& fault) const override {
    const std::size_t i = std::size_t(fault.slot - slots_.data());
    const scenario::PluginChoice& c = *choices()[i];
    const std::string who = fmt::format("{} '{}' ({})", c.slot, c.plugin->descriptor->id, c.source.str());
    if (fault.fault == flight::Fault::non_finite)
      return fmt::format("{} produced NaN or Inf on the board; the run was stopped", who);
    return fmt::format("{} failed on the board: {}", who,
                       last_message_[i].empty() ? "it gave no reason" : last_message_[i]);
  }

  std::vector<std::string> warnings() const override { return warnings_; }
  const run::SignalTable& signals() const override { return signals_; }
  uint32_t estimated_fields() const override { return estimated_fields_; }
  // The station's own events go into the log as messages: the emergency stop and its tick.
  std::size_t message_count() const override { return station_messages_.size(); }
  std::vector<PluginMessage> messages() const override { return station_messages_; }

 private:
  std::vector<const scenario::PluginChoice*> choices() const {
    std::vector<const scenario::PluginChoice*> c = {&scenario_.guidance};
    for (const scenario::PluginChoice& n : scenario_.navigation) c.push_back(&n);
    c.push_back(&scenario_.controller);
    if (scenario_.recovery_controller) c.push_back(&*scenario_.recovery_controller);
    return c;
  }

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
    link_->send(link::SelectController{uint8_t(plugin)});
  }

  void send_start(uint32_t tick) {
    send(link::Start{});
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
    send(link::Stop{});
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
  template <class Message>
  bool send(const Message& m) {
    if constexpr (std::is_same_v<Message, link::SensorFrame>) {
      // What the board's decoder will say of it: a frame it would reject is never sent.
      uint8_t wire[link::max_wire];
      const std::size_t size = link::encode(m, wire, sizeof wire);
      link::FrameReader reader;
      bool got = false;
      for (std::size_t i = 0; i < size; ++i) got = reader.push(wire[i]);
      link::SensorFrame decoded;
      if (!got || !link::decode(reader.frame(), decoded)) return false;
    }
    link_->send(m);
    return true;
  }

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
    const std::string who = text.plugin < slots_.size()
                                ? fmt::format("{} '{}'", choices()[text.plugin]->slot, slots_[text.plugin].descriptor->id)
                                : std::string("board");
    if (text.level >= GNC_LOG_WARNING && warnings_.size() < kept_warnings)
      warnings_.push_back(fmt::format("{}: {}", who, text.text));
    if (text.plugin < last_message_.size() && text.level >= GNC_LOG_WARNING) last_message_[text.plugin] = text.text;
    text_to_hub(level_name(text.level), who, text.text);
  }

  void text_to_hub(std::string level, std::string who, std::string text) {
    if (hub_) hub_->add_text(std::move(level), std::move(who), std::move(text), last_time_s_);
    else early_texts_.push_back({0, std::move(level), std::move(who), std::move(text), 0});
  }

  void boot(const firmware::BuiltImage& image) {
    const firmware::BoardIdentity id = link_->boot(image, scenario_.file, slots_.size());
    estimated_fields_ = id.hello.estimated_fields;
    BoardInfo info;
    info.board = firmware::board_name(image.board);
    info.scenario = id.hello.scenario;
    info.image_id = id.hello.image_id;
    for (const link::PluginInfo& p : id.plugins) info.plugins.push_back({p.index, role_name(p.role), p.slot, p.id});
    signals_.names = id.signal_names;
    signals_.units = id.signal_units;
    signals_.values.assign(id.signal_names.size(), 0.0f);
    for (std::size_t s = 0; s < id.signal_names.size(); ++s) info.signals.push_back({id.signal_names[s], id.signal_units[s]});
    info.channels = sample_channels(info.signals);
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

  const link::MotorFrame& wait_for_motors(uint32_t tick) {
    for (;;) {
      const link::Frame& f = link_->next_frame(tick_timeout, "motor frame");
      if (f.type != link::Type::motors) {
        ++unexpected_;
        continue;
      }
      if (!link::decode(f, motors_))
        throw Error(fmt::format("the board's motor frame for tick {} was rejected: a NaN, an "
                                "infinity or a value beyond the link's limits "
                                "(firmware/core/link/messages.hpp); the run was stopped", tick));
      if (motors_.tick == tick) return motors_;
    }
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
    for (float v : signals_.values) *r++ = v;
    hub_->publish(row_.data());
    const firmware::LinkCounts counts = link_->counts();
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
  Pacer pacer_;
  bool feedback_truth_;
  float calibration_s_;
  std::unique_ptr<Hub> hub_;
  std::vector<flight::PluginSlot> slots_;
  std::vector<std::string> last_message_, warnings_;
  std::vector<TextMessage> early_texts_;
  run::SignalTable signals_;
  uint32_t estimated_fields_ = 0;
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
  link::MotorFrame motors_;
  std::unique_ptr<firmware::BoardLink> link_;  // last: its handlers use the members above
};

}  // namespace

std::unique_ptr<StationBoard> StationBoard::start(const scenario::Scenario& scenario,
                                                  const firmware::BuiltImage& image,
                                                  const fs::path& log_folder, const FlightOptions& options,
                                                  std::function<bool()> interrupted) {
  return std::make_unique<LinkStation>(scenario, image, log_folder, options, std::move(interrupted));
}

}  // namespace gnc::station
