// Who owns each point, estimated from random playouts: the share of K
// playouts from the position in which the point ends Black's, and White's,
// by area. The playouts never play a self-atari of three or more stones, so
// that a seki outlives them (its stones alive, its shared liberties
// nobody's). GTP's final_status_list and final_score on unfinished games rest
// on it.
#pragma once

#include <vector>

#include "games/go/state.h"

namespace arbor::go {

struct Ownership {
  int size = 0;
  std::vector<float> black;  // index row * size + col, in [0, 1]
  std::vector<float> white;
  // Black's share minus White's, in [-1, 1].
  float balance(int index) const {
    return black[static_cast<std::size_t>(index)] - white[static_cast<std::size_t>(index)];
  }
};

Ownership estimate_ownership(const State& state, int playouts, Rng& rng);

}  // namespace arbor::go
