#include "games/gomoku/vcf.h"

#include <algorithm>

namespace arbor::gomoku {
namespace {

constexpr int kDx[4] = {1, 0, 1, 1};
constexpr int kDy[4] = {0, 1, 1, -1};

struct Search {
  const VcfLimits& limits;
  long nodes = 0;

  // True if the mover of `s` wins by fours within `depth` attacking moves.
  bool wins(const State& s, int depth) {
    const int me = s.to_move();
    if (!s.five_points(me).empty()) return true;
    if (depth == 0 || !s.five_points(1 - me).empty()) return false;
    for (Action c : four_moves(s))
      if (attack(s, c, depth)) return true;
    return false;
  }

  // True if the four at `c` wins: an open (or double) four, or a forced
  // block after which the attack goes on.
  bool attack(const State& s, Action c, int depth) {
    if (++nodes > limits.max_nodes) return false;
    const int me = s.to_move();
    State t = s;
    t.apply(c);
    const CellSet& fives = t.five_points(me);
    if (fives.empty()) return false;  // not a four after all (an overline under exact five)
    if (fives.size() >= 2) return true;
    if (!t.five_points(1 - me).empty()) return false;  // the defender has a five of its own
    t.apply(fives[0]);
    return !t.is_terminal() && wins(t, depth - 1);
  }
};

}  // namespace

std::vector<Action> four_moves(const State& s) {
  const int w = s.width(), h = s.height();
  const int own = s.to_move() + 1;
  std::vector<Action> out;
  for (int d = 0; d < 4; ++d) {
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const int ex = x + 4 * kDx[d], ey = y + 4 * kDy[d];
        if (ex < 0 || ex >= w || ey < 0 || ey >= h) continue;
        int mine = 0, empty = 0;
        Action gaps[5];
        for (int k = 0; k < 5; ++k) {
          const int cx = x + k * kDx[d], cy = y + k * kDy[d];
          const int v = s.cell(cx, cy);
          if (v == own) {
            ++mine;
          } else if (v == 0) {
            gaps[empty++] = cy * w + cx;
          } else {
            break;
          }
        }
        if (mine == 3 && empty == 2) out.insert(out.end(), gaps, gaps + 2);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::optional<Action> State::forced_win() const {
  // About a tenth of a second at most on 15x15: cheap next to a move's search.
  return find_vcf(*this, VcfLimits{10, 20'000}).move;
}

bool State::quick_forced_win() const {
  // A few hundred positions: most expansions have no four to try at all.
  return find_vcf(*this, VcfLimits{6, 300}).move.has_value();
}

VcfResult find_vcf(const State& s, const VcfLimits& limits) {
  VcfResult r;
  if (s.is_terminal()) return r;
  const int me = s.to_move();
  if (!s.five_points(me).empty()) {
    r.move = s.five_points(me)[0];
    return r;
  }
  if (!s.five_points(1 - me).empty()) return r;
  Search search{limits};
  // Iterative deepening: the shortest win is found first, and a shallow
  // win is never lost to the node budget spent on deep lines.
  for (int depth = 1; depth <= limits.max_fours && search.nodes <= limits.max_nodes; ++depth) {
    for (Action c : four_moves(s)) {
      if (search.attack(s, c, depth)) {
        r.move = c;
        r.nodes = search.nodes;
        return r;
      }
    }
  }
  r.nodes = search.nodes;
  return r;
}

}  // namespace arbor::gomoku
