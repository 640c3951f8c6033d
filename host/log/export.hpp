// What is read out of a ULog log (log/ulog_reader.hpp): CSV files, one per topic (as PX4's
// ulog2csv names them, `<stem>_<topic>_<multi_id>.csv`) and the wide flight-tick table gnclab's
// CSV log has (log.csv: one row per flight tick, the same columns and bytes as a run with
// [output] log_format = "csv" writes), a summary for `gnclab log info`, and the path rule of
// `gnclab log`: a run folder means its log.ulg.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "log/ulog_reader.hpp"
#include "run/csv_log.hpp"

namespace gnc::ulog {

// FILE.ulg as given; a folder: its log.ulg (or a run's log.ulg.partial when the run stopped).
// Throws gnc::Error saying what was looked for.
std::filesystem::path log_file_of(const std::filesystem::path& file_or_run_folder);

// One CSV per topic into `folder`, named from `stem`; returns the files written. Field names
// are identifiers (arrays `name_0`, nested `outer_inner`); numbers in their shortest round-trip
// form for their type, NaN empty, infinities inf / -inf.
std::vector<std::filesystem::path> export_topic_csvs(const Log& log, const std::filesystem::path& folder,
                                                     const std::string& stem);

// The wide flight-tick table of a gnclab log: each flight tick's truth, estimate, reference,
// error, command, motors, the sensors' readings held at the tick, the flags and the debug
// signals, in the columns of run::log_columns; a log cut short ends at its last complete tick.
// Throws gnc::Error when the log lacks a topic the table needs (not gnclab's).
struct FlightTable {
  std::vector<run::Column> columns;
  std::vector<double> values;  // row-major, columns.size() per row
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
};
FlightTable flight_table(const Log& log);
// The same table from a board's telemetry recording (firmware/telemetry_log.hpp): one row per
// frame received; the truth, the estimation error, the motors' thrust, the sensors and on_ground
// are NaN (a board sends none of them). Throws gnc::Error for a log that is not one.
FlightTable telemetry_table(const Log& log);
// The same as log.csv, byte for byte what a run with log_format = "csv" writes.
void export_flight_table(const Log& log, const std::filesystem::path& file);

// The lines of `gnclab log info`.
std::string describe(const Log& log);

}  // namespace gnc::ulog
