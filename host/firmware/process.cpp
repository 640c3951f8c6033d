#include "firmware/process.hpp"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/error.hpp"

extern char** environ;

namespace gnc::firmware {

namespace fs = std::filesystem;

namespace {

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const std::string& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

// Spawns `argv` with `in` as its stdin (-1: inherit) and `out` as its stdout (-1: the log);
// its stderr is appended to `log`. Every other descriptor of ours is close-on-exec.
pid_t spawn(const std::vector<std::string>& argv, int in, int out, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd < 0)
    throw Error(fmt::format("cannot write '{}': {}", log.string(), std::strerror(errno)));
  posix_spawn_file_actions_adddup2(&actions, in >= 0 ? in : STDIN_FILENO, STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out >= 0 ? out : log_fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  pid_t pid = -1;
  const std::vector<char*> args = c_argv(argv);
  const int status = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(log_fd);
  if (status != 0)
    throw Error(fmt::format("cannot start '{}': {}", argv[0], std::strerror(status)));
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

fs::path find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t begin = 0; begin <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', begin), dirs.size());
    const fs::path candidate = fs::path(dirs.substr(begin, end - begin)) / name;
    if (end > begin && access(candidate.c_str(), X_OK) == 0) return candidate;
    begin = end + 1;
  }
  return {};
}

int run_program(const std::vector<std::string>& argv, const fs::path& log) {
  return wait_for(spawn(argv, -1, -1, log));
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const fs::path& log) : log_(log) {
  int in[2], out[2];
  if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0)
    throw Error(fmt::format("cannot create a pipe: {}", std::strerror(errno)));
  // A child that dies must not kill the host with SIGPIPE: write() reports it instead.
  std::signal(SIGPIPE, SIG_IGN);
  try {
    pid_ = spawn(argv, in[0], out[1], log);
  } catch (...) {
    for (int fd : {in[0], in[1], out[0], out[1]}) ::close(fd);
    throw;
  }
  ::close(in[0]);
  ::close(out[1]);
  to_child_ = in[1];
  from_child_ = out[0];
}

ChildProcess::~ChildProcess() {
  if (to_child_ >= 0) ::close(to_child_);
  if (from_child_ >= 0) ::close(from_child_);
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    wait_for(pid_);
  }
}

void ChildProcess::write(const uint8_t* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(to_child_, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      throw LinkClosed(fmt::format("the board process stopped reading its link ({}); see {}",
                              std::strerror(errno), log_.string()));
    data += n;
    size -= std::size_t(n);
  }
}

std::size_t ChildProcess::read(uint8_t* data, std::size_t capacity,
                               std::chrono::milliseconds timeout) {
  pollfd p{from_child_, POLLIN, 0};
  int ready;
  do ready = ::poll(&p, 1, int(timeout.count()));
  while (ready < 0 && errno == EINTR);
  if (ready == 0) return 0;
  ssize_t n;
  do n = ::read(from_child_, data, capacity);
  while (n < 0 && errno == EINTR);
  if (n <= 0)
    throw LinkClosed(fmt::format("the board process closed its link (it exited); its output ends "
                            "with:\n{}", tail_of(log_, 10)));
  return std::size_t(n);
}

std::string ChildProcess::describe() const { return "the board process"; }

std::string tail_of(const fs::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string text;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
    text += "  " + all[i] + "\n";
  return text.empty() ? "  (nothing)\n" : text;
}

}  // namespace gnc::firmware
