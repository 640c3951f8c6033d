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
constexpr const char* better_names[] = {"lower", "higher", "none"};
constexpr std::size_t bootstrap_resamples = 1000;
constexpr uint64_t bootstrap_seed = 0x67636c6162;  // fixed: the same values give the same interval
constexpr double meaningful_fraction = 0.01;        // medians at least 1 % apart

// The median of sorted values; NaN for none.
double sorted_median(const std::vector<double>& sorted) {
  const std::size_t n = sorted.size();
  if (n == 0) return nan;
  if (n % 2) return sorted[n / 2];
  const double a = sorted[n / 2 - 1], b = sorted[n / 2];
  return a == b ? a : (a + b) / 2;  // (inf + inf) / 2 stays inf
}

Statistics statistics(std::vector<double> values, Better better, std::size_t runs) {
  std::erase_if(values, [](double v) { return std::isnan(v); });
  if (values.empty()) return {nan, nan, nan, nan, nan, nan, nan, nan, 0, runs};
  const double n = double(values.size());
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / n;
  double sum_sq = 0;
  for (double v : values) sum_sq += (v - mean) * (v - mean);  // NaN once a value is infinite
  std::sort(values.begin(), values.end());
  const std::array<double, 2> interval = median_interval(values);
  return {mean, values.size() > 1 ? std::sqrt(sum_sq / (n - 1)) : 0.0, values.front(), values.back(),
          better == Better::higher ? values.front() : values.back(), sorted_median(values),
          interval[0], interval[1], values.size(), runs};
}

// Whether `a` is meaningfully better than `b` by the one rule (summary.hpp, summarize).
bool meaningfully_better(const Statistics& a, const Statistics& b, Better better) {
  const bool separated = better == Better::lower ? a.median_high < b.median_low : a.median_low > b.median_high;
  const double difference = std::fabs(a.median - b.median);  // NaN for inf - inf: not different
  const double scale = std::max(std::fabs(a.median), std::fabs(b.median));
  return separated && difference >= meaningful_fraction * scale;
}

void mark_best(Summary& summary) {
  for (std::size_t f = 0; f < summary.figures.size(); ++f) {
    const Better better = summary.figures[f].better;
    if (better == Better::none) continue;
    std::vector<VariantSummary*> ranked;
    for (VariantSummary& v : summary.variants)
      if (v.ranked && v.statistics[f].count > 0) ranked.push_back(&v);
    if (ranked.size() < 2) continue;  // nothing to rank against
    VariantSummary* best = ranked.front();
    for (VariantSummary* v : ranked) {
      const double m = v->statistics[f].median, b = best->statistics[f].median;
      if (better == Better::lower ? m < b : m > b) best = v;
    }
    const bool beats_all = std::all_of(ranked.begin(), ranked.end(), [&](const VariantSummary* v) {
      return v == best || meaningfully_better(best->statistics[f], v->statistics[f], better);
    });
    best->best[f] = beats_all;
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

// The summary's figures: "crashed" is an outcome, counted with the others, not a statistic.
std::vector<FigureInfo> summary_figures(const std::vector<RunOutcome>& runs) {
  std::vector<FigureInfo> figures = collect_figures(runs);
  std::erase_if(figures, [](const FigureInfo& f) { return f.name == "crashed"; });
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

// "18/20": a count with the runs it is out of.
std::string of_runs(std::size_t count, std::size_t runs) { return fmt::format("{}/{}", count, runs); }

std::string percent(std::size_t count, std::size_t runs) {
  return runs ? fmt::format("{:.0f} %", 100.0 * double(count) / double(runs)) : "-";
}

// The outcomes the count tables show: completed (the success rate) first, crashed always (the
// failure a reader asks about first), then every other outcome some run ended with.
std::vector<Outcome> shown_outcomes(const Summary& summary) {
  std::vector<Outcome> shown = {Outcome::completed, Outcome::crashed};
  for (std::size_t i = 0; i < run::outcome_count; ++i) {
    const Outcome o = Outcome(i);
    if (o == Outcome::completed || o == Outcome::crashed) continue;
    if (std::any_of(summary.variants.begin(), summary.variants.end(),
                    [&](const VariantSummary& v) { return v.counts[o] > 0; }))
      shown.push_back(o);
  }
  return shown;
}

bool any_mission(const Summary& summary) {
  return std::any_of(summary.variants.begin(), summary.variants.end(),
                     [](const VariantSummary& v) { return v.counts.missions_reported > 0; });
}

// The count tables: success rate, the mission's count where a guidance reports one (what a GNC
// person asks first: did it get there), then the outcomes.
std::vector<std::vector<std::string>> count_rows(const Summary& summary) {
  const std::vector<Outcome> shown = shown_outcomes(summary);
  const bool mission = any_mission(summary);
  std::vector<std::string> header = {"variant", "success"};
  if (mission) header.emplace_back("mission completed");
  for (Outcome o : shown) header.emplace_back(run::outcome_label(o));
  std::vector<std::vector<std::string>> rows = {header};
  for (const VariantSummary& v : summary.variants) {
    std::vector<std::string> row = {v.name + (v.ranked ? "" : "!"),
                                    percent(v.counts[Outcome::completed], v.counts.runs)};
    if (mission)
      row.push_back(v.counts.missions_reported ? of_runs(v.counts.missions_completed, v.counts.runs) : "-");
    for (Outcome o : shown) row.push_back(of_runs(v.counts[o], v.counts.runs));
    rows.push_back(std::move(row));
  }
  return rows;
}

// The figure cells of one variant: median (best marked), its interval, mean ± std, worst, n.
std::vector<std::string> figure_cells(const Statistics& s, bool best) {
  return {short_number(s.median) + (best ? "*" : " "),
          s.count ? fmt::format("{}..{}", short_number(s.median_low), short_number(s.median_high)) : "-",
          !s.count ? "-" : std::isfinite(s.mean) ? fmt::format("{}±{}", short_number(s.mean), short_number(s.std))
                                                 : short_number(s.mean),
          short_number(s.worst), of_runs(s.count, s.runs)};
}
const std::vector<std::string> figure_header = {"median ", "95% CI", "mean±std", "worst", "n"};

constexpr const char* ranking_note =
    "n: the runs a figure is taken over (completed runs; recovery_entered, shutdown: those where "
    "it happened) of all the variant's runs. Settling time inf: never settled.";
}  // namespace

const char* const best_rule =
    "best: the best median among the variants whose runs all completed (and all completed their "
    "mission, where the guidance reports one), when against every other such variant the 95 % "
    "bootstrap intervals of the medians do not overlap and the medians differ by >= 1 %; a "
    "variant with a failed run or an unfinished mission (!) is never best.";

namespace {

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
  // A step's time and size come from the reference: what was asked, not how well it was flown.
  if (name.ends_with("_at") || name.ends_with("_size")) return Better::none;
  return Better::lower;
}

double comparable(const run::Figure& figure) {
  if (!run::never_happened(figure)) return figure.value;
  // Never settled ranks last; an event that never happened is left out of its statistics.
  const bool step_time = figure.name.ends_with("_settling_time") || figure.name.ends_with("_rise_time");
  return step_time ? std::numeric_limits<double>::infinity() : nan;
}

Summary summarize(const std::vector<std::string>& variant_names, const std::vector<RunOutcome>& runs) {
  Summary summary;
  summary.figures = summary_figures(runs);
  for (std::size_t v = 0; v < variant_names.size(); ++v) {
    VariantSummary s;
    s.name = variant_names[v];
    for (const RunOutcome& r : runs) {
      if (r.variant != v) continue;
      ++s.counts.runs;
      ++s.counts.outcomes[std::size_t(r.outcome)];
      if (const run::Figure* mission = find_figure(r, "mission_completed")) {
        ++s.counts.missions_reported;
        s.counts.missions_completed += mission->value == 1;
      }
    }
    // Ranked: every run completed, and completed its mission where its guidance reports one
    // (ABI 1.1 report_mission): a variant that never reaches the waypoints is not "best".
    s.ranked = s.counts.all_completed() && s.counts.missions_completed == s.counts.missions_reported;
    for (const FigureInfo& f : summary.figures) {
      std::vector<double> values;
      for (const RunOutcome& r : runs)
        if (r.variant == v && r.outcome == Outcome::completed)
          if (const run::Figure* figure = find_figure(r, f.name)) values.push_back(comparable(*figure));
      s.statistics.push_back(statistics(std::move(values), f.better, s.counts.runs));
    }
    s.best.assign(summary.figures.size(), false);
    summary.variants.push_back(std::move(s));
  }
  mark_best(summary);
  return summary;
}

std::array<double, 2> median_interval(std::vector<double> values) {
  std::erase_if(values, [](double v) { return std::isnan(v); });
  const std::size_t n = values.size();
  if (n == 0) return {nan, nan};
  std::sort(values.begin(), values.end());
  if (values.front() == values.back()) return {values.front(), values.front()};  // every resample alike
  // Each resample draws n indices into the sorted values; its median is found by counting the
  // draws per index (O(n), no sort), so 10^5 runs stay cheap.
  SplitMix64 random(bootstrap_seed);  // monte_carlo.hpp: the same numbers everywhere
  std::vector<uint32_t> draws(n);
  std::vector<double> medians(bootstrap_resamples);
  for (double& median : medians) {
    std::fill(draws.begin(), draws.end(), 0);
    for (std::size_t i = 0; i < n; ++i) ++draws[random.next() % n];
    // The values of ranks (n - 1) / 2 and n / 2 (equal for odd n), ranks counted from 0.
    std::size_t seen = 0, index = 0;
    double low = nan;
    for (; index < n; ++index) {
      seen += draws[index];
      if (std::isnan(low) && seen > (n - 1) / 2) low = values[index];
      if (seen > n / 2) break;
    }
    const double high = values[index];
    median = low == high ? low : (low + high) / 2;
  }
  std::sort(medians.begin(), medians.end());
  // Percentiles 2.5 and 97.5 of the resampled medians.
  const auto at = [&](double q) { return medians[std::size_t(std::lround(q * double(medians.size() - 1)))]; };
  return {at(0.025), at(0.975)};
}

std::string format_table(const Summary& summary) {
  // Figures down, variants across: one group of cells per variant, its name above.
  std::vector<std::vector<std::string>> rows = {{"figure", "unit"}};
  for (std::size_t i = 0; i < summary.variants.size(); ++i)
    rows[0].insert(rows[0].end(), figure_header.begin(), figure_header.end());
  for (std::size_t f = 0; f < summary.figures.size(); ++f) {
    std::vector<std::string> row = {summary.figures[f].name, summary.figures[f].unit};
    for (const VariantSummary& v : summary.variants) {
      const auto cells = figure_cells(v.statistics[f], v.best[f]);
      row.insert(row.end(), cells.begin(), cells.end());
    }
    rows.push_back(std::move(row));
  }
  const std::size_t group_size = figure_header.size();
  std::vector<std::size_t> width = column_widths(rows);
  std::string names;
  for (std::size_t g = 0; g < summary.variants.size(); ++g) {
    const std::size_t first = 2 + group_size * g;
    std::size_t start = 0;
    for (std::size_t i = 0; i < first; ++i) start += width[i] + 2;
    std::size_t group = 2 * (group_size - 1);
    for (std::size_t i = 0; i < group_size; ++i) group += width[first + i];
    const VariantSummary& v = summary.variants[g];
    const std::string name = v.name + (v.ranked ? "" : "!");
    if (name.size() > group) width[first + group_size - 1] += name.size() - group;  // widen to fit
    names.resize(start, ' ');
    names += name;
  }
  return render(count_rows(summary), 1) + "\n" + names + "\n" + render(rows, 2, width) +
         fmt::format("* {}\n{}\n", best_rule, ranking_note);
}

std::string format_markdown(const Summary& summary) {
  const auto counts = count_rows(summary);
  std::string md;
  for (std::size_t r = 0; r < counts.size(); ++r) {
    md += fmt::format("| {} |\n", fmt::join(counts[r], " | "));
    if (r == 0) {
      md += "|---|";
      for (std::size_t i = 1; i < counts[0].size(); ++i) md += "--:|";
      md += "\n";
    }
  }
  md += "\n| figure | unit |";
  for (const VariantSummary& v : summary.variants)
    for (const std::string& column : figure_header)
      md += fmt::format(" {}{} {} |", v.name, v.ranked ? "" : "!", column.substr(0, column.find_last_not_of(' ') + 1));
  md += "\n|---|---|";
  for (std::size_t i = 0; i < summary.variants.size() * figure_header.size(); ++i) md += "--:|";
  md += "\n";
  for (std::size_t f = 0; f < summary.figures.size(); ++f) {
    md += fmt::format("| {} | {} |", summary.figures[f].name, summary.figures[f].unit);
    for (const VariantSummary& v : summary.variants) {
      std::vector<std::string> cells = figure_cells(v.statistics[f], false);
      cells[0].pop_back();  // the text table's room for '*'
      if (v.best[f]) cells[0] = fmt::format("**{}**", cells[0]);
      for (const std::string& cell : cells) md += fmt::format(" {} |", cell);
    }
    md += "\n";
  }
  return md + fmt::format("\nBold: {}\n{}\n", best_rule, ranking_note);
}

std::string format_summary_csv(const Summary& summary) {
  std::string csv = "variant,figure,unit,runs,count,median,median_low,median_high,mean,std,min,max,worst,"
                    "ranked,best,schema_version\n";
  for (const VariantSummary& v : summary.variants) {
    // The outcomes first, as figures of their own: the count of runs that ended so, out of
    // `runs`, with the rate as the mean.
    for (std::size_t i = 0; i < run::outcome_count; ++i) {
      const std::size_t n = v.counts.outcomes[i];
      csv += fmt::format("{},{},runs,{},{},,,,{},,,,,{},0,{}\n", csv_field(v.name), run::outcome_words[i].id,
                         v.counts.runs, n, v.counts.runs ? exact_number(double(n) / double(v.counts.runs)) : "",
                         int(v.ranked), csv_schema_version);
    }
    // The mission as a count of its own, as the outcomes: the runs that completed it.
    if (v.counts.missions_reported)
      csv += fmt::format("{},missions_completed,runs,{},{},,,,{},,,,,{},0,{}\n", csv_field(v.name), v.counts.runs,
                         v.counts.missions_completed,
                         exact_number(double(v.counts.missions_completed) / double(v.counts.runs)), int(v.ranked),
                         csv_schema_version);
    for (std::size_t f = 0; f < summary.figures.size(); ++f) {
      const Statistics& s = v.statistics[f];
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(v.name),
                         summary.figures[f].name, csv_field(summary.figures[f].unit), s.runs, s.count,
                         exact_number(s.median), exact_number(s.median_low), exact_number(s.median_high),
                         exact_number(s.mean), exact_number(s.std), exact_number(s.min), exact_number(s.max),
                         exact_number(s.worst), int(v.ranked), int(v.best[f]), csv_schema_version);
    }
  }
  return csv;
}

std::string format_summary_json(const Summary& summary, const Plan& plan,
                                const std::vector<RunOutcome>& runs) {
  const Dispersion& d = plan.monte_carlo.dispersion;
  json::Json figures = json::Json::array(), variants = json::Json::array(), run_items = json::Json::array();
  json::Json vocabulary = json::Json::array();
  for (const run::OutcomeWords& w : run::outcome_words)
    vocabulary.push_back({{"id", w.id}, {"label", w.label}, {"meaning", w.meaning}});
  for (const FigureInfo& f : summary.figures)
    figures.push_back({{"name", f.name}, {"unit", f.unit}, {"better", better_names[int(f.better)]}});
  for (std::size_t i = 0; i < summary.variants.size(); ++i) {
    const VariantSummary& v = summary.variants[i];
    json::Json stats = json::Json::object(), outcomes = json::Json::object();
    for (std::size_t f = 0; f < summary.figures.size(); ++f) {
      const Statistics& s = v.statistics[f];
      stats[summary.figures[f].name] = {{"runs", s.runs},
                                        {"count", s.count},
                                        {"median", json::number(s.median)},
                                        {"median_interval", {json::number(s.median_low), json::number(s.median_high)}},
                                        {"mean", json::number(s.mean)},
                                        {"std", json::number(s.std)},
                                        {"min", json::number(s.min)},
                                        {"max", json::number(s.max)},
                                        {"worst", json::number(s.worst)},
                                        {"best", bool(v.best[f])}};
    }
    for (std::size_t o = 0; o < run::outcome_count; ++o) outcomes[run::outcome_words[o].id] = v.counts.outcomes[o];
    const double success = v.counts.runs ? double(v.counts[Outcome::completed]) / double(v.counts.runs) : nan;
    variants.push_back({{"name", v.name},
                        {"folder", plan.variants[i].folder},
                        {"scenario", plan.variants[i].scenario.file.string()},
                        {"runs", v.counts.runs},
                        {"success_rate", json::number(success)},
                        {"ranked", v.ranked},
                        {"missions_reported", v.counts.missions_reported},
                        {"missions_completed", v.counts.missions_completed},
                        {"outcomes", std::move(outcomes)},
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
      {"outcomes", std::move(vocabulary)},
      {"best_rule", best_rule},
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
                       run::outcome_label(r.outcome), r.message);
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
