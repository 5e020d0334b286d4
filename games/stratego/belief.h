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
#include <iosfwd>
#include <string>
#include <vector>

#include "core/fixed_vector.h"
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

// What a player has seen each enemy piece do since the setup, carried
// with the piece as it moves: a belief learned from games reads a piece's
// rank from its conduct (the strong pieces go forward and seek contact,
// the Spy hangs back, the Bomb and Flag never move).
struct PieceConduct {
  int moves = 0;            // steps made
  int advance = 0;          // most rows gone forward from its setup row
  bool approached = false;  // ended a move next to one of the player's pieces
  bool retreated = false;   // stepped back toward its own side
  bool back_row = false;    // set up on its owner's back row
};

class ConductTracker {
 public:
  // Takes each observation the player is given, in order (one a turn of
  // its own); an observation of an earlier ply starts a new game.
  void observe(const Observation& obs);
  const PieceConduct& at(int cell) const { return cells_[static_cast<std::size_t>(cell)]; }
  // The class of what a piece did (kClasses of them), the table's row:
  // pieces that never moved by back row and game phase, the others by
  // steps, advance, contact and retreat.
  static constexpr int kClasses = 72;
  static int conduct_class(const PieceConduct& c, int ply);

 private:
  int last_ply_ = -1;
  std::array<PieceConduct, kCells> cells_{};
  std::array<int, kCells> start_row_{};
};

// Exact draws of the unknown enemy ranks in proportion to the product of
// per-piece weights, over the assignments the counts of ranks not yet seen
// allow: a sum over the multisets of ranks left (at most 192), so a draw
// costs a few operations a piece and the marginals are exact.
class RankDealer {
 public:
  static constexpr int kRanks = 7;
  using Weights = std::array<double, kRanks>;
  // `cells`: the unknown enemy pieces; `left`: how many of each rank they
  // hold; `w[i][r]`: piece i's weight for rank r (0: impossible). Returns
  // false when no assignment has weight (the caller falls back).
  bool prepare(const FixedVector<int, 8>& cells, const std::array<int, kRanks>& left,
               const std::array<Weights, 8>& w);
  // Each unknown piece's rank written into `out` (indexed by cell).
  void draw(Rng& rng, std::array<Rank, kCells>& out) const;
  // The probability of each rank for unknown piece i.
  Weights marginal(int i) const;
  const FixedVector<int, 8>& cells() const { return cells_; }

 private:
  int index_of(const std::array<int, kRanks>& m) const;
  void unpack(int index, std::array<int, kRanks>& m) const;  // index_of's inverse
  FixedVector<int, 8> cells_;
  std::array<int, kRanks> left_{}, stride_{};
  std::array<Weights, 8> w_{};
  int states_ = 0;
  // z_[i * states_ + m]: the weight of completing pieces i.. with multiset m.
  std::vector<double> z_;
};

// A belief over every unknown enemy rank from each piece's conduct: the
// likelihood of a conduct class given the rank, learned from stored games,
// times the rules' constraints (a moved piece is neither Bomb nor Flag; a
// guarded setup's Flag stands on the back row behind a piece), the ranks
// drawn by RankDealer. With every likelihood 1 it is the uniform deal.
class ConductBelief {
 public:
  using Table = std::array<RankDealer::Weights, ConductTracker::kClasses>;
  ConductBelief() { table_.fill(RankDealer::Weights{1, 1, 1, 1, 1, 1, 1}); }
  explicit ConductBelief(const Table& likelihood) : table_(likelihood) {}

  // Reads a table written by save(); throws std::runtime_error naming the
  // file and what is wrong.
  static ConductBelief load(const std::string& path);
  void save(std::ostream& out) const;

  // Takes the observation before each search (tracking the conduct) and
  // prepares the draws for it.
  void observe(const Observation& obs, State::Setups prior);
  // A full state for the observation last observed.
  State deal(const Observation& obs, Rng& rng) const;
  // Each unknown enemy piece's rank probabilities, by cell (zero rows for
  // other squares), for the observation last observed.
  std::array<RankDealer::Weights, kCells> marginals() const;
  const ConductTracker& tracker() const { return tracker_; }

 private:
  Table table_;
  ConductTracker tracker_;
  RankDealer dealer_;
  bool uniform_ = false;  // no assignment had weight: the plain deal
  State::Setups prior_ = State::Setups::kUniform;
};

// Counts for learning a ConductBelief: each unknown enemy piece of each
// observation, its conduct class against its true rank.
class ConductCounts {
 public:
  // Replays one game from its start, both players' observations each ply.
  void add_game(const State& start, const std::vector<Action>& moves);
  // The likelihoods with add-one smoothing (each class's share among the
  // pieces of a rank).
  ConductBelief::Table likelihoods() const;
  long pieces() const { return pieces_; }

 private:
  std::array<std::array<double, RankDealer::kRanks>, ConductTracker::kClasses> counts_{};
  long pieces_ = 0;
};

}  // namespace arbor::stratego
