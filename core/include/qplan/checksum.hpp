#pragma once
// FNV-1a 64: the checksum of weights files (weights_file.hpp) and the config
// hash of run manifests. Not cryptographic: it detects corruption and
// changes, not tampering. Pure function, thread safe.
#include <cstdint>
#include <string_view>

namespace qplan {

/// FNV-1a 64 of `bytes` (offset basis 0xcbf29ce484222325, prime 0x100000001b3).
constexpr std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace qplan
