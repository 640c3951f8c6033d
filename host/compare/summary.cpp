#include "compare/summary.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "common/error.hpp"
#include "common/json.hpp"
#include "common/text_file.hpp"

namespace gnc::compare {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr const char* column_names[] = {"mean", "std", "worst"};
constexpr const char* better_names[] = {"lower", "higher", "none"};

Statistics statistics(std::vector<double> values, Better better) {
  std::erase_if(values, [](double v) { return std::isnan(v); });
  if (values.empty()) return {nan, nan, nan, nan, nan, 0};
  const double n = double(values.size());
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / n;
  double sum_sq = 0;
  for (double v : values) sum_sq += (v - mean) * (v - mean);  // NaN once a value is infinite
  const auto [min, max] = std::minmax_element(values.begin(), values.end());
  return {mean, values.size() > 1 ? std::sqrt(sum_sq / (n - 1)) : 0.0, *min, *max,
          better == Better::higher ? *min : *max, values.size()};
}

double column_value(const Statistics& s, int column) {
  return column == mean_column ? s.mean : column == std_column ? s.std : s.worst;
}

void mark_best(Summary& summary) {
  for (std::size_t f = 0; f < summary.figures.size(); ++f)
    for (int column = 0; column < 3; ++column) {
      if (summary.figures[f].better == Better::none) continue;
      // A smaller spread is better whichever way the figure points.
      const bool larger = summary.figures[f].better == Better::higher && column != std_column;
      std::vector<double> values;
      for (const VariantSummary& v : summary.variants) {
        const double value = column_value(v.statistics[f], column);
        if (!std::isnan(value)) values.push_back(value);
      }
      if (values.size() < 2) continue;
      const auto [low, high] = std::minmax_element(values.begin(), values.end());
      if (*low == *high) continue;  // no difference, nothing to mark
      const double best = larger ? *high : *low;
      for (VariantSummary& v : summary.variants)
        v.best[f][column] = column_value(v.statistics[f], column) == best;
    }
}

const run::Figure* find_figure(const RunOutcome& run, const std::string& name) {
  for (const run::Figure& f : run.figures)
    if (f.name == name) return &f;
  return nullptr;
}

// Every figure any run reported, in the order the runs report them.
std::vector<FigureInfo> collect_figures(const std::vector<RunOutcome>& runs) {
  std::vector<FigureInfo> figures;
  for (const RunOutcome& r : runs)
    for (const run::Figure& f : r.figures)
      if (std::none_of(figures.begin(), figures.end(),
                       [&](const FigureInfo& known) { return known.name == f.name; }))
        figures.push_back({f.name, f.unit, figure_better(f.name)});
  return figures;
}

// Four significant digits for people; the CSV and JSON carry full precision.
std::string short_number(double value) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{:.4g}", value);
}

// The CSV rule (host/compare/README.md): shortest round-trip; NaN empty; "inf", "-inf".
std::string exact_number(double value) {
  if (std::isnan(value)) return "";
  return fmt::format("{}", value);
}

std::string exact_figure(const run::Figure& figure) {
  return run::never_happened(figure) ? "never" : exact_number(figure.value);
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + '"';
}

std::string column_name(const FigureInfo& f) {
  std::string unit = f.unit;
  std::replace(unit.begin(), unit.end(), ' ', '_');
  return unit.empty() ? f.name : fmt::format("{}_{}", f.name, unit);
}

std::vector<std::string> count_cells(const Counts& c) {
  return {fmt::format("{}", c.runs),    fmt::format("{}", c.completed),
          fmt::format("{}", c.crashed), fmt::format("{}", c.failed),
          fmt::format("{}", c.signalled), fmt::format("{}", c.timed_out),
          fmt::format("{}", c.interrupted)};
}
const std::vector<std::string> count_header = {"runs", "completed", "crashed", "failed", "signal",
                                               "timeout", "interrupted"};

std::vector<std::size_t> column_widths(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows)
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (width.size() <= i) width.push_back(0);
      width[i] = std::max(width[i], row[i].size());
    }
  return width;
}

// Left-aligns the first `left` columns, right-aligns the rest, two spaces apart.
std::string render(const std::vector<std::vector<std::string>>& rows, std::size_t left,
                   const std::vector<std::size_t>& width) {
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i) line += "  ";
      line += i < left ? fmt::format("{:<{}}", row[i], width[i]) : fmt::format("{:>{}}", row[i], width[i]);
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out += line + '\n';
  }
  return out;
}

std::string render(const std::vector<std::vector<std::string>>& rows, std::size_t left) {
  return render(rows, left, column_widths(rows));
}

}  // namespace

Better figure_better(const std::string& name) {
  if (name == "flown" || name == "mission_completed" || name == "goals_reached") return Better::higher;
  if (name == "recovery_entered" || name == "shutdown" || name == "goal_count") return Better::none;
  return Better::lower;
}

double comparable(const run::Figure& figure) {
  if (!run::never_happened(figure)) return figure.value;
  // Never settled ranks last; an event that never happened is left out of its statistics.
  return figure.name.ends_with("_settling_time") ? std::numeric_limits<double>::infinity() : nan;
}

Summary summarize(const std::vector<std::string>& variant_names, const std::vector<RunOutcome>& runs) {
  Summary summary;
  summary.figures = collect_figures(runs);
  for (std::size_t v = 0; v < variant_names.size(); ++v) {
    VariantSummary s;
    s.name = variant_names[v];
    for (const RunOutcome& r : runs) {
      if (r.variant != v) continue;
      ++s.counts.runs;
      switch (r.outcome) {
        case Outcome::completed: ++s.counts.completed; break;
        case Outcome::crashed: ++s.counts.crashed; break;
        case Outcome::plugin_failed:
        case Outcome::non_finite:
        case Outcome::error: ++s.counts.failed; break;
        case Outcome::signalled: ++s.counts.signalled; break;
        case Outcome::timed_out: ++s.counts.timed_out; break;
        case Outcome::interrupted: ++s.counts.interrupted; break;
      }
    }
    for (const FigureInfo& f : summary.figures) {
      std::vector<double> values;
      for (const RunOutcome& r : runs)
        if (r.variant == v && r.outcome == Outcome::completed)
          if (const run::Figure* figure = find_figure(r, f.name)) values.push_back(comparable(*figure));
      s.statistics.push_back(statistics(std::move(values), f.better));
    }
    s.best.assign(summary.figures.size(), {false, false, false});
    summary.variants.push_back(std::move(s));
  }
  mark_best(summary);
  return summary;
}

std::string format_table(const Summary& summary) {
  std::vector<std::vector<std::string>> counts = {{"variant"}};
  counts[0].insert(counts[0].end(), count_header.begin(), count_header.end());
  for (const VariantSummary& v : summary.variants) {
    counts.push_back({v.name});
    const auto cells = count_cells(v.counts);
    counts.back().insert(counts.back().end(), cells.begin(), cells.end());
  }

  // Figures down, variants across: one group of mean, std, worst per variant, its name above.
  std::vector<std::vector<std::string>> rows = {{"figure", "unit"}};
  for (std::size_t i = 0; i < summary.variants.size(); ++i)
    rows[0].insert(rows[0].end(), {"mean ", "std ", "worst "});
  for (std::size_t f = 0; f < summary.figures.size(); ++f) {
    std::vector<std::string> row = {summary.figures[f].name, summary.figures[f].unit};
    for (const VariantSummary& v : summary.variants)
      for (int column = 0; column < 3; ++column)
        row.push_back(short_number(column_value(v.statistics[f], column)) +
                      (v.best[f][column] ? "*" : " "));
    rows.push_back(std::move(row));
  }
  std::vector<std::size_t> width = column_widths(rows);
  std::string names;
  for (std::size_t g = 0; g < summary.variants.size(); ++g) {
    const std::size_t first = 2 + 3 * g;
    std::size_t start = 0;
    for (std::size_t i = 0; i < first; ++i) start += width[i] + 2;
    const std::size_t group = width[first] + width[first + 1] + width[first + 2] + 4;
    const std::string& name = summary.variants[g].name;
    if (name.size() > group) width[first + 2] += name.size() - group;  // widen to fit the name
    names.resize(start, ' ');
    names += name;
  }
  return render(counts, 1) + "\n" + names + "\n" + render(rows, 2, width) +
         "* best of the variants in its column, over completed runs only. Settling time inf: never "
         "settled; recovery_entered, shutdown: over the runs where they happened, unmarked.\n";
}

std::string format_markdown(const Summary& summary) {
  std::string md = "| variant | " + fmt::format("{}", fmt::join(count_header, " | ")) + " |\n|---|";
  for (std::size_t i = 0; i < count_header.size(); ++i) md += "--:|";
  md += "\n";
  for (const VariantSummary& v : summary.variants)
    md += fmt::format("| {} | {} |\n", v.name, fmt::join(count_cells(v.counts), " | "));
  md += "\n| figure | unit |";
  for (const VariantSummary& v : summary.variants)
    for (const char* column : column_names) md += fmt::format(" {} {} |", v.name, column);
  md += "\n|---|---|";
  for (std::size_t i = 0; i < summary.variants.size() * 3; ++i) md += "--:|";
  md += "\n";
  for (std::size_t f = 0; f < summary.figures.size(); ++f) {
    md += fmt::format("| {} | {} |", summary.figures[f].name, summary.figures[f].unit);
    for (const VariantSummary& v : summary.variants)
      for (int column = 0; column < 3; ++column) {
        const std::string value = short_number(column_value(v.statistics[f], column));
        md += v.best[f][column] ? fmt::format(" **{}** |", value) : fmt::format(" {} |", value);
      }
    md += "\n";
  }
  return md + "\nBold: the best of the variants in its column, over completed runs only. "
              "Settling time inf: never settled; recovery_entered, shutdown: over the runs where "
              "they happened, unmarked.\n";
}

std::string format_summary_csv(const Summary& summary) {
  std::string csv = "variant,figure,unit,count,mean,std,min,max,worst,best_mean,best_std,best_worst,schema_version\n";
  for (const VariantSummary& v : summary.variants)
    for (std::size_t f = 0; f < summary.figures.size(); ++f) {
      const Statistics& s = v.statistics[f];
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(v.name),
                         summary.figures[f].name, csv_field(summary.figures[f].unit),
                         s.count, exact_number(s.mean), exact_number(s.std),
                         exact_number(s.min), exact_number(s.max), exact_number(s.worst),
                         int(v.best[f][0]), int(v.best[f][1]), int(v.best[f][2]),
                         csv_schema_version);
    }
  return csv;
}

std::string format_summary_json(const Summary& summary, const Plan& plan,
                                const std::vector<RunOutcome>& runs) {
  const Dispersion& d = plan.monte_carlo.dispersion;
  json::Json figures = json::Json::array(), variants = json::Json::array(), run_items = json::Json::array();
  for (const FigureInfo& f : summary.figures)
    figures.push_back({{"name", f.name}, {"unit", f.unit}, {"better", better_names[int(f.better)]}});
  for (std::size_t i = 0; i < summary.variants.size(); ++i) {
    const VariantSummary& v = summary.variants[i];
    json::Json stats = json::Json::object();
    for (std::size_t f = 0; f < summary.figures.size(); ++f) {
      const Statistics& s = v.statistics[f];
      json::Json best = json::Json::array();
      for (int column = 0; column < 3; ++column)
        if (v.best[f][column]) best.push_back(column_names[column]);
      stats[summary.figures[f].name] = {
          {"count", s.count},          {"mean", json::number(s.mean)}, {"std", json::number(s.std)},
          {"min", json::number(s.min)}, {"max", json::number(s.max)},   {"worst", json::number(s.worst)},
          {"best", std::move(best)}};
    }
    const Counts& c = v.counts;
    variants.push_back({{"name", v.name},
                        {"folder", plan.variants[i].folder},
                        {"scenario", plan.variants[i].scenario.file.string()},
                        {"runs", c.runs},
                        {"completed", c.completed},
                        {"crashed", c.crashed},
                        {"failed", c.failed},
                        {"signalled", c.signalled},
                        {"timed_out", c.timed_out},
                        {"interrupted", c.interrupted},
                        {"figures", std::move(stats)}});
  }
  for (const RunOutcome& r : runs)
    run_items.push_back({{"variant", plan.variants[r.variant].name},
                         {"seed", r.seed},
                         {"outcome", outcome_name(r.outcome)},
                         {"message", r.message},
                         {"end_time_s", json::number(r.end_time_s)},
                         {"ticks", r.ticks},
                         {"folder", r.folder.string()}});
  const json::Json doc = {
      {"schema_version", summary_schema_version},
      {"seeds", plan.monte_carlo.seeds},
      {"dispersion",
       {{"mass_rel", json::number(d.mass_rel)},
        {"inertia_rel", json::number(d.inertia_rel)},
        {"motor_strength_rel", json::number(d.motor_strength_rel)},
        {"initial_position_m",
         {json::number(d.initial_position_m[0]), json::number(d.initial_position_m[1]),
          json::number(d.initial_position_m[2])}}}},
      {"figures", std::move(figures)},
      {"variants", std::move(variants)},
      {"runs", std::move(run_items)}};
  return json::dump(doc);
}

std::string format_runs_csv(const Plan& plan, const std::vector<RunOutcome>& runs) {
  const std::vector<FigureInfo> figures = collect_figures(runs);
  const Dispersion& d = plan.monte_carlo.dispersion;
  std::string csv = "variant,seed,outcome,end_time_s,ticks";
  // Appending piece by piece: GCC 12 warns falsely (-Wrestrict) about "," + std::string.
  const auto add = [&csv](const std::string& field) { (csv += ',') += field; };
  for (const auto& [name, value] : draw_values(d, Draw{})) add(name);
  for (const FigureInfo& f : figures) add(column_name(f));
  csv += ",message,schema_version\n";
  for (const RunOutcome& r : runs) {
    csv += fmt::format("{},{},{},{},{}", csv_field(plan.variants[r.variant].name), r.seed,
                       outcome_name(r.outcome), exact_number(r.end_time_s), r.ticks);
    for (const auto& [name, value] : draw_values(d, draw(d, r.seed))) add(exact_number(value));
    for (const FigureInfo& f : figures) {
      const run::Figure* figure = find_figure(r, f.name);
      add(figure ? exact_figure(*figure) : std::string());
    }
    add(csv_field(r.message));
    add(std::to_string(csv_schema_version));
    csv += '\n';
  }
  return csv;
}

std::string format_failures(const Plan& plan, const std::vector<RunOutcome>& runs,
                            std::size_t at_most) {
  std::string out;
  std::size_t listed = 0, failed = 0;
  for (const RunOutcome& r : runs) {
    if (r.outcome == Outcome::completed) continue;
    if (++failed > at_most) continue;
    out += fmt::format("  {} seed {}: {}: {}\n", plan.variants[r.variant].name, r.seed,
                       outcome_name(r.outcome), r.message);
    ++listed;
  }
  if (failed > listed) out += fmt::format("  ... and {} more (runs.csv lists every run)\n", failed - listed);
  return out;
}

void write_summary_files(const std::filesystem::path& folder, const Summary& summary,
                         const Plan& plan, const std::vector<RunOutcome>& runs) {
  write_text_file(folder / "summary.csv", format_summary_csv(summary));
  write_text_file(folder / "summary.json", format_summary_json(summary, plan, runs));
  write_text_file(folder / "summary.md", format_markdown(summary));
  write_text_file(folder / "runs.csv", format_runs_csv(plan, runs));
}

}  // namespace gnc::compare
