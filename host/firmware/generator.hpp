// The static registry of a firmware image, generated from a scenario: the host resolves
// everything (plugins, parameters with their defaults, vehicle, flight settings) and writes it
// as C++ constant data, so the board reads no file and parses nothing. Init work too large for
// a board (the LQR design) is done here as well (host_design.hpp).
//
// Generated layout (in the output folder):
//   registry.cpp   the StaticImage (firmware/app/static_image.hpp): extern declarations of the
//                  selected plugins' descriptors in their archives (gnclab_plugin_<library>_<i>)
//                  or of their libraries' entries (gnclab_plugin_entry_<library>),
//                  their gnc_param_value arrays, static instance storage, the gnc_vehicle and
//                  the FlightConfig
//   plugins.cmake  GNC_PLUGIN_ARCHIVES, the firmware archive of each library for the board
//                  (gnc_add_plugin builds them beside the library, its manifest lists them), and
//                  the include folders of the flight core
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "scenario/scenario.hpp"

namespace gnc::firmware {

// A plugin library with plugins in the image, wherever the host found it.
struct ImageLibrary {
  std::string name;              // "gnc_controllers": the library's file stem
  std::filesystem::path file;    // its .so; the manifest and archives are beside it
  std::string suffix;            // its name as a C identifier: gnclab_plugin_entry_<suffix>
  std::string chosen;            // "<file:line:col>: controller 'id'": its first selection, for messages
};

struct GeneratedImage {
  // registry.cpp but for how each plugin is reached, which depends on the board's archives
  // (registry_source fills it in).
  std::string registry_template;
  uint32_t image_id = 0;                          // FNV-1a of the template, baked into it
  std::vector<std::string> plugin_ids;            // in image order
  std::vector<std::string> plugin_libraries;      // each plugin's library name, same order
  std::vector<std::size_t> plugin_library_index;  // into libraries, same order
  std::vector<ImageLibrary> libraries;            // each once, in first-use order
};

// Throws gnc::Error naming the slot, the plugin and where it was chosen when a parameter cannot
// be baked (NaN), or two libraries would give their entries one name.
GeneratedImage generate_image(const scenario::Scenario& scenario);

struct ImageArchive {
  std::string library;
  std::filesystem::path file;            // absolute
  std::string compiler;                  // as its manifest records it: "GNU 12.2.1"
  std::vector<std::string> plugin_ids;   // the library's, in its manifest's (its entry's) order
  bool plugin_symbols = false;           // each has its own symbol gnclab_plugin_<suffix>_<i>
};

// Each library's `target` archive ("host-sitl", "cortex-m4f") from its manifest. Throws
// gnc::Error naming the plugin, where it was chosen, the board and the command that builds one
// when a library has no such archive, its file is missing or changed, or it is stale (built
// from other sources or flags than the library).
std::vector<ImageArchive> find_archives(const GeneratedImage& image, std::string_view target,
                                        std::string_view board);

// registry.cpp for an image linking `archives` (find_archives of `image`, same order as its
// libraries): each plugin referred to by its own descriptor symbol where its archive has one, so
// the linker keeps only the selected plugins, and otherwise through its library's entry.
std::string registry_source(const GeneratedImage& image, const std::vector<ImageArchive>& archives);

// plugins.cmake for those archives.
std::string plugins_cmake(const std::vector<ImageArchive>& archives);

// Writes registry.cpp and plugins.cmake into `folder`, leaving unchanged files untouched (so an
// unchanged scenario rebuilds nothing).
void write_generated(const std::string& registry_source, const std::string& plugins_cmake,
                     const std::filesystem::path& folder);

}  // namespace gnc::firmware
