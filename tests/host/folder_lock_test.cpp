// The output folder lock: one writer at a time, a dead holder's lock taken over.
#include <doctest/doctest.h>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "common/error.hpp"
#include "common/folder_lock.hpp"
#include "common/text_file.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;

namespace {
fs::path fresh_folder(const char* name) {
  const fs::path folder = gnc::test::scratch_file(name);
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

// The pid of a process that has ended (and been reaped).
long ended_pid() {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  int status = 0;
  ::waitpid(child, &status, 0);
  return child;
}

void age(const fs::path& file, long seconds) {
  struct stat st{};
  REQUIRE(::stat(file.c_str(), &st) == 0);
  const struct timespec times[2] = {{st.st_mtim.tv_sec - seconds, 0}, {st.st_mtim.tv_sec - seconds, 0}};
  REQUIRE(::utimensat(AT_FDCWD, file.c_str(), times, 0) == 0);
}
}  // namespace

TEST_CASE("a second writer into a locked folder is refused, naming the holder, and the lock goes with its holder") {
  const fs::path folder = fresh_folder("lock_once");
  {
    const gnc::FolderLock lock(folder);
    CHECK(fs::exists(folder / ".gnclab.lock"));
    char host[256] = "";
    ::gethostname(host, sizeof host - 1);
    const std::string expected = fmt::format("is in use by another gnclab (host {}, pid {})", host, ::getpid());
    CHECK_THROWS_WITH_AS(gnc::FolderLock{folder}, doctest::Contains(expected.c_str()), gnc::Error);
  }
  CHECK_FALSE(fs::exists(folder / ".gnclab.lock"));
  const gnc::FolderLock again(folder);  // free once released
}

TEST_CASE("a lock whose holder on this host has ended is taken over") {
  const fs::path folder = fresh_folder("lock_dead_pid");
  char host[256] = "";
  ::gethostname(host, sizeof host - 1);
  gnc::write_text_file(folder / ".gnclab.lock", fmt::format("gnclab {} {}\n", host, ended_pid()));
  const gnc::FolderLock lock(folder);
  CHECK(gnc::read_text_file(folder / ".gnclab.lock") == fmt::format("gnclab {} {}\n", host, ::getpid()));
}

TEST_CASE("another machine's lock is taken over only once it has not been refreshed for a minute") {
  const fs::path folder = fresh_folder("lock_other_host");
  const fs::path file = folder / ".gnclab.lock";
  gnc::write_text_file(file, "gnclab node017 4242\n");
  age(file, 30);  // refreshed half a minute ago: alive
  CHECK_THROWS_WITH_AS(gnc::FolderLock{folder}, doctest::Contains("(host node017, pid 4242)"), gnc::Error);
  age(file, 61);  // 91 s without a refresh: its holder died
  const gnc::FolderLock lock(folder);
  CHECK(gnc::read_text_file(file)->starts_with("gnclab "));
  CHECK(gnc::read_text_file(file)->find("node017") == std::string::npos);
}
