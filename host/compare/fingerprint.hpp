// What decides a run's result, as 16 hex digits (FNV-1a, 64 bits): gnclab's own executable,
// the variant's scenario file (path and text, comments included: its messages name lines) and
// variant name, the plugin libraries it flies (their bytes), the dispersion and the seed.
// `compare --resume` keeps an earlier run only when its metrics.json records the fingerprint
// this compare would fly it with. Not covered: the system's shared libraries (libm,
// libstdc++) and the CPU, which glibc's maths routines may depend on. A hash, not a proof:
// two setups share one with a chance of 2^-64.
#pragma once

#include <cstdint>
#include <string>

#include "compare/plan.hpp"

namespace gnc::compare {

// Empty when a file it covers cannot be read: such a run is never kept.
std::string run_fingerprint(const Variant& variant, const Dispersion& dispersion, uint64_t seed);

// What decides a whole plan's results, the same from any folder or machine that sees the same
// files: gnclab's executable, every variant's name, scenario text and path relative to the
// first scenario's folder, the plugin libraries, the dispersion and every seed. The shards of
// one compare (--shard K/N) carry it, and `compare merge` refuses shards whose differ. Empty
// when a file it covers cannot be read.
std::string plan_fingerprint(const Plan& plan);

}  // namespace gnc::compare
