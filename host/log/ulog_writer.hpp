// A ULog writer (PX4's "ULog File Format", version 1, little endian): the header, the flag
// bits, then definitions (formats, info, parameters), then data (subscriptions, data and
// logged-text messages). It streams: every message is copied into one of a few fixed blocks;
// a full block goes to a writer thread, which writes it to the file while the caller fills the
// next, so memory stays bounded however long the run and the caller never waits for the kernel
// (copying Sim 3's 4.9 MB into the page cache takes ~1 ms of its ~20 ms flight, and now and
// then one write stalls for 4 ms). The caller waits only when every block is full and the file
// has not taken the oldest yet.
//
// The file is written as `<file>.partial` and renamed to `<file>` by finish(): a reader never
// takes a half-written log for a complete one, and a run stopped before finish() leaves the
// partial file, whose complete messages ULog readers open (the spec's truncated-tail rule).
// A process ended by a signal (a plugin's crash, compare's timeout, Ctrl-C) first writes the
// complete messages buffered so far (common/fatal_signal.hpp): the partial file ends on a
// whole message. Every block has its place in the file, so the handler writes each one not
// yet known to be written at its place (pwrite), the writer thread's block too: the same bytes
// at the same offset twice change nothing. The writer thread blocks the signals, so the handler
// runs in the caller's thread.
//
// Threading: one caller thread uses a Writer; the writer thread is its own.
// Nothing in the file comes from the wall clock: the header's timestamp is 0, so the same
// messages give the same bytes.
#pragma once

#include <array>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <span>
#include <string>
#include <string_view>
#include <thread>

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
  // The same for a packed record struct: its size known here, the copy is a few moves.
  template <class Record>
  void data(uint16_t msg_id, const Record& record) {
    static_assert(sizeof record <= 0xffff - 2, "a ULog message's payload is at most 65535 bytes");
    char* out = reserve(3 + 2 + sizeof record);
    put_header(out, uint16_t(2 + sizeof record), 'D');
    std::memcpy(out + 3, &msg_id, 2);
    std::memcpy(out + 5, &record, sizeof record);
    commit(3 + 2 + sizeof record);
  }
  void logged(Level level, uint64_t timestamp_us, std::string_view text);

  // Writes what is buffered, closes and renames the partial file to its final name. Throws
  // gnc::Error when a write or the rename fails.
  void finish();
  const std::filesystem::path& file() const { return file_; }
  // Bytes written so far, buffered ones included.
  uint64_t size() const { return current_offset_ + used_; }

  void write_pending_on_signal() const override;

 private:
  // A message's payload is at most 65535 bytes (its uint16 size): a block holds several. The
  // blocks' 2 MB (one huge page) ride through a stall of the file of ~5 ms of Sim 3's flight.
  static constexpr std::size_t block_bytes = 1 << 19;
  static constexpr std::size_t block_count = 4;
  // The blocks' memory: one huge page where the kernel gives one, faulted in at once (0.05 ms
  // here, against 0.9 ms for 512 pages of 4 KB).
  class Memory {
   public:
    explicit Memory(std::size_t bytes);  // throws std::bad_alloc
    ~Memory();
    Memory(const Memory&) = delete;
    Memory& operator=(const Memory&) = delete;
    char* data() const { return data_; }

   private:
    char* mapping_;
    std::size_t mapping_bytes_;
    char* data_;
  };
  struct Block {
    char* bytes = nullptr;
    uint64_t offset = 0;              // its place in the file
    std::size_t size = 0;             // bytes, once handed to the writer thread
    std::atomic<bool> queued = false;  // handed over and not yet written
  };

  static void put_header(char* out, uint16_t size, char type) {
    std::memcpy(out, &size, 2);
    out[2] = type;
  }
  // Room for a message of `bytes` at the current block's end; commit(bytes) once it is complete.
  char* reserve(std::size_t bytes) {
    if (used_.load(std::memory_order_relaxed) + bytes > block_bytes) [[unlikely]] hand_over();
    return current_bytes_ + used_;
  }
  // The message is complete: from now on the signal handler may write it. (A release store: a
  // plain move on x86, and the compiler keeps the message's copy before it.)
  void commit(std::size_t bytes) { used_.store(used_.load(std::memory_order_relaxed) + bytes, std::memory_order_release); }
  void message(char type, std::string_view a, std::string_view b = {}, std::string_view c = {});
  void definition_only(const char* what) const;
  [[gnu::noinline]] void hand_over();  // pass_on(), after throwing the writer thread's error if any
  void pass_on();      // the current block to the writer thread; the next becomes current
  void drain();        // hands over the current block, waits until all are written, ends the thread
  void write_blocks();  // [writer thread]
  void throw_if_write_failed() const;

  std::filesystem::path file_, partial_;
  Memory memory_{block_bytes * block_count};
  int fd_ = -1;
  std::array<Block, block_count> blocks_;
  // The block being filled. Changed by pass_on() alone, in an order the handler can follow:
  // used_ to 0, then current_offset_, then current_ (its block's offset is set before).
  std::atomic<std::size_t> current_ = 0;
  char* current_bytes_ = nullptr;
  std::atomic<uint64_t> current_offset_ = 0;
  std::atomic<std::size_t> used_ = 0;  // bytes of complete messages in the current block
  uint16_t subscriptions_ = 0;

  std::mutex mutex_;  // guards the queue's count and stopping_; the blocks' bytes need no lock
  std::condition_variable queue_changed_;
  std::size_t queue_first_ = 0, queue_size_ = 0;  // the queued blocks, in the file's order
  bool stopping_ = false;
  std::atomic<int> write_error_ = 0;  // the writer thread's errno, 0 while all is well
  std::thread thread_;
};

}  // namespace gnc::ulog
