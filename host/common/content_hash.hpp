// A fast, stable fingerprint of bytes: FNV-1a 64 over their little-endian 8-byte words, then the
// last bytes one by one (8 times fewer steps than byte-wise FNV). For telling files apart
// (a plugin library in a log's info, a run's log in its metrics.json), not for security.
#pragma once

#include <cstdint>
#include <string_view>

namespace gnc {

uint64_t content_hash(std::string_view bytes);

}  // namespace gnc
