// The fast Go board: what playouts and search need, and nothing of the game's
// history (superko, move lists and scoring rules live in go::State above it).
//
// A padded 1-D array with a wall ring: with stride = size + 1 the point
// (row, col) is (row + 1) * stride + col + 1, neighbours are +-1 and
// +-stride, and one wall column serves both edges. Chains are circular linked
// lists with their data at the head stone. Liberties are pseudo-liberties
// (one per stone-empty adjacency): exact enough for capture and suicide tests
// and cheap to keep; exact counts are computed on demand.
//
// Search copies boards rather than undoing moves: a board is under 5 KB of
// flat arrays, a copy is one memcpy, and copy-make keeps playouts free of
// undo bookkeeping.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>

#include "core/fixed_vector.h"
#include "core/rng.h"

namespace arbor::go {

using Point = std::int16_t;
enum Color : std::int8_t { kEmpty = 0, kBlack = 1, kWhite = 2, kWall = 3 };
constexpr Color opponent(Color c) { return static_cast<Color>(3 - c); }

inline constexpr int kMinSize = 2;
inline constexpr int kMaxSize = 19;
inline constexpr int kMaxPoints = (kMaxSize + 2) * (kMaxSize + 1) + 1;
inline constexpr Point kNoPoint = 0;  // always a wall

class Board {
 public:
  explicit Board(int size = 9);

  int size() const { return size_; }
  int stride() const { return stride_; }
  Point point(int row, int col) const { return static_cast<Point>((row + 1) * stride_ + col + 1); }
  int row(Point p) const { return p / stride_ - 1; }
  int col(Point p) const { return p % stride_ - 1; }
  Color at(Point p) const { return static_cast<Color>(color_[p]); }
  bool on_board(Point p) const { return p > 0 && p < kMaxPoints && color_[p] != kWall; }

  // Legal on the fast board: empty, not suicide (unless allowed), not the
  // simple-ko recapture. Superko is the caller's business.
  bool is_legal(Point p, Color c, bool allow_suicide = false) const {
    if (p <= 0 || p >= kMaxPoints || color_[p] != kEmpty) return false;
    if (p == ko_point_ && c == ko_color_) return false;
    return has_empty_neighbor(p) || is_legal_crowded(p, c, allow_suicide);
  }
  // Plays a move that is_legal(p, c, allow_suicide) accepts.
  void play(Point p, Color c);
  void pass() { ko_point_ = kNoPoint; }

  // The stones-only Zobrist key after c plays at p (legal), without playing.
  std::uint64_t hash_after(Point p, Color c) const;

  // Setup stones (handicap, SGF AB/AW/AE): sets the point and rebuilds the
  // chains. May leave a chain without liberties; callers that read setups
  // from files check chains_have_liberties().
  void set_stone(Point p, Color c);
  bool chains_have_liberties() const;

  // A single-point true eye of c: every neighbour is c (or the edge) and the
  // diagonals are not the opponent's (one may be, away from the edge).
  bool is_true_eye(Point p, Color c) const;

  int liberties(Point p) const;  // exact, of the chain at p
  int chain_size(Point p) const { return stones_[head_[p]]; }
  // The stone that names the chain at p (same for every stone of a chain).
  Point chain_head(Point p) const { return head_[p]; }
  bool in_atari(Point p) const { return liberties(p) == 1; }
  // The one liberty of a chain in atari, or kNoPoint.
  Point atari_liberty(Point p) const;
  // The liberties of the chain at p into `out` (as many as fit); returns
  // how many it has, counted no further than out.size() + 1.
  int liberty_points(Point p, std::span<Point> out) const;
  // f(stone) for every stone of the chain at p.
  template <class F>
  void for_each_stone(Point p, F f) const {
    const Point h = head_[p];
    Point s = h;
    do {
      f(s);
      s = next_[s];
    } while (s != h);
  }
  template <class F>
  void for_each_neighbor(Point p, F f) const {
    f(static_cast<Point>(p - stride_));
    f(static_cast<Point>(p - 1));
    f(static_cast<Point>(p + 1));
    f(static_cast<Point>(p + stride_));
  }

  std::uint64_t stones_hash() const { return hash_; }
  Point ko_point() const { return ko_point_; }
  // The colour barred from ko_point() on its next move.
  Color ko_color() const { return ko_point_ == kNoPoint ? kEmpty : ko_color_; }
  int captures(Color c) const { return captures_[c]; }
  int num_empty() const { return static_cast<int>(empties_.size()); }
  const FixedVector<Point, kMaxSize * kMaxSize>& empties() const { return empties_; }

  // Tromp-Taylor area: stones plus empty points reaching only one colour.
  // Returns black's area minus white's. owner_out, if given, receives the
  // owning colour of every point (kEmpty for neutral).
  int area_score(std::array<std::int8_t, kMaxPoints>* owner_out = nullptr) const;

  // Uniform random moves that never fill a single-point true eye of the
  // mover, from `to_move` until two passes in a row or max_moves; returns
  // the final area score (black minus white).
  int playout(Color to_move, Rng& rng, int max_moves);
  // The area score (black minus white) of a board a playout finished, fast
  // when every empty region is one point.
  int playout_score() const;

  // A random move of the kind playouts make, or kNoPoint for pass.
  Point random_move(Color c, Rng& rng) const;

  std::string to_string() const;
  bool operator==(const Board& other) const;

  // Full consistency check of chains, liberties, hash and empties (tests).
  bool is_consistent() const;

  static std::uint64_t stone_key(Point p, Color c);

 private:
  bool has_empty_neighbor(Point p) const {
    return color_[p - stride_] == kEmpty || color_[p - 1] == kEmpty || color_[p + 1] == kEmpty ||
           color_[p + stride_] == kEmpty;
  }
  // is_legal for an empty point without empty neighbours (not the ko point).
  bool is_legal_crowded(Point p, Color c, bool allow_suicide) const;
  void rebuild();
  void merge(Point a, Point b);
  void remove_chain(Point p);
  void add_empty(Point p);
  void remove_empty(Point p);

  int size_;
  int stride_;
  Point ko_point_ = kNoPoint;
  Color ko_color_ = kEmpty;  // the colour that may not retake at ko_point_
  std::uint64_t hash_ = 0;
  std::array<int, 3> captures_{};
  std::array<std::int8_t, kMaxPoints> color_;
  std::array<Point, kMaxPoints> head_;
  std::array<Point, kMaxPoints> next_;
  std::array<std::int16_t, kMaxPoints> libs_;    // pseudo-liberties, at heads
  std::array<std::int16_t, kMaxPoints> stones_;  // stones of the chain, at heads
  std::array<std::int16_t, kMaxPoints> empty_index_;
  FixedVector<Point, kMaxSize * kMaxSize> empties_;
};

}  // namespace arbor::go
