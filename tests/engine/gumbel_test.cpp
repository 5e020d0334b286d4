// The Gumbel AlphaZero root against the paper's definitions: the halving
// schedule, the chosen move as a brute-force argmax, the improved policy in
// closed form, and perfect tic-tac-toe when Q is exact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "engine/gumbel.h"
#include "engine/mcts.h"
#include "games/tictactoe.h"
#include "tests/support/bandit_game.h"
#include "tests/support/minimax.h"

namespace arbor {
namespace {

using testing::BanditState;

// A bandit whose root has given priors and value, and whose arms pay a
// fixed value to the player at the root: Q is known exactly.
struct KnownBandit {
  static constexpr bool kGivesPriors = true;
  std::vector<float> prior;
  std::vector<float> q;
  float root_value = 0.0f;
  Returns evaluate(const BanditState& s, const ActionList& actions, std::span<float> priors, Rng&) {
    if (s.pulled() < 0) {
      for (std::size_t i = 0; i < priors.size(); ++i)
        priors[i] = prior[static_cast<std::size_t>(actions[i])];
      return {root_value, -root_value};
    }
    const float v = q[static_cast<std::size_t>(s.pulled())];
    return {v, -v};
  }
};

SearchConfig gumbel_config(int m, std::uint64_t seed, bool noise = true) {
  SearchConfig c;
  c.rule = SelectionRule::kPuct;
  c.root_rule = RootRule::kGumbel;
  c.gumbel_actions = m;
  c.gumbel_noise = noise;
  c.expand_visits = std::numeric_limits<int>::max();  // the arms stay leaves
  c.solver = false;
  c.seed = seed;
  c.max_memory = std::size_t{1} << 20;  // a small tree (a sanitizer maps each arena's shadow)
  return c;
}

std::vector<int> visits_by_action(const SearchSummary& s, int actions) {
  std::vector<int> v(static_cast<std::size_t>(actions), 0);
  for (const ChildInfo& c : s.children) v[static_cast<std::size_t>(c.action)] = c.visits;
  return v;
}

TEST(Gumbel, HalvingScheduleIsThePapers) {
  // n = 16, m = 4: two phases; two visits to each of the four, then four
  // more to each of the best two.
  const std::vector<int> expected = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5};
  EXPECT_EQ(gumbel::halving_schedule(16, 4), expected);
  // n = 200, m = 16: phases of floor(200 / (4 * left)) visits for 16, 8, 4
  // and 2 actions (3, 6, 12 and 25), then the last two share the rest.
  const auto s = gumbel::halving_schedule(200, 16);
  ASSERT_EQ(s.size(), 200u);
  EXPECT_EQ(std::count(s.begin(), s.begin() + 48, 2), 16);  // 16 actions x 3 visits
  EXPECT_EQ(s[48], 3);
  EXPECT_EQ(std::count(s.begin() + 48, s.begin() + 96, 8), 8);  // 8 actions x 6 visits
  // Fewer playouts than actions: each playout tries a new one.
  EXPECT_EQ(gumbel::halving_schedule(3, 16), (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(gumbel::halving_schedule(4, 1), (std::vector<int>{0, 1, 2, 3}));
}

// noise + log prior + sigma(completed Q rescaled to [0, 1]) of each arm,
// written out from the paper's definitions.
std::vector<float> brute_scores(const std::vector<float>& base, const std::vector<float>& prior,
                                const std::vector<int>& visits, const std::vector<float>& q,
                                float net_value) {
  double n = 0, p = 0, pq = 0;
  for (std::size_t a = 0; a < q.size(); ++a)
    if (visits[a] > 0) n += visits[a], p += prior[a], pq += prior[a] * q[a];
  const double v_mix = n == 0 ? net_value : (net_value + n * pq / p) / (1 + n);
  std::vector<double> completed(q.size());
  for (std::size_t a = 0; a < q.size(); ++a) completed[a] = visits[a] > 0 ? q[a] : v_mix;
  const double lo = *std::min_element(completed.begin(), completed.end());
  const double hi = *std::max_element(completed.begin(), completed.end());
  const int max_n = *std::max_element(visits.begin(), visits.end());
  std::vector<float> score(q.size());
  for (std::size_t a = 0; a < q.size(); ++a)
    score[a] = static_cast<float>(base[a] + (50.0 + max_n) * 0.1 * (completed[a] - lo) / (hi - lo));
  return score;
}

int best_of(const std::vector<float>& score, const std::vector<int>& among) {
  int best = among.front();
  for (int a : among)
    if (score[a] > score[best]) best = a;
  return best;
}

TEST(Gumbel, SearchSpendsTheScheduleAndPlaysTheBruteForceArgmax) {
  // Eight arms; the noise picks four, the halving keeps two, the move is
  // the better of those by noise + log prior + sigma(Q).
  const std::vector<float> prior = {0.30f, 0.20f, 0.15f, 0.10f, 0.10f, 0.06f, 0.05f, 0.04f};
  const std::vector<float> q = {-0.2f, 0.5f, 0.1f, 0.9f, -0.6f, 0.3f, 0.0f, 0.7f};
  const float v = 0.05f;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Mcts<BanditState, KnownBandit> mcts(gumbel_config(4, seed), KnownBandit{prior, q, v});
    mcts.set_root(BanditState(8));
    const SearchSummary s = mcts.search(16);
    ASSERT_TRUE(mcts.used_gumbel());
    const std::vector<float>& base = mcts.gumbel_base();
    ASSERT_EQ(base.size(), 8u);
    // The root's children are in action order (the bandit's move list).
    std::vector<int> by_base(8);
    std::iota(by_base.begin(), by_base.end(), 0);
    std::sort(by_base.begin(), by_base.end(), [&](int a, int b) { return base[a] > base[b]; });
    const std::vector<int> visits = visits_by_action(s, 8);
    const std::vector<int> sampled(by_base.begin(), by_base.begin() + 4);
    for (int a = 0; a < 8; ++a) {
      if (std::find(sampled.begin(), sampled.end(), a) == sampled.end()) {
        EXPECT_EQ(visits[a], 0) << "seed " << seed << " arm " << a;
      }
    }
    std::vector<int> counts;
    for (int a : sampled) counts.push_back(visits[a]);
    std::sort(counts.begin(), counts.end());
    EXPECT_EQ(counts, (std::vector<int>{2, 2, 6, 6})) << "seed " << seed;
    // The second phase: its first playout goes to the best of the four at
    // two visits each, its second to the best of the other three once the
    // first has three; those two are kept.
    std::vector<int> phase(8, 0);
    for (int a : sampled) phase[a] = 2;
    const int first = best_of(brute_scores(base, prior, phase, q, v), sampled);
    ++phase[first];
    std::vector<int> rest;
    for (int a : sampled)
      if (a != first) rest.push_back(a);
    const int second = best_of(brute_scores(base, prior, phase, q, v), rest);
    EXPECT_EQ(visits[first], 6) << "seed " << seed;
    EXPECT_EQ(visits[second], 6) << "seed " << seed;
    // The move: the better of the two by the final scores.
    const int best = best_of(brute_scores(base, prior, visits, q, v), {first, second});
    EXPECT_EQ(s.best_action(), best) << "seed " << seed;
    Rng rng(seed);
    EXPECT_EQ(mcts.choose_action(0.0f, rng), best);
  }
}

TEST(Gumbel, TwoThreadsSpendTheSameSchedule) {
  const std::vector<float> prior = {0.4f, 0.3f, 0.2f, 0.1f, 0.0f};
  const std::vector<float> q = {0.0f, 0.2f, -0.5f, 0.6f, 1.0f};
  SearchConfig c = gumbel_config(4, 7);
  c.threads = 2;
  Mcts<BanditState, KnownBandit> mcts(c, KnownBandit{prior, q, 0.0f});
  mcts.set_root(BanditState(5));
  const SearchSummary s = mcts.search(64);
  std::vector<int> visits = visits_by_action(s, 5);
  EXPECT_EQ(std::accumulate(visits.begin(), visits.end(), 0), 64);
  // A prior of 0 is never sampled before four with a prior.
  EXPECT_EQ(visits[4], 0);
  std::sort(visits.begin(), visits.end());
  // 64 over 4 in two phases: 8 each, then the best two take 16 more each.
  EXPECT_EQ(visits, (std::vector<int>{0, 8, 8, 24, 24}));
}

TEST(Gumbel, ImprovedPolicyIsTheClosedForm) {
  // Hand-computed: visits (2, 1, 0) over priors (0.5, 0.3, 0.2), Q (0.2,
  // -0.4, unvisited), net value 0.1. v_mix = (0.1 + 3 * (0.5 * 0.2 + 0.3 *
  // -0.4) / 0.8) / 4 = 0.00625; completed Q (0.2, -0.4, 0.00625) rescaled to
  // (1, 0, 0.677083); sigma's scale (50 + 2) * 0.1.
  const std::vector<float> prior = {0.5f, 0.3f, 0.2f};
  const std::vector<int> visits = {2, 1, 0};
  const std::vector<float> q = {0.2f, -0.4f, 0.0f};
  EXPECT_NEAR(gumbel::mixed_value(0.1f, prior, visits, q), 0.00625f, 1e-6f);
  std::vector<float> pi(3);
  gumbel::improved_policy(0.1f, prior, visits, q, 50.0f, 0.1f, pi);
  EXPECT_NEAR(pi[0], 0.927711f, 1e-5f);
  EXPECT_NEAR(pi[1], 0.003071f, 1e-5f);
  EXPECT_NEAR(pi[2], 0.069218f, 1e-5f);
  EXPECT_NEAR(pi[0] + pi[1] + pi[2], 1.0f, 1e-6f);
  // Unvisited everywhere: the prior itself (every completed Q is v_mix).
  gumbel::improved_policy(0.3f, prior, std::vector<int>{0, 0, 0}, q, 50.0f, 0.1f, pi);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(pi[a], prior[a], 1e-6f);
}

TEST(Gumbel, SearchPolicyTargetIsTheImprovedPolicyOfItsRoot) {
  const std::vector<float> prior = {0.1f, 0.4f, 0.2f, 0.2f, 0.1f, 0.0f};
  const std::vector<float> q = {0.3f, -0.1f, 0.8f, 0.2f, -0.9f, 0.0f};
  Mcts<BanditState, KnownBandit> mcts(gumbel_config(4, 3), KnownBandit{prior, q, -0.2f});
  mcts.set_root(BanditState(6));
  const SearchSummary s = mcts.search(24);
  const std::vector<int> visits = visits_by_action(s, 6);
  std::vector<float> expected(6);
  gumbel::improved_policy(-0.2f, prior, visits, q, 50.0f, 0.1f, expected);
  const std::vector<float> pi = mcts.policy_target();
  ASSERT_EQ(pi.size(), 6u);
  for (int a = 0; a < 6; ++a) EXPECT_NEAR(pi[a], expected[a], 1e-6f) << a;
  EXPECT_NEAR(std::accumulate(pi.begin(), pi.end(), 0.0f), 1.0f, 1e-5f);
  EXPECT_NEAR(mcts.gumbel_value(), -0.2f, 1e-7f);
}

TEST(Gumbel, WithoutABudgetTheRootIsTheTreesAndTargetsAreVisits) {
  SearchConfig c = gumbel_config(4, 3);
  Mcts<BanditState, KnownBandit> mcts(c, KnownBandit{{0.25f, 0.25f, 0.25f, 0.25f}, {0, 0, 0, 0}});
  mcts.set_root(BanditState{});
  SearchLimits limits;
  limits.seconds = 0.01;
  mcts.search(limits);
  EXPECT_FALSE(mcts.used_gumbel());
  EXPECT_EQ(mcts.policy_target(), mcts.visit_policy());
}

// Uniform priors and the exact minimax value at every leaf.
struct OracleEvaluator {
  static constexpr bool kGivesPriors = true;
  testing::Minimax<tictactoe::State>* minimax;
  Returns evaluate(const tictactoe::State& s, const ActionList& actions, std::span<float> priors,
                   Rng&) {
    for (float& p : priors) p = 1.0f / static_cast<float>(actions.size());
    const float v = minimax->value(s);
    Returns r{};
    r[s.to_move()] = v;
    r[1 - s.to_move()] = -v;
    return r;
  }
};

TEST(Gumbel, WithExactValuesPlaysPerfectTicTacToeAndImprovesThePolicy) {
  // The root's children are leaves valued exactly, so Q is the truth after
  // one visit: without noise the move keeps the minimax value in every
  // position; with noise, where every move was visited, the improved
  // policy's expected value is at least the prior's (the paper's policy
  // improvement for exact Q), and more wherever the moves differ in value.
  testing::Minimax<tictactoe::State> minimax;
  const auto positions = testing::reachable_positions(tictactoe::State{});
  int improved = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const auto& p = positions[i];
    for (const bool noise : {false, true}) {
      SearchConfig c;
      c.rule = SelectionRule::kPuct;
      c.root_rule = RootRule::kGumbel;
      c.gumbel_noise = noise;
      c.expand_visits = std::numeric_limits<int>::max();
      c.seed = 100 + i;
      c.max_memory = std::size_t{1} << 20;
      Mcts<tictactoe::State, OracleEvaluator> mcts(c, OracleEvaluator{&minimax});
      mcts.set_root(p);
      const SearchSummary s = mcts.search(32);
      if (!noise) {
        const auto best = minimax.optimal_actions(p);
        EXPECT_NE(std::find(best.begin(), best.end(), s.best_action()), best.end())
            << p.to_string();
        continue;
      }
      // A proven win draws every playout to itself; the others' completed Q
      // is then the mixed value, not the truth.
      if (std::any_of(s.children.begin(), s.children.end(),
                      [](const ChildInfo& ch) { return ch.visits == 0; }))
        continue;
      const std::vector<float> pi = mcts.policy_target();
      double before = 0, after = 0, low = 1, high = -1;
      for (const ChildInfo& ch : s.children) {
        tictactoe::State next = p;
        next.apply(ch.action);
        const double value =
            next.is_terminal() ? next.returns()[p.to_move()] : -minimax.value(next);
        before += ch.prior * value;
        after += pi[static_cast<std::size_t>(ch.action)] * value;
        low = std::min(low, value), high = std::max(high, value);
      }
      EXPECT_GE(after, before - 1e-6) << p.to_string();

      if (high > low) {
        EXPECT_GT(after, before) << p.to_string();
        ++improved;
      }
    }
  }
  EXPECT_GT(improved, 1000);
}

}  // namespace
}  // namespace arbor
