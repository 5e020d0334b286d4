// Nim, normal play: players alternately take 1..k stones from one pile; who
// takes the last stone wins. Solved by the nim-sum (Bouton), which makes it
// an independent truth for search tests. Action = pile * max_pile + (take - 1).
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>

#include "games/game.h"

namespace arbor::nim {

class State : public PerfectInformation<State> {
 public:
  static constexpr std::string_view kName = "nim";
  static constexpr int kMaxPiles = 6;
  static constexpr int kMaxPile = 15;

  // Default: the classic 1-3-5-7 position.
  State() : State({1, 3, 5, 7}) {}
  explicit State(std::initializer_list<int> piles);

  int to_move() const { return to_move_; }
  void legal_actions(ActionList& out) const;
  bool is_legal(Action a) const;
  void apply(Action a);
  bool is_terminal() const { return stones_ == 0; }
  // The player who took the last stone (the one not to move) wins.
  Returns returns() const { return win_for(1 - to_move_); }
  std::uint64_t hash() const { return hash_; }
  std::uint64_t compute_hash() const;

  int num_actions() const { return num_piles_ * max_pile_; }
  PlaneShape plane_shape() const { return {1, num_piles_, max_pile_}; }
  // Unary: plane cell (pile, j) is 1 when the pile holds more than j stones.
  void encode(std::span<float> planes) const;

  int num_symmetries() const { return 1; }
  Action symmetry_action(int /*sym*/, Action a) const { return a; }
  State transformed(int /*sym*/) const { return *this; }

  std::string action_to_string(Action a) const;
  std::optional<Action> parse_action(std::string_view text) const;
  std::string to_string() const;
  bool operator==(const State&) const = default;

  int pile(int i) const { return piles_[i]; }
  int num_piles() const { return num_piles_; }
  int nim_sum() const;

 private:
  std::array<std::int8_t, kMaxPiles> piles_{};
  int num_piles_ = 0;
  int max_pile_ = 0;
  int stones_ = 0;
  int to_move_ = 0;
  std::uint64_t hash_ = 0;
};

}  // namespace arbor::nim
