#include "core/rng.h"

namespace arbor {

namespace {
std::uint64_t splitmix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
}  // namespace

void Rng::reseed(std::uint64_t seed) {
  std::uint64_t x = seed;
  for (auto& word : s_) word = splitmix64(x);
}

std::uint64_t Rng::hash_seed(std::string_view seed) {
  // FNV-1a, then one splitmix round in reseed spreads the bits.
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (unsigned char c : seed) {
    h ^= c;
    h *= 0x100000001B3ULL;
  }
  return h;
}

}  // namespace arbor
