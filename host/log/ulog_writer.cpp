#include "log/ulog_writer.hpp"

#include <cerrno>
#include <csignal>
#include <fcntl.h>
#include <fmt/format.h>
#include <new>
#include <pthread.h>
#include <sys/mman.h>
#include <unistd.h>

#include "common/error.hpp"

namespace gnc::ulog {

namespace {

constexpr char magic[8] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35, 0x01};  // magic, version 1

// All of `size` bytes at `offset`, through partial writes and EINTR: async-signal-safe.
bool pwrite_fully(int fd, const char* data, std::size_t size, uint64_t offset) {
  while (size > 0) {
    const ssize_t n = ::pwrite(fd, data, size, off_t(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= std::size_t(n);
    offset += uint64_t(n);
  }
  return true;
}

constexpr std::size_t huge_page_bytes = 2 << 20;

}  // namespace

Writer::Memory::Memory(std::size_t bytes) {
  // Mapped with a huge page's room to spare, so that a huge page's boundary lies inside.
  mapping_bytes_ = bytes + huge_page_bytes;
  void* mapping = ::mmap(nullptr, mapping_bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapping == MAP_FAILED) throw std::bad_alloc();
  mapping_ = static_cast<char*>(mapping);
  const auto at = reinterpret_cast<std::uintptr_t>(mapping_);
  data_ = mapping_ + ((huge_page_bytes - at % huge_page_bytes) % huge_page_bytes);
  ::madvise(data_, bytes, MADV_HUGEPAGE);  // a hint: without it, 4 KB pages
  // Faulted in now, not in the flight.
  for (std::size_t at_byte = 0; at_byte < bytes; at_byte += 4096) data_[at_byte] = 0;
}

Writer::Memory::~Memory() { ::munmap(mapping_, mapping_bytes_); }

Writer::Writer(const std::filesystem::path& file) : file_(file), partial_(file.string() + ".partial") {
  fd_ = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0)
    throw Error(fmt::format("cannot write the log '{}': {}; check the output folder",
                            partial_.string(), std::strerror(errno)));
  for (std::size_t k = 0; k < block_count; ++k) blocks_[k].bytes = memory_.data() + k * block_bytes;
  current_bytes_ = blocks_[0].bytes;
  char* header = reserve(16);
  std::memcpy(header, magic, 8);
  std::memset(header + 8, 0, 8);  // the header's time: none (the file is deterministic)
  commit(16);
  // Flag bits: no compatible or incompatible flags, no appended data.
  char* flags = reserve(3 + 40);
  put_header(flags, 40, 'B');
  std::memset(flags + 3, 0, 40);
  commit(3 + 40);
  // The writer thread starts with the saved signals blocked (it inherits this thread's mask),
  // so that they reach the thread that fills the blocks.
  sigset_t all, previous;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, &previous);
  thread_ = std::thread([this] { write_blocks(); });
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  save_on_fatal_signal(this);
}

Writer::~Writer() {
  stop_saving_on_signal(this);
  if (fd_ < 0) return;
  drain();
  ::close(fd_);
}

void Writer::definition_only(const char* what) const {
  if (subscriptions_)
    throw Error(fmt::format("internal: ULog {} after the data section began ('{}')", what, file_.string()));
}

void Writer::message(char type, std::string_view a, std::string_view b, std::string_view c) {
  const std::size_t size = a.size() + b.size() + c.size();
  if (size > 0xffff)
    throw Error(fmt::format("internal: a ULog '{}' message of {} bytes (at most 65535) in '{}'", type,
                            size, file_.string()));
  char* out = reserve(3 + size);
  put_header(out, uint16_t(size), type);
  out += 3;
  for (std::string_view part : {a, b, c}) {
    std::memcpy(out, part.data(), part.size());
    out += part.size();
  }
  commit(3 + size);
}

void Writer::format(std::string_view format) {
  definition_only("format");
  message('F', format);
}

void Writer::info(std::string_view type_and_name, const void* value, std::size_t size) {
  if (type_and_name.size() > 255)
    throw Error(fmt::format("internal: the ULog info key '{}' is longer than 255 bytes", type_and_name));
  const char key_size = char(uint8_t(type_and_name.size()));
  message('I', std::string_view(&key_size, 1), type_and_name,
          std::string_view(static_cast<const char*>(value), size));
}

void Writer::info(std::string_view name, std::string_view text) {
  info(fmt::format("char[{}] {}", text.size(), name), text.data(), text.size());
}
void Writer::info(std::string_view name, double value) { info(fmt::format("double {}", name), &value, 8); }
void Writer::info(std::string_view name, int32_t value) { info(fmt::format("int32_t {}", name), &value, 4); }
void Writer::info(std::string_view name, uint64_t value) { info(fmt::format("uint64_t {}", name), &value, 8); }
void Writer::info(std::string_view name, std::span<const double> values) {
  info(fmt::format("double[{}] {}", values.size(), name), values.data(), values.size() * 8);
}

void Writer::parameter(std::string_view name, int32_t value) {
  definition_only("parameter");
  const std::string key = fmt::format("int32_t {}", name);
  const char key_size = char(uint8_t(key.size()));
  message('P', std::string_view(&key_size, 1), key, std::string_view(reinterpret_cast<const char*>(&value), 4));
}

void Writer::parameter(std::string_view name, float value) {
  definition_only("parameter");
  const std::string key = fmt::format("float {}", name);
  const char key_size = char(uint8_t(key.size()));
  message('P', std::string_view(&key_size, 1), key, std::string_view(reinterpret_cast<const char*>(&value), 4));
}

uint16_t Writer::subscribe(std::string_view format_name) {
  const uint16_t id = subscriptions_++;
  char head[3] = {0};  // multi_id 0, then the msg_id
  std::memcpy(head + 1, &id, 2);
  message('A', std::string_view(head, 3), format_name);
  return id;
}

void Writer::logged(Level level, uint64_t timestamp_us, std::string_view text) {
  char head[9];
  head[0] = char(level);
  std::memcpy(head + 1, &timestamp_us, 8);
  message('L', std::string_view(head, 9), text.substr(0, 0xffff - 9));
}

void Writer::write_pending_on_signal() const {
  if (fd_ < 0) return;
  // Oldest first, the current block last: a handler cut short leaves a prefix of the log.
  const std::size_t current = current_.load(std::memory_order_acquire);
  for (std::size_t i = 1; i < block_count; ++i) {
    const Block& b = blocks_[(current + i) % block_count];
    if (b.queued.load(std::memory_order_acquire)) pwrite_fully(fd_, b.bytes, b.size, b.offset);
  }
  const Block& b = blocks_[current];
  if (b.queued.load(std::memory_order_acquire)) pwrite_fully(fd_, b.bytes, b.size, b.offset);
  else pwrite_fully(fd_, b.bytes, used_.load(std::memory_order_acquire), current_offset_.load());
}

void Writer::throw_if_write_failed() const {
  if (const int error = write_error_.load())
    throw Error(fmt::format("writing the log '{}' failed: {}", partial_.string(), std::strerror(error)));
}

void Writer::hand_over() {
  throw_if_write_failed();
  pass_on();
}

void Writer::pass_on() {
  const std::size_t current = current_.load(std::memory_order_relaxed);
  const std::size_t next = (current + 1) % block_count;
  Block& b = blocks_[current];
  b.size = used_.load(std::memory_order_relaxed);
  b.queued.store(true, std::memory_order_release);
  {
    std::unique_lock lock(mutex_);
    ++queue_size_;
    queue_changed_.notify_all();
    // Bounded memory: the next block is free once the file has it.
    queue_changed_.wait(lock, [&] { return !blocks_[next].queued.load(std::memory_order_acquire); });
  }
  const uint64_t next_offset = b.offset + b.size;
  blocks_[next].offset = next_offset;
  used_.store(0, std::memory_order_release);
  current_offset_.store(next_offset, std::memory_order_release);
  current_.store(next, std::memory_order_release);
  current_bytes_ = blocks_[next].bytes;
}

void Writer::write_blocks() {
  // A batch thread does not preempt the one that woke it: woken by each hand-over, it waits
  // for a free processor or the flight's time slice to end (Sim 3's flight was preempted twice
  // per block, 21 times a run, on a loaded machine; 6 times so). A write can wait: the blocks
  // hold ~8 ms of the flight's records.
  const sched_param batch{};
  pthread_setschedparam(pthread_self(), SCHED_BATCH, &batch);  // may fail: then as before
  std::unique_lock lock(mutex_);
  while (true) {
    queue_changed_.wait(lock, [&] { return queue_size_ > 0 || stopping_; });
    if (queue_size_ == 0) return;  // stopping, and all written
    Block& b = blocks_[queue_first_];
    lock.unlock();
    if (!write_error_.load() && !pwrite_fully(fd_, b.bytes, b.size, b.offset)) write_error_ = errno;
    lock.lock();
    b.queued.store(false, std::memory_order_release);
    queue_first_ = (queue_first_ + 1) % block_count;
    --queue_size_;
    queue_changed_.notify_all();
  }
}

void Writer::drain() {
  if (!thread_.joinable()) return;
  if (used_.load(std::memory_order_relaxed) > 0) pass_on();
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  queue_changed_.notify_all();
  thread_.join();
}

void Writer::finish() {
  stop_saving_on_signal(this);
  drain();
  const int fd = fd_;
  fd_ = -1;
  const int close_error = ::close(fd) != 0 ? errno : 0;
  throw_if_write_failed();
  if (close_error)
    throw Error(fmt::format("writing the log '{}' failed: {}", partial_.string(), std::strerror(close_error)));
  std::error_code ec;
  std::filesystem::rename(partial_, file_, ec);
  if (ec)
    throw Error(fmt::format("cannot rename the log '{}' to '{}': {}", partial_.string(), file_.string(),
                            ec.message()));
}

}  // namespace gnc::ulog
