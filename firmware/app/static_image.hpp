// What `gnclab firmware build` generates for an image (generated/registry.cpp): the
// plugins a scenario selects, referenced by their libraries' archive entries, with their resolved
// parameters, static instance memory, the vehicle and the flight settings, all constant data.
// The firmware reads nothing else to fly: no files, no TOML, no parsing on the board.
#pragma once

#include <cstdint>

#include "core/esc.hpp"
#include "core/flight_core.hpp"
#include "core/link/messages.hpp"
#include "gnclab/plugin_api.h"

namespace gnc::firmware {

struct StaticPlugin {
  // The plugin in its library's firmware archive: its own descriptor (gnclab_plugin_<library>_<i>)
  // where the archive has one, else the library's entry (gnclab_plugin_entry_<library>), which
  // boot asks for the descriptor of `id`. Exactly one is set.
  const gnc_plugin_entry* library;
  const gnc_plugin_descriptor* descriptor;
  const char* library_name;
  const char* id;                           // what the scenario selected
  const char* slot;                         // "guidance", "navigation[0]", "controller", ...
  link::Role role;
  const gnc_param_value* params;            // one per spec, in spec order
  uint32_t param_count;
  // Instance memory, sized and aligned from the host build's descriptor (a 64-bit build's
  // sizes bound a 32-bit board's); boot checks the board's own descriptor against it.
  void* storage;
  uint32_t storage_size, storage_align;
};

// Plugins are in flight-core order: the guidance, the navigation chain, the controller, then
// the recovery controller when the scenario names one.
struct StaticImage {
  const char* scenario_name;
  uint32_t image_id;  // FNV-1a of the generated source: the host checks it matches its scenario
  const StaticPlugin* plugins;
  uint32_t plugin_count;
  uint32_t navigation_count;
  bool has_recovery_controller;
  gnc_vehicle vehicle;
  flight::FlightConfig flight;
  flight::EscProfile esc;  // the vehicle's ESC thrust profiles ([vehicle.esc]; gnclab bench fit)
};

extern const StaticImage static_image;

}  // namespace gnc::firmware
