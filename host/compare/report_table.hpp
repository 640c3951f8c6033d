// The compare's summary as the HTML report's metrics table (host/report): the same statistics,
// counts and best marks as summary.md, so the page and the files never disagree.
#pragma once

#include "compare/summary.hpp"
#include "report/report.hpp"

namespace gnc::compare {

report::MetricsTable report_table(const Summary& summary);

}  // namespace gnc::compare
