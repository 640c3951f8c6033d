#include "compare/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

namespace gnc::compare {

Progress::Progress(std::size_t total, std::FILE* out)
    : total_(total), out_(out), terminal_(::isatty(::fileno(out)) == 1) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

std::string Progress::line() const {
  const double elapsed = elapsed_s();
  const std::string eta =
      done_ == 0 || done_ == total_
          ? std::string()
          : fmt::format("  ETA {:.1f} s", elapsed / double(done_) * double(total_ - done_));
  constexpr std::size_t width = 30;
  const std::size_t filled = total_ ? done_ * width / total_ : width;
  return fmt::format("[{}{}] {}/{} runs  elapsed {:.1f} s{}", std::string(filled, '#'),
                     std::string(width - filled, '.'), done_, total_, elapsed, eta);
}

void Progress::draw() {
  // \r and "erase to end of line": the bar overwrites itself.
  fmt::print(out_, "\r{}\x1b[K", line());
  std::fflush(out_);
  last_draw_ = Clock::now();
}

void Progress::run_kept() {
  if (total_ > 0) --total_;
}

void Progress::run_finished(const std::string& note) {
  ++done_;
  if (terminal_) {
    if (!note.empty()) fmt::print(out_, "\r\x1b[K{}\n", note);
    draw();
    return;
  }
  if (!note.empty()) fmt::print(out_, "{}\n", note);
  const bool tenth = (done_ * 10 / total_) > (last_reported_ * 10 / total_);
  if (done_ < total_ && tenth) {
    fmt::print(out_, "{}\n", line());
    last_reported_ = done_;
    last_draw_ = Clock::now();
  }
}

void Progress::refresh() {
  const Clock::duration since = Clock::now() - last_draw_;
  if (terminal_ && since >= std::chrono::milliseconds(100)) draw();
  if (!terminal_ && since >= std::chrono::seconds(5)) {
    fmt::print(out_, "{}\n", line());
    last_draw_ = Clock::now();
  }
}

void Progress::finish() {
  if (terminal_) {
    draw();
    fmt::print(out_, "\n");
  } else {
    fmt::print(out_, "{}\n", line());
  }
  std::fflush(out_);
}

}  // namespace gnc::compare
