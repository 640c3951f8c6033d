// The [vehicle] section. Private to host/scenario.
#pragma once

#include "core/esc.hpp"
#include "scenario/toml_reader.hpp"
#include "sim/vehicle.hpp"

namespace gnc::scenario {

// A preset with the explicit keys overriding it, or, without a preset, every physical key that
// has no sensible default (mass, inertia, arms, maximum thrust).
sim::Vehicle read_vehicle(const Section& section);

// [vehicle.esc]: the ESCs' thrust profiles (what `gnclab bench fit` writes), each key
// overriding the thesis quad's.
flight::EscProfile read_esc(const Section& section);

}  // namespace gnc::scenario
