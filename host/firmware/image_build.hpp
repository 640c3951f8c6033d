// The firmware build driver: generates a scenario's static registry, configures and builds the
// image project (firmware/image) for a board, and reads the image's size against the budget.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/generator.hpp"
#include "scenario/scenario.hpp"

namespace gnc::firmware {

// The folder holding what an image compiles (firmware/, plugins/, plugin_api/include): the
// executable's <prefix>/share/gnclab/source, a copy when installed, a link to the source tree
// in a build tree. Throws gnc::Error when it is not there.
std::filesystem::path source_root();
// `path` as the catalog and generator write it: relative to source_root(), or absolute.
std::filesystem::path from_source_root(const std::filesystem::path& path);

enum class Board { sitl, qemu_an386, nano33ble };
const char* board_name(Board board);  // "sitl", "qemu-an386", "nano33ble"
std::optional<Board> board_from_name(std::string_view name);
// The firmware archive a board links: "host-sitl" for sitl, "cortex-m4f" for the others.
const char* archive_target(Board board);

// Berkeley `size` of an ELF image: flash holds text + data, RAM data + bss (bss includes the
// stack and the boot heap, which the linker script reserves).
struct ImageSize {
  uint64_t text = 0, data = 0, bss = 0;
  uint64_t flash() const { return text + data; }
  uint64_t ram() const { return data + bss; }
};

struct Budget {
  uint64_t flash_bytes, ram_bytes;
};
// The nano33ble's budget (DESIGN.md section 7): 256 KB flash, 64 KB RAM. None for the others.
std::optional<Budget> budget_of(Board board);

struct BuiltImage {
  Board board;
  std::filesystem::path executable;  // the SITL program or the ELF image
  std::optional<ImageSize> size;     // Cortex-M4F boards
  GeneratedImage generated;
  std::vector<ImageArchive> archives;  // the plugin archives it links (empty for a prebuilt image)
};

// Builds the image for `board` into `folder` (generated/ holds the registry, build-<board>/
// the build tree, build-<board>.log its output). Incremental: an unchanged scenario rebuilds
// nothing. Throws gnc::Error when a tool is missing (naming the package to install), a plugin's
// archive for the board is missing or stale (find_archives), an archive was built by another
// compiler than the image's, or the build fails (with the log's last lines).
BuiltImage build_image(const scenario::Scenario& scenario, Board board,
                       const std::filesystem::path& folder);

// An archive is code for one compiler's runtime and struct layout: throws gnc::Error naming the
// archive, its compiler and the image's when one of `archives` was built by none of the image's
// compilers (`compiler_file`: the image project's compiler.txt, lines "C GNU 12.2.0").
void check_compilers(const std::vector<ImageArchive>& archives, const std::filesystem::path& compiler_file,
                     const std::string& board);

// An image built before for `board` (by build_image into `folder`, here or on another machine),
// without building: `folder` is that folder, or the executable itself. The generated registry
// is SCENARIO's, so the board's hello refuses an image baked from another scenario. Throws
// gnc::Error naming the file when there is no such image, with the command that builds one.
BuiltImage prebuilt_image(const scenario::Scenario& scenario, Board board, const std::filesystem::path& folder);

// "flash 123456 B of 262144 (47 %), RAM ..." for the size, with its budget when there is one.
std::string size_report(const BuiltImage& image);
// True when the image meets its board's budget (or the board has none).
bool within_budget(const BuiltImage& image);

}  // namespace gnc::firmware
