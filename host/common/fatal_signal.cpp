#include "common/fatal_signal.hpp"

#include <atomic>
#include <csignal>

namespace gnc {

namespace {

std::atomic<const SavedOnSignal*> open_logs[4]{};

constexpr int saved_signals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTERM, SIGINT, SIGHUP};
struct sigaction previous_action[NSIG];
bool handler_installed[NSIG];

// The other saved signals are blocked while this runs. It puts every one of them back to the
// default, then raises this one again: once the handler returns, the process ends by it (core
// or not), and a second signal that came meanwhile (compare's SIGTERM after the terminal's
// SIGINT) ends it too instead of writing the records a second time.
void on_fatal_signal(int signal) {
  for (const auto& slot : open_logs)
    if (const SavedOnSignal* log = slot.load()) log->write_pending_on_signal();
  for (int s : saved_signals)
    if (handler_installed[s]) sigaction(s, &previous_action[s], nullptr);
  raise(signal);
}

void install_handler_once() {
  static const bool once = [] {
    struct sigaction action {};
    action.sa_handler = &on_fatal_signal;
    sigemptyset(&action.sa_mask);
    for (int signal : saved_signals) sigaddset(&action.sa_mask, signal);
    action.sa_flags = 0;
    for (int signal : saved_signals) {
      struct sigaction current {};
      if (sigaction(signal, nullptr, &current) != 0 || current.sa_handler != SIG_DFL ||
          (current.sa_flags & SA_SIGINFO))
        continue;
      previous_action[signal] = current;
      handler_installed[signal] = true;
      sigaction(signal, &action, nullptr);
    }
    return true;
  }();
  (void)once;
}

}  // namespace

void save_on_fatal_signal(const SavedOnSignal* log) {
  install_handler_once();
  for (auto& slot : open_logs) {
    const SavedOnSignal* empty = nullptr;
    if (slot.compare_exchange_strong(empty, log)) return;
  }
}

void stop_saving_on_signal(const SavedOnSignal* log) {
  for (auto& slot : open_logs) {
    const SavedOnSignal* self = log;
    slot.compare_exchange_strong(self, nullptr);
  }
}

}  // namespace gnc
