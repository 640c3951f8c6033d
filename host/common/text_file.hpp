// Whole files as strings: read one, or write one so that a reader sees the old file or the
// new one, never half of it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace gnc {

// std::nullopt when the file cannot be opened or read to its end.
std::optional<std::string> read_text_file(const std::filesystem::path& file);

// Writes `text` to a temporary file beside `file` and renames it over `file` when every byte
// is written: an interrupted or failed write leaves the earlier file as it was, and a symlink
// planted at `file` is replaced, never followed. Throws gnc::Error naming the file and the
// cause (a full disk: "No space left on device").
void write_text_file(const std::filesystem::path& file, std::string_view text);

}  // namespace gnc
