#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace maxinfo::core {

// The 64-bit FNV-1a hash of bytes: a checksum that catches corrupted or truncated files (not a
// defence against deliberate tampering).
std::uint64_t fnv1a64(std::string_view bytes);

// fnv1a64 as 16 lower-case hex digits.
std::string fnv1a64_hex(std::string_view bytes);

}  // namespace maxinfo::core
