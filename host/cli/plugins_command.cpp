#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/commands.hpp"
#include "common/json.hpp"

namespace gnc::cli {

const char* const plugins_help = R"(usage: gnclab plugins [--json]

Lists every plugin found (built-in folder, GNC_PLUGIN_PATH): id, kind, version, file, and each
parameter with its type, default, unit, range and help. --json prints the same as a JSON array.
)";

namespace {

const char* type_name(gnc_param_type type) {
  switch (type) {
    case GNC_PARAM_REAL: return "real";
    case GNC_PARAM_INT: return "int";
    case GNC_PARAM_BOOL: return "bool";
    case GNC_PARAM_STRING: return "string";
    case GNC_PARAM_REAL_ARRAY: return "real-array";
    case GNC_PARAM_MATRIX: return "matrix";
    default: return "?";
  }
}

std::string shape(const gnc_param_spec& p) {
  auto dim = [](uint32_t n) { return n ? std::to_string(n) : std::string("N"); };
  if (p.type == GNC_PARAM_REAL_ARRAY) return fmt::format("[{}]", dim(p.cols));
  if (p.type == GNC_PARAM_MATRIX) return fmt::format("[{}x{}]", dim(p.rows), dim(p.cols));
  return "";
}

std::string default_text(const gnc_param_spec& p, bool as_json) {
  switch (p.type) {
    case GNC_PARAM_BOOL: return p.default_number != 0 ? "true" : "false";
    case GNC_PARAM_STRING:
      return as_json ? json::quote(p.default_string ? p.default_string : "")
                     : fmt::format("\"{}\"", p.default_string ? p.default_string : "");
    case GNC_PARAM_REAL_ARRAY:
    case GNC_PARAM_MATRIX: {
      std::vector<std::string> rows;
      for (uint32_t r = 0; r < p.default_rows; ++r) {
        std::vector<std::string> cells;
        for (uint32_t c = 0; c < p.default_cols; ++c)
          cells.push_back(json::number(p.default_array[r * p.default_cols + c]));
        rows.push_back(fmt::format("[{}]", fmt::join(cells, ", ")));
      }
      if (p.type == GNC_PARAM_REAL_ARRAY) return rows.empty() ? "[]" : rows[0];
      return fmt::format("[{}]", fmt::join(rows, ", "));
    }
    default: return json::number(p.default_number);
  }
}

std::string range_text(const gnc_param_spec& p) {
  if (p.type == GNC_PARAM_BOOL) return "";
  if (p.type == GNC_PARAM_STRING) return p.choices ? fmt::format("one of {}", p.choices) : "";
  // A bound a plugin wrote as a float (its float pi) reads as that float, not as the double
  // carrying it (3.1415927, not 3.1415927410125732).
  auto bound = [](double v) {
    if (std::isinf(v)) return std::string(v < 0 ? "-inf" : "inf");
    return double(float(v)) == v ? fmt::format("{}", float(v)) : fmt::format("{}", v);
  };
  return fmt::format("[{}, {}]", bound(p.min_value), bound(p.max_value));
}

void print_text(const std::vector<const plugins::Plugin*>& all) {
  for (const plugins::Plugin* plugin : all) {
    const gnc_plugin_descriptor& d = *plugin->descriptor;
    fmt::print("{}  ({} {}, version {})\n  {}\n  file: {}\n", d.id, plugins::kind_name(d.kind),
               d.name, d.version, d.description, plugin->file.string());
    if (d.kind == GNC_KIND_ESTIMATOR) {
      const char* fields[] = {"x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "p", "q", "r"};
      std::vector<std::string> written;
      for (int i = 0; i < GNC_STATE_COUNT; ++i)
        if (d.writes_state & GNC_STATE_BIT(i)) written.emplace_back(fields[i]);
      fmt::print("  writes: {}\n", fmt::join(written, ", "));
    }
    for (uint32_t i = 0; i < d.param_count; ++i) {
      const gnc_param_spec& p = d.params[i];
      fmt::print("    {:<22} {:<12} = {}{}{}\n", p.name, fmt::format("{}{}", type_name(p.type), shape(p)),
                 default_text(p, false), *p.unit ? fmt::format(" {}", p.unit) : "",
                 range_text(p).empty() ? "" : fmt::format("  {}", range_text(p)));
      fmt::print("    {:<22} {}\n", "", p.help ? p.help : "");
    }
    fmt::print("\n");
  }
}

void print_json(const std::vector<const plugins::Plugin*>& all) {
  std::vector<std::string> items;
  for (const plugins::Plugin* plugin : all) {
    const gnc_plugin_descriptor& d = *plugin->descriptor;
    std::vector<std::string> params;
    for (uint32_t i = 0; i < d.param_count; ++i) {
      const gnc_param_spec& p = d.params[i];
      params.push_back(fmt::format(
          "{{\"name\": {}, \"type\": {}, \"rows\": {}, \"cols\": {}, \"default\": {}, \"unit\": {}, "
          "\"min\": {}, \"max\": {}, \"choices\": {}, \"help\": {}}}",
          json::quote(p.name), json::quote(type_name(p.type)), p.rows, p.cols, default_text(p, true),
          json::quote(p.unit ? p.unit : ""), json::number(p.min_value), json::number(p.max_value),
          p.choices ? json::quote(p.choices) : "null", json::quote(p.help ? p.help : "")));
    }
    items.push_back(fmt::format(
        "  {{\"id\": {}, \"kind\": {}, \"name\": {}, \"version\": {}, \"description\": {}, "
        "\"file\": {}, \"writes_state\": {}, \"parameters\": [{}]}}",
        json::quote(d.id), json::quote(plugins::kind_name(d.kind)), json::quote(d.name),
        json::quote(d.version), json::quote(d.description), json::quote(plugin->file.string()),
        d.writes_state, fmt::join(params, ", ")));
  }
  fmt::print("[\n{}\n]\n", fmt::join(items, ",\n"));
}

}  // namespace

int plugins_command(const Args& args) {
  bool as_json = false;
  for (const std::string& a : args) {
    if (a == "--json") as_json = true;
    else throw UsageError{fmt::format("unknown argument '{}'", a)};
  }
  const plugins::Registry registry = default_registry();
  const std::vector<const plugins::Plugin*> all = registry.all();
  if (as_json) print_json(all);
  else print_text(all);
  return exit_codes::ok;
}

}  // namespace gnc::cli
