#include "compare/fingerprint.hpp"

#include <array>
#include <boost/dll/runtime_symbol_info.hpp>
#include <bit>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <optional>
#include <string_view>


namespace gnc::compare {
namespace {

struct Fnv1a {
  uint64_t hash = 0xcbf29ce484222325;
  void add(std::string_view bytes) {
    for (const char c : bytes) hash = (hash ^ uint8_t(c)) * 0x100000001b3;
  }
  void add(uint64_t value) {
    const auto bytes = std::bit_cast<std::array<char, 8>>(value);
    add(std::string_view(bytes.data(), bytes.size()));
  }
  void add(double value) { add(std::bit_cast<uint64_t>(value)); }
};

// A file's content hash, each file read once per process (the executable, plugin libraries);
// nullopt when it cannot be read whole.
std::optional<uint64_t> file_hash(const std::filesystem::path& file) {
  static std::map<std::filesystem::path, std::optional<uint64_t>> known;
  if (const auto found = known.find(file); found != known.end()) return found->second;
  std::ifstream in(file, std::ios::binary);
  Fnv1a h;
  std::array<char, 1 << 16> buffer;
  while (in && (in.read(buffer.data(), buffer.size()) || in.gcount() > 0))
    h.add(std::string_view(buffer.data(), std::size_t(in.gcount())));
  const bool whole = in.eof() && !in.bad();
  return known[file] = whole ? std::optional(h.hash) : std::nullopt;
}

bool add_plugin(Fnv1a& h, const scenario::PluginChoice& choice) {
  h.add(choice.slot);
  if (!choice.plugin) return true;
  h.add(choice.plugin->descriptor->id);
  if (!choice.plugin->library) return true;  // compiled in: the executable covers it
  const std::optional<uint64_t> library = file_hash(choice.plugin->file);
  if (library) h.add(*library);
  return library.has_value();
}

// gnclab's own executable, hashed once per process.
std::optional<uint64_t> executable_hash() {
  static const std::optional<uint64_t> hash = file_hash(boost::dll::program_location().string());
  return hash;
}

// Every plugin the scenario flies, in flight-core order; false when a library cannot be read.
bool add_plugins(Fnv1a& h, const scenario::Scenario& sc) {
  bool readable = add_plugin(h, sc.guidance);
  for (const scenario::PluginChoice& n : sc.navigation) readable &= add_plugin(h, n);
  readable &= add_plugin(h, sc.controller);
  if (sc.recovery_controller) readable &= add_plugin(h, *sc.recovery_controller);
  return readable;
}

void add_dispersion(Fnv1a& h, const Dispersion& d) {
  h.add(d.mass_rel);
  h.add(d.inertia_rel);
  h.add(d.motor_strength_rel);
  for (const double x : d.initial_position_m) h.add(x);
}

}  // namespace

std::string run_fingerprint(const Variant& variant, const Dispersion& dispersion, uint64_t seed) {
  const std::optional<uint64_t> executable = executable_hash();
  if (!executable) return "";
  Fnv1a h;
  h.add("gnclab-run-fingerprint/1");
  h.add(*executable);
  const scenario::Scenario& sc = variant.scenario;
  h.add(sc.file.string());
  h.add(variant.file_text);
  h.add(variant.name);
  if (!add_plugins(h, sc)) return "";
  add_dispersion(h, dispersion);
  h.add(seed);
  return fmt::format("{:016x}", h.hash);
}

std::string plan_fingerprint(const Plan& plan) {
  const std::optional<uint64_t> executable = executable_hash();
  if (!executable || plan.variants.empty()) return "";
  std::error_code ec;
  const std::filesystem::path root =
      std::filesystem::weakly_canonical(plan.variants.front().scenario.file, ec).parent_path();
  Fnv1a h;
  h.add("gnclab-plan-fingerprint/1");
  h.add(*executable);
  for (const Variant& variant : plan.variants) {
    const scenario::Scenario& sc = variant.scenario;
    h.add(std::filesystem::weakly_canonical(sc.file, ec).lexically_relative(root).generic_string());
    h.add(variant.file_text);
    h.add(variant.name);
    if (!add_plugins(h, sc)) return "";
  }
  add_dispersion(h, plan.monte_carlo.dispersion);
  for (const uint64_t seed : plan.monte_carlo.seeds) h.add(seed);
  return fmt::format("{:016x}", h.hash);
}

}  // namespace gnc::compare
