// Tic-tac-toe: the smallest real game, solved, used to test search.
// Actions 0..8 are the cells row by row; X (player 0) moves first.
#pragma once

#include <array>
#include <cstdint>

#include "games/game.h"

namespace arbor::tictactoe {

class State : public PerfectInformation<State> {
 public:
  static constexpr std::string_view kName = "tictactoe";
  static constexpr int kCells = 9;

  int to_move() const { return to_move_; }
  void legal_actions(ActionList& out) const;
  bool is_legal(Action a) const;
  void apply(Action a);
  bool is_terminal() const { return winner_ >= 0 || moves_ == kCells; }
  Returns returns() const;
  std::uint64_t hash() const { return hash_; }
  std::uint64_t compute_hash() const;

  int num_actions() const { return kCells; }
  PlaneShape plane_shape() const { return {3, 3, 3}; }
  // Planes: the mover's marks, the opponent's marks, all ones when X moves.
  void encode(std::span<float> planes) const;

  int num_symmetries() const { return 8; }
  Action symmetry_action(int sym, Action a) const;
  State transformed(int sym) const;

  std::string action_to_string(Action a) const;
  std::optional<Action> parse_action(std::string_view text) const;
  std::string to_string() const;
  bool operator==(const State&) const = default;

  // 0 empty, 1 X, 2 O.
  int cell(int i) const { return cells_[i]; }
  int winner() const { return winner_; }
  static std::string player_name(int player) { return player == 0 ? "X" : "O"; }

 private:
  std::array<std::int8_t, kCells> cells_{};
  int to_move_ = 0;
  int moves_ = 0;
  int winner_ = -1;
  std::uint64_t hash_ = 0;
};

}  // namespace arbor::tictactoe
