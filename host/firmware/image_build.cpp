#include "firmware/image_build.hpp"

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
  const fs::path source_dir = fs::path(GNCLAB_SOURCE_DIR) / "firmware";
  if (!fs::exists(source_dir / "image" / "CMakeLists.txt"))
    throw Error(fmt::format("the firmware sources are not at '{}': building an image needs the "
                            "gnclab source tree gnclab was built from", source_dir.string()));
  const bool arm = board != Board::sitl;
  const fs::path cmake = require("cmake", "cmake");
  require("ninja", "ninja-build");
  if (arm) require("arm-none-eabi-g++", arm_packages);

  BuiltImage image{board, {}, std::nullopt, generate_image(sc)};
  const fs::path generated = folder / "generated";
  write_generated(image.generated, generated);

  const std::string name = board_name(board);
  const fs::path build = folder / ("build-" + name);
  const fs::path log = folder / ("build-" + name + ".log");
  std::ofstream(log, std::ios::trunc);  // this build's output only
  auto fail = [&](const char* step) {
    throw Error(fmt::format("the firmware {} for board {} failed; see {}; it ends with:\n{}", step,
                            name, log.string(), tail_of(log, 15)));
  };
  if (!fs::exists(build / "build.ninja")) {
    std::vector<std::string> configure = {cmake.string(), "-S", (source_dir / "image").string(),
                                          "-B", build.string(), "-G", "Ninja",
                                          "-DCMAKE_BUILD_TYPE=Release", "-DGNC_BOARD=" + name,
                                          "-DGNC_GENERATED_DIR=" + generated.string()};
    if (arm)
      configure.push_back("-DCMAKE_TOOLCHAIN_FILE=" +
                          (source_dir / "cmake" / "arm-none-eabi.cmake").string());
    if (run_program(configure, log) != 0) fail("configuration");
  }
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

BuiltImage prebuilt_image(const scenario::Scenario& sc, Board board, const fs::path& path) {
  const std::string name = board_name(board);
  const bool arm = board != Board::sitl;
  std::error_code ec;
  const fs::path executable =
      fs::is_directory(path, ec) ? path / ("build-" + name) / (arm ? "gnclab_firmware.elf" : "gnclab_firmware") : path;
  if (!fs::is_regular_file(executable, ec))
    throw Error(fmt::format("--image: no {} image at '{}'; build one with `gnclab firmware build {} --board {} -o {}`",
                            name, executable.string(), sc.file.string(), name, path.string()));
  BuiltImage image{board, fs::absolute(executable), std::nullopt, generate_image(sc)};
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
