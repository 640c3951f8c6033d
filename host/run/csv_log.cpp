#include "run/csv_log.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <string_view>
#include <unistd.h>

#include "common/error.hpp"
#include "common/fatal_signal.hpp"
#include "common/write_fully.hpp"

namespace gnc::run {

namespace {
constexpr std::size_t buffer_bytes = 1 << 16;
constexpr std::size_t max_number_chars = 32;  // "-1.2345678901234567e-308" fits
// Every row ends with its schema_version field.
constexpr std::string_view schema_field = ",1";
static_assert(log_schema_version == 1, "schema_field spells the version");

}  // namespace

CsvLog::CsvLog(const std::filesystem::path& file) : path_(file), buffer_(buffer_bytes) {
  fd_ = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw Error(fmt::format("cannot write the log '{}': {}; check the output folder",
                            file.string(), std::strerror(errno)));
}

CsvLog::~CsvLog() {
  stop_saving_on_signal(this);
  if (fd_ >= 0) ::close(fd_);
}

void CsvLog::write_all(const char* data, std::size_t size) {
  if (!write_fully(fd_, data, size))
    throw Error(fmt::format("writing the log '{}' failed: {}", path_.string(), std::strerror(errno)));
}

void CsvLog::write_pending_on_signal() const {
  if (writing_ || fd_ < 0) return;  // interrupted mid-write: what is written stays
  write_fully(fd_, buffer_.data(), used_);
}

void CsvLog::begin(const std::vector<Column>& columns) {
  std::string header;
  numbers_.clear();
  for (const Column& c : columns) {
    if (!header.empty()) header += ',';
    header += c.name;
    numbers_.push_back(c.number);
  }
  header += ",schema_version\n";
  // Out at once, so that even a run that crashes on its first tick leaves a readable log.
  write_all(header.data(), header.size());
  save_on_fatal_signal(this);
}

void CsvLog::row(const double* values) {
  const std::size_t worst = numbers_.size() * (max_number_chars + 1) + schema_field.size() + 1;
  if (used_ + worst > buffer_.size()) flush();
  char* const start = buffer_.data() + used_;
  char* out = start;
  char* const limit = buffer_.data() + buffer_.size();
  for (std::size_t i = 0; i < numbers_.size(); ++i) {
    if (i) *out++ = ',';
    switch (numbers_[i]) {
      case Number::float64: out = std::to_chars(out, limit, values[i]).ptr; break;
      case Number::float32: out = std::to_chars(out, limit, float(values[i])).ptr; break;
      case Number::integer: out = std::to_chars(out, limit, int64_t(values[i])).ptr; break;
    }
  }
  out = std::copy(schema_field.begin(), schema_field.end(), out);
  *out++ = '\n';
  used_ = std::size_t(out - buffer_.data());  // the row is complete: the handler may write it
}

void CsvLog::flush() {
  // Until used_ is back at 0 the handler must not write these rows a second time.
  writing_ = true;
  write_all(buffer_.data(), used_);
  used_ = 0;
  writing_ = false;
}

void CsvLog::end() {
  flush();
  stop_saving_on_signal(this);
}

}  // namespace gnc::run
