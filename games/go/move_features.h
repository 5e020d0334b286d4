// Cheap local features of a candidate move, for AlphaGo's fast rollout
// policy (a linear softmax over them): the 3x3 pattern around the point,
// captures, escapes from atari, self-atari, ataris, and the distance to the
// last move. Computed on the fast board, so rollouts can use them.
//
// Liberty counts after a move are estimated from the chains around it
// (shared liberties count twice), which is what makes a feature O(1); the
// self-atari and escape features are therefore approximate, as a rollout
// policy may be.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include "core/rng.h"
#include "games/go/board.h"

namespace arbor::go {

namespace move_feature {
// 3x3 patterns: the 8 neighbours (empty, mover's, opponent's, off-board),
// base 4, mapped to one representative of their 8 board symmetries.
inline constexpr int kPatterns = 65536;
inline constexpr int kCaptureOne = kPatterns;         // captures one stone
inline constexpr int kCaptureFew = kCaptureOne + 1;   // two or three
inline constexpr int kCaptureMany = kCaptureOne + 2;  // four or more
inline constexpr int kEscapeAtari = kCaptureOne + 3;  // an own chain in atari gets 2+ liberties
inline constexpr int kSelfAtari = kCaptureOne + 4;    // the new chain has one liberty
inline constexpr int kAtari = kCaptureOne + 5;        // an enemy chain drops to one liberty
// Distance to the last move: touching it (8 neighbours), then Manhattan 2,
// 3, 4, and further; none after a pass or at the start.
inline constexpr int kNearLast = kCaptureOne + 6;
inline constexpr int kFarFromLast = kNearLast + 4;
inline constexpr int kPass = kFarFromLast + 1;
inline constexpr int kCount = kPass + 1;
inline constexpr int kMaxActive = 8;
}  // namespace move_feature

class MoveFeatures {
 public:
  // Once per position: exact liberties of every chain.
  void prepare(const Board& board, Color to_move, Point last_move);

  // The features of the mover playing the empty point p; returns how many
  // were written.
  int features(Point p, std::array<int, move_feature::kMaxActive>& out) const;

  // The representative of a raw 3x3 code (tests check the symmetry).
  static int canonical_pattern(int code);
  int pattern_code(Point p) const;

 private:
  const Board* board_ = nullptr;
  Color me_ = kBlack;
  Point last_ = kNoPoint;
  std::array<std::int16_t, kMaxPoints> libs_{};  // at chain heads
};

// A playout with moves drawn from the softmax of score(feature ids) over
// the legal points (never filling a true eye of the mover; a pass only when
// no such point is left), from `to_move` until two passes or max_moves.
// Returns the area score, black minus white.
template <class Score>
int policy_playout(Board& b, Color to_move, Point last, Rng& rng, int max_moves, Score&& score) {
  MoveFeatures features;
  std::array<int, move_feature::kMaxActive> ids;
  std::array<Point, kMaxSize * kMaxSize> points;
  std::array<float, kMaxSize * kMaxSize> weights;
  int passes = 0;
  Color c = to_move;
  for (int m = 0; m < max_moves && passes < 2; ++m) {
    features.prepare(b, c, last);
    int n = 0;
    float top = -1e30f;
    for (const Point p : b.empties()) {
      if (!b.is_legal(p, c) || b.is_true_eye(p, c)) continue;
      const int k = features.features(p, ids);
      points[static_cast<std::size_t>(n)] = p;
      weights[static_cast<std::size_t>(n)] =
          score(std::span<const int>(ids.data(), static_cast<std::size_t>(k)));
      top = std::max(top, weights[static_cast<std::size_t>(n)]);
      ++n;
    }
    if (n == 0) {
      b.pass();
      ++passes;
      last = kNoPoint;
    } else {
      float total = 0;
      for (int i = 0; i < n; ++i)
        total += (weights[static_cast<std::size_t>(i)] =
                      std::exp(weights[static_cast<std::size_t>(i)] - top));
      float x = static_cast<float>(rng.uniform_double()) * total;
      int pick = 0;
      while (pick + 1 < n && (x -= weights[static_cast<std::size_t>(pick)]) >= 0) ++pick;
      last = points[static_cast<std::size_t>(pick)];
      b.play(last, c);
      passes = 0;
    }
    c = opponent(c);
  }
  return b.playout_score();
}

}  // namespace arbor::go
