#include "compare/isolated.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <stdexcept>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "common/error.hpp"
#include "common/write_fully.hpp"

namespace gnc::compare {
namespace {

using Clock = std::chrono::steady_clock;

struct Child {
  std::size_t index;
  pid_t pid;
  int fd;     // read end of the result pipe (non-blocking); -1 once the child closed it
  int pidfd;  // readable once the child has exited; -1 on kernels without pidfds (< 5.3)
  Clock::time_point start;
  std::string output;
};

[[noreturn]] void child_main(int fd, std::size_t index,
                             const std::function<std::string(std::size_t)>& task, pid_t parent) {
  // A parent that dies (killed, a second Ctrl-C) takes its runs with it instead of leaving them
  // to run on without a timeout; their logs keep what they flew.
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::_exit(1);  // it died before the line above
  // A crashing task must not leave a core file per run behind.
  const rlimit no_core{0, 0};
  setrlimit(RLIMIT_CORE, &no_core);
  int code = 0;
  std::string output;
  try {
    output = task(index);
  } catch (const std::exception& e) {
    output = e.what();
    code = 1;
  } catch (...) {
    output = "unknown exception";
    code = 1;
  }
  write_fully(fd, output.data(), output.size());  // false: the parent is gone, nobody to tell
  ::close(fd);
  std::fflush(nullptr);
  ::_exit(code);
}

Child start_child(std::size_t index, const std::function<std::string(std::size_t)>& task) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw Error(fmt::format("cannot create a pipe for a run: {}", std::strerror(errno)));
  std::fflush(nullptr);  // or the child would flush the parent's buffered output again
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw Error(fmt::format("cannot start a run (fork): {}", std::strerror(error)));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], index, task, parent);
  }
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, O_NONBLOCK);
  // Polling the pidfd wakes the parent the moment the child is gone, so the next run starts at
  // once instead of at the next poll timeout.
  // (By number: glibc 2.36's <sys/pidfd.h> declares pidfd_open without C linkage for C++.)
  return {index, pid, fds[0], int(::syscall(SYS_pidfd_open, pid, 0)), Clock::now(), {}};
}

// Reads what the pipe holds; closes it at end of file. With `until_empty`, also once nothing is
// left (the child has exited: whatever still holds the pipe open is not the child).
void drain(Child& c, bool until_empty = false) {
  char buffer[65536];
  while (c.fd >= 0) {
    const ssize_t n = ::read(c.fd, buffer, sizeof buffer);
    if (n > 0) {
      c.output.append(buffer, std::size_t(n));
      if (!until_empty) return;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN && !until_empty) return;
    ::close(c.fd);
    c.fd = -1;
  }
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// The child's end, once it has closed its pipe (or been killed): blocks only briefly, because
// a child closes its pipe just before _exit.
// `ended_as`: timed_out or stopped when the parent ended the child itself, exited otherwise.
ChildExit reap(Child& c, ChildExit::How ended_as) {
  int status = 0;
  while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  drain(c, true);  // what it wrote before it went
  if (c.pidfd >= 0) ::close(c.pidfd);
  ChildExit e;
  e.wall_s = seconds(Clock::now() - c.start);
  e.output = std::move(c.output);
  const bool gave_result = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  // Stopped means ended by the stop (or the same Ctrl-C): a child that failed on its own
  // meanwhile keeps its own cause.
  const int signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  const bool ended_by_stop = signal == SIGTERM || signal == SIGKILL || signal == SIGINT;
  if (ended_as == ChildExit::How::timed_out && !gave_result) {
    e.how = ended_as;
  } else if (ended_as == ChildExit::How::stopped && ended_by_stop) {
    e.how = ended_as;  // its output may still be whole: a result sent just before
  } else if (WIFSIGNALED(status)) {
    e.how = ChildExit::How::signalled;
    e.code = WTERMSIG(status);
  } else {
    e.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  return e;
}

bool has_exited(pid_t pid) {
  siginfo_t info{};
  // WNOWAIT: look without reaping, so reap() still gets the status.
  return ::waitid(P_PID, id_t(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid;
}

// A child asked to stop (SIGTERM, so that its log writes the rows it holds, csv_log.hpp):
// SIGKILL if it has not gone by the deadline.
void await_or_kill(const Child& c, Clock::time_point deadline) {
  while (!has_exited(c.pid) && Clock::now() < deadline) {
    if (c.pidfd >= 0) {
      pollfd p{c.pidfd, POLLIN, 0};
      ::poll(&p, 1, 1000);
    } else {
      ::usleep(10'000);
    }
  }
  ::kill(c.pid, SIGKILL);  // gone already: harmless, the zombie is reaped next
}

}  // namespace

std::size_t run_isolated(std::size_t count, const std::function<std::string(std::size_t)>& task,
                         const Isolation& limits,
                         const std::function<void(std::size_t, ChildExit&&)>& finished,
                         const std::function<void()>& idle) {
  const auto timeout = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(limits.timeout_s));
  const std::size_t jobs = std::max(1u, limits.jobs);
  std::vector<Child> running;
  std::vector<pollfd> fds;
  std::size_t next = 0;
  // Once asked to stop: no new child, every running one gets SIGTERM (its log keeps what it
  // flew), and whichever is left a second later SIGKILL.
  bool stopping = false;
  Clock::time_point stop_deadline{};
  const auto check_stop = [&] {
    if (stopping || !limits.stop_requested || !limits.stop_requested()) return;
    stopping = true;
    stop_deadline = Clock::now() + std::chrono::seconds(1);
    for (const Child& c : running) ::kill(c.pid, SIGTERM);
  };
  while ((next < count && !stopping) || !running.empty()) {
    check_stop();
    while (!stopping && next < count && running.size() < jobs) {
      try {
        running.push_back(start_child(next, task));
        ++next;
      } catch (const Error&) {
        if (running.empty()) throw;
        break;  // out of processes for now (EAGAIN): retry once a running child has ended
      }
    }

    fds.clear();
    for (const Child& c : running) {
      if (c.fd >= 0) fds.push_back({c.fd, POLLIN, 0});
      if (c.pidfd >= 0) fds.push_back({c.pidfd, POLLIN, 0});
    }
    const Clock::time_point now = Clock::now();
    auto wait = std::chrono::milliseconds(200);
    for (const Child& c : running)
      wait = std::min(wait, std::chrono::ceil<std::chrono::milliseconds>(c.start + timeout - now));
    // Without a pidfd, a child that has closed its pipe but not yet exited is polled in 1 ms.
    const bool closing = std::any_of(running.begin(), running.end(),
                                     [](const Child& c) { return c.fd < 0 && c.pidfd < 0; });
    if (closing) wait = std::min(wait, std::chrono::milliseconds(1));
    ::poll(fds.data(), fds.size(), int(std::max<int64_t>(0, wait.count())));
    // A signal cuts the poll short: the children the same Ctrl-C ended count as stopped.
    check_stop();

    for (Child& c : running)
      for (const pollfd& p : fds)
        if (p.fd == c.fd && (p.revents & (POLLIN | POLLHUP | POLLERR))) drain(c);

    for (std::size_t i = 0; i < running.size();) {
      Child& c = running[i];
      const bool exited = (c.fd < 0 || c.pidfd >= 0) && has_exited(c.pid);
      if (exited) drain(c, true);
      const bool timed_out = !exited && !stopping && Clock::now() - c.start >= timeout;
      if (!exited && !timed_out && !stopping) {
        ++i;
        continue;
      }
      if (timed_out) {
        ::kill(c.pid, SIGTERM);
        await_or_kill(c, Clock::now() + std::chrono::seconds(1));
      } else if (!exited) {
        await_or_kill(c, stop_deadline);
      }
      const auto ended_as = timed_out ? ChildExit::How::timed_out
                            : stopping ? ChildExit::How::stopped
                                       : ChildExit::How::exited;
      const std::size_t index = c.index;
      ChildExit e = reap(c, ended_as);
      running.erase(running.begin() + std::ptrdiff_t(i));
      finished(index, std::move(e));
    }
    if (idle) idle();
  }
  return next;
}

void* map_shared(std::size_t size) {
  void* memory = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (memory == MAP_FAILED)
    throw Error(fmt::format("cannot map memory shared with a run's process: {}", std::strerror(errno)));
  return memory;
}

void unmap_shared(void* memory, std::size_t size) { ::munmap(memory, size); }

std::string signal_description(int signal) {
  const char* abbreviation = sigabbrev_np(signal);
  const char* description = strsignal(signal);
  return fmt::format("SIG{} ({})", abbreviation ? abbreviation : std::to_string(signal).c_str(),
                     description ? description : "unknown signal");
}

}  // namespace gnc::compare
