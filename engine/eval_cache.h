// Network answers remembered by what the network saw: the key is a hash of
// the encoded input planes (so positions with the same stones but another
// history, where the planes carry history, are different entries), the
// entry the priors over the legal actions and the value.
//
// Direct-mapped, newest wins, guarded by striped locks: safe for any number
// of search threads.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <span>
#include <vector>

namespace arbor {

class EvalCache {
 public:
  explicit EvalCache(std::size_t entries) : slots_(entries ? entries : 1) {}

  static std::uint64_t key_of(std::span<const float> planes, std::size_t num_legal) {
    // FNV-1a over the bytes, then a final mix (splitmix64's finaliser).
    std::uint64_t h = 1469598103934665603ull ^ num_legal;
    const auto* p = reinterpret_cast<const unsigned char*>(planes.data());
    for (std::size_t i = 0; i < planes.size_bytes(); ++i) h = (h ^ p[i]) * 1099511628211ull;
    h ^= h >> 30;
    h *= 0xbf58476d1ce4e5b9ull;
    h ^= h >> 27;
    h *= 0x94d049bb133111ebull;
    return h ^ (h >> 31);
  }

  // True and fills priors/value if present with as many priors.
  bool lookup(std::uint64_t key, std::span<float> priors, float& value) {
    lookups_.fetch_add(1, std::memory_order_relaxed);
    Slot& s = slots_[key % slots_.size()];
    std::lock_guard lock(stripe(key));
    if (!s.used || s.key != key || s.priors.size() != priors.size()) return false;
    std::copy(s.priors.begin(), s.priors.end(), priors.begin());
    value = s.value;
    hits_.fetch_add(1, std::memory_order_relaxed);
    return true;
  }

  void insert(std::uint64_t key, std::span<const float> priors, float value) {
    Slot& s = slots_[key % slots_.size()];
    std::lock_guard lock(stripe(key));
    s.used = true;
    s.key = key;
    s.value = value;
    s.priors.assign(priors.begin(), priors.end());
  }

  std::uint64_t hits() const { return hits_.load(std::memory_order_relaxed); }
  std::uint64_t lookups() const { return lookups_.load(std::memory_order_relaxed); }

 private:
  struct Slot {
    bool used = false;
    std::uint64_t key = 0;
    float value = 0;
    std::vector<float> priors;
  };
  // Stripes are chosen by slot, so one slot always takes the same lock.
  std::mutex& stripe(std::uint64_t key) {
    return stripes_[(key % slots_.size()) % stripes_.size()];
  }

  std::vector<Slot> slots_;
  std::array<std::mutex, 64> stripes_;
  std::atomic<std::uint64_t> hits_{0}, lookups_{0};
};

}  // namespace arbor
