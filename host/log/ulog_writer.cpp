#include "log/ulog_writer.hpp"

#include <cerrno>
#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include "common/error.hpp"
#include "common/write_fully.hpp"

namespace gnc::ulog {

namespace {

// A message's payload is at most 65535 bytes (its uint16 size): the buffer holds two.
constexpr std::size_t buffer_bytes = 1 << 17;
constexpr char magic[8] = {'U', 'L', 'o', 'g', 0x01, 0x12, 0x35, 0x01};  // magic, version 1

}  // namespace

Writer::Writer(const std::filesystem::path& file)
    : file_(file), partial_(file.string() + ".partial"), buffer_(buffer_bytes) {
  fd_ = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0)
    throw Error(fmt::format("cannot write the log '{}': {}; check the output folder",
                            partial_.string(), std::strerror(errno)));
  char* header = reserve(16);
  std::memcpy(header, magic, 8);
  std::memset(header + 8, 0, 8);  // the header's time: none (the file is deterministic)
  commit(16);
  // Flag bits: no compatible or incompatible flags, no appended data.
  char* flags = reserve(3 + 40);
  put_header(flags, 40, 'B');
  std::memset(flags + 3, 0, 40);
  commit(3 + 40);
  save_on_fatal_signal(this);
}

Writer::~Writer() {
  stop_saving_on_signal(this);
  if (fd_ >= 0) {
    if (used_) write_fully(fd_, buffer_.data(), used_);
    ::close(fd_);
  }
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
  if (writing_ || fd_ < 0) return;  // interrupted mid-write: what is written stays
  write_fully(fd_, buffer_.data(), used_);
}

void Writer::flush() {
  // Until used_ is back at 0 the handler must not write these messages a second time.
  writing_ = true;
  if (!write_fully(fd_, buffer_.data(), used_))
    throw Error(fmt::format("writing the log '{}' failed: {}", partial_.string(), std::strerror(errno)));
  written_ += used_;
  used_ = 0;
  writing_ = false;
}

void Writer::finish() {
  stop_saving_on_signal(this);
  flush();
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0)
    throw Error(fmt::format("writing the log '{}' failed: {}", partial_.string(), std::strerror(errno)));
  std::error_code ec;
  std::filesystem::rename(partial_, file_, ec);
  if (ec)
    throw Error(fmt::format("cannot rename the log '{}' to '{}': {}", partial_.string(), file_.string(),
                            ec.message()));
}

}  // namespace gnc::ulog
