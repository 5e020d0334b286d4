// Zobrist keys derived from a fixed mixing function, so every build and every
// process agrees on them (hashes are stored in databases and compared across
// runs) without a table written out by hand.
#pragma once

#include <cstdint>

namespace arbor {

constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// Key number `index` of the family `salt` (one family per game and feature).
constexpr std::uint64_t zobrist_key(std::uint64_t salt, std::uint64_t index) {
  return mix64(mix64(salt) ^ index);
}

}  // namespace arbor
