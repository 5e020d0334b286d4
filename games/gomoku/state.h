// Gomoku on boards from 5x5 to 22x22 (square or rectangular): Black (player
// 0) and White alternate placing stones; a line of five wins. Freestyle
// counts five or more; exact five (the Gomocup's "standard" rule) does not
// count an overline. A full board, or the optional move cap, is a draw.
// Renju's restrictions on Black are not implemented.
//
// Actions are cells, y * width + x, with (x, y) the Gomocup coordinates
// (x the column from the left, y the row from the top). As text a cell is
// a column letter and a row number from the bottom ("h8" is the centre of
// 15x15), as in renju notation.
//
// The state keeps, incrementally, what tactics need every move: for each
// player the cells where a stone would make five (so neither a rollout nor
// the search ever misses a win in one or a forced block), each empty cell's
// four lines as pattern keys (games/gomoku/patterns.h) and from them the
// cells where a stone makes a four, a winning four or an open three, and
// the cells within two of a stone (where nearly every good move is).
#pragma once

#include <array>
#include <cstdint>

#include "games/game.h"
#include "games/gomoku/patterns.h"

namespace arbor::gomoku {

inline constexpr int kMinSize = 5;
inline constexpr int kMaxSize = 22;
inline constexpr int kMaxCells = kMaxSize * kMaxSize;

struct Rules {
  int width = 15, height = 15;
  bool exact_five = false;  // false: freestyle (five or more wins)
  int max_moves = 0;        // a draw after this many stones (0: only a full board)
  bool operator==(const Rules&) const = default;
  std::string validate() const;  // empty when valid
};

// What a stone on a cell would make for a player, along its best line.
enum class Threat : std::int8_t { kNone, kOpenThree, kFour, kOpenFour, kFive };

// A set of cells with O(1) insert, erase and uniform choice.
class CellSet {
 public:
  CellSet() { pos_.fill(-1); }
  bool contains(int c) const { return pos_[static_cast<std::size_t>(c)] >= 0; }
  void insert(int c);
  void erase(int c);
  int size() const { return size_; }
  bool empty() const { return size_ == 0; }
  int operator[](int i) const { return cells_[static_cast<std::size_t>(i)]; }
  // Equal as sets: the order of insertion (and stale slots) does not count.
  bool operator==(const CellSet& other) const {
    if (size_ != other.size_) return false;
    for (int i = 0; i < size_; ++i)
      if (!other.contains(cells_[static_cast<std::size_t>(i)])) return false;
    return true;
  }

 private:
  std::array<std::int16_t, kMaxCells> cells_{};
  std::array<std::int16_t, kMaxCells> pos_{};
  int size_ = 0;
};

class State : public PerfectInformation<State> {
 public:
  static constexpr std::string_view kName = "gomoku";

  explicit State(const Rules& rules = Rules{});

  int to_move() const { return to_move_; }
  void legal_actions(ActionList& out) const;
  bool is_legal(Action a) const;
  void apply(Action a);
  bool is_terminal() const;
  Returns returns() const;
  std::uint64_t hash() const { return hash_; }
  std::uint64_t compute_hash() const;

  int num_actions() const { return rules_.width * rules_.height; }
  // Two input sets. "stones", the default: the mover's stones, the
  // opponent's, the last move, all ones when Black is to move. "threats":
  // those and, for the mover then the opponent, the cells where a stone
  // makes five, a four, a win next (an open four or two fours) and an open
  // three: the threat sets the state keeps, so that a net need not learn
  // to read lines from few games.
  static constexpr int kPlanes = 4, kPlanesWithThreats = 12;
  PlaneShape plane_shape() const { return {kPlanes, rules_.height, rules_.width}; }
  void encode(std::span<float> planes) const { encode_as(kPlanes, planes); }
  bool encodes(int planes) const { return planes == kPlanes || planes == kPlanesWithThreats; }
  void encode_as(int planes, std::span<float> out) const;
  // The planes of a set by name; 0 for a name that is not one.
  static int feature_planes(std::string_view name);

  // 8 on a square board, 1 on a rectangular one.
  int num_symmetries() const { return rules_.width == rules_.height ? 8 : 1; }
  Action symmetry_action(int sym, Action a) const;
  State transformed(int sym) const;

  std::string action_to_string(Action a) const;
  std::optional<Action> parse_action(std::string_view text) const;
  std::string to_string() const;
  bool operator==(const State&) const = default;

  // What the search expands: the winning cells if the mover has one; else
  // the cells that block the opponent's five (every other move loses at
  // once); else the mover's open fours and double fours (each wins); else,
  // when the opponent threatens one, the defences (threat_defences); else
  // the empty cells within two of a stone (the centre on an empty board).
  void search_actions(ActionList& out) const;
  // When the opponent has a cell that would make an open four or a double
  // four (and no five to make): the moves that do not lose to it at once,
  // the mover's fours and every cell after which the opponent has no such
  // cell left. Every other move lets the opponent make it, and a four or a
  // five is then the only answer, so the list is complete. When nothing
  // defends (two threats apart), the opponent's winning cells.
  void threat_defences(ActionList& out) const;
  // The empty cells within two of a stone (the centre on an empty board).
  void candidate_actions(ActionList& out) const;
  // A hand-made policy over `actions` (summing to 1): what a stone there
  // makes for the mover and takes from the opponent, fours and open threes
  // above closed threes above room to grow.
  void move_priors(const ActionList& actions, std::span<float> priors) const;
  // A threat-aware random game to the end: win now, else block a five,
  // else make a winning four, else block the opponent's, else mostly a
  // four or an open three to make or to stop, else a random candidate.
  Returns playout(Rng& rng);

  // A win by continuous fours for the mover, if a bounded search finds one
  // (games/gomoku/vcf.h); the search engine asks this at its root.
  std::optional<Action> forced_win() const;
  // Whether the mover wins by fours, on a budget small enough to ask at
  // every node the search expands (a win in one counts).
  bool quick_forced_win() const;

  // Cells where `player`'s stone would make five (under the rules).
  const CellSet& five_points(int player) const { return fives_[static_cast<std::size_t>(player)]; }
  // What `player`'s stone on the empty cell would make (best line), by
  // scanning its lines (the tables below are the fast way).
  Threat threat_at(Action cell, int player) const;
  // The same over all four lines, from the pattern keys.
  CellThreats threats_at(Action cell, int player) const;
  // Empty cells where `player`'s stone makes a four (or better) on some line.
  const CellSet& four_points(int player) const { return fours_[static_cast<std::size_t>(player)]; }
  // Empty cells where it makes an open four or two fours: a five next.
  const CellSet& win_points(int player) const { return wins_[static_cast<std::size_t>(player)]; }
  // Empty cells where it makes an open three on some line.
  const CellSet& three_points(int player) const {
    return threes_[static_cast<std::size_t>(player)];
  }

  const Rules& rules() const { return rules_; }
  int width() const { return rules_.width; }
  int height() const { return rules_.height; }
  // 0 empty, 1 Black, 2 White.
  int cell(int x, int y) const { return cells_[static_cast<std::size_t>(y * rules_.width + x)]; }
  int stones() const { return static_cast<int>(history_.size()); }
  int winner() const { return winner_; }
  Action last_move() const { return history_.empty() ? kNoAction : history_.back(); }
  const FixedVector<std::int16_t, kMaxCells>& history() const { return history_; }
  static std::string player_name(int player) { return player == 0 ? "Black" : "White"; }

 private:
  // The cell's memberships in the threat sets, from its line shapes.
  void refresh_sets(int cell);

  Rules rules_;
  std::array<std::int8_t, kMaxCells> cells_{};
  std::array<CellSet, 2> fives_;
  const LineTable* lines_ = nullptr;
  // [player][cell][direction]: the cell's line as the player sees it.
  std::array<std::array<std::array<std::uint16_t, 4>, kMaxCells>, 2> line_keys_{};
  // [player][cell][direction]: the shape its key reads to (kept for empty cells).
  std::array<std::array<std::array<LineShape, 4>, kMaxCells>, 2> shapes_{};
  std::array<CellSet, 2> fours_, wins_, threes_;
  CellSet candidates_;  // empty cells within two (Chebyshev) of a stone
  FixedVector<std::int16_t, kMaxCells> history_;
  int to_move_ = 0;
  int winner_ = -1;
  std::uint64_t hash_ = 0;
};

}  // namespace arbor::gomoku
