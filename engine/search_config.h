// Settings of one search. Plain data; range checks live where the values are
// read from the user (cli/), and in validate() for programmatic use.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>

namespace arbor {

enum class SelectionRule { kUcb1, kPuct };

// How the root picks the child each playout goes to.
enum class RootRule {
  kTree,  // as every other node does (SelectionRule)
  // Gumbel AlphaZero (Danihelka et al., ICLR 2022): the playout budget is
  // spent by sequential halving over the m best of Gumbel noise + log prior,
  // the move is the survivor with the best noise + log prior + sigma(Q), and
  // the policy target is softmax(log prior + sigma(completed Q)). It needs a
  // playout budget: a search limited by time alone keeps the tree rule.
  kGumbel,
};

// Value of an unvisited child under PUCT (first-play urgency).
enum class FirstPlay {
  kParentMinus,  // the parent's Q minus fpu_reduction (Leela Zero, KataGo)
  kLoss,         // -1: try what the prior favours, and little else
};

struct SearchConfig {
  SelectionRule rule = SelectionRule::kUcb1;
  // UCB1 exploration on values mapped to [0, 1]: sqrt(2) is the textbook
  // constant for rewards in that range.
  float c_uct = 1.41421356f;
  float c_puct = 1.5f;
  FirstPlay first_play = FirstPlay::kParentMinus;
  float fpu_reduction = 0.25f;
  // A leaf is expanded once it has been visited this many times (the root
  // always is). Rollout searches save memory with a few visits first.
  int expand_visits = 1;
  // Dirichlet noise mixed into the root priors (self-play): epsilon 0 turns
  // it off; alpha 0 means 10 / (number of legal moves).
  float dirichlet_epsilon = 0.0f;
  float dirichlet_alpha = 0.0f;
  RootRule root_rule = RootRule::kTree;
  int gumbel_actions = 16;  // m: the actions sampled at the root
  // Sample the m actions and the move by Gumbel noise (self-play); off,
  // the m best by prior and the best move (play).
  bool gumbel_noise = false;
  // sigma(q) = (c_visit + max N) * c_scale * q, q mapped to [0, 1]: the
  // paper's constants, which let Q outweigh the prior as visits grow.
  float gumbel_c_visit = 50.0f;
  float gumbel_c_scale = 0.1f;
  // MCTS-solver: prove wins and losses from terminal states upwards.
  bool solver = true;
  // The game's own tactics: the moves it says are worth searching (gomoku:
  // a win, else the forced blocks, else cells near stones) and its solver
  // at the root. Off, every legal move is expanded: pure MCTS.
  bool game_tactics = true;
  // With the game's tactics and the solver: the root move the search
  // prefers is checked by the game's deep solver (gomoku: can the opponent
  // force a win after it?) and marked lost when refuted.
  bool refute_root = true;
  int threads = 1;
  std::size_t max_memory = std::size_t{1} << 30;
  std::uint64_t seed = 1;

  // Empty when valid, otherwise the first problem found.
  std::string validate() const;
};

inline std::string SearchConfig::validate() const {
  if (!(c_uct >= 0.0f)) return "c_uct must be >= 0";
  if (!(c_puct >= 0.0f)) return "c_puct must be >= 0";
  if (expand_visits < 0) return "expand_visits must be >= 0";
  if (!(dirichlet_epsilon >= 0.0f && dirichlet_epsilon <= 1.0f))
    return "dirichlet_epsilon must be in [0, 1]";
  if (!(dirichlet_alpha >= 0.0f)) return "dirichlet_alpha must be >= 0";
  if (gumbel_actions < 1 || gumbel_actions > 4096) return "gumbel_actions must be in [1, 4096]";
  if (!(gumbel_c_visit >= 0.0f) || !(gumbel_c_scale >= 0.0f))
    return "gumbel_c_visit and gumbel_c_scale must be >= 0";
  if (threads < 1 || threads > 256) return "threads must be in [1, 256]";
  if (max_memory < 1024) return "max_memory must be at least 1 KiB";
  return {};
}

// When a search stops. Whichever limit is reached first ends it.
struct SearchLimits {
  int playouts = 0;      // new playouts in this call; 0: no limit
  double seconds = 0.0;  // wall time; 0: no limit
  // Polled between playouts (GTP analysis stops on the next input line).
  const std::atomic<bool>* stop = nullptr;
  // Stop as soon as the root's best move is a proven win.
  bool stop_when_proven = true;
};

}  // namespace arbor
