#include "compare/plan.hpp"

#include <cctype>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "compare/merge.hpp"
#include "scenario/scenario_table.hpp"
#include "scenario/toml_reader.hpp"

namespace gnc::compare {
namespace {

namespace fs = std::filesystem;

struct ScenarioFile {
  fs::path path;
  std::string text;
};

ScenarioFile read_file(const fs::path& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error))
    throw Error(fmt::format("{}: {}; check the path", path.string(),
                            fs::exists(path, error) ? "not a scenario file" : "no such scenario file"));
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  if (!stream)
    throw Error(fmt::format("{}: cannot read the scenario file; check its permissions", path.string()));
  return {path, std::move(text).str()};
}

// Parsed afresh for every variant: toml++ drops source positions when a table is copied.
toml::table parse(const ScenarioFile& file) {
  try {
    return toml::parse(std::string_view(file.text), file.path.string());
  } catch (const toml::parse_error& e) {
    throw Error(fmt::format("{}:{}:{}: invalid TOML: {}; fix the syntax", file.path.string(),
                            e.source().begin.line, e.source().begin.column, e.description()));
  }
}

std::string folder_name(const std::string& name) {
  std::string folder = name;
  for (char& c : folder)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  return folder;
}

// The scenario table with [[variant]] and [monte_carlo] removed (they belong to compare), as
// a variant.
Variant validate(std::string name, toml::table table, const ScenarioFile& file,
                 plugins::Registry& registry, bool from_variant_table) {
  table.erase("variant");
  table.erase("monte_carlo");
  Variant v{std::move(name), "", scenario::scenario_from_table(table, file.path, file.text, registry),
            from_variant_table, file.text};
  v.folder = folder_name(v.name);
  return v;
}

// A file's [[variant]] tables; null when it has none.
const toml::array* variant_tables(const toml::table& root, const scenario::Reader& reader) {
  const toml::node* node = root.get("variant");
  if (!node) return nullptr;
  const toml::array* array = node->as_array();
  if (!array || array->empty() || !array->is_array_of_tables())
    reader.fail(node->source(), "variant",
                fmt::format("expected [[variant]] tables (one per variant), got {}",
                            scenario::describe(*node)));
  return array;
}

std::string variant_name(const toml::table& variant, std::size_t index, const scenario::Reader& reader) {
  const scenario::Section section(reader, variant, fmt::format("variant[{}]", index));
  for (const char* shared : {"variant", "monte_carlo"})
    if (const toml::node* node = variant.get(shared))
      reader.fail(node->source(), section.key_path(shared),
                  "applies to every variant; set it at the top level of the scenario");
  if (const toml::node* simulation = variant.get("simulation"); simulation && simulation->is_table())
    if (const toml::node* seed = simulation->as_table()->get("seed"))
      reader.fail(seed->source(), section.key_path("simulation.seed"),
                  "the run seeds come from [monte_carlo] or --seeds/--seed-list; remove it");
  if (!variant.get("name")) section.missing("name", "give each variant a unique name");
  const std::string name = *section.string("name");
  if (name.empty()) reader.fail(variant.get("name")->source(), section.key_path("name"), "must not be empty");
  return name;
}

void add_variants(const ScenarioFile& file, plugins::Registry& registry, std::vector<Variant>& out) {
  const scenario::Reader reader(file.path.string());
  toml::table root = parse(file);
  const toml::array* variants = variant_tables(root, reader);
  if (!variants) {
    Variant v = validate("", std::move(root), file, registry, false);
    v.name = v.scenario.name;
    v.folder = folder_name(v.name);
    out.push_back(std::move(v));
    return;
  }
  for (std::size_t i = 0; i < variants->size(); ++i) {
    const std::string name = variant_name(*variants->get(i)->as_table(), i, reader);
    toml::table table = parse(file);
    toml::table overrides = std::move(*table["variant"].as_array()->get(i)->as_table());
    overrides.erase("name");
    try {
      merge_overrides(table, std::move(overrides), file.path.string());
      out.push_back(validate(name, std::move(table), file, registry, true));
    } catch (const Error& e) {
      throw Error(fmt::format("variant '{}': {}", name, e.what()));
    }
  }
}

// The files' [monte_carlo] settings must agree: every variant sees the same seeds and draws.
MonteCarlo shared_monte_carlo(const std::vector<ScenarioFile>& files, bool seeds_given) {
  std::optional<MonteCarlo> shared;
  fs::path from;
  for (const ScenarioFile& file : files) {
    const std::optional<MonteCarlo> mc = read_monte_carlo(parse(file), file.path.string());
    if (!mc) continue;
    if (shared && (!(mc->dispersion == shared->dispersion) ||
                   (!seeds_given && mc->seeds != shared->seeds)))
      throw Error(fmt::format("{} and {} have different [monte_carlo] settings; every variant "
                              "must see the same {}: make them equal{}",
                              from.string(), file.path.string(),
                              seeds_given ? "dispersions" : "seeds and dispersions",
                              seeds_given ? "" : ", or give --seeds/--seed-list"));
    if (!shared) shared = mc, from = file.path;
  }
  return shared.value_or(MonteCarlo{});
}

}  // namespace

Plan load_plan(const std::vector<fs::path>& paths, const std::optional<std::vector<uint64_t>>& seeds,
               plugins::Registry& registry) {
  std::vector<ScenarioFile> files;
  for (const fs::path& path : paths) files.push_back(read_file(path));
  Plan plan;
  for (const ScenarioFile& file : files) add_variants(file, registry, plan.variants);

  for (std::size_t i = 0; i < plan.variants.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const Variant &a = plan.variants[j], &b = plan.variants[i];
      if (a.folder != b.folder) continue;
      const std::string which = a.name == b.name
                                    ? fmt::format("two variants are named '{}'", a.name)
                                    : fmt::format("variants '{}' and '{}' share the folder name '{}'",
                                                  a.name, b.name, a.folder);
      throw Error(fmt::format("{} (in {} and {}); give each variant (or scenario) its own name",
                              which, a.scenario.file.string(), b.scenario.file.string()));
    }

  plan.monte_carlo = shared_monte_carlo(files, seeds.has_value());
  if (seeds) plan.monte_carlo.seeds = *seeds;
  if (plan.monte_carlo.seeds.empty())
    plan.monte_carlo.seeds = {plan.variants.front().scenario.simulation.seed};
  for (const Variant& v : plan.variants) {
    try {
      check_dispersion_fits(plan.monte_carlo.dispersion, v.scenario);
    } catch (const Error& e) {
      throw Error(fmt::format("variant '{}': {}", v.name, e.what()));
    }
  }
  return plan;
}

}  // namespace gnc::compare
