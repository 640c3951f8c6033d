#include "report/page.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <optional>
#include <set>

#include "report/assets.hpp"

namespace gnc::report {

std::string escape_html(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

std::string number(double v) { return std::isnan(v) ? "-" : fmt::format("{:.4g}", v); }

bool completed(const ReportRun& run) { return run.status == run::outcome_id(run::Outcome::completed); }

// A status in the words of run/outcome.hpp (whichever of its id or label the run recorded).
std::string status_label(const std::string& status) {
  const std::optional<run::Outcome> o = run::outcome_from_text(status);
  return o ? std::string(run::outcome_label(*o)) : status;
}

std::string percent(std::size_t count, std::size_t runs) {
  return runs ? fmt::format("{:.0f} %", 100.0 * double(count) / double(runs)) : "-";
}

// "scenario X · status completed · seed 1" for one run; counts and seeds for a comparison.
std::string meta_line(const ReportInput& input) {
  std::vector<std::string> parts;
  if (!input.scenario_name.empty())
    parts.push_back(fmt::format("scenario <b>{}</b>", escape_html(input.scenario_name)));
  const std::vector<ReportRun>& runs = input.runs;
  if (runs.size() == 1) {
    const ReportRun& run = runs.front();
    parts.push_back(fmt::format("status <b class=\"status-{}\">{}</b>{}", completed(run) ? "ok" : "failed",
                                escape_html(status_label(run.status)),
                                run.message.empty() ? "" : ": " + escape_html(run.message)));
    parts.push_back(fmt::format("seed {}", run.seed));
  } else if (!runs.empty()) {
    std::vector<std::string> variants;
    std::set<uint64_t> seeds;
    std::array<std::size_t, run::outcome_count> outcomes{};
    for (const ReportRun& run : runs) {
      if (std::find(variants.begin(), variants.end(), run.variant) == variants.end()) variants.push_back(run.variant);
      seeds.insert(run.seed);
      if (const auto o = run::outcome_from_text(run.status)) ++outcomes[std::size_t(*o)];
    }
    const bool contiguous = *seeds.rbegin() - *seeds.begin() + 1 == seeds.size();
    const std::string seed_text = seeds.size() == 1 ? fmt::format("seed {}", *seeds.begin())
                                  : contiguous      ? fmt::format("seeds {}-{}", *seeds.begin(), *seeds.rbegin())
                                                    : fmt::format("{} seeds", seeds.size());
    parts.push_back(fmt::format("{} variant{} x {}", variants.size(), variants.size() == 1 ? "" : "s", seed_text));
    // Every outcome some run had, in the vocabulary's order: "20 runs: 2 completed, 18 crashed".
    std::vector<std::string> ended;
    for (std::size_t i = 0; i < run::outcome_count; ++i)
      if (outcomes[i])
        ended.push_back(fmt::format("<b class=\"status-{}\">{} {}</b>", i == 0 ? "ok" : "failed", outcomes[i],
                                    run::outcome_words[i].label));
    parts.push_back(fmt::format("{} runs: {}", runs.size(), fmt::join(ended, ", ")));
  }
  std::string line;
  for (const std::string& p : parts) line += (line.empty() ? "" : " &middot; ") + p;
  return line;
}

// A cell's text: a single run's value ("never" where its -1 means so, as gnclab run prints
// it), or the statistics with the runs they are taken over.
std::string cell_text(const MetricCell& cell, std::size_t runs) {
  if (runs <= 1 && cell.count <= 1 && std::isnan(cell.median)) return cell.never ? "never" : number(cell.mean);
  std::string text = number(cell.median);
  if (std::isfinite(cell.median_low) || std::isfinite(cell.median_high))
    text += fmt::format(" <small>[{}, {}]</small>", number(cell.median_low), number(cell.median_high));
  // One small line under the median: mean ± std, worst, and over how many of the runs.
  std::vector<std::string> more;
  if (std::isfinite(cell.mean)) more.push_back(fmt::format("mean {} &plusmn; {}", number(cell.mean), number(cell.std)));
  if (!std::isnan(cell.worst)) more.push_back(fmt::format("worst {}", number(cell.worst)));
  more.push_back(fmt::format("<span class=\"over\">n {}/{}</span>", cell.count, runs));
  return text + fmt::format("<br><small>{}</small>", fmt::join(more, " &middot; "));
}

// One row per metric and one column per run or variant: tens of metrics read down a page. A
// comparison opens with how its runs ended: the success rate, then each other outcome's count.
std::string metrics_table(const MetricsTable& table) {
  if (table.columns.empty() || table.rows.empty()) return "<p>No metrics (no metrics.json).</p>\n";
  std::string out = "<table class=\"metrics\">\n<thead><tr><th>metric</th><th>unit</th>";
  for (const MetricsRow& row : table.rows)
    out += row.ranked || table.best_rule.empty()
               ? fmt::format("<th>{}</th>", escape_html(row.label))
               : fmt::format("<th class=\"unranked\" title=\"not every run completed its flight and mission: never marked best\">{}!</th>",
                             escape_html(row.label));
  out += "</tr></thead>\n<tbody>\n";
  const bool statistics = std::any_of(table.rows.begin(), table.rows.end(), [](const MetricsRow& r) { return r.runs > 1; });
  if (statistics) {
    out += "<tr data-metric=\"success\"><th>success</th><td>runs</td>";
    for (const MetricsRow& row : table.rows) {
      const std::size_t ok = row.outcomes[0];
      out += fmt::format("<td{}>{}/{} <small>{}</small></td>", ok < row.runs ? " class=\"bad\"" : "", ok, row.runs,
                         percent(ok, row.runs));
    }
    out += "</tr>\n";
    // Did it get there: the runs that completed the mission their guidance reports (ABI 1.1).
    if (std::any_of(table.rows.begin(), table.rows.end(), [](const MetricsRow& r) { return r.missions_reported > 0; })) {
      out += "<tr data-metric=\"missions_completed\"><th title=\"the runs whose guidance reported its mission "
             "complete (e.g. the last waypoint reached)\">mission completed</th><td>runs</td>";
      for (const MetricsRow& row : table.rows)
        out += row.missions_reported
                   ? fmt::format("<td{}>{}/{} <small>{}</small></td>", row.missions_completed < row.runs ? " class=\"bad\"" : "",
                                 row.missions_completed, row.runs, percent(row.missions_completed, row.runs))
                   : std::string("<td>-</td>");
      out += "</tr>\n";
    }
    for (std::size_t i = 1; i < run::outcome_count; ++i) {
      const bool any = std::any_of(table.rows.begin(), table.rows.end(), [&](const MetricsRow& r) { return r.outcomes[i] > 0; });
      if (!any && run::Outcome(i) != run::Outcome::crashed) continue;
      const run::OutcomeWords& w = run::outcome_words[i];
      out += fmt::format("<tr data-metric=\"{}\"><th title=\"{}\">{}</th><td>runs</td>", w.id, w.meaning, w.label);
      for (const MetricsRow& row : table.rows)
        out += fmt::format("<td{}>{}/{}</td>", row.outcomes[i] ? " class=\"bad\"" : "", row.outcomes[i], row.runs);
      out += "</tr>\n";
    }
  }
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const MetricColumn& column = table.columns[c];
    out += fmt::format("<tr data-metric=\"{0}\"><th>{0}</th><td>{1}</td>", escape_html(column.name),
                       escape_html(column.unit));
    for (const MetricsRow& row : table.rows) {
      const MetricCell cell = c < row.cells.size() ? row.cells[c] : MetricCell{};
      out += fmt::format("<td{}>{}</td>", cell.best ? " class=\"best\" title=\"best\"" : "", cell_text(cell, row.runs));
    }
    out += "</tr>\n";
  }
  out += "</tbody>\n</table>\n";
  if (!table.best_rule.empty())
    out += fmt::format("<p class=\"hint\">Shaded: {} n: the runs a statistic is taken over, of the "
                       "variant's runs.</p>\n", escape_html(table.best_rule));
  return out;
}

std::string failed_runs(const std::vector<ReportRun>& runs) {
  if (runs.size() < 2) return "";  // a single run's status is in the heading
  std::string out;
  for (const ReportRun& run : runs)
    if (!completed(run))
      out += fmt::format("<li>{} seed {}: <b>{}</b>{}</li>\n", escape_html(run.variant), run.seed,
                         escape_html(status_label(run.status)), run.message.empty() ? "" : ": " + escape_html(run.message));
  return out.empty() ? "" : "<h3>Runs that did not complete</h3>\n<ul class=\"failures\">\n" + out + "</ul>\n";
}

std::string chart_sections(const Layout& layout) {
  std::string out;
  for (std::size_t i = 0; i < layout.sections.size(); ++i) {
    const SectionSpec& section = layout.sections[i];
    // Three charts a row (x, y, z), four for the four commands and the four motors.
    out += fmt::format("<section class=\"charts\" id=\"section-{}\">\n<h2>{}</h2>\n<div class=\"grid{}\">\n", i,
                       escape_html(section.title), section.charts.size() == 4 ? " four" : "");
    for (const ChartSpec& chart : section.charts)
      out += fmt::format("<div class=\"chart{}\" id=\"chart-{}\"></div>\n", chart.xy ? " xy" : "", escape_html(chart.id));
    out += "</div>\n</section>\n";
  }
  return out;
}

}  // namespace

std::string render_page(const ReportInput& input, const MetricsTable& table, const Layout& layout,
                        const std::string& data_json) {
  std::string page = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{0}</title>\n"
      "<style>\n{1}\n{2}</style>\n</head>\n<body>\n<header>\n<h1>{0}</h1>\n<p class=\"meta\">{3}</p>\n"
      "<p class=\"hint\">Drag across a chart to zoom, double-click to reset, click a legend entry to "
      "hide or show its curve; PNG and CSV under a chart save it as a picture or its data. Curves "
      "are decimated for display (about 2000 points each, peaks kept); the metrics use every "
      "sample.</p>\n</header>\n"
      "<section id=\"metrics\">\n<h2>Metrics</h2>\n{4}{5}</section>\n",
      escape_html(input.title), assets::uplot_css, assets::page_css, meta_line(input), metrics_table(table),
      failed_runs(input.runs));
  page += chart_sections(layout);
  if (!input.scenario_text.empty())
    page += fmt::format("<section id=\"scenario\">\n<h2>Scenario</h2>\n<pre class=\"scenario\">{}</pre>\n</section>\n",
                        escape_html(input.scenario_text));
  page += fmt::format("<script type=\"application/json\" id=\"report-data\">{}</script>\n", data_json);
  page += fmt::format("<script>{}</script>\n<script>\n{}</script>\n</body>\n</html>\n", assets::uplot_js, assets::page_js);
  return page;
}

}  // namespace gnc::report
