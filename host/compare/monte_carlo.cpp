#include "compare/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "common/error.hpp"
#include "scenario/toml_reader.hpp"

namespace gnc::compare {

uint64_t SplitMix64::next() {
  uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double SplitMix64::symmetric() { return double(next() >> 11) * 0x1.0p-52 - 1.0; }

bool Dispersion::any() const { return !(*this == Dispersion{}); }

namespace {

// One stream per dispersed quantity; the numbers are part of the format (a change would change
// every published draw), so new quantities take new numbers.
enum Stream : uint64_t { mass = 1, inertia = 2, motor_strength = 3, initial_position = 4 };

SplitMix64 stream(uint64_t seed, Stream id) {
  // Scramble the seed first so that neighbouring seeds do not start neighbouring states.
  SplitMix64 scramble(seed);
  return SplitMix64(scramble.next() ^ (uint64_t(id) * 0xd1342543de82ef95ull));
}

}  // namespace

Draw draw(const Dispersion& d, uint64_t seed) {
  Draw out;
  SplitMix64 mass_stream = stream(seed, mass);
  out.mass_factor = 1 + d.mass_rel * mass_stream.symmetric();
  SplitMix64 inertia_stream = stream(seed, inertia);
  for (double& f : out.inertia_factor) f = 1 + d.inertia_rel * inertia_stream.symmetric();
  SplitMix64 motor_stream = stream(seed, motor_strength);
  for (double& f : out.motor_strength_factor) f = 1 + d.motor_strength_rel * motor_stream.symmetric();
  SplitMix64 position_stream = stream(seed, initial_position);
  for (int i = 0; i < 3; ++i)
    out.initial_offset_m[i] = d.initial_position_m[i] * position_stream.symmetric();
  return out;
}

std::vector<std::pair<std::string, double>> draw_values(const Dispersion& d, const Draw& draw) {
  std::vector<std::pair<std::string, double>> v;
  const char* axes[] = {"x", "y", "z"};
  if (d.mass_rel > 0) v.emplace_back("mass_factor", draw.mass_factor);
  if (d.inertia_rel > 0)
    for (int i = 0; i < 3; ++i)
      v.emplace_back(fmt::format("inertia_{}_factor", axes[i]), draw.inertia_factor[i]);
  if (d.motor_strength_rel > 0)
    for (int i = 0; i < 4; ++i)
      v.emplace_back(fmt::format("motor{}_strength_factor", i + 1), draw.motor_strength_factor[i]);
  for (int i = 0; i < 3; ++i)
    if (d.initial_position_m[i] > 0)
      v.emplace_back(fmt::format("initial_{}_offset_m", axes[i]), draw.initial_offset_m[i]);
  return v;
}

scenario::Scenario for_seed(const scenario::Scenario& base, const Dispersion& dispersion,
                            uint64_t seed) {
  scenario::Scenario sc = base;
  sc.simulation.seed = seed;
  if (!dispersion.any()) return sc;
  const Draw d = draw(dispersion, seed);
  if (!sc.nominal_vehicle) sc.nominal_vehicle = base.vehicle;  // what the flight computer knows
  sc.vehicle.mass_kg *= d.mass_factor;
  const Eigen::Vector3d s(std::sqrt(d.inertia_factor[0]), std::sqrt(d.inertia_factor[1]),
                          std::sqrt(d.inertia_factor[2]));
  sc.vehicle.inertia_kg_m2 = (s.asDiagonal() * sc.vehicle.inertia_kg_m2 * s.asDiagonal()).eval();
  for (int i = 0; i < 4; ++i) sc.vehicle.max_thrust_N[i] *= d.motor_strength_factor[i];
  for (int i = 0; i < 3; ++i) sc.initial_state[sim::X + i] += d.initial_offset_m[i];
  return sc;
}

std::optional<MonteCarlo> read_monte_carlo(const toml::table& root, const std::string& file) {
  const scenario::Reader reader(file);
  const scenario::Section top(reader, root, "");
  const std::optional<scenario::Section> section = top.subtable("monte_carlo");
  if (!section) return std::nullopt;
  section->check_keys({"seeds", "seed_list", "dispersion"}, "unknown key");
  MonteCarlo mc;
  const toml::node* count = section->find("seeds");
  const toml::node* list = section->find("seed_list");
  if (count && list)
    reader.fail(list->source(), "monte_carlo.seed_list",
                "give either seeds (a count) or seed_list, not both");
  if (count) {
    const int64_t n = reader.as_integer(*count, "monte_carlo.seeds", scenario::non_negative);
    if (n == 0) reader.fail(count->source(), "monte_carlo.seeds", "zero seeds: give at least 1");
    for (int64_t s = 1; s <= n; ++s) mc.seeds.push_back(uint64_t(s));
  }
  if (list) {
    const auto* array = list->as_array();
    if (!array)
      reader.fail(list->source(), "monte_carlo.seed_list",
                  fmt::format("expected an array of seeds, got {}", scenario::describe(*list)));
    if (array->empty())
      reader.fail(list->source(), "monte_carlo.seed_list", "zero seeds: give at least 1");
    for (std::size_t i = 0; i < array->size(); ++i) {
      const std::string key = fmt::format("monte_carlo.seed_list[{}]", i);
      const auto seed = uint64_t(reader.as_integer(*array->get(i), key, scenario::non_negative));
      if (std::find(mc.seeds.begin(), mc.seeds.end(), seed) != mc.seeds.end())
        reader.fail(array->get(i)->source(), key,
                    fmt::format("seed {} is listed twice; list each seed once", seed));
      mc.seeds.push_back(seed);
    }
  }
  if (const std::optional<scenario::Section> d = section->subtable("dispersion")) {
    d->check_keys({"mass_rel", "inertia_rel", "motor_strength_rel", "initial_position_m"},
                  "unknown dispersion");
    // Below 1, so that a factor 1 + rel * u stays positive.
    const scenario::Range fraction{0, 1, false};
    const auto relative = [&](std::string_view key) {
      const std::optional<double> value = d->number(key, fraction);
      if (value && *value >= 1)
        reader.fail(d->find(key)->source(), d->key_path(key),
                    fmt::format("expected a fraction in [0, 1), got {}", *value));
      return value.value_or(0);
    };
    mc.dispersion.mass_rel = relative("mass_rel");
    mc.dispersion.inertia_rel = relative("inertia_rel");
    mc.dispersion.motor_strength_rel = relative("motor_strength_rel");
    if (const toml::node* node = d->find("initial_position_m")) {
      if (node->is_array()) {
        const auto v = *d->array("initial_position_m", 3, scenario::non_negative);
        std::copy(v.begin(), v.end(), mc.dispersion.initial_position_m.begin());
      } else {
        mc.dispersion.initial_position_m.fill(*d->number("initial_position_m", scenario::non_negative));
      }
    }
  }
  return mc;
}

void check_dispersion_fits(const Dispersion& d, const scenario::Scenario& sc) {
  const double weakest_N =
      *std::min_element(sc.vehicle.max_thrust_N.begin(), sc.vehicle.max_thrust_N.end()) *
      (1 - d.motor_strength_rel);
  if (weakest_N < sc.vehicle.idle_thrust_N)
    throw Error(fmt::format("{}: monte_carlo.dispersion.motor_strength_rel: {} can lower a "
                            "motor's max thrust to {:.3f} N, below the idle thrust {:.3f} N; "
                            "give a smaller fraction",
                            sc.file.string(), d.motor_strength_rel, weakest_N,
                            sc.vehicle.idle_thrust_N));
  if (sc.simulation.ground && sc.initial_state[sim::Z] + d.initial_position_m[2] > 0)
    throw Error(fmt::format("{}: monte_carlo.dispersion.initial_position_m: a z dispersion of "
                            "{} m can start the vehicle below the ground (z > 0, z is down); "
                            "give 0 for z, or start higher",
                            sc.file.string(), d.initial_position_m[2]));
}

}  // namespace gnc::compare
