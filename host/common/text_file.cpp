#include "common/text_file.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "common/error.hpp"
#include "common/write_fully.hpp"

namespace gnc {

std::optional<std::string> read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return std::move(text).str();
}

void write_text_file(const std::filesystem::path& file, std::string_view text) {
  // The process id keeps two writers (two processes of one compare) off each other's file.
  const std::filesystem::path temporary = file.string() + fmt::format(".partial-{}", ::getpid());
  const auto fail = [&](const char* what, int error) {
    ::unlink(temporary.c_str());
    throw Error(fmt::format("cannot write '{}': {} ({}); check the folder and the free space",
                            file.string(), std::strerror(error), what));
  };
  const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    const int error = errno;
    throw Error(fmt::format("cannot write '{}': {}; check the folder", file.string(), std::strerror(error)));
  }
  errno = 0;  // write(2) returning 0 sets none
  if (!write_fully(fd, text.data(), text.size())) {
    const int error = errno ? errno : EIO;
    ::close(fd);
    fail("write", error);
  }
  if (::close(fd) != 0) fail("close", errno);
  if (::rename(temporary.c_str(), file.c_str()) != 0) fail("rename", errno);
}

}  // namespace gnc
