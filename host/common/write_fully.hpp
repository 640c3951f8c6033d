// All of `size` bytes to a file descriptor, through partial writes and EINTR, with write(2)
// alone: async-signal-safe, so the logs' fatal-signal handlers use it too. False on an error
// (errno says which).
#pragma once

#include <cstddef>

namespace gnc {

bool write_fully(int fd, const char* data, std::size_t size);

}  // namespace gnc
