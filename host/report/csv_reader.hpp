// Streaming reader of a numeric CSV (gnclab run's log.csv, thrust-bench readings): a header of
// column names, then rows of numbers.
// Holds one line at a time, so a log of any length reads in constant memory.
#pragma once

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace gnc::report {

class CsvReader {
 public:
  // Opens the file and reads the header; throws gnc::Error if it cannot.
  explicit CsvReader(const std::filesystem::path& file);

  const std::vector<std::string>& columns() const { return columns_; }

  // The next row, one value per column (nan, inf accepted). False at the end of the file.
  // Throws gnc::Error "<file>:<line>: ..." for a malformed row, except that a last line
  // without its newline that does not parse (a run killed mid-write) counts as the end.
  bool next(std::vector<double>& values);
  std::size_t line_number() const { return line_number_; }  // of the row next() last read

 private:
  bool parse(std::vector<double>& values, bool throw_on_error) const;
  [[noreturn]] void fail(const std::string& what) const;

  std::filesystem::path file_;
  std::ifstream in_;
  std::string line_;
  std::size_t line_number_ = 0;
  std::vector<std::string> columns_;
};

// The first value (the time) of the file's last newline-terminated row, read from the end of
// the file; nullopt when it has no such row.
std::optional<double> last_row_time(const std::filesystem::path& file);

}  // namespace gnc::report
