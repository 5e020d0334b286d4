// The one random number generator of Arbor: xoshiro256** (Blackman & Vigna),
// seeded through splitmix64 from an integer or from a string. There is no
// global instance: every component that draws takes an Rng it was given.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

namespace arbor {

class Rng {
 public:
  using result_type = std::uint64_t;

  explicit Rng(std::uint64_t seed) { reseed(seed); }
  // A string seed ("selfplay/worker-3") is hashed to 64 bits, so runs can be
  // named rather than numbered.
  explicit Rng(std::string_view seed) : Rng(hash_seed(seed)) {}

  void reseed(std::uint64_t seed);
  static std::uint64_t hash_seed(std::string_view seed);

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()() { return next(); }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  // Uniform integer in [0, n), n > 0; Lemire's multiply-shift with rejection,
  // so there is no modulo bias.
  std::uint32_t uniform(std::uint32_t n) {
    std::uint64_t m = static_cast<std::uint64_t>(static_cast<std::uint32_t>(next() >> 32)) * n;
    auto low = static_cast<std::uint32_t>(m);
    if (low < n) {
      const std::uint32_t threshold = static_cast<std::uint32_t>(-n) % n;
      while (low < threshold) {
        m = static_cast<std::uint64_t>(static_cast<std::uint32_t>(next() >> 32)) * n;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32);
  }

  // Uniform double in [0, 1) with 53 random bits.
  double uniform_double() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  // An independent generator for a sub-task (a worker, a game), derived
  // deterministically from this one's next output and the index.
  Rng split(std::uint64_t index) { return Rng(next() ^ (0x9E3779B97F4A7C15ULL * (index + 1))); }

  // The raw state, for checkpoints that resume a stream exactly.
  std::array<std::uint64_t, 4> state() const { return {s_[0], s_[1], s_[2], s_[3]}; }
  void set_state(const std::array<std::uint64_t, 4>& s) {
    for (int i = 0; i < 4; ++i) s_[i] = s[static_cast<std::size_t>(i)];
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace arbor
