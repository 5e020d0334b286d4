#include "games/stratego/belief.h"

#include <cmath>

namespace arbor::stratego {

void StillnessBelief::observe(const Observation& obs) {
  if (obs.ply == last_ply_) return;  // seen already
  if (obs.ply < last_ply_) {         // a new game
    log_odds_.fill(0);
    weight_ = ones();
  }
  last_ply_ = obs.ply;
  const int enemy = 1 - obs.player;
  const int from = obs.last_from[static_cast<std::size_t>(enemy)];
  const int to = obs.last_to[static_cast<std::size_t>(enemy)];
  const auto cell = [&obs](int c) -> const Piece& {
    return obs.cells[static_cast<std::size_t>(c)];
  };
  const auto hidden_unmoved = [&](int c) {
    const Piece& p = cell(c);
    return p.owner == enemy && p.rank == kNoRank && !p.moved;
  };
  // Squares of pieces no longer standing there unmoved and hidden carry no
  // evidence (a piece that has moved is known to be mobile).
  for (int c = 0; c < kCells; ++c)
    if (!hidden_unmoved(c)) log_odds_[static_cast<std::size_t>(c)] = 0;
  if (from >= 0 && to >= 0) {
    // The position the enemy chose in: its mover back on `from`, and `to`
    // not its own (empty, or ours before a combat).
    const auto own_before = [&](int c) {
      if (c == from) return true;
      if (c == to) return false;
      return cell(c).owner == enemy;
    };
    const auto could_step = [&](int c) {
      const int r = c / kSize, k = c % kSize;
      const int dr[4] = {1, -1, 0, 0}, dk[4] = {0, 0, 1, -1};
      for (int d = 0; d < 4; ++d) {
        const int rr = r + dr[d], kk = k + dk[d];
        if (rr < 0 || rr >= kSize || kk < 0 || kk >= kSize) continue;
        const int n = rr * kSize + kk;
        if (!is_lake(n) && !own_before(n)) return true;
      }
      return false;
    };
    // The pieces able to step then, the mover among them; the hidden fixed
    // pieces still on the board count among them by their expected share.
    int steppers = 1, hidden_steppers = 0, hidden = 0;
    const auto& lost = obs.captured[static_cast<std::size_t>(enemy)];
    int fixed_left = 2 - lost[kBomb] - lost[kFlag];
    for (int c = 0; c < kCells; ++c) {
      const Piece& p = cell(c);
      if (p.owner != enemy || c == to) continue;
      if (p.rank == kBomb || p.rank == kFlag) {
        --fixed_left;  // revealed and still standing
        continue;
      }
      const bool unknown_still = hidden_unmoved(c);
      hidden += unknown_still;
      if (!could_step(c)) continue;
      ++steppers;
      hidden_steppers += unknown_still;
    }
    const double expected_fixed =
        hidden > 0 ? static_cast<double>(fixed_left) * hidden_steppers / hidden : 0.0;
    const double n = std::max(1.0, steppers - expected_fixed);
    const double gain = n > 1 ? -std::log(1 - 1 / n) : 0.0;
    for (int c = 0; c < kCells; ++c)
      if (c != to && hidden_unmoved(c) && could_step(c))
        log_odds_[static_cast<std::size_t>(c)] += gain;
  }
  for (int c = 0; c < kCells; ++c)
    weight_[static_cast<std::size_t>(c)] =
        std::exp(strength_ * log_odds_[static_cast<std::size_t>(c)]);
}

}  // namespace arbor::stratego
