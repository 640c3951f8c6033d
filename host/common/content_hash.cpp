#include "common/content_hash.hpp"

#include <cstring>

namespace gnc {

uint64_t content_hash(std::string_view bytes) {
  uint64_t hash = 0xcbf29ce484222325ULL;
  std::size_t at = 0;
  for (; at + 8 <= bytes.size(); at += 8) {
    uint64_t word;
    std::memcpy(&word, bytes.data() + at, 8);
    hash = (hash ^ word) * 0x100000001b3ULL;
  }
  for (; at < bytes.size(); ++at) hash = (hash ^ uint8_t(bytes[at])) * 0x100000001b3ULL;
  return hash;
}

}  // namespace gnc
