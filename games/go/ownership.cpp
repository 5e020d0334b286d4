#include "games/go/ownership.h"

#include <algorithm>

#include "core/check.h"

namespace arbor::go {

namespace {

// A random move, as Board::random_move draws them, that is no self-atari of
// kBigChain or more stones. Uniform random playouts resolve a seki by
// whoever fills a shared liberty first (a self-atari of a whole chain), so
// they would count seki stones dead. Smaller self-ataris stay allowed, as
// killing a group with one eye needs them (a throw-in, a two-stone nakade):
// with 2, `tools/score_check --no-self-atari` agreed with GNU Go on fewer
// 9x9 games than before (985 of 1000 against 992); with 3, on 996.
constexpr int kBigChain = 3;

Point seki_keeping_move(const Board& b, Color c, Rng& rng) {
  const auto& empties = b.empties();
  const auto n = static_cast<std::uint32_t>(empties.size());
  if (n == 0) return kNoPoint;
  const std::uint32_t start = rng.uniform(n);
  for (std::uint32_t i = 0, j = start; i < n; ++i, j = j + 1 == n ? 0 : j + 1) {
    const Point p = empties[j];
    if (!b.is_legal(p, c) || b.is_true_eye(p, c)) continue;
    Board after = b;
    after.play(p, c);
    if (after.chain_size(p) >= kBigChain && after.liberties(p) == 1) continue;
    return p;
  }
  return kNoPoint;
}

}  // namespace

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
    Color c = state.color_to_move();
    for (int m = 0, passes = 0; m < moves && passes < 2; ++m, c = opponent(c)) {
      const Point p = seki_keeping_move(b, c, rng);
      if (p == kNoPoint) {
        b.pass();
        ++passes;
      } else {
        b.play(p, c);
        passes = 0;
      }
    }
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
