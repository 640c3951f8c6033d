#include "compare/interrupt.hpp"

#include <csignal>
#include <pthread.h>

namespace gnc::compare {
namespace {

volatile std::sig_atomic_t requested = 0;
bool active = false;
bool caught_int = false, caught_term = false;
struct sigaction previous_int, previous_term;

void restore_previous() {
  if (caught_int) sigaction(SIGINT, &previous_int, nullptr);
  if (caught_term) sigaction(SIGTERM, &previous_term, nullptr);
}

// Only over the default: an ignored SIGINT (a background job of a script) stays ignored.
bool catch_signal(int signal, const struct sigaction& action, struct sigaction& previous) {
  if (sigaction(signal, nullptr, &previous) != 0 || previous.sa_handler == SIG_IGN) return false;
  return sigaction(signal, &action, nullptr) == 0;
}

// In a run's child: Ctrl-C and SIGTERM end the run as they would by default (its log saving
// what it flew), not ask the parent's question.
void in_child() {
  if (active) restore_previous();
}

void on_interrupt(int signal) {
  if (requested) {  // asked twice: the user means it
    ::signal(signal, SIG_DFL);
    ::raise(signal);
    return;
  }
  requested = signal;
}

}  // namespace

InterruptRequests::InterruptRequests() {
  static const int registered = pthread_atfork(nullptr, nullptr, &in_child);
  (void)registered;
  requested = 0;
  struct sigaction action {};
  action.sa_handler = &on_interrupt;
  sigemptyset(&action.sa_mask);
  // poll returns on a signal with or without SA_RESTART; the restart keeps writes to a full
  // terminal from failing with EINTR.
  action.sa_flags = SA_RESTART;
  caught_int = catch_signal(SIGINT, action, previous_int);
  caught_term = catch_signal(SIGTERM, action, previous_term);
  active = true;
}

InterruptRequests::~InterruptRequests() {
  active = false;
  restore_previous();
  caught_int = caught_term = false;
}

int InterruptRequests::signal() const { return requested; }

}  // namespace gnc::compare
