// The compare's summary as the HTML report's metrics table (host/report): the same statistics,
// counts and best marks as summary.md, so the page and the files never disagree; and the runs'
// own reports, which the compare report's runs table links to.
#pragma once

#include "compare/summary.hpp"
#include "report/report.hpp"

namespace gnc::compare {

report::MetricsTable report_table(const Summary& summary);

// At most this many runs that did not complete get their own report (besides the traced ones).
constexpr std::size_t failed_run_reports = 50;

// Writes each run's own report, <run folder>/report.html, for the runs a researcher opens first
// from the runs table: those the compare's report draws as traces (report::traced_runs: at most
// about 50) and the first `failed_run_reports` that did not complete, each with a log. Marks
// them `own_report` in `input` (whose runs are `runs`, in the same order). A compare of 10^5
// runs so writes about 100 reports, not 10^5; `gnclab report <run folder>` makes any other.
void write_run_reports(const Plan& plan, const std::vector<RunOutcome>& runs, report::ReportInput& input);

}  // namespace gnc::compare
