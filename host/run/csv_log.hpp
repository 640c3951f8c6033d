// The run log: one CSV row per flight-computer tick. Numbers are written in their shortest
// round-trip form (std::to_chars), so the same run gives a byte-identical file. The last column,
// `schema_version`, is the layout's version (log_schema_version; CHANGELOG.md).
//
// Nothing is lost when a plugin crashes the process: while a log is open, a fatal signal
// first writes the rows buffered so far (common/fatal_signal.hpp).
#pragma once

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

#include "common/fatal_signal.hpp"

namespace gnc::run {

constexpr int log_schema_version = 1;

// How a column's numbers are written: a value that came through the ABI as float in float's
// shortest form (no spurious digits of the double it is carried in), a count or flag as an
// integer (tick 100000, not 1e+05).
enum class Number : unsigned char { float64, float32, integer };

struct Column {
  std::string name;  // with its unit, e.g. "z_m"
  Number number;
};

class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void begin(const std::vector<Column>& columns) = 0;
  virtual void row(const double* values) = 0;  // one value per column
  virtual void end() = 0;
};

class CsvLog final : public LogSink, public SavedOnSignal {
 public:
  explicit CsvLog(const std::filesystem::path& file);  // throws gnc::Error if it cannot open
  ~CsvLog() override;
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;
  void begin(const std::vector<Column>& columns) override;
  void row(const double* values) override;
  void end() override;

  // From the signal handler: the complete rows not yet written, with write(2) alone.
  void write_pending_on_signal() const override;

 private:
  void flush();
  void write_all(const char* data, std::size_t size);
  std::filesystem::path path_;
  int fd_ = -1;
  std::vector<Number> numbers_;
  std::vector<char> buffer_;  // fixed capacity: rows are formatted in place, no allocation
  // Bytes of complete rows in buffer_; set only once a row is complete. Atomic for the handler.
  std::atomic<std::size_t> used_ = 0;
  std::atomic<bool> writing_ = false;  // a write is under way: the handler leaves it alone
};

}  // namespace gnc::run
