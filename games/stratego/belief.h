// A belief over which enemy pieces are the Bomb and the Flag, from how long
// each has stood still. A Bomb or a Flag never moves, so a piece that could
// have stepped turn after turn and never did is likelier to be one. The
// model: at each of its turns the enemy moves one of the n pieces able to
// step, each with chance 1/n whatever its rank; a mobile piece passed over
// at such turns stays put with probability prod (1 - 1/n), a fixed one
// surely, so each turn a piece could have moved and did not multiplies its
// odds of being fixed by 1 / (1 - 1/n).
#pragma once

#include <array>

#include "games/stratego/state.h"

namespace arbor::stratego {

class StillnessBelief {
 public:
  // `strength` scales the evidence (0: the plain counting prior, 1: the
  // model as stated).
  explicit StillnessBelief(double strength = 1) : strength_(strength) {}

  // Takes each observation the player is given, in order (one a turn of
  // its own); the enemy's move since the last one is the evidence. An
  // observation of an earlier ply starts a new game.
  void observe(const Observation& obs);

  // A full state as State::deal gives, with the Bomb and Flag dealt by the
  // evidence (at strength 0 exactly State::deal's).
  State deal(const Observation& obs, Rng& rng, State::Setups prior) const {
    return State::deal(obs, rng, prior, strength_ > 0 ? &weight_ : nullptr);
  }

  // The odds factor of each square's unmoved enemy piece being fixed (1 for
  // every other square).
  const std::array<double, kCells>& weights() const { return weight_; }

 private:
  double strength_;
  int last_ply_ = -1;
  std::array<double, kCells> log_odds_{};
  std::array<double, kCells> weight_ = ones();

  static std::array<double, kCells> ones() {
    std::array<double, kCells> w;
    w.fill(1.0);
    return w;
  }
};

}  // namespace arbor::stratego
