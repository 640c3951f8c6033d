#include "firmware/generator.hpp"

#include "firmware/image_build.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <set>
#include <sstream>

#include "common/error.hpp"
#include "firmware/host_design.hpp"
#include "plugins/manifest.hpp"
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

std::vector<std::string> split_list(std::string_view text) {
  std::vector<std::string> items;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find(';', at), text.size());
    if (end > at) items.emplace_back(text.substr(at, end - at));
    at = end + 1;
  }
  return items;
}

struct Selected {
  const scenario::PluginChoice* choice;
  const char* role;
  std::size_t library;  // into GeneratedImage::libraries
};

// The C identifier gnc_add_plugin names a library's archive entry after
// (string(MAKE_C_IDENTIFIER) in gnclabFirmwareArchive.cmake).
std::string entry_suffix(const std::string& library) {
  std::string id = library;
  for (char& c : id)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  if (!id.empty() && std::isdigit(static_cast<unsigned char>(id[0]))) id = "_" + id;
  return id;
}

std::string chosen(const scenario::PluginChoice& c) {
  return fmt::format("{}: {} '{}'", c.source.str(), c.slot, c.plugin->descriptor->id);
}

std::string param_values(std::size_t index, const Selected& s, const gnc_vehicle& vehicle,
                         std::string& arrays) {
  const gnc_plugin_descriptor& d = *s.choice->plugin->descriptor;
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
  selected.push_back({&sc.guidance, "guidance", 0});
  for (const scenario::PluginChoice& n : sc.navigation) selected.push_back({&n, "navigation", 0});
  selected.push_back({&sc.controller, "controller", 0});
  if (sc.recovery_controller) selected.push_back({&*sc.recovery_controller, "recovery_controller", 0});

  GeneratedImage image;
  for (Selected& s : selected) {
    const fs::path& file = s.choice->plugin->file;
    auto same = [&](const ImageLibrary& l) { return fs::equivalent(l.file, file); };
    const auto found = std::find_if(image.libraries.begin(), image.libraries.end(), same);
    s.library = std::size_t(found - image.libraries.begin());
    if (found != image.libraries.end()) continue;
    const std::string name = file.stem().string();
    for (const ImageLibrary& other : image.libraries)
      if (other.suffix == entry_suffix(name))
        throw Error(fmt::format("{}: the libraries {} and {} both name their firmware entry "
                                "gnclab_plugin_entry_{}, so one image cannot hold both; rename one of "
                                "the libraries", chosen(*s.choice), other.file.string(), file.string(),
                                entry_suffix(name)));
    image.libraries.push_back({name, file, entry_suffix(name), chosen(*s.choice)});
  }

  const gnc_vehicle vehicle = sim::to_abi(sc.known_vehicle(), sc.flight.rate_hz);
  std::string data, table;
  for (std::size_t i = 0; i < selected.size(); ++i) {
    const Selected& s = selected[i];
    const gnc_plugin_descriptor& d = *s.choice->plugin->descriptor;
    const ImageLibrary& library = image.libraries[s.library];
    image.plugin_ids.emplace_back(d.id);
    image.plugin_libraries.push_back(library.name);
    image.plugin_library_index.push_back(s.library);

    std::string arrays;
    const std::string params = param_values(i, s, vehicle, arrays);
    // Storage from the host's descriptor: a 64-bit build's instance bounds the board's.
    data += fmt::format("// {} '{}' ({})\n{}{}alignas({}) unsigned char plugin{}_storage[{}];\n\n",
                        s.choice->slot, d.id, s.choice->source.str(), arrays, params,
                        d.instance_align, i, std::max<uint32_t>(d.instance_size, 1));
    // (@PLUGIN<i>@: how the plugin is reached depends on the board's archive: registry_source.)
    table += fmt::format(
        "    {{@PLUGIN{}@, {}, {}, {}, link::Role::{},\n"
        "     plugin{}_params, {}, plugin{}_storage, sizeof plugin{}_storage, {}}},\n",
        i, c_literal(library.name), c_literal(d.id), c_literal(s.choice->slot), s.role, i,
        d.param_count, i, i, d.instance_align);
  }

  std::string source = fmt::format(
      "// Generated by `gnclab firmware build` from {}: the static registry of a\n"
      "// firmware image, with the scenario's plugins, parameters, vehicle and flight settings.\n"
      "// Do not edit.\n"
      "#include \"app/static_image.hpp\"\n\n@DECLARATIONS@\nnamespace {{\n\n{}}}  // namespace\n\n"
      "namespace gnc::firmware {{\n\n"
      "const StaticPlugin static_plugins[] = {{\n{}}};\n\n"
      "const StaticImage static_image = {{\n"
      "    {},\n    @IMAGE_ID@,\n    static_plugins,\n    {},  // plugins\n    {},  // navigation\n"
      "    {},  // recovery controller\n    {},\n    {},\n    {}}};\n\n"
      "}}  // namespace gnc::firmware\n",
      sc.file.string(), data, table, c_literal(sc.name), selected.size(),
      sc.navigation.size(), sc.recovery_controller.has_value(), vehicle_literal(vehicle),
      flight_literal(run::flight_config(sc)), esc_literal(sc.esc));
  // The id is the board's and the archives' alike: one scenario's images for every board share it.
  image.image_id = fnv1a(source);
  const std::string id_text = fmt::format("0x{:08x}u", image.image_id);
  source.replace(source.find("@IMAGE_ID@"), 10, id_text);
  image.registry_template = std::move(source);
  return image;
}

std::string registry_source(const GeneratedImage& image, const std::vector<ImageArchive>& archives) {
  std::string source = image.registry_template, declarations;
  std::set<std::string> declared;
  auto declare = [&](const std::string& line) {
    if (declared.insert(line).second) declarations += line;
  };
  for (std::size_t i = 0; i < image.plugin_ids.size(); ++i) {
    const ImageLibrary& library = image.libraries.at(image.plugin_library_index[i]);
    const ImageArchive& archive = archives.at(image.plugin_library_index[i]);
    const auto at = std::find(archive.plugin_ids.begin(), archive.plugin_ids.end(), image.plugin_ids[i]);
    std::string reference;
    if (archive.plugin_symbols && at != archive.plugin_ids.end()) {
      const std::string symbol =
          fmt::format("gnclab_plugin_{}_{}", library.suffix, at - archive.plugin_ids.begin());
      declare(fmt::format("extern \"C\" const gnc_plugin_descriptor {};  // {}\n", symbol, image.plugin_ids[i]));
      reference = "nullptr, &" + symbol;
    } else {
      const std::string symbol = "gnclab_plugin_entry_" + library.suffix;
      declare(fmt::format("extern \"C\" const gnc_plugin_entry {};  // {}\n", symbol, library.name));
      reference = "&" + symbol + ", nullptr";
    }
    const std::string token = fmt::format("@PLUGIN{}@", i);
    source.replace(source.find(token), token.size(), reference);
  }
  source.replace(source.find("@DECLARATIONS@"), 14, declarations);
  return source;
}

std::vector<ImageArchive> find_archives(const GeneratedImage& image, std::string_view target,
                                        std::string_view board) {
  std::vector<ImageArchive> archives;
  for (const ImageLibrary& l : image.libraries) {
    const fs::path manifest_file = plugins::manifest_path(l.file);
    const std::string rebuild = fmt::format(
        "rebuild the plugin (`cmake --build` of its project: gnc_add_plugin() builds {}.{}.a beside "
        "the library{})", l.name, target,
        target == "cortex-m4f" ? " when arm-none-eabi-gcc is installed as the project is configured" : "");
    const plugins::Manifest m = plugins::read_manifest(manifest_file);
    const plugins::ManifestTarget* t = m.target(target);
    if (!t)
      throw Error(fmt::format("{} has no {} archive, so it cannot go into a {} image ({} lists none); {}",
                              l.chosen, target, board, manifest_file.string(), rebuild));
    const fs::path file = l.file.parent_path() / t->file;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw Error(fmt::format("{}: its {} archive {} is missing (its manifest lists it); {}", l.chosen, target,
                              file.string(), rebuild));
    if (plugins::file_sha256(file) != t->sha256)
      throw Error(fmt::format("{}: its {} archive {} changed since it was indexed; {}", l.chosen, target,
                              file.string(), rebuild));
    if (m.sources_sha256.empty() || t->sources_sha256 != m.sources_sha256)
      throw Error(fmt::format("{}: its {} archive {} is stale: it was built from other sources or flags "
                              "than {} (the archive's sources hash {:.12}, the library's {:.12}); {} so "
                              "that both come from one source",
                              l.chosen, target, file.string(), l.file.string(), t->sources_sha256,
                              m.sources_sha256.empty() ? "(none)" : m.sources_sha256, rebuild));
    std::vector<std::string> ids;
    for (const plugins::ManifestPlugin& p : m.plugins) ids.push_back(p.id);
    archives.push_back({l.name, fs::absolute(file), t->compiler, std::move(ids), t->plugin_symbols > 0});
  }
  return archives;
}

std::string plugins_cmake(const std::vector<ImageArchive>& archives) {
  // Folders outside the gnclab tree (Eigen) are system headers: their warnings are not ours.
  // The flight core needs Eigen and the ABI headers whatever the plugins are.
  std::string includes, system_includes, linked;
  for (const std::string& dir : split_list(GNCLAB_EIGEN_INCLUDE_DIRS ";plugin_api/include"))
    (fs::path(dir).is_relative() ? includes : system_includes) +=
        "  " + c_literal(from_source_root(dir).string()) + "\n";
  for (const ImageArchive& a : archives) linked += "  " + c_literal(a.file.string()) + "\n";
  return fmt::format(
      "# Generated by `gnclab firmware build`. Do not edit.\n"
      "# The selected plugins' firmware archives, and the include folders of the flight core.\n"
      "set(GNC_PLUGIN_ARCHIVES\n{})\nset(GNC_INCLUDE_DIRS\n{})\nset(GNC_SYSTEM_INCLUDE_DIRS\n{})\n",
      linked, includes, system_includes);
}

void write_generated(const std::string& registry_source, const std::string& plugins_cmake, const fs::path& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  for (const auto& [name, text] : {std::pair{"registry.cpp", &registry_source},
                                   std::pair{"plugins.cmake", &plugins_cmake}}) {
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
