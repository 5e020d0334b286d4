// A checkpoint for resuming an RL run exactly: named arrays (weights,
// optimizer moments, the replay buffer, RNG states, counters) in one file
// sealed by a SHA-256 of its contents, written atomically.
//
// Layout: "ARBORRL\0", u32 version, u32 entry count, then per entry: u32 name
// length, name, u8 kind (0 f32, 1 f64, 2 u64), u64 count, the values
// (little-endian); then the 64 hex digits of the SHA-256 of all before.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/rng.h"

namespace arbor::rl {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Checkpoint {
 public:
  void put(const std::string& name, std::span<const float> v);
  void put(const std::string& name, std::span<const double> v);
  void put(const std::string& name, std::span<const std::uint64_t> v);
  void put(const std::string& name, std::uint64_t v) { put(name, std::span(&v, 1)); }

  // Throw CheckpointError if the entry is missing, of another kind, or of
  // another length than `expected` (when given).
  std::vector<float> floats(const std::string& name, std::size_t expected = kAny) const;
  std::vector<double> doubles(const std::string& name, std::size_t expected = kAny) const;
  std::vector<std::uint64_t> words(const std::string& name, std::size_t expected = kAny) const;
  std::uint64_t word(const std::string& name) const { return words(name, 1)[0]; }

  std::string serialize() const;
  static Checkpoint parse(const std::string& bytes, const std::string& source);
  // Atomic: a temporary file renamed over the target.
  void save(const std::string& path) const;
  static Checkpoint load(const std::string& path);

  static constexpr std::size_t kAny = static_cast<std::size_t>(-1);

 private:
  struct Entry {
    std::uint8_t kind = 0;
    std::vector<std::uint64_t> bits;
    std::vector<float> f32;
    std::vector<double> f64;
  };
  const Entry& find(const std::string& name, std::uint8_t kind, std::size_t expected) const;
  std::map<std::string, Entry> entries_;
  std::string source_ = "checkpoint";
};

// A random stream's state under `name`; restore() throws CheckpointError
// for a missing entry.
void save(Checkpoint& c, const std::string& name, const Rng& rng);
void restore(const Checkpoint& c, const std::string& name, Rng& rng);

}  // namespace arbor::rl
