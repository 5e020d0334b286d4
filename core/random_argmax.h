// A streaming arg max whose ties are broken uniformly at random (a
// reservoir of one): a greedy agent must not favour the first of equal
// options. Candidates are offered once each, in order; a tie draws one
// number from the Rng, nothing else does.
#pragma once

#include <cstdint>
#include <limits>

#include "core/rng.h"

namespace arbor {

class RandomArgmax {
 public:
  explicit RandomArgmax(Rng& rng) : rng_(rng) {}
  // True when the candidate with this value becomes the pick.
  bool offer(double value) {
    if (value > best_) {
      best_ = value;
      ties_ = 1;
      return true;
    }
    return value == best_ && rng_.uniform(static_cast<std::uint32_t>(++ties_)) == 0;
  }
  double best() const { return best_; }

 private:
  Rng& rng_;
  double best_ = -std::numeric_limits<double>::infinity();
  int ties_ = 0;
};

}  // namespace arbor
