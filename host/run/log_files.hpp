// The log files of one run in its folder, as its scenario's [output] asks: log.ulg (ULog) or
// log.csv, or none. The other name's file from an earlier run, and a partial log.ulg.partial,
// are removed, so that no stale log sits beside this run's metrics.
#pragma once

#include <filesystem>
#include <memory>

#include "run/csv_log.hpp"
#include "run/simulation.hpp"
#include "run/ulog_recorder.hpp"

namespace gnc::run {

class RunLogFiles {
 public:
  // Opens the log (throws gnc::Error when it cannot); `enabled` false: no log at all.
  // `variant`: the compare variant flown ("" for none), an info entry of log.ulg.
  RunLogFiles(const scenario::Scenario& scenario, const std::filesystem::path& folder, bool enabled,
              const std::string& variant = {});
  RunLogs logs() const { return {csv_.get(), ulog_.get()}; }

 private:
  std::unique_ptr<CsvLog> csv_;
  std::unique_ptr<UlogRecorder> ulog_;
};

}  // namespace gnc::run
