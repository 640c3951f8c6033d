#include "firmware/board_computer.hpp"

#include <chrono>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <unistd.h>
#include <vector>

#include "common/error.hpp"
#include "core/link/messages.hpp"
#include "firmware/link_budget.hpp"
#include "firmware/board_link.hpp"

namespace gnc::firmware {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

constexpr auto tick_timeout = 30s;

// A board may send a message on every tick (a plugin warning at each step, 119 a second): the
// host keeps the first `kept_messages` of each plugin, and of the board's own notes, and counts
// the rest, so a flood costs memory and output in proportion to this, not to the flight.
constexpr std::size_t kept_messages = 20;

struct Messages {
  std::vector<std::string> kept;
  uint64_t dropped = 0;
  void add(const char* text) {
    if (kept.size() < kept_messages) kept.emplace_back(text);
    else ++dropped;
  }
  // The kept messages, then one line counting the others.
  std::vector<std::string> lines() const {
    std::vector<std::string> out = kept;
    if (dropped)
      out.push_back(fmt::format("{} more messages not shown (only the first {} are kept)", dropped,
                                kept_messages));
    return out;
  }
};

class LinkComputer final : public BoardComputer {
 public:
  LinkComputer(const scenario::Scenario& sc, const BuiltImage& image, const fs::path& logs,
               const BoardOptions& options)
      : scenario_(sc),
        feedback_truth_(sc.simulation.feedback == scenario::Feedback::truth),
        calibration_s_(run::flight_config(sc).calibration_s),
        link_(image, logs, {[this](const link::Text& text) { on_text(text); }, {}}) {
    for (const scenario::PluginChoice* c : choices()) slots_.push_back({c->plugin->descriptor, nullptr, 0, false});
    messages_.resize(slots_.size());
    last_message_.resize(slots_.size());
    const BoardIdentity id = link_.boot(image, sc.file, slots_.size());
    hello_ = id.hello;
    estimated_fields_ = id.hello.estimated_fields;
    signals_.names = id.signal_names;
    signals_.units = id.signal_units;
    signals_.values.assign(id.signal_names.size(), 0.0f);
    if (options.telemetry_every_ticks || options.telemetry_within_budget) start_telemetry(options, logs);
    link_.send(link::Start{});
  }

  ~LinkComputer() override {
    if (progress_shown_) std::fputs("\n", stderr);
  }

  flight::TickResult step(const flight::TickInput& in, flight::TickOutput& out) override {
    show_progress(in.time_s);
    link::SensorFrame frame;
    frame.tick = in.tick;
    frame.time_s = in.time_s;
    frame.sensors = *in.sensors;
    // The truth only once it can be used (from the end of calibration): a processor-in-the-loop
    // link spends most of its time on bytes from the host.
    frame.has_truth = feedback_truth_ && in.time_s >= calibration_s_;
    if (frame.has_truth) frame.truth = *in.truth;
    if (!link_accepts(frame))
      throw Error(fmt::format("t = {:.4f} s: the simulated sensor readings or truth hold a NaN or a "
                              "value beyond what the link carries (firmware/core/link/"
                              "messages.hpp limits); the board would take the tick as a missed "
                              "sample, so the run was stopped", in.time_s));
    link_.send(frame);
    const link::MotorFrame& m = wait_for_motors(in.tick);
    out.mode = m.mode;
    out.estimate = m.estimate;
    out.reference = m.reference;
    out.command = m.command;
    for (int i = 0; i < 4; ++i) out.motor_thrust_N[i] = m.motor_thrust_N[i];
    out.saturated = m.saturated;
    for (std::size_t s = 0; s < signals_.values.size() && s < m.signal_count; ++s)
      signals_.values[s] = m.signals[s];
    if (m.mode == flight::Mode::flying || m.mode == flight::Mode::recovery) {
      cost_.mean_instructions += (double(m.step_instructions) - cost_.mean_instructions) /
                                 double(++cost_.ticks);
      cost_.max_instructions = std::max(cost_.max_instructions, m.step_instructions);
    }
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

  std::vector<std::string> warnings() const override {
    std::vector<std::string> out;
    const std::vector<const scenario::PluginChoice*> c = choices();
    for (std::size_t i = 0; i < messages_.size(); ++i)
      for (const std::string& m : messages_[i].lines())
        out.push_back(fmt::format("{} '{}': {}", c[i]->slot, c[i]->plugin->descriptor->id, m));
    return out;
  }

  const run::SignalTable& signals() const override { return signals_; }
  uint32_t estimated_fields() const override { return estimated_fields_; }
  const StepCost& step_cost() const override { return cost_; }
  const std::vector<std::string>& notes() const override { return notes_; }

 private:
  // A PIL minute takes tens of seconds: on a terminal, the flight time once a second.
  void show_progress(float time_s) {
    if (!progress_to_terminal_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now < next_progress_) return;
    next_progress_ = now + std::chrono::seconds(1);
    fmt::print(stderr, "\rflying t = {:.1f} / {:.1f} s", time_s, scenario_.simulation.duration_s);
    std::fflush(stderr);
    progress_shown_ = true;
  }
  const bool progress_to_terminal_ = ::isatty(STDERR_FILENO) == 1;
  bool progress_shown_ = false;
  std::chrono::steady_clock::time_point next_progress_ = std::chrono::steady_clock::now() + std::chrono::seconds(1);

  std::vector<const scenario::PluginChoice*> choices() const {
    std::vector<const scenario::PluginChoice*> c = {&scenario_.guidance};
    for (const scenario::PluginChoice& n : scenario_.navigation) c.push_back(&n);
    c.push_back(&scenario_.controller);
    if (scenario_.recovery_controller) c.push_back(&*scenario_.recovery_controller);
    return c;
  }

  // What the board's decoder will say of `frame`.
  static bool link_accepts(const link::SensorFrame& frame) {
    uint8_t wire[link::max_wire];
    const std::size_t size = link::encode(frame, wire, sizeof wire);
    link::FrameReader reader;
    bool got = false;
    for (std::size_t i = 0; i < size; ++i) got = reader.push(wire[i]);
    link::SensorFrame decoded;
    return got && link::decode(reader.frame(), decoded);
  }

  void on_text(const link::Text& text) {
    if (text.level == GNC_LOG_INFO && text.plugin == link::no_plugin) {
      if (notes_.size() < kept_messages) notes_.emplace_back(text.text);
      else if (notes_.size() == kept_messages) notes_.emplace_back("(further notes not shown)");
    }
    if (text.level < GNC_LOG_WARNING) return;
    if (text.plugin < messages_.size()) {
      messages_[text.plugin].add(text.text);
      last_message_[text.plugin] = text.text;  // a failure's reason is its plugin's last word
    }
  }

  std::optional<TelemetryReport> finish_telemetry() override {
    if (!telemetry_log_) return std::nullopt;
    telemetry_.counts = telemetry_log_->counts();
    telemetry_log_->finish();
    telemetry_log_.reset();
    return telemetry_;
  }

  void start_telemetry(const BoardOptions& options, const fs::path& logs) {
    const double rate_hz = run::flight_config(scenario_).rate_hz;
    const uint32_t signals = uint32_t(signals_.names.size());
    telemetry_.frame_bytes = link::telemetry_max_wire(signals);
    telemetry_.every_ticks = options.telemetry_every_ticks;
    if (options.telemetry_within_budget) {
      const TelemetryBudget budget = telemetry_budget(nano33ble_baud, rate_hz, signals);
      telemetry_.every_ticks = budget.every_ticks;
      telemetry_.budget_bytes_per_s = budget.link_bytes_per_s;
    }
    telemetry_log_ = std::make_unique<TelemetryLog>(logs / "telemetry.ulg", hello_, rate_hz, telemetry_.every_ticks,
                                                    signals_.names, signals_.units);
    const uint64_t mask = signals >= 64 ? ~uint64_t(0) : (uint64_t(1) << signals) - 1;
    link_.send(link::ConfigureTelemetry{uint16_t(std::min<uint32_t>(telemetry_.every_ticks, UINT16_MAX)), mask});
  }

  const link::MotorFrame& wait_for_motors(uint32_t tick) {
    for (;;) {
      const link::Frame& f = link_.next_frame(tick_timeout, "motor frame");
      if (f.type == link::Type::telemetry && telemetry_log_) {
        // Observations, not commands: one that does not decode is counted and the flight goes on.
        if (link::decode(f, telemetry_frame_)) telemetry_log_->record(telemetry_frame_, link_.frame_wire_bytes());
        else ++telemetry_.rejected;
        continue;
      }
      if (f.type != link::Type::motors) continue;
      if (!link::decode(f, motors_))
        throw Error(fmt::format("the board's motor frame for tick {} was rejected: a NaN, an "
                                "infinity or a value beyond the link's limits "
                                "(firmware/core/link/messages.hpp); the run was stopped", tick));
      if (motors_.tick == tick) return motors_;
    }
  }

  const scenario::Scenario& scenario_;
  bool feedback_truth_;
  float calibration_s_;
  std::vector<flight::PluginSlot> slots_;  // stand-ins naming each plugin in fault reports
  std::vector<Messages> messages_;  // each plugin's warnings and errors
  std::vector<std::string> last_message_;
  std::vector<std::string> notes_;
  BoardLink link_;  // after the members on_text fills: it may call it while booting
  run::SignalTable signals_;
  uint32_t estimated_fields_ = 0;
  StepCost cost_;
  link::MotorFrame motors_;
  link::Hello hello_;
  std::unique_ptr<TelemetryLog> telemetry_log_;
  link::Telemetry telemetry_frame_;
  TelemetryReport telemetry_;
};

}  // namespace

std::unique_ptr<BoardComputer> start_board(const scenario::Scenario& scenario, const BuiltImage& image,
                                           const fs::path& log_folder, const BoardOptions& options) {
  return std::make_unique<LinkComputer>(scenario, image, log_folder, options);
}

}  // namespace gnc::firmware
