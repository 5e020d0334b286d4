// A K-armed bandit as a one-move game, for testing selection rules: the
// root offers K arms (4 unless given); after a pull the game waits at a leaf that the search
// never expands, and BanditEvaluator pays the puller 1 with probability
// p[arm], else 0 (mapped to +1 / -1 for the search).
#pragma once

#include <vector>

#include "games/game.h"

namespace arbor::testing {

class BanditState : public PerfectInformation<BanditState> {
 public:
  static constexpr std::string_view kName = "bandit";
  explicit BanditState(int arms = 4) : arms_(arms) {}
  int to_move() const { return pulled_ < 0 ? 0 : 1; }
  void legal_actions(ActionList& out) const {
    out.clear();
    if (pulled_ < 0)
      for (int a = 0; a < arms_; ++a) out.push_back(a);
    else
      out.push_back(0);  // a dummy move the search never reaches
  }
  bool is_legal(Action a) const { return a >= 0 && (pulled_ < 0 ? a < arms_ : a == 0); }
  void apply(Action a) { pulled_ = pulled_ < 0 ? a : pulled_; }
  bool is_terminal() const { return false; }
  Returns returns() const { return kDraw; }
  std::uint64_t hash() const { return static_cast<std::uint64_t>(pulled_ + 1); }
  std::uint64_t compute_hash() const { return hash(); }
  int num_actions() const { return arms_; }
  PlaneShape plane_shape() const { return {1, 1, 1}; }
  void encode(std::span<float> planes) const { planes[0] = static_cast<float>(pulled_); }
  int num_symmetries() const { return 1; }
  Action symmetry_action(int, Action a) const { return a; }
  BanditState transformed(int) const { return *this; }
  std::string action_to_string(Action a) const { return std::to_string(a); }
  std::optional<Action> parse_action(std::string_view) const { return std::nullopt; }
  std::string to_string() const { return "bandit"; }
  int pulled() const { return pulled_; }
  bool operator==(const BanditState&) const = default;

 private:
  int arms_;
  int pulled_ = -1;
};

struct BanditEvaluator {
  static constexpr bool kGivesPriors = false;
  std::vector<double> p;
  Returns evaluate(const BanditState& s, const ActionList&, std::span<float>, Rng& rng) {
    const bool win = rng.uniform_double() < p[static_cast<std::size_t>(s.pulled())];
    return win ? win_for(0) : win_for(1);
  }
};

}  // namespace arbor::testing
