#include "run/csv_log.hpp"

#include <charconv>
#include <cstring>
#include <fmt/format.h>

#include "common/error.hpp"

namespace gnc::run {

namespace {
constexpr std::size_t buffer_bytes = 1 << 16;
constexpr std::size_t max_number_chars = 32;  // "-1.2345678901234567e-308" fits
}  // namespace

CsvLog::CsvLog(const std::filesystem::path& file) : path_(file), buffer_(buffer_bytes) {
  file_ = std::fopen(file.c_str(), "wb");
  if (!file_)
    throw Error(fmt::format("cannot write the log '{}': {}; check the output folder",
                            file.string(), std::strerror(errno)));
}

CsvLog::~CsvLog() {
  if (file_) std::fclose(file_);
}

void CsvLog::begin(const std::vector<Column>& columns) {
  std::string header;
  numbers_.clear();
  for (const Column& c : columns) {
    if (!header.empty()) header += ',';
    header += c.name;
    numbers_.push_back(c.number);
  }
  header += '\n';
  // Out at once: a run that crashes before its first full buffer still leaves a readable log.
  if (std::fwrite(header.data(), 1, header.size(), file_) != header.size() || std::fflush(file_) != 0)
    throw Error(fmt::format("writing the log '{}' failed: {}", path_.string(), std::strerror(errno)));
}

void CsvLog::row(const double* values) {
  const std::size_t worst = numbers_.size() * (max_number_chars + 1) + 1;
  if (used_ + worst > buffer_.size()) flush();
  char* out = buffer_.data() + used_;
  char* const limit = buffer_.data() + buffer_.size();
  for (std::size_t i = 0; i < numbers_.size(); ++i) {
    if (i) *out++ = ',';
    switch (numbers_[i]) {
      case Number::float64: out = std::to_chars(out, limit, values[i]).ptr; break;
      case Number::float32: out = std::to_chars(out, limit, float(values[i])).ptr; break;
      case Number::integer: out = std::to_chars(out, limit, int64_t(values[i])).ptr; break;
    }
  }
  *out++ = '\n';
  used_ = std::size_t(out - buffer_.data());
}

void CsvLog::flush() {
  if (used_ && std::fwrite(buffer_.data(), 1, used_, file_) != used_)
    throw Error(fmt::format("writing the log '{}' failed: {}", path_.string(), std::strerror(errno)));
  used_ = 0;
}

void CsvLog::end() {
  flush();
  if (std::fflush(file_) != 0)
    throw Error(fmt::format("writing the log '{}' failed: {}", path_.string(), std::strerror(errno)));
}

}  // namespace gnc::run
