// Running tasks each in its own child process, so that a task that crashes (even a
// segfault), hangs or calls exit() cannot take the others, or the caller, down with it.
// POSIX (fork, pipe, poll, waitpid). The caller must be single-threaded when it calls this:
// fork copies only the calling thread.
#pragma once

#include <cstddef>
#include <functional>
#include <new>
#include <string>
#include <type_traits>

namespace gnc::compare {

struct ChildExit {
  enum class How { exited, signalled, timed_out, stopped };  // stopped: the caller asked to stop
  How how = How::exited;
  int code = 0;         // the exit code (exited) or the signal number (signalled)
  std::string output;   // everything the task returned (exit code 0) or its error (code 1)
  double wall_s = 0;
};

struct Isolation {
  unsigned jobs = 1;        // children at a time, >= 1
  double timeout_s = 120;   // wall time after which a child is stopped (SIGTERM, 1 s later SIGKILL)
  // Asked between waits (at least every 0.2 s): once true, no new child starts and the running
  // ones are stopped as on a timeout (How::stopped, unless one ended otherwise meanwhile).
  std::function<bool()> stop_requested;
};

// Runs task(0) .. task(count - 1), each in a fresh child forked from the caller, at most
// `limits.jobs` at once, starting them in index order. A child sends the string its task
// returns through a pipe and exits with 0; a task that throws sends the exception's what()
// and exits with 1. `finished(index, exit)` is called in the parent as each child ends, in
// completion order; `idle()` is called at least every 0.2 s while children run (to redraw
// progress). The child never returns into the caller's code: it leaves with _exit, running no
// destructors or atexit handlers of the parent's state. A child whose parent dies gets SIGTERM
// (Linux). Returns how many tasks were started (task 0 .. that - 1): fewer than `count` only
// when stopped.
std::size_t run_isolated(std::size_t count, const std::function<std::string(std::size_t)>& task,
                  const Isolation& limits,
                  const std::function<void(std::size_t, ChildExit&&)>& finished,
                  const std::function<void()>& idle = {});

// Memory for one T shared with every child forked after it (an anonymous MAP_SHARED mapping):
// what a child writes there, the parent reads after the child has ended, however it ended. T
// must be trivially copyable (no pointers into either process).
void* map_shared(std::size_t size);  // throws gnc::Error when the mapping fails
void unmap_shared(void* memory, std::size_t size);

template <class T>
class Shared {
  static_assert(std::is_trivially_copyable_v<T>);

 public:
  Shared() : value_(new (map_shared(sizeof(T))) T{}) {}
  ~Shared() { unmap_shared(value_, sizeof(T)); }
  Shared(const Shared&) = delete;
  Shared& operator=(const Shared&) = delete;
  T& operator*() const { return *value_; }
  T* operator->() const { return value_; }
  T* get() const { return value_; }

 private:
  T* value_;
};

// "SIGSEGV (Segmentation fault)".
std::string signal_description(int signal);

}  // namespace gnc::compare
