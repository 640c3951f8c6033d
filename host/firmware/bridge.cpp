#include "firmware/bridge.hpp"

#include <algorithm>
#include <type_traits>
#include <fmt/format.h>

#include "core/link/messages.hpp"
#include "firmware/lockstep.hpp"
#include "firmware/pacer.hpp"

namespace gnc::firmware {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

namespace {

class Bridge final : public BridgedBoard {
 public:
  Bridge(const scenario::Scenario& sc, const BuiltImage& image, const fs::path& logs, Uplink& uplink,
         const BridgeOptions& options)
      : uplink_(uplink),
        options_(options),
        pacer_(options.rate),
        line_credit_(double(options.tx_buffer_bytes)),
        lockstep_(sc, image, logs, {[this](const link::Text& m) { up(m); }, [this](const link::Ack& m) { up(m); }}) {
    // The boot's hello and lists went to the lockstep; a station that connects asks again
    // (link::Identify), as it would a board that has been running for a while.
    lockstep_.boot(image);
  }

  flight::TickResult step(const flight::TickInput& in, flight::TickOutput& out) override {
    // Until the tick is due, the ground's commands go to the board, and its acks and texts to
    // the ground, as they come (within 2 ms: the two links are polled in turn).
    const Clock::time_point due = pacer_.due(in.time_s, Clock::now());
    for (Clock::time_point now = Clock::now();; now = Clock::now()) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(due - now);
      from_ground(std::clamp(left, 0ms, 2ms));
      while (const link::Frame* f = lockstep_.link().poll(0ms)) up_frame(*f);
      if (left <= 0ms) break;
    }
    if (options_.baud)
      line_credit_ = std::min(double(options_.tx_buffer_bytes),
                              line_credit_ + (in.time_s - last_time_s_) * options_.baud / 10.0);
    last_time_s_ = in.time_s;
    return lockstep_.tick(in, out, [this](const link::Frame& f) { up_frame(f); });
  }

  std::string describe_fault(const flight::TickResult& fault) const override { return lockstep_.describe_fault(fault); }
  const run::SignalTable& signals() const override { return lockstep_.signals(); }
  uint32_t estimated_fields() const override { return lockstep_.identity().hello.estimated_fields; }
  std::vector<std::string> warnings() const override { return {}; }
  BridgeCounts counts() const override { return counts_; }

 private:
  // ---- board -> ground ----
  // A board on a full line drops its telemetry, never its answers: hello and lists, texts and
  // acks go out and take the line's time from the frames after them (the credit goes negative).
  template <class Message>
  void up(const Message& m) {
    uint8_t wire[link::max_wire];
    const std::size_t size = link::encode(m, wire, sizeof wire);
    if (options_.baud && std::is_same_v<Message, link::Telemetry> && double(size) > line_credit_) {
      ++counts_.frames_dropped;
      return;
    }
    if (!uplink_.write(wire, size)) {
      ++counts_.frames_dropped;
      return;
    }
    if (options_.baud) line_credit_ -= double(size);
    ++counts_.frames_up;
  }

  template <class Message>
  bool up_as(const link::Frame& f) {
    Message m;
    if (!link::decode(f, m)) return false;
    up(m);
    return true;
  }

  // What a board sends a ground station between the motor frames: its hello and lists (after
  // identify) and its telemetry. (Text and ack come through the link's handlers.)
  void up_frame(const link::Frame& f) {
    switch (f.type) {
      case link::Type::hello: up_as<link::Hello>(f); return;
      case link::Type::plugin_info: up_as<link::PluginInfo>(f); return;
      case link::Type::signal_info: up_as<link::SignalInfo>(f); return;
      case link::Type::telemetry: up_as<link::Telemetry>(f); return;
      default: return;
    }
  }

  // ---- ground -> board ----
  void from_ground(std::chrono::milliseconds timeout) {
    uint8_t bytes[512];
    const std::size_t n = uplink_.read(bytes, sizeof bytes, timeout);
    for (std::size_t i = 0; i < n; ++i)
      if (ground_reader_.push(bytes[i])) down(ground_reader_.frame());
  }

  template <class Message>
  void down_as(const link::Frame& f) {
    Message m;
    if (!link::decode(f, m)) {
      ++counts_.refused;
      return;
    }
    lockstep_.link().send(m);
    ++counts_.commands;
  }

  void down(const link::Frame& f) {
    switch (f.type) {
      case link::Type::start: return down_as<link::Start>(f);
      case link::Type::stop: return down_as<link::Stop>(f);
      case link::Type::select_controller: return down_as<link::SelectController>(f);
      case link::Type::configure_telemetry: return down_as<link::ConfigureTelemetry>(f);
      case link::Type::identify: return down_as<link::Identify>(f);
      default: ++counts_.refused; return;  // sensor frames are the simulator's alone
    }
  }

  Uplink& uplink_;
  const BridgeOptions options_;
  Pacer pacer_;
  double line_credit_;  // bytes the line's transmit buffer takes now
  double last_time_s_ = 0;
  link::FrameReader ground_reader_;
  BridgeCounts counts_;
  Lockstep lockstep_;  // last: its handlers use the members above
};

}  // namespace

std::unique_ptr<BridgedBoard> start_bridge(const scenario::Scenario& scenario, const BuiltImage& image,
                                           const fs::path& log_folder, Uplink& uplink, const BridgeOptions& options) {
  return std::make_unique<Bridge>(scenario, image, log_folder, uplink, options);
}

}  // namespace gnc::firmware
