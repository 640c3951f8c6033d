// Child processes for the firmware tools: a build step run to completion with its output in a
// log file, and a board (SITL executable or QEMU) whose stdin/stdout carry the link.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <sys/types.h>
#include <vector>

#include "firmware/byte_stream.hpp"

namespace gnc::firmware {

// The first `name` on PATH (or `name` itself when it holds a '/'); empty when not found.
std::filesystem::path find_program(const std::string& name);

// Runs `argv` to completion, stdout and stderr appended to `log`; returns the exit code
// (128 + signal when killed). Throws gnc::Error when it cannot start.
int run_program(const std::vector<std::string>& argv, const std::filesystem::path& log);

class ChildProcess final : public ByteStream {
 public:
  // Starts `argv` with pipes on its stdin and stdout; its stderr goes to `log`.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log);
  ~ChildProcess();  // kills and reaps the child
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  void write(const uint8_t* data, std::size_t size) override;  // throws LinkClosed if the child is gone
  // Waits up to `timeout` for output; returns the bytes read, 0 on timeout. Throws LinkClosed
  // when the child closed its output (exited).
  std::size_t read(uint8_t* data, std::size_t capacity, std::chrono::milliseconds timeout) override;
  std::string describe() const override;
  const std::filesystem::path& log() const { return log_; }

 private:
  pid_t pid_ = -1;
  int to_child_ = -1, from_child_ = -1;
  std::filesystem::path log_;
};

// The last `lines` lines of a text file, for error messages.
std::string tail_of(const std::filesystem::path& file, std::size_t lines);

}  // namespace gnc::firmware
