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
#include "firmware/lockstep.hpp"

namespace gnc::firmware {

namespace fs = std::filesystem;

namespace {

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
      : scenario_(sc), lockstep_(sc, image, logs, {[this](const link::Text& text) { on_text(text); }, {}}) {
    messages_.resize(lockstep_.choices().size());
    lockstep_.boot(image);
    if (options.telemetry_every_ticks || options.telemetry_within_budget) start_telemetry(options, logs);
    lockstep_.link().send(link::Start{});
  }

  ~LinkComputer() override {
    if (progress_shown_) std::fputs("\n", stderr);
  }

  flight::TickResult step(const flight::TickInput& in, flight::TickOutput& out) override {
    show_progress(in.time_s);
    const flight::TickResult result = lockstep_.tick(in, out, [this](const link::Frame& f) { on_other(f); });
    const link::MotorFrame& m = lockstep_.motors();
    if (m.mode == flight::Mode::flying || m.mode == flight::Mode::recovery) {
      cost_.mean_instructions += (double(m.step_instructions) - cost_.mean_instructions) /
                                 double(++cost_.ticks);
      cost_.max_instructions = std::max(cost_.max_instructions, m.step_instructions);
    }
    return result;
  }

  std::string describe_fault(const flight::TickResult& fault) const override {
    return lockstep_.describe_fault(fault);
  }

  std::vector<std::string> warnings() const override {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < messages_.size(); ++i)
      for (const std::string& m : messages_[i].lines()) out.push_back(fmt::format("{}: {}", lockstep_.plugin_name(i), m));
    return out;
  }

  const run::SignalTable& signals() const override { return lockstep_.signals(); }
  uint32_t estimated_fields() const override { return lockstep_.identity().hello.estimated_fields; }
  const StepCost& step_cost() const override { return cost_; }
  const std::vector<std::string>& notes() const override { return notes_; }

  std::optional<TelemetryReport> finish_telemetry() override {
    if (!telemetry_log_) return std::nullopt;
    telemetry_.counts = telemetry_log_->counts();
    telemetry_log_->finish();
    telemetry_log_.reset();
    return telemetry_;
  }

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

  void on_text(const link::Text& text) {
    if (text.level == GNC_LOG_INFO && text.plugin == link::no_plugin) {
      if (notes_.size() < kept_messages) notes_.emplace_back(text.text);
      else if (notes_.size() == kept_messages) notes_.emplace_back("(further notes not shown)");
    }
    if (text.level >= GNC_LOG_WARNING && text.plugin < messages_.size()) messages_[text.plugin].add(text.text);
  }

  // Between motor frames: the telemetry, when asked for. Observations, not commands: one that
  // does not decode is counted and the flight goes on.
  void on_other(const link::Frame& f) {
    if (f.type != link::Type::telemetry || !telemetry_log_) return;
    if (link::decode(f, telemetry_frame_)) telemetry_log_->record(telemetry_frame_, lockstep_.link().frame_wire_bytes());
    else ++telemetry_.rejected;
  }

  void start_telemetry(const BoardOptions& options, const fs::path& logs) {
    const double rate_hz = run::flight_config(scenario_).rate_hz;
    const run::SignalTable& signals = lockstep_.signals();
    const uint32_t count = uint32_t(signals.names.size());
    telemetry_.frame_bytes = link::telemetry_max_wire(count);
    telemetry_.every_ticks = options.telemetry_every_ticks;
    if (options.telemetry_within_budget) {
      const TelemetryBudget budget = telemetry_budget(nano33ble_baud, rate_hz, count);
      telemetry_.every_ticks = budget.every_ticks;
      telemetry_.budget_bytes_per_s = budget.link_bytes_per_s;
    }
    telemetry_log_ = std::make_unique<TelemetryLog>(logs / "telemetry.ulg", lockstep_.identity().hello, rate_hz,
                                                    telemetry_.every_ticks, signals.names, signals.units);
    const uint64_t mask = count >= 64 ? ~uint64_t(0) : (uint64_t(1) << count) - 1;
    lockstep_.link().send(
        link::ConfigureTelemetry{uint16_t(std::min<uint32_t>(telemetry_.every_ticks, UINT16_MAX)), mask});
  }

  const scenario::Scenario& scenario_;
  std::vector<Messages> messages_;  // each plugin's warnings and errors
  std::vector<std::string> notes_;
  Lockstep lockstep_;  // after the members on_text fills: it may call it while booting
  StepCost cost_;
  const bool progress_to_terminal_ = ::isatty(STDERR_FILENO) == 1;
  bool progress_shown_ = false;
  std::chrono::steady_clock::time_point next_progress_ = std::chrono::steady_clock::now() + std::chrono::seconds(1);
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
