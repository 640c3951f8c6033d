// What the report draws: display signals computed from log columns, and the charts that show
// them, in the thesis's order. Heights point up: the state's z (down) is shown as -z.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace gnc::report {

// scale * (column - minus_column); with `wrap_angle` the difference is first wrapped to
// [-pi, pi], so a yaw error near +-180 deg does not jump by a full turn.
struct SignalSpec {
  std::string key;           // e.g. "height", "est.height", "err.height"
  std::string column;
  std::string minus_column;  // empty: none
  double scale = 1;
  bool wrap_angle = false;
  bool square_root = false;  // scale * sqrt(column): a standard deviation from a variance
};

struct SeriesSpec {
  std::string signal;    // time charts: the y signal; XY chart: the x signal
  std::string signal_y;  // XY chart only
  std::string label;     // "truth", "estimate", "reference", ...
  std::string kind;      // truth, estimate, reference, error, command, actual, signal: the style
};

struct ChartSpec {
  std::string id;  // the page's element id is "chart-<id>"
  std::string title;
  std::string unit;
  bool xy = false;
  // XY charts: what the axes show, "<direction>: <quantity> [m]"; the series' signal is drawn
  // up (vertical), its signal_y across (horizontal).
  std::string horizontal, vertical;
  std::vector<SeriesSpec> series;
};

struct SectionSpec {
  std::string title;
  std::vector<ChartSpec> charts;
};

struct Layout {
  std::vector<SignalSpec> signals;
  std::vector<SectionSpec> sections;
};

// The debug-signal column that declares the variance of a state field (plugin_api/README.md):
// "<slot>.var_<field>_<unit squared>", e.g. "navigation[1].var_z_m^2" for z_m; the last such
// column (the last estimator of the chain to declare it); empty when none does.
std::string variance_column(const std::vector<std::string>& columns, const std::string& state_column);

// Every chart the columns allow (the union of the columns of the runs drawn).
Layout make_layout(const std::vector<std::string>& columns);

// Removes the series with a signal `keep` rejects, then the charts and sections left empty,
// then the signals no series uses.
void prune(Layout& layout, const std::function<bool(const std::string& signal)>& keep);

}  // namespace gnc::report
