#include "station/link_watch.hpp"

namespace gnc::station {

LinkWatch::LinkWatch(Clock::duration frame_period, uint32_t lost_after_frames)
    : period_(frame_period), lost_after_frames_(lost_after_frames) {}

void LinkWatch::frame(Clock::time_point now) {
  seen_ = true;
  last_ = now;
  state_ = State::alive;
}

LinkWatch::State LinkWatch::update(Clock::time_point now) {
  if (state_ == State::alive && now - last_ > lost_after()) {
    state_ = State::lost;
    ++losses_;
  }
  return state_;
}

}  // namespace gnc::station
