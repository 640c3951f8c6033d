// What decides a run's result, as 16 hex digits (FNV-1a, 64 bits): gnclab's own executable,
// the variant's scenario as validated (its TOML text), the plugin libraries it flies, the
// dispersion and the seed. `compare --resume` keeps an earlier run only when its metrics.json
// records the fingerprint this compare would fly it with. A hash, not a proof: two different
// setups share one with a chance of 2^-64.
#pragma once

#include <cstdint>
#include <string>

#include "compare/plan.hpp"

namespace gnc::compare {

std::string run_fingerprint(const Variant& variant, const Dispersion& dispersion, uint64_t seed);

}  // namespace gnc::compare
