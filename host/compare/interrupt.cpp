#include "compare/interrupt.hpp"

#include <csignal>
#include <pthread.h>

namespace gnc::compare {
namespace {

volatile std::sig_atomic_t requested = 0;
bool active = false;
struct sigaction previous_int, previous_term;

void restore_previous() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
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
  action.sa_flags = 0;  // no SA_RESTART: the parent's poll returns at once to notice
  sigaction(SIGINT, &action, &previous_int);
  sigaction(SIGTERM, &action, &previous_term);
  active = true;
}

InterruptRequests::~InterruptRequests() {
  active = false;
  restore_previous();
}

int InterruptRequests::signal() const { return requested; }

}  // namespace gnc::compare
