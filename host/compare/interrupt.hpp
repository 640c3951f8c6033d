// Ctrl-C (SIGINT) or SIGTERM during a compare asks it to stop instead of ending it at once: no
// new run starts, the runs under way are stopped (their logs keep what they flew), and the
// results so far are summarised. A second Ctrl-C ends the process at once. POSIX.
#pragma once

namespace gnc::compare {

// While it lives, SIGINT and SIGTERM are caught (the previous handlers come back after).
class InterruptRequests {
 public:
  InterruptRequests();
  ~InterruptRequests();
  InterruptRequests(const InterruptRequests&) = delete;
  InterruptRequests& operator=(const InterruptRequests&) = delete;

  int signal() const;  // the signal that asked to stop; 0 while none has
};

}  // namespace gnc::compare
