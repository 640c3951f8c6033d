// Monte Carlo: the seed list every variant runs over, and the parameter dispersions drawn per
// seed (scenarios/README.md, "Compare"). A seed's draw depends on the seed alone, so every
// variant flies the same perturbed vehicle, and each run's scenario seed is that seed, so
// noise realisations match across variants too.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <toml++/toml.h>
#include <utility>
#include <vector>

#include "scenario/scenario.hpp"

namespace gnc::compare {

// SplitMix64 (Steele, Lea, Flood 2014): a 64-bit generator whose output is fixed by its
// definition, unlike std::uniform_real_distribution, which differs between standard libraries.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t state) : state_(state) {}
  uint64_t next();
  double symmetric();  // uniform in [-1, 1), from the top 53 bits

 private:
  uint64_t state_;
};

// Half-widths of uniform dispersions; 0 = not dispersed. Each quantity has its own generator
// stream (seeded by the run seed and the quantity), so adding a quantity (sensor bias, once
// the noisy sensors exist) never changes the draws of the others.
struct Dispersion {
  double mass_rel = 0;                        // mass * (1 + mass_rel * u)
  double inertia_rel = 0;                     // each principal moment, independently
  double motor_strength_rel = 0;              // each motor's max thrust, independently
  std::array<double, 3> initial_position_m{};  // added to the initial x, y, z
  bool any() const;
  bool operator==(const Dispersion&) const = default;
};

struct MonteCarlo {
  std::vector<uint64_t> seeds;
  Dispersion dispersion;
};

// One seed's draw: multiplicative factors and offsets, 1 and 0 where not dispersed.
struct Draw {
  double mass_factor = 1;
  std::array<double, 3> inertia_factor{1, 1, 1};
  std::array<double, 4> motor_strength_factor{1, 1, 1, 1};
  std::array<double, 3> initial_offset_m{};
};
Draw draw(const Dispersion& dispersion, uint64_t seed);

// The dispersed quantities by name ("mass_factor", "motor2_strength_factor", ...), in a fixed
// order, for runs.csv and metrics.json.
std::vector<std::pair<std::string, double>> draw_values(const Dispersion& dispersion,
                                                        const Draw& draw);

// The scenario one run flies: `base` with the seed's draw applied to the plant (`vehicle`;
// `nominal_vehicle` keeps the undrawn one for the flight computer) and simulation.seed = seed.
// Inertia is scaled as S I S with S = diag(sqrt(factor)), which scales the diagonal by the
// factors and keeps a full inertia matrix symmetric positive definite.
scenario::Scenario for_seed(const scenario::Scenario& base, const Dispersion& dispersion,
                            uint64_t seed);

// Reads the root's [monte_carlo] table, std::nullopt when there is none. Throws gnc::Error
// ("<file>:<line>:<column>: monte_carlo.<key>: ...") for a bad value, zero seeds, or both
// `seeds` and `seed_list`.
std::optional<MonteCarlo> read_monte_carlo(const toml::table& root, const std::string& file);

// Throws gnc::Error when the widest draw would make `scenario` invalid: a motor's max thrust
// below the idle thrust, or a start below the ground.
void check_dispersion_fits(const Dispersion& dispersion, const scenario::Scenario& scenario);

}  // namespace gnc::compare
