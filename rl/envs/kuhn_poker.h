// Kuhn poker (Kuhn 1950): three cards J < Q < K, one dealt to each of two
// players, who ante one chip. Player 0 passes or bets one chip; after a
// pass player 1 passes (showdown for 1) or bets, and player 0 then folds or
// calls (showdown for 2); after a bet player 1 folds or calls. The game's
// value for player 0 is -1/18. Actions: 0 pass (check or fold), 1 bet
// (bet or call).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/rng.h"
#include "rl/game_tree.h"
#include "rl/multi_agent.h"

namespace arbor::rl {

// The whole game: a chance node dealing the six card pairs, then the
// betting. Information sets are named by the card and the betting so far
// ("Q" is player 0 holding the queen at the start, "Kpb" player 0 holding
// the king facing a bet after passing, "Jb" player 1 holding the jack
// facing a bet).
GameTree kuhn_poker_tree();

// The game as a turn-based environment. Each agent observes its own card
// and the betting: card * 9 + the index of the betting in kHistories.
class KuhnPoker : public TurnEnv<Discrete, Discrete> {
 public:
  static constexpr std::array<const char*, 9> kHistories = {"",   "p",  "b",   "pb", "pp",
                                                            "bp", "bb", "pbp", "pbb"};
  KuhnPoker();
  int num_agents() const override { return 2; }
  std::string agent_name(int agent) const override { return "player_" + std::to_string(agent); }
  void reset(std::optional<std::uint64_t> seed = std::nullopt) override;
  int agent_selection() const override;
  std::int64_t observe(int agent) const override;
  std::vector<char> action_mask() const override { return {1, 1}; }
  void step(const std::int64_t& action) override;
  const std::vector<double>& rewards() const override { return rewards_; }
  const std::vector<double>& cumulative_rewards() const override { return cumulative_; }
  bool terminated() const override { return over_; }
  bool truncated() const override { return false; }
  const Discrete& observation_space(int) const override { return observations_; }
  const Discrete& action_space(int) const override { return actions_; }

  int card(int agent) const { return cards_[static_cast<std::size_t>(agent)]; }
  const std::string& history() const { return history_; }
  // The information set name kuhn_poker_tree() gives what `agent` sees.
  std::string infoset_name(int agent) const;

 private:
  Discrete observations_{27}, actions_{2};
  Rng rng_{0};
  std::array<int, 2> cards_{};
  std::string history_;
  bool over_ = true;
  std::vector<double> rewards_{0, 0}, cumulative_{0, 0};
};

// Player 0's payoff at a finished betting history with these cards;
// throws std::invalid_argument for a history that has not ended.
double kuhn_payoff(int card0, int card1, const std::string& history);

}  // namespace arbor::rl
