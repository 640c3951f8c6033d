// A folder of the test process's own under the temporary folder, removed when the process
// ends: ctest runs test cases in parallel processes, and none may see another's files or leave
// its own behind.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>
#include <unistd.h>

namespace gnc::test {

inline const std::filesystem::path& scratch_folder() {
  struct Folder {
    std::filesystem::path path = std::filesystem::temp_directory_path() /
                                 ("gnclab_test_" + std::to_string(::getpid()));
    Folder() { std::filesystem::create_directories(path); }
    ~Folder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder;
  return folder.path;
}

inline std::filesystem::path scratch_file(const std::string& name) { return scratch_folder() / name; }

}  // namespace gnc::test
