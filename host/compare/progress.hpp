// Progress of a compare on stderr: on a terminal a one-line bar redrawn in place,
//   [#####.....] 37/120 runs  elapsed 4.1 s  ETA 9.2 s
// otherwise (a log, CI) a plain line at every further 10 % of the runs, and after 5 s without.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace gnc::compare {

class Progress {
 public:
  Progress(std::size_t total, std::FILE* out);
  // One run ended; `note` (e.g. why it failed) is printed on a line of its own when not empty.
  void run_finished(const std::string& note);
  void run_kept();  // a run not to fly (compare --resume): one fewer in the total and the ETA
  // Called while runs are going: redraws the bar's elapsed time (at most 10 times a second), or
  // prints a plain line when none was printed for 5 s (a hanging run is still visible).
  void refresh();
  void finish();   // the final state, on its own line

 private:
  using Clock = std::chrono::steady_clock;
  std::string line() const;
  void draw();
  double elapsed_s() const;

  std::size_t total_, done_ = 0, last_reported_ = 0;
  std::FILE* out_;
  bool terminal_;
  Clock::time_point start_ = Clock::now(), last_draw_ = start_;
};

}  // namespace gnc::compare
