#include "firmware/image_build.hpp"

#include <algorithm>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "firmware/process.hpp"

namespace gnc::firmware {

namespace fs = std::filesystem;

const char* board_name(Board board) {
  switch (board) {
    case Board::sitl: return "sitl";
    case Board::qemu_an386: return "qemu-an386";
    case Board::nano33ble: return "nano33ble";
  }
  return "?";
}

std::optional<Board> board_from_name(std::string_view name) {
  for (Board b : {Board::sitl, Board::qemu_an386, Board::nano33ble})
    if (name == board_name(b)) return b;
  return std::nullopt;
}

const char* archive_target(Board board) { return board == Board::sitl ? "host-sitl" : "cortex-m4f"; }

fs::path source_root() {
  static const fs::path root = [] {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? fs::path() : exe.parent_path().parent_path() / GNCLAB_SOURCE_ROOT;
  }();
  std::error_code ec;
  if (root.empty() || !fs::exists(root / "firmware" / "image" / "CMakeLists.txt", ec))
    throw Error(fmt::format("the firmware sources are not at '{}': building an image needs them beside the "
                            "gnclab executable (install gnclab with `cmake --install`, which copies them there)",
                            root.string()));
  return root;
}

fs::path from_source_root(const fs::path& path) { return path.is_absolute() ? path : source_root() / path; }

std::optional<Budget> budget_of(Board board) {
  if (board == Board::nano33ble) return Budget{256 * 1024, 64 * 1024};
  return std::nullopt;
}

namespace {

constexpr const char* arm_packages =
    "gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib";

fs::path require(const std::string& program, const std::string& install) {
  const fs::path found = find_program(program);
  if (found.empty())
    throw Error(fmt::format("'{}' is not on PATH; the firmware build needs it: install {} "
                            "(third_party/setup.sh installs everything gnclab needs)",
                            program, install));
  return found;
}

ImageSize read_size(const fs::path& elf, const fs::path& folder) {
  const fs::path report = folder / "size.txt";
  std::error_code ec;
  fs::remove(report, ec);
  if (run_program({require("arm-none-eabi-size", arm_packages).string(), "-B", "-d", elf.string()},
                  report) != 0)
    throw Error(fmt::format("arm-none-eabi-size failed on '{}':\n{}", elf.string(),
                            tail_of(report, 5)));
  std::ifstream in(report);
  std::string header;
  std::getline(in, header);
  ImageSize size;
  if (!(in >> size.text >> size.data >> size.bss))
    throw Error(fmt::format("cannot read the size of '{}' from {}", elf.string(), report.string()));
  return size;
}

}  // namespace

BuiltImage build_image(const scenario::Scenario& sc, Board board, const fs::path& out) {
  const fs::path folder = fs::absolute(out);
  const fs::path source_dir = source_root() / "firmware";
  const bool arm = board != Board::sitl;
  const fs::path cmake = require("cmake", "cmake");
  require("ninja", "ninja-build");
  if (arm) require("arm-none-eabi-g++", arm_packages);

  BuiltImage image{board, {}, std::nullopt, generate_image(sc), {}};
  image.archives = find_archives(image.generated, archive_target(board), board_name(board));
  const std::vector<ImageArchive>& archives = image.archives;
  const fs::path generated = folder / "generated";
  write_generated(registry_source(image.generated, archives), plugins_cmake(archives), generated);

  const std::string name = board_name(board);
  const fs::path build = folder / ("build-" + name);
  const fs::path log = folder / ("build-" + name + ".log");
  std::ofstream(log, std::ios::trunc);  // this build's output only
  auto fail = [&](const char* step) {
    throw Error(fmt::format("the firmware {} for board {} failed; see {}; it ends with:\n{}", step,
                            name, log.string(), tail_of(log, 15)));
  };
  // (compiler.txt: a folder configured by an older gnclab lacks it.)
  if (!fs::exists(build / "build.ninja") || !fs::exists(build / "compiler.txt")) {
    std::vector<std::string> configure = {cmake.string(), "-S", (source_dir / "image").string(),
                                          "-B", build.string(), "-G", "Ninja",
                                          "-DCMAKE_BUILD_TYPE=Release", "-DGNC_BOARD=" + name,
                                          "-DGNC_GENERATED_DIR=" + generated.string()};
    if (arm)
      configure.push_back("-DCMAKE_TOOLCHAIN_FILE=" +
                          (source_dir / "cmake" / "arm-none-eabi.cmake").string());
    if (run_program(configure, log) != 0) fail("configuration");
  }
  check_compilers(archives, build / "compiler.txt", name);
  // The machine is shared: two jobs unless CMAKE_BUILD_PARALLEL_LEVEL says otherwise.
  const char* jobs = std::getenv("CMAKE_BUILD_PARALLEL_LEVEL");
  if (run_program({cmake.string(), "--build", build.string(), "--parallel", jobs ? jobs : "2"},
                  log) != 0)
    fail("build");

  image.executable = build / (arm ? "gnclab_firmware.elf" : "gnclab_firmware");
  if (arm) {
    image.size = read_size(image.executable, folder);
    std::ofstream(folder / ("size-" + name + ".txt")) << size_report(image) << "\n";
  }
  return image;
}

void check_compilers(const std::vector<ImageArchive>& archives, const fs::path& compiler_file,
                     const std::string& board) {
  std::ifstream in(compiler_file);
  std::vector<std::string> image_compilers;
  for (std::string line; std::getline(in, line);)
    if (const std::size_t space = line.find(' '); space != std::string::npos)
      image_compilers.push_back(line.substr(space + 1));  // "CXX GNU 12.2.1" -> "GNU 12.2.1"
  if (image_compilers.empty())
    throw Error(fmt::format("cannot read the image's compilers from {}; delete {} and build again",
                            compiler_file.string(), compiler_file.parent_path().string()));
  for (const ImageArchive& a : archives)
    if (std::find(image_compilers.begin(), image_compilers.end(), a.compiler) == image_compilers.end())
      throw Error(fmt::format("{}: built by {}, but the {} image is built by {}; rebuild the plugin with the "
                              "image's compiler (or build the image with the plugin's)", a.file.string(),
                              a.compiler, board, image_compilers.back()));
}

BuiltImage prebuilt_image(const scenario::Scenario& sc, Board board, const fs::path& path) {
  const std::string name = board_name(board);
  const bool arm = board != Board::sitl;
  std::error_code ec;
  const fs::path executable =
      fs::is_directory(path, ec) ? path / ("build-" + name) / (arm ? "gnclab_firmware.elf" : "gnclab_firmware") : path;
  if (!fs::is_regular_file(executable, ec))
    throw Error(fmt::format("--image: no {} image at '{}'; build one with `gnclab firmware build {} --board {} -o {}`",
                            name, executable.string(), sc.file.string(), name, path.string()));
  BuiltImage image{board, fs::absolute(executable), std::nullopt, generate_image(sc), {}};
  if (arm) image.size = read_size(image.executable, fs::path(image.executable).parent_path());
  return image;
}

std::string size_report(const BuiltImage& image) {
  if (!image.size) return fmt::format("{}: host executable (no size budget)", board_name(image.board));
  const ImageSize& s = *image.size;
  const std::optional<Budget> budget = budget_of(image.board);
  auto part = [](const char* what, uint64_t bytes, std::optional<uint64_t> limit) {
    if (!limit) return fmt::format("{} {} B ({:.1f} KiB)", what, bytes, bytes / 1024.0);
    return fmt::format("{} {} B ({:.1f} KiB) of {} KiB budget ({:.0f} %)", what, bytes,
                       bytes / 1024.0, *limit / 1024, 100.0 * double(bytes) / double(*limit));
  };
  return fmt::format("{}: text {} B, data {} B, bss {} B (stack and boot heap included); {}; {}",
                     board_name(image.board), s.text, s.data, s.bss,
                     part("flash", s.flash(), budget ? std::optional(budget->flash_bytes) : std::nullopt),
                     part("RAM", s.ram(), budget ? std::optional(budget->ram_bytes) : std::nullopt));
}

bool within_budget(const BuiltImage& image) {
  const std::optional<Budget> budget = budget_of(image.board);
  return !budget || !image.size ||
         (image.size->flash() <= budget->flash_bytes && image.size->ram() <= budget->ram_bytes);
}

}  // namespace gnc::firmware
