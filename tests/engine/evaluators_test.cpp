// The batched evaluator and the lambda mix, against direct computation.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/batching_evaluator.h"
#include "engine/mcts.h"
#include "engine/mixed_evaluator.h"
#include "games/tictactoe.h"
#include "tests/support/minimax.h"

namespace arbor {
namespace {

// A stand-in network on tic-tac-toe planes. Each cell's logit depends only
// on that cell (so it commutes with the board's symmetries) and the value
// on the stone counts.
struct FakeNet {
  int input_size() const { return 27; }
  int num_actions() const { return 9; }
  static float logit(const float* in, int cell) {
    return 2.0f * in[cell] - in[9 + cell] + 0.3f * (cell == 4);
  }
  static float value(const float* in) {
    float own = 0, opp = 0;
    for (int c = 0; c < 9; ++c) own += in[c], opp += in[9 + c];
    return std::tanh(0.2f * (own - opp) + 0.1f);
  }
  void evaluate(const float* inputs, int batch, float* logits, float* values) {
    largest = std::max(largest, batch);
    positions += batch;
    for (int b = 0; b < batch; ++b) {
      const float* in = inputs + b * 27;
      for (int c = 0; c < 9; ++c) logits[b * 9 + c] = logit(in, c);
      values[b] = value(in);
    }
  }
  int largest = 0;
  long positions = 0;
};

// What the evaluator must return, computed directly.
void expected(const tictactoe::State& s, std::vector<float>& priors, float& v) {
  std::vector<float> planes(27);
  s.encode(planes);
  ActionList actions;
  s.legal_actions(actions);
  priors.clear();
  float total = 0;
  for (Action a : actions) total += priors.emplace_back(std::exp(FakeNet::logit(planes.data(), a)));
  for (float& p : priors) p /= total;
  v = FakeNet::value(planes.data());
}

// Caller `t` of `callers` evaluates every callers-th of the first `count`
// positions through its own evaluator on `queue`: the answers that differ
// from the direct computation.
template <class Net>
int wrong_answers(const std::shared_ptr<BatchQueue<Net>>& queue,
                  const std::vector<tictactoe::State>& positions, int t, int callers, int count,
                  bool symmetry = false) {
  BatchingEvaluator<tictactoe::State, Net> eval(queue, symmetry);
  Rng rng(static_cast<std::uint64_t>(t));
  int wrong = 0;
  for (int i = t; i < count; i += callers) {
    const auto& s = positions[static_cast<std::size_t>(i)];
    ActionList actions;
    s.legal_actions(actions);
    std::vector<float> priors(actions.size()), want;
    float v = 0;
    const Returns r = eval.evaluate(s, actions, priors, rng);
    expected(s, want, v);
    if (std::fabs(r[s.to_move()] - v) > 1e-6f || std::fabs(r[1 - s.to_move()] + v) > 1e-6f) ++wrong;
    for (std::size_t k = 0; k < want.size(); ++k)
      if (std::fabs(priors[k] - want[k]) > 1e-6f) ++wrong;
  }
  return wrong;
}

// Batches of eight through the batcher thread, and of one, which each
// caller runs itself: the same answers.
TEST(BatchingEvaluator, GivesTheNetsPriorsAndValue) {
  FakeNet net;
  for (const auto& [symmetry, batch] : {std::pair{false, 8}, {true, 8}, {false, 1}, {true, 1}}) {
    auto queue = std::make_shared<BatchQueue<FakeNet>>(
        net, BatchingConfig{batch, std::chrono::microseconds(100), symmetry});
    EXPECT_EQ(
        wrong_answers(queue, testing::reachable_positions(tictactoe::State{}), 0, 1, 300, symmetry),
        0)
        << "symmetry " << symmetry << ", batch " << batch;
  }
}

TEST(BatchingEvaluator, CacheAnswersRepeatsWithoutTheNet) {
  FakeNet net;
  auto queue = std::make_shared<BatchQueue<FakeNet>>(
      net, BatchingConfig{1, std::chrono::microseconds(0), false});
  auto cache =
      std::make_shared<EvalCache>(1 << 18);  // direct-mapped: ~98% of 4520 keys keep a slot
  BatchingEvaluator<tictactoe::State, FakeNet> eval(queue, false, cache);
  Rng rng(1);
  const auto positions = testing::reachable_positions(tictactoe::State{});
  std::vector<std::vector<float>> first;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t k = 0; k < positions.size(); ++k) {
      ActionList actions;
      positions[k].legal_actions(actions);
      std::vector<float> priors(actions.size());
      const Returns r = eval.evaluate(positions[k], actions, priors, rng);
      priors.push_back(r[positions[k].to_move()]);
      if (pass == 0) {
        first.push_back(priors);
      } else {
        ASSERT_EQ(priors, first[k]) << positions[k].to_string();
      }
    }
    if (pass == 0) {
      EXPECT_EQ(net.positions, static_cast<long>(positions.size()));
    }
  }
  // The second pass came from the cache alone (a few slots may collide).
  EXPECT_GE(cache->hits(), positions.size() * 9 / 10);
  EXPECT_LE(net.positions, static_cast<long>(positions.size() * 11 / 10));
}

TEST(BatchingEvaluator, ConcurrentCallersAreBatchedAndEachGetsItsOwnAnswer) {
  for (const int batch : {4, 1}) {
    FakeNet net;
    auto queue = std::make_shared<BatchQueue<FakeNet>>(
        net, BatchingConfig{batch, std::chrono::microseconds(2000), false});
    const auto positions = testing::reachable_positions(tictactoe::State{});
    std::atomic<int> wrong{0};
    std::vector<std::thread> callers;
    for (int t = 0; t < 4; ++t)
      callers.emplace_back([&, t] { wrong += wrong_answers(queue, positions, t, 4, 800); });
    for (auto& c : callers) c.join();
    EXPECT_EQ(wrong.load(), 0);
    const auto counts = queue->batches_of_size();
    ASSERT_EQ(counts.size(), static_cast<std::size_t>(batch) + 1);  // a count for each size
    EXPECT_EQ(counts[0], 0);
    long total = 0, batched = 0;
    for (std::size_t n = 1; n < counts.size(); ++n) {
      total += static_cast<long>(n) * counts[n];
      if (n > 1) batched += counts[n];
    }
    EXPECT_EQ(total, 800);
    if (batch > 1) {
      EXPECT_GT(batched, 0) << "no batching";
    }
    EXPECT_LE(net.largest, batch);
  }
}

// A barrier for two inside the net: each evaluation waits for one of the
// other caller's, so both must be running at once. Waiting gives up after
// five seconds, and then for good (a queue that runs one evaluation at a
// time fails fast).
struct Rendezvous {
  // Whether the other caller arrived.
  bool meet() {
    std::unique_lock lock(m);
    if (gave_up) return false;
    const long phase_now = phase;
    if (++arrived == 2) {
      arrived = 0;
      ++phase;
      cv.notify_all();
      return true;
    }
    if (cv.wait_for(lock, std::chrono::seconds(5), [&] { return phase != phase_now; })) return true;
    gave_up = true;
    return false;
  }
  std::mutex m;
  std::condition_variable cv;
  int arrived = 0;
  long phase = 0;
  bool gave_up = false;
};

// A net that meets the other caller inside each evaluation, counting the
// evaluations that ran alone and whether any caller ran it while another
// held it.
struct MeetingNet : FakeNet {
  explicit MeetingNet(Rendezvous& r) : r_(r) {}
  void evaluate(const float* inputs, int batch, float* logits, float* values) {
    if (busy.exchange(true)) ++shared;
    if (!r_.meet()) ++alone;
    FakeNet::evaluate(inputs, batch, logits, values);
    busy = false;
  }
  Rendezvous& r_;
  std::atomic<bool> busy{false};
  std::atomic<int> shared{0}, alone{0};
};

// Batches of one on two copies of a net: two search threads evaluate at
// once (each copy waits inside for the other to be running), each copy is
// run by one caller at a time, and each caller gets its own answer.
TEST(BatchingEvaluator, TwoCopiesOfANetEvaluateForTwoCallersAtOnce) {
  Rendezvous meeting;
  MeetingNet a(meeting), b(meeting);
  auto queue = std::make_shared<BatchQueue<MeetingNet>>(
      std::vector<MeetingNet*>{&a, &b}, BatchingConfig{1, std::chrono::microseconds(0), false});
  // Positions with moves to play, the same count for each caller, so that
  // no evaluation waits alone.
  std::vector<tictactoe::State> positions;
  for (const auto& s : testing::reachable_positions(tictactoe::State{}))
    if (!s.is_terminal() && positions.size() < 200) positions.push_back(s);
  ASSERT_EQ(positions.size(), 200u);
  std::atomic<int> wrong{0};
  std::vector<std::thread> callers;
  for (int t = 0; t < 2; ++t)
    callers.emplace_back([&, t] { wrong += wrong_answers(queue, positions, t, 2, 200); });
  for (auto& c : callers) c.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(a.alone + b.alone, 0) << "an evaluation ran while the other caller waited";
  EXPECT_EQ(a.shared + b.shared, 0) << "two callers ran one copy at once";
  EXPECT_EQ(a.positions + b.positions, 200);
  EXPECT_EQ(queue->batches_of_size()[1], 200);
}

TEST(BatchingEvaluator, DrivesATwoThreadPuctSearch) {
  FakeNet net;
  auto queue = std::make_shared<BatchQueue<FakeNet>>(
      net, BatchingConfig{2, std::chrono::microseconds(1000), true});
  SearchConfig config;
  config.rule = SelectionRule::kPuct;
  config.expand_visits = 0;
  config.threads = 2;
  Mcts<tictactoe::State, BatchingEvaluator<tictactoe::State, FakeNet>> mcts(
      config, BatchingEvaluator<tictactoe::State, FakeNet>(queue, true));
  tictactoe::State s;
  for (Action a : {0, 4, 8}) s.apply(a);  // O to move; a corner loses, an edge holds
  mcts.set_root(s);
  const auto summary = mcts.search(3000);
  EXPECT_EQ(mcts.root().visits(), 3000);
  float total = 0;
  for (const auto& c : summary.children) total += c.prior;
  EXPECT_NEAR(total, 1.0f, 1e-5f);
  testing::Minimax<tictactoe::State> minimax;
  const auto best = minimax.optimal_actions(s);
  EXPECT_NE(std::find(best.begin(), best.end(), summary.best_action()), best.end());
}

struct ConstantValue {
  static constexpr bool kGivesPriors = true;
  Returns evaluate(const tictactoe::State&, const ActionList& a, std::span<float> p, Rng&) {
    for (float& x : p) x = 1.0f / static_cast<float>(a.size());
    return {0.25f, -0.25f};
  }
};

TEST(MixedEvaluator, LambdaZeroIsValueOnlyAndOneIsRolloutOnly) {
  tictactoe::State s;
  s.apply(4);
  ActionList actions;
  s.legal_actions(actions);
  std::vector<float> priors(actions.size());
  for (int seed = 0; seed < 50; ++seed) {
    Rng r0(static_cast<std::uint64_t>(seed)), r_half(static_cast<std::uint64_t>(seed)),
        r1(static_cast<std::uint64_t>(seed)), rz(static_cast<std::uint64_t>(seed));
    const Returns z = random_playout(s, rz);
    const Returns v0 = MixedEvaluator<ConstantValue>{{}, 0.0f}.evaluate(s, actions, priors, r0);
    const Returns v1 = MixedEvaluator<ConstantValue>{{}, 1.0f}.evaluate(s, actions, priors, r1);
    const Returns vh = MixedEvaluator<ConstantValue>{{}, 0.5f}.evaluate(s, actions, priors, r_half);
    EXPECT_EQ(v0, (Returns{0.25f, -0.25f}));
    EXPECT_EQ(r0.next(), Rng(static_cast<std::uint64_t>(seed)).next())
        << "lambda 0 must not roll out";
    EXPECT_EQ(v1, z);
    EXPECT_FLOAT_EQ(vh[0], 0.5f * 0.25f + 0.5f * z[0]);
  }
}

// A stand-in net: priors and a value that depend on the position alone.
struct HashNet {
  static constexpr bool kGivesPriors = true;
  float scale = 1.0f;
  Returns evaluate(const tictactoe::State& s, const ActionList& a, std::span<float> p, Rng&) {
    float total = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      total += (p[i] = 1.0f + static_cast<float>((s.hash() >> (i % 32)) & 7));
    for (float& x : p) x /= total;
    const float v = scale * (static_cast<float>(s.hash() % 200) / 100.0f - 1.0f);
    return {v, -v};
  }
};

// Priors from one net, the value a random playout's.
struct PriorsAndRollout {
  static constexpr bool kGivesPriors = true;
  HashNet net;
  Returns evaluate(const tictactoe::State& s, const ActionList& a, std::span<float> p, Rng& rng) {
    net.evaluate(s, a, p, rng);
    return random_playout(s, rng);
  }
};

// Value only: the priors of the first net, the values of the second.
struct ValueOnly {
  static constexpr bool kGivesPriors = true;
  Returns evaluate(const tictactoe::State& s, const ActionList& a, std::span<float> p, Rng& r) {
    HashNet{1.0f}.evaluate(s, a, p, r);
    std::vector<float> unused(p.size());
    return HashNet{0.5f}.evaluate(s, a, unused, r);
  }
};

template <class E>
std::vector<std::pair<Action, int>> tree_of(E evaluator) {
  SearchConfig c;
  c.rule = SelectionRule::kPuct;
  c.expand_visits = 0;
  c.seed = 11;
  Mcts<tictactoe::State, E> mcts(c, std::move(evaluator));
  mcts.set_root(tictactoe::State{});
  const SearchSummary s = mcts.search(3000);
  std::vector<std::pair<Action, int>> out;
  for (const auto& child : s.children) out.push_back({child.action, child.visits});
  out.push_back({-1, static_cast<int>(s.nodes)});
  return out;
}

// Whole searches, not single leaves: AlphaGo's leaf with lambda 0 searches
// exactly as the value net alone, with lambda 1 exactly as the prior net
// with rollouts; in between it is neither.
TEST(MixedEvaluator, LambdaEndsReduceExactlyToValueOnlyAndRolloutOnlySearch) {
  using Leaf = MixedEvaluator<PriorAndValue<HashNet, HashNet>>;
  const auto alphago = [](float lambda) {
    return tree_of(Leaf{{HashNet{1.0f}, HashNet{0.5f}}, lambda});
  };
  EXPECT_EQ(alphago(0.0f), tree_of(ValueOnly{}));
  EXPECT_EQ(alphago(1.0f), tree_of(PriorsAndRollout{HashNet{1.0f}}));
  EXPECT_NE(alphago(0.5f), tree_of(ValueOnly{}));
  EXPECT_NE(alphago(0.5f), tree_of(PriorsAndRollout{HashNet{1.0f}}));
  // Without a value net, lambda 1 is still the rollout-only search.
  EXPECT_EQ(tree_of(Leaf{{HashNet{1.0f}, std::nullopt}, 1.0f}),
            tree_of(PriorsAndRollout{HashNet{1.0f}}));
}

}  // namespace
}  // namespace arbor
