#include "rl/envs/kuhn_poker.h"

#include <algorithm>
#include <stdexcept>

namespace arbor::rl {
namespace {

constexpr char kCards[] = {'J', 'Q', 'K'};

bool finished(const std::string& h) {
  return h == "pp" || h == "bp" || h == "bb" || h == "pbp" || h == "pbb";
}

// The betting below `history`, for the dealt cards.
int build(GameTree& tree, int card0, int card1, const std::string& history) {
  if (finished(history)) return tree.add_terminal(kuhn_payoff(card0, card1, history));
  const int player = static_cast<int>(history.size() % 2);
  const int card = player == 0 ? card0 : card1;
  const int pass = build(tree, card0, card1, history + "p");
  const int bet = build(tree, card0, card1, history + "b");
  return tree.add_decision(std::string(1, kCards[card]) + history, player, {pass, bet});
}

}  // namespace

double kuhn_payoff(int card0, int card1, const std::string& h) {
  if (!finished(h)) throw std::invalid_argument("Kuhn poker: '" + h + "' has not ended");
  if (h == "bp") return 1;    // player 1 folded to the bet
  if (h == "pbp") return -1;  // player 0 folded
  const double pot = h == "pp" ? 1 : 2;
  return card0 > card1 ? pot : -pot;
}

GameTree kuhn_poker_tree() {
  GameTree tree;
  std::vector<int> deals;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) deals.push_back(build(tree, a, b, ""));
  tree.add_chance(deals, std::vector<double>(deals.size(), 1.0 / 6.0));
  tree.finish();
  return tree;
}

KuhnPoker::KuhnPoker() = default;

void KuhnPoker::reset(std::optional<std::uint64_t> seed) {
  if (seed) rng_.reseed(*seed);
  cards_[0] = static_cast<int>(rng_.uniform(3));
  cards_[1] = (cards_[0] + 1 + static_cast<int>(rng_.uniform(2))) % 3;
  history_.clear();
  over_ = false;
  rewards_ = {0, 0};
  cumulative_ = {0, 0};
}

int KuhnPoker::agent_selection() const { return static_cast<int>(history_.size() % 2); }

std::int64_t KuhnPoker::observe(int agent) const {
  const auto it = std::find(kHistories.begin(), kHistories.end(), history_);
  return card(agent) * 9 + static_cast<std::int64_t>(it - kHistories.begin());
}

std::string KuhnPoker::infoset_name(int agent) const {
  return std::string(1, kCards[card(agent)]) + history_;
}

void KuhnPoker::step(const std::int64_t& action) {
  check_action(actions_, action);
  if (over_) throw std::logic_error("Kuhn poker: step() before reset() or after the hand ended");
  history_ += action == 0 ? 'p' : 'b';
  rewards_ = {0, 0};
  if (finished(history_)) {
    const double u = kuhn_payoff(cards_[0], cards_[1], history_);
    rewards_ = {u, -u};
    cumulative_ = rewards_;
    over_ = true;
  }
}

}  // namespace arbor::rl
