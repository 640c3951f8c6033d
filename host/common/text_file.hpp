// A whole file's bytes as a string.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace gnc {

// std::nullopt when the file cannot be opened or read to its end.
std::optional<std::string> read_text_file(const std::filesystem::path& file);

}  // namespace gnc
