#include "games/go/ownership.h"

#include <algorithm>

#include "core/check.h"

namespace arbor::go {

Ownership estimate_ownership(const State& state, int playouts, Rng& rng) {
  ARBOR_CHECK_GT(playouts, 0);
  const int n = state.size();
  Ownership own;
  own.size = n;
  own.black.assign(static_cast<std::size_t>(n * n), 0.0f);
  own.white.assign(static_cast<std::size_t>(n * n), 0.0f);
  std::array<std::int8_t, kMaxPoints> owner;
  const int moves = std::max(0, state.max_plies() - state.ply()) + 2;
  for (int k = 0; k < playouts; ++k) {
    Board b = state.board();
    b.playout(state.color_to_move(), rng, moves);
    b.area_score(&owner);
    for (int i = 0; i < n * n; ++i) {
      const std::int8_t o = owner[b.point(i / n, i % n)];
      own.black[static_cast<std::size_t>(i)] += o == kBlack;
      own.white[static_cast<std::size_t>(i)] += o == kWhite;
    }
  }
  for (int i = 0; i < n * n; ++i) {
    own.black[static_cast<std::size_t>(i)] /= static_cast<float>(playouts);
    own.white[static_cast<std::size_t>(i)] /= static_cast<float>(playouts);
  }
  return own;
}

}  // namespace arbor::go
