// Whether a free-running board's link is alive, judged from when its frames arrive: lost once
// `lost_after_frames` frame periods passed without one, alive again with the next frame. Pure
// logic over the time points the caller passes (the tests drive the clock).
#pragma once

#include <chrono>
#include <cstdint>

namespace gnc::station {

class LinkWatch {
 public:
  using Clock = std::chrono::steady_clock;
  enum class State { waiting, alive, lost };  // waiting: neither a frame nor a connection yet

  // `frame_period`: how often the board sends (its telemetry's period), > 0.
  LinkWatch(Clock::duration frame_period, uint32_t lost_after_frames);

  void frame(Clock::time_point now);  // one arrived
  // The link (re)opened and the board answered: the first frame is due within lost_after().
  void connected(Clock::time_point now) { frame(now); }
  // The state at `now`; counts a change to lost once (losses()).
  State update(Clock::time_point now);
  // The telemetry's period changed (configure_telemetry): lost after as many of the new ones.
  void set_frame_period(Clock::duration frame_period) { period_ = frame_period; }

  Clock::duration lost_after() const { return period_ * lost_after_frames_; }
  uint64_t losses() const { return losses_; }
  uint32_t lost_after_frames() const { return lost_after_frames_; }

 private:
  Clock::duration period_;
  uint32_t lost_after_frames_;
  bool seen_ = false;
  Clock::time_point last_{};
  State state_ = State::waiting;
  uint64_t losses_ = 0;
};

// The emergency stop until the board acknowledges it: sent at once, then again every
// `interval` (a lost stop frame or a lost ack costs one interval, never the stop). Pure logic
// over the time points the caller passes.
class StopResend {
 public:
  using Clock = std::chrono::steady_clock;
  explicit StopResend(Clock::duration interval) : interval_(interval) {}

  // True when the stop is to be sent now: the first request, then each interval until acknowledged.
  bool due(Clock::time_point now) const { return requested_ && !acknowledged_ && (!sends_ || now - last_ >= interval_); }
  void request() { requested_ = true; }
  void sent(Clock::time_point now) {
    last_ = now;
    ++sends_;
  }
  void acknowledged() { acknowledged_ = requested_; }

  bool requested() const { return requested_; }
  bool is_acknowledged() const { return acknowledged_; }
  uint32_t sends() const { return sends_; }

 private:
  Clock::duration interval_;
  bool requested_ = false, acknowledged_ = false;
  uint32_t sends_ = 0;
  Clock::time_point last_{};
};

}  // namespace gnc::station
