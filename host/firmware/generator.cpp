#include "firmware/generator.hpp"

#include "firmware/image_build.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <set>
#include <sstream>

#include "common/error.hpp"
#include "firmware/host_design.hpp"
#include "firmware/static_catalog.hpp"
#include "run/flight_computer.hpp"
#include "sim/vehicle.hpp"

namespace gnc::firmware {

namespace fs = std::filesystem;

namespace {

// Exact literals: hexadecimal floating point carries every bit of the value.
std::string real(double v) {
  if (std::isnan(v)) throw Error("NaN");
  if (std::isinf(v)) return v > 0 ? "__builtin_huge_val()" : "-__builtin_huge_val()";
  return fmt::format("{:a}", v);
}
std::string single(float v) {
  if (std::isinf(v)) return v > 0 ? "__builtin_huge_valf()" : "-__builtin_huge_valf()";
  return fmt::format("{:a}f", v);
}
std::string singles(const float* v, int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + single(v[i]);
  return "{" + s + "}";
}

std::string c_literal(std::string_view text) {
  std::string s = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') s += fmt::format("\\{}", c);
    else if (c >= 0x20 && c < 0x7F) s += c;
    else s += fmt::format("\\{:03o}", static_cast<unsigned char>(c));
  }
  return s + "\"";
}

uint32_t fnv1a(std::string_view text) {
  uint32_t hash = 2166136261u;
  for (const char c : text) hash = (hash ^ static_cast<unsigned char>(c)) * 16777619u;
  return hash;
}

struct Selected {
  const scenario::PluginChoice* choice;
  const char* role;
  const CatalogPlugin* plugin;
};

const CatalogPlugin& static_build(const scenario::PluginChoice& choice) {
  const gnc_plugin_descriptor& d = *choice.plugin->descriptor;
  const CatalogPlugin* plugin = find_static_plugin(d.id);
  if (!plugin)
    throw Error(fmt::format(
        "{}: {} '{}' has no static build, so it cannot go into a firmware image: it comes from "
        "{}, not from the built-in plugins; add it to plugins/ with gnc_add_builtin_plugin (its "
        "GNC_PLUGIN(Class) line gives the static descriptor), or select a built-in plugin",
        choice.source.str(), choice.slot, d.id, choice.plugin->file.string()));
  if (plugin->descriptor->param_count != choice.params.size())
    throw Error(fmt::format("{}: {} '{}': its static build has {} parameters but the loaded "
                            "plugin ({}) has {}; rebuild gnclab so both come from one source",
                            choice.source.str(), choice.slot, d.id,
                            plugin->descriptor->param_count, choice.plugin->file.string(),
                            choice.params.size()));
  return *plugin;
}

std::string param_values(std::size_t index, const Selected& s, const gnc_vehicle& vehicle,
                         std::string& arrays) {
  const gnc_plugin_descriptor& d = *s.plugin->descriptor;
  const std::vector<scenario::ParamValue> params = board_params(*s.choice, vehicle);
  std::string rows;
  for (std::size_t k = 0; k < params.size(); ++k) {
    const scenario::ParamValue& p = params[k];
    std::string array = "nullptr";
    try {
      if (!p.array.empty()) {
        array = fmt::format("plugin{}_param{}", index, k);
        std::string values;
        for (std::size_t i = 0; i < p.array.size(); ++i)
          values += fmt::format("{}{}", i == 0 ? "\n    " : i % 4 ? ", " : ",\n    ",
                                 real(p.array[i]));
        arrays += fmt::format("constexpr double {}[] = {{{}}};\n", array, values);
      }
      const scenario::ParamValue& written = s.choice->params[k];
      const bool on_host = p.string != written.string || p.array != written.array;
      rows += fmt::format("    {{{}, {}, {}, {}, {}}},  // {}{}\n", real(p.number),
                          c_literal(p.string), array, p.rows, p.cols, d.params[k].name,
                          on_host ? " (resolved on the host: host/firmware/host_design.hpp)" : "");
    } catch (const Error&) {
      throw Error(fmt::format("{}: {} '{}': parameter '{}' is NaN, which cannot be baked into "
                              "a firmware image; give it a number",
                              s.choice->source.str(), s.choice->slot, d.id, d.params[k].name));
    }
  }
  return fmt::format("constexpr gnc_param_value plugin{}_params[] = {{\n{}}};\n", index,
                     rows.empty() ? "    {}\n" : rows);
}

std::string vehicle_literal(const gnc_vehicle& v) {
  return fmt::format(
      "{{sizeof(gnc_vehicle), {},\n     {},\n     {}, {},\n     {}, {}, {}, {}, {},\n     {{{}}}}}",
      single(v.mass_kg),
      singles(v.inertia_kg_m2, 9), singles(v.arm_x_m, 4), singles(v.arm_y_m, 4),
      single(v.yaw_coeff_m), single(v.gravity_m_s2), singles(v.max_thrust_N, 4),
      single(v.idle_thrust_N), single(v.flight_rate_hz), fmt::join(v.rotor_spin, ", "));
}

std::string esc_literal(const flight::EscProfile& e) {
  return fmt::format("{{{}, {}, {}, {}}}", singles(e.offset_g, 4), singles(e.grams_per_command, 4),
                     single(e.idle_command), single(e.weakest_max_g));
}

std::string flight_literal(const flight::FlightConfig& c) {
  const flight::SupervisorConfig& s = c.supervisor;
  return fmt::format(
      "{{.rate_hz = {}, .saturation = {}, .feedback_truth = {}, .calibration_s = {},\n"
      "     .stop_at_s = {},\n"
      "     .supervisor = {{.linear_range_restriction = {}, .recovery_rad = {},\n"
      "                    .resume_rad = {}, .shutdown_rad = {}, .resume_rate_rad_s = {}}}}}",
      single(c.rate_hz), c.saturation, c.feedback_truth, single(c.calibration_s),
      single(c.stop_at_s), s.linear_range_restriction, single(s.recovery_rad),
      single(s.resume_rad), single(s.shutdown_rad), single(s.resume_rate_rad_s));
}

}  // namespace

GeneratedImage generate_image(const scenario::Scenario& sc) {
  std::vector<Selected> selected;
  selected.push_back({&sc.guidance, "guidance", nullptr});
  for (const scenario::PluginChoice& n : sc.navigation) selected.push_back({&n, "navigation", nullptr});
  selected.push_back({&sc.controller, "controller", nullptr});
  if (sc.recovery_controller)
    selected.push_back({&*sc.recovery_controller, "recovery_controller", nullptr});
  for (Selected& s : selected) s.plugin = &static_build(*s.choice);

  const gnc_vehicle vehicle = sim::to_abi(sc.known_vehicle(), sc.flight.rate_hz);
  GeneratedImage image;
  std::string declarations, data, table;
  std::set<std::string> declared;
  std::set<std::size_t> libraries;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    const Selected& s = selected[i];
    const gnc_plugin_descriptor& d = *s.plugin->descriptor;
    if (declared.insert(s.plugin->symbol).second)
      declarations += fmt::format("extern \"C\" const gnc_plugin_descriptor {};\n", s.plugin->symbol);
    libraries.insert(s.plugin->library);
    image.plugin_ids.emplace_back(d.id);
    image.plugin_symbols.emplace_back(s.plugin->symbol);

    std::string arrays;
    const std::string params = param_values(i, s, vehicle, arrays);
    // Storage from the host's descriptor: a 64-bit build's instance bounds the board's.
    data += fmt::format("// {} '{}' ({})\n{}{}alignas({}) unsigned char plugin{}_storage[{}];\n\n",
                        s.choice->slot, d.id, s.choice->source.str(), arrays, params,
                        d.instance_align, i, std::max<uint32_t>(d.instance_size, 1));
    table += fmt::format(
        "    {{&{}, {}, {}, link::Role::{},\n"
        "     plugin{}_params, {}, plugin{}_storage, sizeof plugin{}_storage, {}}},\n",
        s.plugin->symbol, c_literal(d.id), c_literal(s.choice->slot), s.role, i, d.param_count, i, i,
        d.instance_align);
  }

  std::string source = fmt::format(
      "// Generated by `gnclab firmware build` from {}: the static registry of a\n"
      "// firmware image, with the scenario's plugins, parameters, vehicle and flight settings.\n"
      "// Do not edit.\n"
      "#include \"app/static_image.hpp\"\n\n{}\nnamespace {{\n\n{}}}  // namespace\n\n"
      "namespace gnc::firmware {{\n\n"
      "const StaticPlugin static_plugins[] = {{\n{}}};\n\n"
      "const StaticImage static_image = {{\n"
      "    {},\n    @IMAGE_ID@,\n    static_plugins,\n    {},  // plugins\n    {},  // navigation\n"
      "    {},  // recovery controller\n    {},\n    {},\n    {}}};\n\n"
      "}}  // namespace gnc::firmware\n",
      sc.file.string(), declarations, data, table, c_literal(sc.name), selected.size(),
      sc.navigation.size(), sc.recovery_controller.has_value(), vehicle_literal(vehicle),
      flight_literal(run::flight_config(sc)), esc_literal(sc.esc));
  image.image_id = fnv1a(source);
  const std::string id_text = fmt::format("0x{:08x}u", image.image_id);
  source.replace(source.find("@IMAGE_ID@"), 10, id_text);
  image.registry_source = std::move(source);

  // Folders outside the gnclab tree (Eigen) are system headers: their warnings are not ours.
  std::string sources, includes, system_includes;
  std::set<std::string> include_set;
  // Relative paths are gnclab's own (under source_root()); absolute ones are the system's.
  auto include = [&](const std::string& dir) {
    if (!include_set.insert(dir).second) return;
    (fs::path(dir).is_relative() ? includes : system_includes) +=
        "  " + c_literal(from_source_root(dir).string()) + "\n";
  };
  // The flight core needs Eigen and the ABI headers whatever the plugins are.
  for (const std::string& dir : split_list(GNCLAB_EIGEN_INCLUDE_DIRS ";plugin_api/include")) include(dir);
  for (const std::size_t l : libraries) {
    for (const std::string& s : split_list(catalog_libraries[l].sources))
      sources += "  " + c_literal(from_source_root(s).string()) + "\n";
    for (const std::string& dir : split_list(catalog_libraries[l].include_dirs)) include(dir);
  }
  image.plugins_cmake = fmt::format(
      "# Generated by `gnclab firmware build` from {}. Do not edit.\n"
      "# The plugin sources the image compiles (with GNC_PLUGIN_STATIC) and their include folders.\n"
      "set(GNC_PLUGIN_SOURCES\n{})\nset(GNC_INCLUDE_DIRS\n{})\nset(GNC_SYSTEM_INCLUDE_DIRS\n{})\n",
      sc.file.string(), sources, includes, system_includes);
  return image;
}

void write_generated(const GeneratedImage& image, const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  for (const auto& [name, text] : {std::pair{"registry.cpp", &image.registry_source},
                                   std::pair{"plugins.cmake", &image.plugins_cmake}}) {
    const fs::path file = folder / name;
    std::ifstream in(file, std::ios::binary);
    std::stringstream old;
    old << in.rdbuf();
    if (in && old.str() == *text) continue;
    std::ofstream out(file, std::ios::binary);
    out << *text;
    if (!out) throw Error(fmt::format("cannot write '{}'; check the output folder", file.string()));
  }
}

}  // namespace gnc::firmware
