#include "compare/report_table.hpp"

namespace gnc::compare {

report::MetricsTable report_table(const Summary& summary) {
  report::MetricsTable table;
  const report::Better better[] = {report::Better::lower, report::Better::higher, report::Better::none};
  for (const FigureInfo& f : summary.figures) table.columns.push_back({f.name, f.unit, better[int(f.better)]});
  for (const VariantSummary& v : summary.variants) {
    report::MetricsRow row;
    row.label = v.name;
    row.runs = v.counts.runs;
    row.outcomes = v.counts.outcomes;
    row.ranked = v.ranked;
    row.missions_reported = v.counts.missions_reported;
    row.missions_completed = v.counts.missions_completed;
    for (std::size_t f = 0; f < v.statistics.size(); ++f) {
      const Statistics& s = v.statistics[f];
      report::MetricCell cell;
      cell.mean = s.mean;
      cell.std = s.std;
      cell.worst = s.worst;
      cell.median = s.median;
      cell.median_low = s.median_low;
      cell.median_high = s.median_high;
      cell.count = s.count;
      cell.best = v.best[f];
      row.cells.push_back(cell);
    }
    table.rows.push_back(std::move(row));
  }
  table.best_rule = best_rule;
  return table;
}

}  // namespace gnc::compare
