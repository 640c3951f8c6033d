// Thrust-bench readings from a CSV file as a spreadsheet or a bench logger exports it.
#pragma once

#include <filesystem>
#include <vector>

#include "bench/thrust_fit.hpp"

namespace gnc::bench {

// Reads the readings of `file`: a header naming the columns motor (1-4), command_pct (0-100)
// and thrust_g in any order, then one reading per line. Other columns, text or numbers, are
// ignored. Read as spreadsheets write CSV (RFC 4180): a UTF-8 byte-order mark, fields in double
// quotes (with "" for a quote), spaces around fields (", " separators), CRLF line ends, blank
// lines and a last line without its newline are all accepted; every line is read. Throws
// gnc::Error "<file>:<line>: ..." for a missing column, an unclosed quote, a reading without
// the three values or one that is not a number in its range, and for a file without readings.
std::vector<Sample> read_measurements(const std::filesystem::path& file);

}  // namespace gnc::bench
