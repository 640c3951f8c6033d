#include "compare/fingerprint.hpp"

#include <array>
#include <bit>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <string_view>

#include "common/error.hpp"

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

// A file's content hash, each file read once per process (the executable, plugin libraries).
uint64_t file_hash(const std::filesystem::path& file) {
  static std::map<std::filesystem::path, uint64_t> known;
  if (const auto found = known.find(file); found != known.end()) return found->second;
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(fmt::format("cannot read '{}' for the run fingerprint", file.string()));
  Fnv1a h;
  std::array<char, 1 << 16> buffer;
  while (in.read(buffer.data(), buffer.size()) || in.gcount() > 0)
    h.add(std::string_view(buffer.data(), std::size_t(in.gcount())));
  return known[file] = h.hash;
}

void add_plugin(Fnv1a& h, const scenario::PluginChoice& choice) {
  h.add(choice.slot);
  if (!choice.plugin) return;
  h.add(choice.plugin->descriptor->id);
  h.add(file_hash(choice.plugin->file));
}

}  // namespace

std::string run_fingerprint(const Variant& variant, const Dispersion& dispersion, uint64_t seed) {
  Fnv1a h;
  h.add("gnclab-run-fingerprint/1");
  h.add(file_hash("/proc/self/exe"));
  h.add(variant.table);
  const scenario::Scenario& sc = variant.scenario;
  add_plugin(h, sc.guidance);
  for (const scenario::PluginChoice& n : sc.navigation) add_plugin(h, n);
  add_plugin(h, sc.controller);
  if (sc.recovery_controller) add_plugin(h, *sc.recovery_controller);
  h.add(dispersion.mass_rel);
  h.add(dispersion.inertia_rel);
  h.add(dispersion.motor_strength_rel);
  for (const double d : dispersion.initial_position_m) h.add(d);
  h.add(seed);
  return fmt::format("{:016x}", h.hash);
}

}  // namespace gnc::compare
