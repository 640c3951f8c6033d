// A log sink for whole-run tests: keeps every row in memory, read back by column name.
#pragma once

#include <doctest/doctest.h>
#include <map>
#include <string>
#include <vector>

#include "run/csv_log.hpp"

namespace gnc::test {

class MemoryLog final : public run::LogSink {
 public:
  void begin(const std::vector<run::Column>& columns) override {
    for (std::size_t i = 0; i < columns.size(); ++i) index_[columns[i].name] = i;
    width_ = columns.size();
  }
  void row(const double* values) override { rows_.emplace_back(values, values + width_); }
  void end() override {}
  double at(std::size_t row, const std::string& column) const {
    REQUIRE(index_.count(column) == 1);
    return rows_.at(row)[index_.at(column)];
  }
  double last(const std::string& column) const { return at(rows_.size() - 1, column); }
  std::size_t size() const { return rows_.size(); }
  bool has(const std::string& column) const { return index_.count(column) == 1; }

 private:
  std::map<std::string, std::size_t> index_;
  std::size_t width_ = 0;
  std::vector<std::vector<double>> rows_;
};

}  // namespace gnc::test
