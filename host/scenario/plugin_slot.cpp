#include "scenario/plugin_slot.hpp"

#include <algorithm>
#include <fmt/format.h>

#include "common/error.hpp"
#include "common/suggest.hpp"

namespace gnc::scenario {
namespace {

std::vector<std::string> split_choices(std::string_view choices) {
  std::vector<std::string> values;
  for (std::size_t begin = 0;;) {
    const std::size_t end = choices.find('|', begin);
    values.emplace_back(choices.substr(begin, end - begin));
    if (end == std::string_view::npos) return values;
    begin = end + 1;
  }
}

ParamValue default_value(const gnc_param_spec& spec) {
  ParamValue value;
  value.type = spec.type;
  value.number = spec.default_number;
  value.string = spec.default_string ? spec.default_string : "";
  if (spec.default_array)
    value.array.assign(spec.default_array,
                       spec.default_array + spec.default_rows * spec.default_cols);
  value.rows = spec.default_rows;
  value.cols = spec.default_cols;
  return value;
}

ParamValue written_value(const Reader& reader, const gnc_param_spec& spec, const toml::node& node,
                         const std::string& key) {
  ParamValue value;
  value.type = spec.type;
  const Range range{spec.min_value, spec.max_value};
  switch (spec.type) {
    case GNC_PARAM_REAL:
      value.number = reader.as_number(node, key, range);
      break;
    case GNC_PARAM_INT:
      value.number = static_cast<double>(reader.as_integer(node, key, range));
      break;
    case GNC_PARAM_BOOL:
      value.number = reader.as_boolean(node, key) ? 1 : 0;
      break;
    case GNC_PARAM_STRING:
      value.string = spec.choices ? reader.as_choice(node, key, split_choices(spec.choices))
                                  : reader.as_string(node, key);
      break;
    case GNC_PARAM_REAL_ARRAY:
      value.array = reader.as_array(node, key, spec.cols, range);
      value.rows = 1;
      value.cols = static_cast<uint32_t>(value.array.size());
      break;
    case GNC_PARAM_MATRIX: {
      Matrix matrix = reader.as_matrix(node, key, spec.rows, spec.cols, range);
      value.array = std::move(matrix.values);
      value.rows = matrix.rows;
      value.cols = matrix.cols;
      break;
    }
    default:  // the registry refuses newer ABIs, so only a broken plugin gets here
      reader.fail(node.source(), key,
                  fmt::format("the plugin declares an unknown parameter type {}", spec.type));
  }
  return value;
}

// " (guidance plugins: a, b)", or why there is nothing to list.
std::string available(std::string_view kind, const std::vector<std::string>& ids) {
  if (ids.empty()) return fmt::format(" (no {} plugin is loaded: check the plugin folders)", kind);
  return fmt::format(" ({} plugins: {})", kind, fmt::join(ids, ", "));
}

const plugins::Plugin& find_plugin(const Section& slot, gnc_kind kind,
                                   const plugins::Registry& registry) {
  const std::string kind_text = plugins::kind_name(kind);
  const std::vector<std::string> of_kind = registry.ids_of_kind(kind);
  const toml::node* node = slot.find("plugin");
  if (!node)
    slot.missing("plugin", fmt::format("name the plugin with plugin = \"<id>\"{}",
                                       available(kind_text, of_kind)));
  const std::string key = slot.key_path("plugin");
  const std::string id = slot.reader().as_string(*node, key);
  const plugins::Plugin* plugin = nullptr;
  try {
    plugin = registry.find(id);
  } catch (const Error& e) {  // two libraries provide it
    slot.reader().fail(node->source(), key, e.what());
  }
  if (!plugin) {
    const std::string hint =
        of_kind.empty() ? available(kind_text, of_kind) : did_you_mean(id, of_kind);
    slot.reader().fail(node->source(), key,
                       fmt::format("unknown {} plugin '{}'{} ({})", kind_text, id, hint,
                                   registry.search_summary()));
  }
  if (plugin->descriptor->kind != kind)
    slot.reader().fail(node->source(), key,
                       fmt::format("'{}' is a {} plugin, not a {} plugin{}", id,
                                   plugins::kind_name(plugin->descriptor->kind), kind_text,
                                   available(kind_text, of_kind)));
  return *plugin;
}

}  // namespace

PluginChoice read_plugin_slot(const Section& slot, gnc_kind kind,
                              const plugins::Registry& registry) {
  const plugins::Plugin& plugin = find_plugin(slot, kind, registry);
  const gnc_plugin_descriptor& descriptor = *plugin.descriptor;
  const std::vector<gnc_param_spec> specs(descriptor.params,
                                          descriptor.params + descriptor.param_count);
  std::vector<std::string> names;
  for (const gnc_param_spec& spec : specs) names.emplace_back(spec.name);

  for (auto&& [key, value] : slot.table()) {
    if (key.str() == "plugin" || std::find(names.begin(), names.end(), key.str()) != names.end())
      continue;
    const std::string hint =
        names.empty() ? std::string(" (it takes no parameters)") : did_you_mean(key.str(), names);
    slot.reader().fail(key.source(), slot.key_path(key.str()),
                       fmt::format("unknown parameter of {}{}", descriptor.id, hint));
  }

  PluginChoice choice;
  choice.plugin = &plugin;
  choice.slot = slot.path();
  choice.source = slot.reader().where(slot.table().find("plugin")->first.source());
  for (const gnc_param_spec& spec : specs) {
    const toml::node* node = slot.find(spec.name);
    choice.params.push_back(node ? written_value(slot.reader(), spec, *node,
                                                 slot.key_path(spec.name))
                                 : default_value(spec));
  }
  return choice;
}

}  // namespace gnc::scenario
