#include "common/folder_lock.hpp"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/error.hpp"
#include "common/text_file.hpp"

namespace gnc {

namespace fs = std::filesystem;

namespace {

std::string host_name() {
  char name[256] = "";
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown-host";
  return name;
}

struct Holder {
  std::string host;
  long pid = 0;
};

// "gnclab <host> <pid>"; nullopt for anything else (a lock of another program, a torn write).
std::optional<Holder> parse_holder(const std::string& text) {
  char host[256] = "";
  long pid = 0;
  if (std::sscanf(text.c_str(), "gnclab %255s %ld", host, &pid) != 2 || pid <= 0) return std::nullopt;
  return Holder{host, pid};
}

// The file server's "now": the mtime of a file just written beside the lock.
std::optional<struct timespec> server_now(const fs::path& folder) {
  const fs::path probe = folder / fmt::format(".gnclab.lock.probe-{}", ::getpid());
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) return std::nullopt;
  struct stat st{};
  const bool ok = ::fstat(fd, &st) == 0;
  ::close(fd);
  ::unlink(probe.c_str());
  if (!ok) return std::nullopt;
  return st.st_mtim;
}

// Why the lock file's holder no longer holds it ("" while it does).
std::string stale_reason(const fs::path& file, const fs::path& folder, const std::optional<Holder>& holder,
                         const std::string& this_host) {
  if (holder && holder->host == this_host) {
    if (::kill(pid_t(holder->pid), 0) != 0 && errno == ESRCH)
      return fmt::format("its holder, process {} of this host, has ended", holder->pid);
    return "";
  }
  struct stat st{};
  if (::stat(file.c_str(), &st) != 0) return "it is gone";
  const std::optional<struct timespec> now = server_now(folder);
  if (!now) return "";
  const long age_s = long(now->tv_sec - st.st_mtim.tv_sec);
  if (age_s > FolderLock::stale_after.count())
    return fmt::format("it was last refreshed {} s ago (a live holder refreshes it every {} s)", age_s,
                       FolderLock::refresh.count());
  return "";
}

}  // namespace

FolderLock::FolderLock(const fs::path& folder) : file_(folder / ".gnclab.lock") {
  const std::string host = host_name();
  holder_ = fmt::format("gnclab {} {}\n", host, ::getpid());
  for (int attempt = 0; attempt < 3; ++attempt) {
    const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const bool written = ::write(fd, holder_.data(), holder_.size()) == ssize_t(holder_.size());
      const bool closed = ::close(fd) == 0;
      if (!written || !closed) {
        const int error = errno;
        ::unlink(file_.c_str());
        throw Error(fmt::format("cannot write the lock '{}': {}; check the folder and the free space",
                                file_.string(), std::strerror(error)));
      }
      refresher_ = std::thread([this] { keep_fresh(); });
      return;
    }
    if (errno != EEXIST)
      throw Error(fmt::format("cannot create the lock '{}': {}; check that the folder is writable",
                              file_.string(), std::strerror(errno)));
    const std::string text = read_text_file(file_).value_or("");
    const std::optional<Holder> holder = parse_holder(text);
    const std::string stale = stale_reason(file_, folder, holder, host);
    if (stale.empty())
      throw Error(fmt::format("'{}' is in use by another gnclab ({}): two writers would mix their outputs; "
                              "wait for it to finish, or write elsewhere with -o (a lock whose holder "
                              "died is taken over after {} s)",
                              folder.string(),
                              holder ? fmt::format("host {}, pid {}", holder->host, holder->pid)
                                     : fmt::format("its lock file {} does not say which", file_.string()),
                              stale_after.count()));
    // Stale: remove it and try again (another taker may win the race; the O_EXCL create decides).
    fmt::print(stderr, "gnclab: warning: took over the lock of '{}': {}\n", folder.string(), stale);
    ::unlink(file_.c_str());
  }
  throw Error(fmt::format("cannot take the lock '{}': other writers keep taking it; write elsewhere with -o",
                          file_.string()));
}

FolderLock::~FolderLock() {
  {
    const std::lock_guard<std::mutex> guard(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (refresher_.joinable()) refresher_.join();
  // Only our own: a holder that took over a lock it thought stale must keep it.
  if (read_text_file(file_).value_or("") == holder_) ::unlink(file_.c_str());
}

void FolderLock::keep_fresh() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!wake_.wait_for(lock, refresh, [this] { return stop_; }))
    ::utimensat(AT_FDCWD, file_.c_str(), nullptr, 0);  // the server's time
}

}  // namespace gnc
