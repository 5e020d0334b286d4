#include "games/go/ladder.h"

#include <algorithm>

namespace arbor::go {
namespace {

bool escaping(const Board& b, Point p, int& budget);

bool attacked(const Board& b, Point p, int& budget, Point* first) {
  const Color defender = b.at(p), attacker = opponent(defender);
  std::array<Point, 2> libs{};
  const int count = b.liberty_points(p, libs);
  if (count <= 1) return true;  // the attacker takes it
  if (count >= 3) return false;
  for (const Point lib : libs) {
    if (--budget < 0) return false;
    if (!b.is_legal(lib, attacker)) continue;
    Board next = b;
    next.play(lib, attacker);
    if (next.liberties(p) != 1) continue;  // not an atari (cannot happen with two liberties)
    if (escaping(next, p, budget)) {
      if (first) *first = lib;
      return true;
    }
  }
  return false;
}

// True if the chain at p (in atari, its owner to move) dies.
bool escaping(const Board& b, Point p, int& budget) {
  const Color defender = b.at(p), attacker = opponent(defender);
  // Capturing a neighbouring chain in atari, the atari'ing stone most often.
  FixedVector<Point, kMaxSize * kMaxSize> captures;
  b.for_each_stone(p, [&](Point s) {
    b.for_each_neighbor(s, [&](Point q) {
      if (b.at(q) != attacker) return;
      const Point take = b.atari_liberty(q);
      if (take != kNoPoint && std::find(captures.begin(), captures.end(), take) == captures.end())
        captures.push_back(take);
    });
  });
  for (const Point take : captures) {
    if (--budget < 0) return false;
    if (!b.is_legal(take, defender)) continue;
    Board next = b;
    next.play(take, defender);
    const int libs = next.liberties(p);
    if (libs >= 3 || (libs == 2 && !attacked(next, p, budget, nullptr))) return false;
  }
  const Point run = b.atari_liberty(p);
  if (run == kNoPoint || !b.is_legal(run, defender)) return true;
  if (--budget < 0) return false;
  Board next = b;
  next.play(run, defender);
  const int libs = next.liberties(p);
  if (libs >= 3) return false;
  if (libs <= 1) return true;
  return attacked(next, p, budget, nullptr);
}

}  // namespace

bool dies_in_ladder_escaping(const Board& board, Point p, int budget) {
  if (!board.in_atari(p)) return false;
  return escaping(board, p, budget);
}

bool dies_in_ladder_attacked(const Board& board, Point p, int budget, Point* first) {
  std::array<Point, 3> libs{};
  if (board.liberty_points(p, libs) != 2) return false;
  return attacked(board, p, budget, first);
}

}  // namespace arbor::go
