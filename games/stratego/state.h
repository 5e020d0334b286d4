// Stratego-lite: Barrage-sized armies on a 6x6 board, with hidden
// identities. Red (player 0) sets up on rows 0-1 and moves first; Blue on
// rows 4-5. Lakes at (row 2|3, column 1|4) leave three lanes.
//
// Each side: Marshal (10), General (9), Miner (3), two Scouts (2), Spy (1),
// Bomb and Flag. A piece steps one square orthogonally to an empty or
// enemy square; a Scout slides through empty squares and may attack at the
// end; Bombs and Flags never move. Combat: the higher rank wins, equal ranks
// both go; the Spy takes the Marshal only when it attacks; a Bomb removes
// any attacker but a Miner, which removes it; taking the Flag wins. Both
// pieces of a combat are revealed for good, a Scout that slides more than
// one square is revealed, and a piece that has moved is known to be
// neither Bomb nor Flag. A side with no legal move loses (both: a draw); a
// piece may not make a fourth consecutive move back and forth between the
// same two squares; 200 plies are a draw.
//
// Pieces are known by where they stand, never by an identity that could
// leak their rank: the observation is per square, and sample_state deals
// the unknown ranks from the observation alone.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "games/game.h"

namespace arbor::stratego {

inline constexpr int kSize = 6;
inline constexpr int kCells = kSize * kSize;
inline constexpr int kMaxPlies = 200;

enum Rank : std::int8_t {
  kNoRank = 0,  // empty square, or an enemy piece whose rank is unknown
  kSpy = 1,
  kScout = 2,
  kMiner = 3,
  kGeneral = 9,
  kMarshal = 10,
  kBomb = 11,
  kFlag = 12,
};

// The army, as ranks: what every setup holds.
inline constexpr std::array<Rank, 8> kArmy = {kMarshal, kGeneral, kMiner, kScout,
                                              kScout,   kSpy,     kBomb,  kFlag};

struct Piece {
  std::int8_t owner = -1;  // -1: empty square
  Rank rank = kNoRank;
  bool moved = false;
  bool revealed = false;
  bool operator==(const Piece&) const = default;
};

// The seven ranks in the order of the planes and the beliefs (Marshal,
// General, Miner, Scout, Spy, Bomb, Flag; -1 for no rank), and back.
int rank_index(Rank r);
Rank rank_of_index(int i);

// Who survives an attack: +1 the attacker, -1 the defender, 0 neither
// (taking the Flag counts as the attacker's).
int combat(Rank attacker, Rank defender);
// What a piece is worth to the material evaluation (the Flag is the game,
// not material: 0).
double piece_value(Rank r);

inline bool is_lake(int cell) {
  const int r = cell / kSize, c = cell % kSize;
  return (r == 2 || r == 3) && (c == 1 || c == 4);
}

// What one player knows: every square's occupant, own ranks, the enemy's
// revealed ranks (kNoRank otherwise) and moved flags, the ranks lost so
// far by both sides, and the public move history the rules need.
struct Observation {
  int player = 0;
  std::array<Piece, kCells> cells{};
  std::array<std::array<std::int8_t, 13>, 2> captured{};  // [owner][rank] counts
  int to_move = 0, ply = 0, winner = -1;
  bool over = false;
  std::array<std::int16_t, 2> last_from{-1, -1}, last_to{-1, -1};
  std::array<std::int8_t, 2> shuttles{};  // consecutive back-and-forth moves
  std::uint64_t setup_cells = 0;          // squares occupied when play began (bit per cell)
  bool operator==(const Observation&) const = default;
};

class State {
 public:
  static constexpr std::string_view kName = "stratego";
  using Observation = stratego::Observation;

  // The armies of seed 1 (a fixed, ordinary position). Otherwise both set
  // up at random (seeded), or from setup texts: 12
  // characters, the owner's back row first then the row in front of it,
  // each from the owner's left: M G 3 2 S B F and '.' for empty.
  State();
  // kGuarded setups keep the Flag on the back row behind one of the owner's
  // own pieces (uniform over such setups), so no opening move reaches it.
  enum class Setups { kUniform, kGuarded };
  static State random(Rng& rng, Setups setups = Setups::kUniform);
  static State from_setups(const std::string& red, const std::string& blue);
  static std::string random_setup(Rng& rng, Setups setups = Setups::kUniform);
  // Any position, for tests and studies: 36 squares separated by spaces,
  // rows 6 down to 1, each "." (or "~" on a lake), or the owner r / b and
  // the piece letter ("rM", "b2"). Pieces start unmoved and hidden.
  static State from_board(const std::string& squares, int to_move = 0);
  // Throws std::invalid_argument naming what is wrong with a setup text.
  static void check_setup(const std::string& setup);

  int to_move() const { return to_move_; }
  void legal_actions(ActionList& out) const;
  bool is_legal(Action a) const;
  void apply(Action a);
  bool is_terminal() const { return over_; }
  Returns returns() const;
  std::uint64_t hash() const { return compute_hash(); }
  std::uint64_t compute_hash() const;

  int num_actions() const { return kCells * kCells; }  // from * 36 + to
  // The mover's observation as planes, never the hidden ranks: own pieces
  // by rank (0-6: Marshal, General, Miner, Scout, Spy, Bomb, Flag), the
  // enemy's revealed pieces by rank (7-13), its unknown pieces that have
  // moved (14) and never moved (15), own pieces the enemy has seen (16) or
  // seen move (17), the last move of the mover (18 from, 19 to) and of the
  // enemy (20, 21), the share of each enemy rank still unseen (22-28, in
  // the order of 0-6, constant planes), the lakes (29), Red to move (30),
  // the ply over the 200-ply limit (31). A wider set adds where a guarded
  // setup can hide each Flag, which those cannot say once the pieces that
  // stood in front have moved away: the enemy's unknown, never-moved
  // pieces on such squares (32), and the mover's own pieces the enemy could
  // take for the Flag by the same rule, unseen and never moved (33).
  static constexpr int kPlanes = 32, kPlanesWithFlags = 34;
  PlaneShape plane_shape() const { return {kPlanes, kSize, kSize}; }
  void encode(std::span<float> planes) const { encode_as(kPlanes, planes); }
  // Both sets, for nets of either (games/game.h).
  bool encodes(int planes) const { return planes == kPlanes || planes == kPlanesWithFlags; }
  void encode_as(int planes, std::span<float> out) const;
  // The sets' names for training (`--features`): "observation" (32),
  // "observation-flags" (34); 0 for another name.
  static int feature_planes(std::string_view name);

  // The board's one symmetry: the left-right mirror (the lakes and the
  // rules are the same from either side; the rows are not, each army
  // starting on its own). Symmetry 1 takes column c to 5 - c.
  int num_symmetries() const { return 2; }
  Action symmetry_action(int sym, Action a) const;
  State transformed(int sym) const;

  Observation observation(int player) const;
  // A full state consistent with the player's observation, uniform over
  // the ways to give the unknown enemy pieces the ranks not yet seen (a
  // piece that has moved is neither Bomb nor Flag).
  State sample_state(int player, Rng& rng) const { return deal(observation(player), rng); }
  // With `prior` kGuarded the deals also keep the Flag where a guarded
  // setup can have put it: the setup's back row, behind a piece.
  // With `fixed_weight` the hidden Bomb and Flag go to a pair of squares
  // (b, f) with probability in proportion to weight[b] * weight[f] (times
  // the prior's), for a belief that some pieces are likelier to be fixed.
  static State deal(const Observation& obs, Rng& rng, Setups prior = Setups::kUniform,
                    const std::array<double, kCells>* fixed_weight = nullptr);
  // Whether a guarded setup can have put the enemy's Flag on `cell` (of the
  // observer's enemy): its back row, with a piece in front at the start.
  static bool guarded_flag_square(const Observation& obs, int cell);
  // The same for `owner`'s Flag, from the squares occupied at the start.
  static bool guarded_flag_square(int owner, std::uint64_t setup_cells, int cell);

  // The state of the observation with each unknown enemy piece given the
  // rank `ranks` holds for its square (a belief's deal; the caller keeps
  // to the ranks not yet seen).
  static State with_hidden_ranks(const Observation& obs, const std::array<Rank, kCells>& ranks);

  std::string action_to_string(Action a) const;
  std::optional<Action> parse_action(std::string_view text) const;
  std::string to_string() const;            // everything (for logs and tests)
  std::string to_string(int viewer) const;  // what `viewer` sees
  static std::string player_name(int player) { return player == 0 ? "Red" : "Blue"; }
  bool operator==(const State&) const = default;

  const Piece& at(int cell) const { return cells_[static_cast<std::size_t>(cell)]; }
  int ply() const { return ply_; }
  int winner() const { return winner_; }
  // Material from `player`'s view, in [-1, 1]: the search's cut-off value.
  double material(int player) const;
  // A playout move for the mover of this state, where every rank is known
  // (a dealt state): the Flag when it is in reach, else the capture that
  // gains most, else a random move among those that do not throw a piece
  // away (any move when every move does).
  Action playout_action(const ActionList& moves, Rng& rng) const;
  // What both players learn from `a` beyond the move itself: a combat
  // reveals both ranks (a code > 1); any other move, nothing (0).
  int public_outcome(Action a) const {
    const Piece& target = at(a % kCells);
    if (target.owner < 0) return 0;
    return 2 + at(a / kCells).rank * 13 + target.rank;
  }
  // What the mover alone may know of `a`: the rank of the piece it moves.
  int private_detail(Action a) const { return at(a / kCells).rank; }

 private:
  struct Empty {};
  explicit State(Empty) {}
  // Everything of the observation; the unknown enemy pieces without ranks.
  static State of_observation(const Observation& obs);
  void add_moves(int from, ActionList& out) const;
  bool shuttle_forbidden(int from, int to) const;
  void finish_if_stuck();
  void mark_setup();

  std::array<Piece, kCells> cells_{};
  std::array<std::array<std::int8_t, 13>, 2> captured_{};
  int to_move_ = 0, ply_ = 0, winner_ = -1;
  bool over_ = false;
  std::array<std::int16_t, 2> last_from_{-1, -1}, last_to_{-1, -1};
  std::array<std::int8_t, 2> shuttles_{};
  std::uint64_t setup_cells_ = 0;
};

}  // namespace arbor::stratego
