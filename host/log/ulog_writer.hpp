// A ULog writer (PX4's "ULog File Format", version 1, little endian): the header, the flag
// bits, then definitions (formats, info, parameters), then data (subscriptions, data and
// logged-text messages). It streams: every message is copied into a fixed buffer that goes to
// the file when full, so memory stays bounded however long the run.
//
// The file is written as `<file>.partial` and renamed to `<file>` by finish(): a reader never
// takes a half-written log for a complete one, and a run stopped before finish() leaves the
// partial file, whose complete messages ULog readers open (the spec's truncated-tail rule).
// A process ended by a signal (a plugin's crash, compare's timeout, Ctrl-C) first writes the
// complete messages buffered so far (common/fatal_signal.hpp): the partial file ends on a
// whole message.
// Nothing in the file comes from the wall clock: the header's timestamp is 0, so the same
// messages give the same bytes.
#pragma once

#include <atomic>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/fatal_signal.hpp"

namespace gnc::ulog {

// The spec's log levels, as the ASCII digits 'L' messages carry.
enum class Level : char { error = '3', warning = '4', info = '6', debug = '7' };

class Writer final : public SavedOnSignal {
 public:
  // Creates `<file>.partial` and writes the header and flag bits. Throws gnc::Error naming the
  // file and the cause when it cannot.
  explicit Writer(const std::filesystem::path& file);
  ~Writer();  // without finish(): closes the partial file, keeping what was written
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // Definitions: only before the first subscribe(). `format` is "name:type field;type field;".
  void format(std::string_view format);
  // An info entry: key "<type> <name>" (e.g. "char[6] sys_name", "double sim/duration_s").
  void info(std::string_view type_and_name, const void* value, std::size_t size);
  void info(std::string_view name, std::string_view text);  // char[N]
  void info(std::string_view name, double value);
  void info(std::string_view name, int32_t value);
  void info(std::string_view name, uint64_t value);
  void info(std::string_view name, std::span<const double> values);  // double[N]
  void parameter(std::string_view name, int32_t value);
  void parameter(std::string_view name, float value);

  // Data: subscribes to a defined format and returns its msg_id (0, 1, ... in order).
  uint16_t subscribe(std::string_view format_name);
  // One data message: `payload` is the packed record, first field the uint64 timestamp.
  void data(uint16_t msg_id, const void* payload, std::size_t size) {
    char* out = reserve(3 + 2 + size);
    put_header(out, uint16_t(2 + size), 'D');
    std::memcpy(out + 3, &msg_id, 2);
    std::memcpy(out + 5, payload, size);
    commit(3 + 2 + size);
  }
  template <class Record>
  void data(uint16_t msg_id, const Record& record) {
    data(msg_id, &record, sizeof record);
  }
  void logged(Level level, uint64_t timestamp_us, std::string_view text);

  // Writes what is buffered, closes and renames the partial file to its final name. Throws
  // gnc::Error when a write or the rename fails.
  void finish();
  const std::filesystem::path& file() const { return file_; }
  // Bytes written so far, buffered ones included.
  uint64_t size() const { return written_ + used_; }

  void write_pending_on_signal() const override;

 private:
  static void put_header(char* out, uint16_t size, char type) {
    std::memcpy(out, &size, 2);
    out[2] = type;
  }
  // Room for a message of `bytes` at the buffer's end; commit(bytes) once it is complete.
  char* reserve(std::size_t bytes) {
    if (used_ + bytes > buffer_.size()) flush();
    return buffer_.data() + used_;
  }
  // The message is complete: from now on the signal handler may write it. (A release store: a
  // plain move on x86, and the compiler keeps the message's copy before it.)
  void commit(std::size_t bytes) { used_.store(used_.load(std::memory_order_relaxed) + bytes, std::memory_order_release); }
  void message(char type, std::string_view a, std::string_view b = {}, std::string_view c = {});
  void definition_only(const char* what) const;
  void flush();

  std::filesystem::path file_, partial_;
  int fd_ = -1;
  std::vector<char> buffer_;
  std::atomic<std::size_t> used_ = 0;     // bytes of complete messages in buffer_
  std::atomic<bool> writing_ = false;  // a write is under way: the handler leaves it alone
  uint64_t written_ = 0;
  uint16_t subscriptions_ = 0;
};

}  // namespace gnc::ulog
