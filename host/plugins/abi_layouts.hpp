// The published size of every ABI struct at each minor of ABI major 1, on the desktop hosts
// (LP64: x86-64, AArch64). Layouts never change within a major (plugin_api.h): a minor only
// appends, so a library built at minor N is checked against row N, and the host fills and
// reads only the fields both know. A new minor adds a row; published rows never change.
#pragma once

#include <cstdint>
#include <iterator>

#include "gnclab/plugin_api.h"

namespace gnc::plugins {

struct PublishedLayout {
  gnc_abi_layout structs;
  uint32_t entry;  // sizeof(gnc_plugin_entry)
};

// {state, command, sensors, context, vehicle, param_spec, param_value, host, descriptor}
inline constexpr PublishedLayout published_layouts[] = {
    {{48, 36, 80, 16, 108, 96, 32, 40, 120}, 64},  // 1.0 (gnclab 0.1)
    {{48, 36, 80, 16, 124, 96, 32, 56, 120}, 64},  // 1.1: vehicle.rotor_spin, host.abi_minor, report_mission
};

static_assert(sizeof(void*) == 8, "the published layouts are those of LP64 hosts");
static_assert(std::size(published_layouts) == GNC_ABI_MINOR + 1, "one row per minor up to this header's");

constexpr bool same(const gnc_abi_layout& a, const gnc_abi_layout& b) {
  return a.state == b.state && a.command == b.command && a.sensors == b.sensors &&
         a.context == b.context && a.vehicle == b.vehicle && a.param_spec == b.param_spec &&
         a.param_value == b.param_value && a.host == b.host && a.descriptor == b.descriptor;
}
static_assert(same(published_layouts[GNC_ABI_MINOR].structs, gnc_abi_layout GNC_ABI_LAYOUT_INIT) &&
                  published_layouts[GNC_ABI_MINOR].entry == sizeof(gnc_plugin_entry),
              "this header's layout is its minor's published row: a published struct changed");

}  // namespace gnc::plugins
