// Logs that keep what they buffered when the process is ended by a signal: a plugin's crash
// (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT), compare's timeout (SIGTERM), Ctrl-C (SIGINT) or
// SIGHUP first writes every registered log's complete records, then takes its previous course
// (the process ends by the same signal). POSIX; the handler goes only over the default
// disposition: an ignored signal (nohup) stays ignored, another handler (a test framework, a
// sanitizer) keeps its signal. Used by the CSV log (run/csv_log.hpp) and the ULog writer
// (log/ulog_writer.hpp).
#pragma once

namespace gnc {

class SavedOnSignal {
 public:
  // [signal handler] Writes the complete records not yet written, with write(2) alone; nothing
  // when a write is under way (what is written stays).
  virtual void write_pending_on_signal() const = 0;

 protected:
  ~SavedOnSignal() = default;
};

// Up to 4 logs open at once are saved (a run writes one or two); more are not, silently.
void save_on_fatal_signal(const SavedOnSignal* log);
void stop_saving_on_signal(const SavedOnSignal* log);

}  // namespace gnc
