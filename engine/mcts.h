// The MCTS core shared by every search in Arbor: selection (UCB1 or PUCT),
// expansion into the node arena, leaf evaluation through an Evaluator,
// backup of one value per player, the MCTS-solver, root noise, tree reuse,
// and several threads on one tree with virtual loss.
//
// Templated on the game, so the playout loop has no virtual calls.
//
// Thread-safety: search() runs config.threads workers on the tree and
// returns when all have stopped; every other member is for one caller
// thread between searches. The evaluator is shared by the workers and must
// be safe to call from several threads (rollouts and the uniform evaluator
// hold no state; a network evaluator batches behind a queue).
#pragma once

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "core/check.h"
#include "core/log.h"
#include "engine/evaluator.h"
#include "engine/gumbel.h"
#include "engine/node.h"
#include "engine/search_config.h"

namespace arbor {

// The moves the search expands: with `game_tactics` a game may narrow its
// legal moves to those worth searching (gomoku: a win in one, else the
// forced blocks, else cells near stones); otherwise all legal moves.
template <Game S>
void search_actions(const S& state, ActionList& out, bool game_tactics = true) {
  if constexpr (requires { state.search_actions(out); }) {
    if (game_tactics) {
      state.search_actions(out);
      return;
    }
  }
  state.legal_actions(out);
}

// Whether a game's own solver proves, cheaply, that the mover of `state`
// wins (gomoku: a short win by fours); asked once for each node the search
// expands, so that a forced line ends the subtree without playouts.
template <Game S>
bool mover_wins_by_tactics(const S& state) {
  if constexpr (requires {
                  { state.quick_forced_win() } -> std::same_as<bool>;
                }) {
    return state.quick_forced_win();
  } else {
    return false;
  }
}

struct ChildInfo {
  Action action = kNoAction;
  int visits = 0;
  float q = 0.0f;  // mean value for the player to move at the root, in [-1, 1]
  float prior = 0.0f;
  float lcb = -1.0f;  // 95% lower confidence bound of q
  int proven = 0;     // +1 a proven win for the root player, -1 a proven loss
};

struct SearchSummary {
  int playouts = 0;  // playouts run by the last call
  double seconds = 0.0;
  std::uint32_t nodes = 0;
  bool arena_full = false;
  float root_q = 0.0f;  // for the player to move at the root
  int root_proven = 0;  // +1 the root player wins with best play, -1 loses
  // Root children, best first: proven wins, then by visits (then Q); proven
  // losses last.
  std::vector<ChildInfo> children;
  std::vector<Action> pv;  // principal variation, by visits
  Action best_action() const { return children.empty() ? kNoAction : children.front().action; }
};

template <Game S, Evaluator<S> E>
class Mcts {
 public:
  Mcts(const SearchConfig& config, E evaluator)
      : config_(config),
        evaluator_(std::move(evaluator)),
        arena_(config.max_memory),
        rng_(config.seed) {
    const std::string problem = config_.validate();
    ARBOR_CHECK_EQ(problem, std::string{});
    for (int t = 0; t < config_.threads; ++t) workers_.push_back(Worker{worker_rng(t)});
  }

  // Back to the state of a new Mcts (random generators included) at
  // `state`: a cleared search repeats a fresh one exactly.
  void clear(const S& state) {
    rng_.reseed(config_.seed);
    for (int t = 0; t < config_.threads; ++t)
      workers_[static_cast<std::size_t>(t)].rng = worker_rng(t);
    set_root(state);
  }

  // Start a fresh tree at `state`.
  void set_root(const S& state) {
    arena_.clear();
    root_state_ = state;
    root_ = arena_.allocate(1);
    ARBOR_CHECK_NE(root_, NodeArena::kFull);
    arena_full_.store(false);
    root_noised_ = false;
    root_tactics_done_ = false;
    root_checked_.clear();
    gumbel_.active = false;
    root_value_known_ = false;
  }

  // Playout-cap randomisation searches its fast moves without root noise:
  // they are played, not learnt from, so they should be the net's best.
  // Holds until set again; a root already noised stays noised.
  void set_root_noise(bool on) { root_noise_ = on; }

  // Tree reuse: the child reached by `action` becomes the root, keeping its
  // subtree (compacted to the front of the arena). Returns false when there
  // was nothing to keep (the tree starts afresh at the new position).
  bool advance(Action action) {
    S next = root_state_;
    ARBOR_CHECK(next.is_legal(action));
    next.apply(action);
    const Node& root = arena_[root_];
    std::uint32_t child = NodeArena::kFull;
    if (root.expanded())
      for (std::uint32_t i = 0; i < root.num_children; ++i)
        if (arena_[root.first_child + i].action == action) child = root.first_child + i;
    if (child == NodeArena::kFull) {
      set_root(next);
      return false;
    }
    compact_into_root(child);
    // A leaf proven by the game's tactics names no winning move; as the
    // root its proof is found again (prove_root_tactics), with the move.
    if (!arena_[root_].expanded()) arena_[root_].proven.store(0);
    root_state_ = next;
    root_noised_ = false;
    root_tactics_done_ = false;
    root_checked_.clear();
    gumbel_.active = false;
    root_value_known_ = false;
    arena_full_.store(false);
    return true;
  }

  const S& root_state() const { return root_state_; }
  const Node& root() const { return arena_[root_]; }
  const NodeArena& arena() const { return arena_; }
  const SearchConfig& config() const { return config_; }

  SearchSummary search(const SearchLimits& limits) {
    ARBOR_CHECK(root_ != NodeArena::kFull);
    const auto start = std::chrono::steady_clock::now();
    prepare_root();
    prepare_gumbel(limits.playouts);
    // The playout budget is claimed in small chunks, and completions are
    // counted per worker: one shared counter touched by every playout costs
    // two-thread scaling measurably.
    std::atomic<int> claimed{0};
    constexpr int kChunk = 16;
    auto work = [&](Worker& w) {
      w.completed = 0;
      int budget = 0;
      // The first worker always completes one playout, so the root has a
      // move to give even when the clock ran out before the search began.
      const bool owes_one = &w == &workers_[0];
      while (true) {
        if (!owes_one || w.completed > 0) {
          if (limits.stop != nullptr && limits.stop->load(std::memory_order_relaxed)) break;
          // The root's cache line is the busiest in the tree: look at it now and then.
          if (limits.stop_when_proven && config_.solver && (w.completed & 7) == 0 &&
              arena_[root_].proven.load(std::memory_order_relaxed) != 0)
            break;
          if (limits.seconds > 0 &&
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
                  limits.seconds)
            break;
        }
        if (limits.playouts > 0 && budget == 0) {
          const int first = claimed.fetch_add(kChunk, std::memory_order_relaxed);
          budget = std::clamp(limits.playouts - first, 0, kChunk);
          if (budget == 0) break;
        }
        playout(w);
        ++w.completed;
        if (limits.playouts > 0) --budget;
        if (&w == &workers_[0] && w.completed % kRefuteEvery == 0) refute_root_choice();
      }
    };
    if (config_.threads == 1) {
      work(workers_[0]);
    } else {
      std::vector<std::thread> threads;
      for (int t = 1; t < config_.threads; ++t)
        threads.emplace_back(work, std::ref(workers_[static_cast<std::size_t>(t)]));
      work(workers_[0]);
      for (auto& t : threads) t.join();
    }
    int completed = 0;
    for (const Worker& w : workers_) completed += w.completed;
    SearchSummary s = summary();
    s.playouts = completed;
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return s;
  }

  SearchSummary search(int playouts) {
    SearchLimits limits;
    limits.playouts = playouts;
    limits.stop_when_proven = false;
    return search(limits);
  }

  SearchSummary summary() const {
    SearchSummary s;
    s.nodes = arena_.used();
    s.arena_full = arena_full_.load();
    const Node& root = arena_[root_];
    s.root_q = -root.mean_value();
    s.root_proven = -root.proven.load();
    if (!root.expanded()) return s;
    for (std::uint32_t i = 0; i < root.num_children; ++i) {
      const Node& c = arena_[root.first_child + i];
      ChildInfo info{static_cast<Action>(c.action),
                     c.visits(),
                     c.mean_value(),
                     c.prior,
                     -1.0f,
                     c.proven.load()};
      if (info.visits > 0) {
        const float w = 0.5f * (info.q + 1.0f);
        const float half =
            1.96f * std::sqrt(std::max(w * (1.0f - w), 1e-4f) / static_cast<float>(info.visits));
        info.lcb = 2.0f * (w - half) - 1.0f;
      }
      s.children.push_back(info);
    }
    std::stable_sort(s.children.begin(), s.children.end(),
                     [](const ChildInfo& a, const ChildInfo& b) {
                       if (a.proven != b.proven) return a.proven > b.proven;
                       return a.visits != b.visits ? a.visits > b.visits : a.q > b.q;
                     });
    // Under the Gumbel root the move is the halving's survivor, not the
    // most visited child (a proven win still comes first).
    if (const int pick = gumbel_choice(); pick >= 0 && s.children.front().proven <= 0) {
      const auto action = arena_[root.first_child + static_cast<std::uint32_t>(pick)].action;
      const auto it = std::find_if(s.children.begin(), s.children.end(),
                                   [&](const ChildInfo& c) { return c.action == action; });
      std::rotate(s.children.begin(), it, it + 1);
    }
    for (std::uint32_t index = root_; s.pv.size() < 64;) {
      const Node& n = arena_[index];
      if (!n.expanded() || n.num_children == 0) break;
      std::uint32_t best = n.first_child;
      for (std::uint32_t i = 1; i < n.num_children; ++i)
        if (arena_[n.first_child + i].visits() > arena_[best].visits()) best = n.first_child + i;
      if (arena_[best].visits() == 0) break;
      s.pv.push_back(arena_[best].action);
      index = best;
    }
    return s;
  }

  // The root's visit distribution over all num_actions() actions (the
  // self-play policy target pi).
  std::vector<float> visit_policy() const {
    std::vector<float> pi(static_cast<std::size_t>(root_state_.num_actions()), 0.0f);
    const Node& root = arena_[root_];
    float total = 0;
    for (std::uint32_t i = 0; root.expanded() && i < root.num_children; ++i) {
      const Node& c = arena_[root.first_child + i];
      pi[static_cast<std::size_t>(c.action)] = static_cast<float>(c.visits());
      total += static_cast<float>(c.visits());
    }
    if (total > 0)
      for (float& p : pi) p /= total;
    return pi;
  }

  // The policy a net learns from this search: Gumbel's improved policy
  // when the last search used the Gumbel root, else the visit distribution.
  std::vector<float> policy_target() const {
    if (!gumbel_.active) return visit_policy();
    std::vector<float> pi(static_cast<std::size_t>(root_state_.num_actions()), 0.0f);
    RootStats r;
    fill_root_stats(r);
    std::vector<float> improved(r.prior.size());
    gumbel::improved_policy(gumbel_value(), r.prior, r.visits, r.q, config_.gumbel_c_visit,
                            config_.gumbel_c_scale, improved);
    const Node& root = arena_[root_];
    for (std::uint32_t i = 0; i < root.num_children; ++i)
      pi[static_cast<std::size_t>(arena_[root.first_child + i].action)] = improved[i];
    return pi;
  }

  // Whether the last search ran the Gumbel root (it needs a playout budget).
  bool used_gumbel() const { return gumbel_.active; }
  // The Gumbel noise and log prior of each root child, in child order (for tests).
  const std::vector<float>& gumbel_base() const { return gumbel_.base; }
  // The root's value by the evaluator, for the mover, that stands in for
  // unvisited children's Q under the Gumbel root.
  float gumbel_value() const {
    return root_value_known_ ? root_value_ : -arena_[root_].mean_value();
  }

  // The move to play: the best by visits (proven wins first; under the
  // Gumbel root, the halving's survivor) at temperature 0, otherwise sampled
  // with probability proportional to N^(1/temperature) (as the Gumbel
  // paper's Go runs did in their first moves).
  Action choose_action(float temperature, Rng& rng) const {
    const SearchSummary s = summary();
    if (s.children.empty()) return kNoAction;
    if (temperature <= 1e-3f || s.children.front().proven > 0) return s.best_action();
    std::vector<double> weights;
    double total = 0;
    for (const ChildInfo& c : s.children) {
      const double w =
          c.proven < 0 ? 0.0 : std::pow(static_cast<double>(c.visits), 1.0 / temperature);
      weights.push_back(w);
      total += w;
    }
    if (!(total > 0)) return s.best_action();
    double x = rng.uniform_double() * total;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      x -= weights[i];
      if (x < 0) return s.children[i].action;
    }
    return s.children.back().action;
  }

 private:
  Rng worker_rng(int t) const {
    return Rng(config_.seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(t) + 1);
  }

  struct Step {
    std::uint32_t node;
    int mover;  // the player who chose this node
  };
  struct Worker {
    Rng rng;
    std::vector<Step> path{};
    std::vector<float> priors{};
    ActionList actions{};
    int completed = 0;
  };

  // Undoes the virtual loss of a descent that did not reach its backup
  // (an exception in an evaluator); backup() disarms it.
  class VirtualLossGuard {
   public:
    VirtualLossGuard(NodeArena& arena, std::vector<Step>& path) : arena_(arena), path_(path) {}
    ~VirtualLossGuard() {
      if (!armed_) return;
      for (std::size_t i = 1; i < path_.size(); ++i)
        arena_[path_[i].node].virtual_loss.fetch_sub(1, std::memory_order_relaxed);
    }
    void disarm() { armed_ = false; }
    VirtualLossGuard(const VirtualLossGuard&) = delete;
    VirtualLossGuard& operator=(const VirtualLossGuard&) = delete;

   private:
    NodeArena& arena_;
    std::vector<Step>& path_;
    bool armed_ = true;
  };

  void playout(Worker& w) {
    S state = root_state_;
    w.path.clear();
    w.path.push_back({root_, 1 - state.to_move()});
    VirtualLossGuard guard(arena_, w.path);
    std::uint32_t index = root_;
    Returns value{};
    while (true) {
      Node& node = arena_[index];
      const int mover = w.path.back().mover;
      if (state.is_terminal()) {
        value = state.returns();
        if (config_.solver && value[mover] != 0.0f)
          node.proven.store(value[mover] > 0 ? 1 : -1, std::memory_order_relaxed);
        break;
      }
      if (const int proven = node.proven.load(std::memory_order_relaxed);
          proven != 0 && index != root_) {
        value[mover] = static_cast<float>(proven);
        value[1 - mover] = static_cast<float>(-proven);
        break;
      }
      if (!node.expanded()) {
        if (try_expand(node, index, state, w, &value)) {
          if constexpr (E::kGivesPriors) break;  // the evaluation came with the expansion
          continue;
        }
        search_actions(state, w.actions, config_.game_tactics);
        value = evaluator_.evaluate(state, w.actions, std::span<float>{}, w.rng);
        break;
      }
      const int to_move = state.to_move();
      index = index == root_ && gumbel_.active ? select_gumbel_child() : select_child(node);
      arena_[index].virtual_loss.fetch_add(1, std::memory_order_relaxed);
      state.apply(static_cast<Action>(arena_[index].action));
      w.path.push_back({index, to_move});
    }
    backup(w.path, value);
    guard.disarm();
  }

  // Expands `node` if the rules say so and no other thread is on it.
  // Returns true when this thread expanded it.
  bool try_expand(Node& node, std::uint32_t index, const S& state, Worker& w, Returns* value) {
    const bool wants = index == root_ || node.visits() >= config_.expand_visits;
    if (!wants) return false;
    std::uint8_t expected = Node::kLeaf;
    if (!node.expand_state.compare_exchange_strong(expected, Node::kExpanding,
                                                   std::memory_order_acq_rel)) {
      if constexpr (E::kGivesPriors) {
        // Another thread evaluates this node; its priors are worth waiting for.
        while (node.expand_state.load(std::memory_order_acquire) == Node::kExpanding)
          std::this_thread::yield();
      }
      return false;  // a rollout from here meanwhile is as good as any
    }
    if (index != root_ && config_.solver && config_.game_tactics && mover_wins_by_tactics(state)) {
      // Proven lost for the player who moved into it; never descended again
      // (a proven node is a terminal to the search), so it stays a leaf.
      node.proven.store(-1, std::memory_order_relaxed);
      node.expand_state.store(Node::kLeaf, std::memory_order_release);
      (*value)[state.to_move()] = 1.0f;
      (*value)[1 - state.to_move()] = -1.0f;
      return true;
    }
    search_actions(state, w.actions, config_.game_tactics);
    const auto count = static_cast<std::uint32_t>(w.actions.size());
    const std::uint32_t first = arena_.allocate(count);
    if (first == NodeArena::kFull) {
      report_full();
      node.expand_state.store(Node::kLeaf, std::memory_order_release);
      return false;
    }
    w.priors.resize(count);
    if constexpr (E::kGivesPriors) {
      *value =
          evaluator_.evaluate(state, w.actions, std::span<float>(w.priors.data(), count), w.rng);
      if (index == root_) {
        root_value_ = (*value)[root_state_.to_move()];
        root_value_known_ = true;
      }
    } else {
      // Unvisited children are tried in random order, not move-generator order.
      for (std::uint32_t i = count; i > 1; --i)
        std::swap(w.actions[i - 1], w.actions[w.rng.uniform(i)]);
      std::fill(w.priors.begin(), w.priors.end(), count ? 1.0f / static_cast<float>(count) : 0.0f);
    }
    for (std::uint32_t i = 0; i < count; ++i) {
      Node& c = arena_[first + i];
      c.action = static_cast<std::int16_t>(w.actions[i]);
      c.prior = w.priors[i];
    }
    node.first_child = first;
    node.num_children = static_cast<std::uint16_t>(count);
    node.expand_state.store(Node::kExpanded, std::memory_order_release);
    return true;
  }

  void backup(const std::vector<Step>& path, const Returns& value) {
    for (std::size_t i = 0; i < path.size(); ++i) {
      Node& n = arena_[path[i].node];
      n.add_visit(value[path[i].mover]);
      if (i > 0) n.virtual_loss.fetch_sub(1, std::memory_order_relaxed);
    }
    if (!config_.solver) return;
    // A proof moves up while it changes something: a child that wins for
    // its chooser makes the parent lost for the parent's chooser; children
    // that all lose make the parent won.
    for (std::size_t i = path.size() - 1; i > 0; --i) {
      const Node& child = arena_[path[i].node];
      Node& parent = arena_[path[i - 1].node];
      const int c = child.proven.load(std::memory_order_relaxed);
      if (c == 0 || parent.proven.load(std::memory_order_relaxed) != 0) break;
      if (c > 0) {
        parent.proven.store(-1, std::memory_order_relaxed);
        continue;
      }
      bool all_lose = parent.expanded();
      for (std::uint32_t k = 0; all_lose && k < parent.num_children; ++k)
        all_lose = arena_[parent.first_child + k].proven.load(std::memory_order_relaxed) < 0;
      if (!all_lose) break;
      parent.proven.store(1, std::memory_order_relaxed);
    }
  }

  std::uint32_t select_child(const Node& node) const {
    const int parent_visits = std::max(
        1, node.visits() + static_cast<int>(node.virtual_loss.load(std::memory_order_relaxed)));
    std::uint32_t best = node.first_child;
    float best_score = -std::numeric_limits<float>::infinity();
    const bool ucb = config_.rule == SelectionRule::kUcb1;
    const float log_n = std::log(static_cast<float>(parent_visits));
    const float sqrt_n = std::sqrt(static_cast<float>(parent_visits));
    // Q of unvisited children under PUCT. The parent's value is from its own
    // chooser's view; its children are chosen by the other player.
    const float fpu =
        config_.first_play == FirstPlay::kLoss ? -1.0f : -node.mean_value() - config_.fpu_reduction;
    for (std::uint32_t i = 0; i < node.num_children; ++i) {
      const std::uint32_t ci = node.first_child + i;
      const Node& c = arena_[ci];
      const int proven = c.proven.load(std::memory_order_relaxed);
      if (proven > 0 && config_.solver) return ci;  // a proven win needs no more thought
      const int vl = c.virtual_loss.load(std::memory_order_relaxed);
      const std::uint64_t word = c.stats.load(std::memory_order_relaxed);
      const int n = Node::visits_of(word) + vl;
      const float sum = Node::sum_of(word) - static_cast<float>(vl);
      float score;
      if (ucb) {
        if (n == 0) return ci;
        const float q01 = 0.5f * (sum / static_cast<float>(n) + 1.0f);
        score = q01 + config_.c_uct * std::sqrt(log_n / static_cast<float>(n));
      } else {
        const float q = n > 0 ? sum / static_cast<float>(n) : fpu;
        score = q + config_.c_puct * c.prior * sqrt_n / static_cast<float>(1 + n);
      }
      // Proven losses are kept only as a last resort.
      if (proven < 0 && config_.solver) score -= 1e6f;
      if (score > best_score) best_score = score, best = ci;
    }
    return best;
  }

  // Expands the root before any playout (its evaluation is not backed up).
  // False when it cannot be (the arena is full).
  bool expand_root_now() {
    Node& root = arena_[root_];
    if (root.expanded()) return true;
    Returns ignored{};
    return try_expand(root, root_, root_state_, workers_[0], &ignored);
  }

  void prepare_root() {
    prove_root_tactics();
    if (!root_noise_ || config_.dirichlet_epsilon <= 0.0f || root_noised_) return;
    // Expand now so the noise lands on the first playouts too.
    if (!expand_root_now()) return;
    Node& root = arena_[root_];
    const std::uint32_t k = root.num_children;
    if (k == 0) return;
    const float alpha =
        config_.dirichlet_alpha > 0.0f ? config_.dirichlet_alpha : 10.0f / static_cast<float>(k);
    std::gamma_distribution<float> gamma(alpha, 1.0f);
    std::vector<float> noise(k);
    float total = 0;
    for (float& x : noise) total += (x = gamma(rng_));
    if (!(total > 0)) return;
    for (std::uint32_t i = 0; i < k; ++i) {
      Node& c = arena_[root.first_child + i];
      c.prior = (1.0f - config_.dirichlet_epsilon) * c.prior +
                config_.dirichlet_epsilon * noise[i] / total;
    }
    root_noised_ = true;
  }

  // A game with a tactical solver of its own (gomoku: wins by continuous
  // fours) names a forced win at the root before any playout: that child
  // is marked proven, and the MCTS-solver plays it at once.
  void prove_root_tactics() {
    if constexpr (requires(const S& st) {
                    { st.forced_win() } -> std::same_as<std::optional<Action>>;
                  }) {
      if (!config_.solver || !config_.game_tactics || root_tactics_done_) return;
      root_tactics_done_ = true;
      Node& root = arena_[root_];
      if (root.proven.load() != 0 || root_state_.is_terminal()) return;
      const std::optional<Action> win = root_state_.forced_win();
      if (!win || !expand_root_now()) return;
      for (std::uint32_t i = 0; i < root.num_children; ++i) {
        Node& c = arena_[root.first_child + i];
        if (c.action != *win) continue;
        c.proven.store(1);
        root.proven.store(-1);  // lost for the player who moved into the root
      }
    }
  }

  // The game's deep solver on the root move the search now prefers (gomoku:
  // a win by fours or threats for the opponent after it). Expanded nodes
  // get only the game's short check; the move about to be played deserves
  // the long one, and a refuted move is marked lost, so the visits go to
  // the others. Worker 0 alone, every kRefuteEvery of its playouts, each
  // root child at most once: a search by playouts stays deterministic.
  static constexpr int kRefuteEvery = 32;
  void refute_root_choice() {
    if constexpr (requires(const S& st) {
                    { st.forced_win() } -> std::same_as<std::optional<Action>>;
                  }) {
      if (!config_.solver || !config_.game_tactics || !config_.refute_root) return;
      Node& root = arena_[root_];
      if (!root.expanded() || root.proven.load(std::memory_order_relaxed) != 0) return;
      const std::uint32_t k = root.num_children;
      if (root_checked_.size() != k) root_checked_.assign(k, 0);
      std::uint32_t best = k;
      for (std::uint32_t i = 0; i < k; ++i) {
        const Node& c = arena_[root.first_child + i];
        if (c.proven.load(std::memory_order_relaxed) != 0) continue;
        if (best == k) {
          best = i;
          continue;
        }
        const Node& b = arena_[root.first_child + best];
        if (c.visits() > b.visits() || (c.visits() == b.visits() && c.prior > b.prior)) best = i;
      }
      if (best == k || root_checked_[best]) return;
      root_checked_[best] = 1;
      Node& child = arena_[root.first_child + best];
      S next = root_state_;
      next.apply(static_cast<Action>(child.action));
      if (next.is_terminal() || !next.forced_win()) return;
      child.proven.store(-1, std::memory_order_relaxed);
      bool all_lose = true;
      for (std::uint32_t i = 0; all_lose && i < k; ++i)
        all_lose = arena_[root.first_child + i].proven.load(std::memory_order_relaxed) < 0;
      if (all_lose) root.proven.store(1, std::memory_order_relaxed);
    }
  }

  // The Gumbel root for a search of `budget` playouts: the root expanded,
  // the noise drawn, the m best children by noise + log prior considered
  // (proven losses last), and the halving schedule. Inactive without a
  // budget (a search by time alone) or a move to choose.
  void prepare_gumbel(int budget) {
    gumbel_.active = false;
    if (config_.root_rule != RootRule::kGumbel || budget <= 0 || root_state_.is_terminal()) return;
    if (!expand_root_now()) return;
    Node& root = arena_[root_];
    const std::uint32_t k = root.num_children;
    if (k == 0) return;
    if constexpr (E::kGivesPriors) {
      if (!root_value_known_) {  // a root kept from the last move: ask the evaluator once
        Worker& w = workers_[0];
        search_actions(root_state_, w.actions, config_.game_tactics);
        w.priors.resize(w.actions.size());
        const Returns r = evaluator_.evaluate(root_state_, w.actions, w.priors, w.rng);
        root_value_ = r[root_state_.to_move()];
        root_value_known_ = true;
      }
    }
    gumbel_.base.assign(k, 0.0f);
    gumbel_.started.assign(k, 0);
    gumbel_.considered.assign(k, 0);
    std::vector<std::uint32_t> order(k);
    int not_lost = 0;
    for (std::uint32_t i = 0; i < k; ++i) {
      const Node& c = arena_[root.first_child + i];
      gumbel_.base[i] =
          gumbel::logit_of(c.prior) + (config_.gumbel_noise ? gumbel::sample(rng_) : 0.0f);
      order[i] = i;
      not_lost += !(config_.solver && c.proven.load() < 0);
    }
    const auto lost = [&](std::uint32_t i) {
      return config_.solver && arena_[root.first_child + i].proven.load() < 0;
    };
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      if (lost(a) != lost(b)) return lost(b);
      return gumbel_.base[a] > gumbel_.base[b];
    });
    const int m = std::min(config_.gumbel_actions, not_lost > 0 ? not_lost : static_cast<int>(k));
    for (int i = 0; i < m; ++i) gumbel_.considered[order[static_cast<std::size_t>(i)]] = 1;
    gumbel_.schedule = gumbel::halving_schedule(budget, m);
    gumbel_.next = 0;
    gumbel_.active = true;
  }

  // The root children's priors, Q and visits, in child order.
  struct RootStats {
    std::vector<float> prior, q;
    std::vector<int> visits;
  };
  void fill_root_stats(RootStats& r) const {
    const Node& root = arena_[root_];
    r.prior.clear(), r.q.clear(), r.visits.clear();
    for (std::uint32_t i = 0; i < root.num_children; ++i) {
      const Node& c = arena_[root.first_child + i];
      r.prior.push_back(c.prior);
      r.q.push_back(c.mean_value());
      r.visits.push_back(c.visits());
    }
  }

  // What a Gumbel decision reads: the root's statistics, each child's
  // score and whether it is still in the running. The search keeps one
  // (under the root's mutex), so a root playout allocates nothing.
  struct GumbelView {
    RootStats stats;
    std::vector<float> score;   // noise + log prior + sigma(completed Q); a proven loss far below
    std::vector<char> running;  // considered, less those proven lost since (unless every one is)
  };
  void fill_gumbel_view(GumbelView& v) const {
    fill_root_stats(v.stats);
    const RootStats& r = v.stats;
    v.score.resize(r.q.size());
    gumbel::transformed_q(gumbel_value(), r.prior, r.visits, r.q, config_.gumbel_c_visit,
                          config_.gumbel_c_scale, v.score);
    const Node& root = arena_[root_];
    v.running = gumbel_.considered;
    bool any = false;
    for (std::size_t i = 0; i < v.score.size(); ++i) {
      v.score[i] += gumbel_.base[i];
      const bool lost =
          config_.solver && arena_[root.first_child + static_cast<std::uint32_t>(i)].proven.load(
                                std::memory_order_relaxed) < 0;
      if (lost) v.score[i] -= 1e6f;
      v.running[i] = v.running[i] && !lost;
      any = any || v.running[i];
    }
    if (!any) v.running = gumbel_.considered;
  }

  // The best-scoring child in the running that this search sent `started`
  // playouts into; -1 when there is none.
  int best_running_with(const GumbelView& v, int started) const {
    int best = -1;
    for (std::size_t i = 0; i < v.score.size(); ++i)
      if (v.running[i] && gumbel_.started[i] == started &&
          (best < 0 || v.score[i] > v.score[static_cast<std::size_t>(best)]))
        best = static_cast<int>(i);
    return best;
  }

  // The root child of the next playout: the best-scoring child in the
  // running with the visit count the schedule names (else the least visited).
  std::uint32_t select_gumbel_child() {
    const std::lock_guard lock(gumbel_.mutex);
    const Node& root = arena_[root_];
    if (config_.solver)
      for (std::uint32_t i = 0; i < root.num_children; ++i)
        if (arena_[root.first_child + i].proven.load(std::memory_order_relaxed) > 0)
          return root.first_child + i;
    GumbelView& v = gumbel_.view;
    fill_gumbel_view(v);
    const std::size_t step = gumbel_.next++;
    int best = step < gumbel_.schedule.size() ? best_running_with(v, gumbel_.schedule[step]) : -1;
    if (best < 0) {
      int least = std::numeric_limits<int>::max();
      for (std::size_t i = 0; i < v.running.size(); ++i)
        if (v.running[i]) least = std::min(least, gumbel_.started[i]);
      best = best_running_with(v, least);
    }
    ++gumbel_.started[static_cast<std::size_t>(best)];
    return root.first_child + static_cast<std::uint32_t>(best);
  }

  // The move of the last Gumbel search: the best-scoring of the children in
  // the running that this search visited most. -1 when the root was not
  // Gumbel's.
  int gumbel_choice() const {
    if (!gumbel_.active) return -1;
    GumbelView v;
    fill_gumbel_view(v);
    int most = -1;
    for (std::size_t i = 0; i < v.running.size(); ++i)
      if (v.running[i]) most = std::max(most, gumbel_.started[i]);
    return best_running_with(v, most);
  }

  // The subtree under `child` slides down to the front of the arena, in
  // place and in its order. A block of children is always allocated after
  // its parent is (at expansion, or by an earlier compaction, which keeps
  // the order), so one upward pass sees every node's parent before the
  // node: it marks the subtree and moves each kept node to the next free
  // slot below; a second pass points the parents at their children's new
  // places (a kept node's rank among the kept). Only the kept nodes are
  // touched, and no fresh memory.
  void compact_into_root(std::uint32_t child) {
    const std::uint32_t span = arena_.used() - child;
    const std::size_t words = (span + 63) / 64;
    kept_.assign(words, 0);
    kept_[0] = 1;
    std::uint32_t count = 0;
    for (std::size_t w = 0; w < words; ++w) {
      // Children lie above their parent, so bits set while this word is
      // walked are always above the one being handled.
      for (std::uint64_t done = 0, bits; (bits = kept_[w] & ~done) != 0;) {
        const std::uint64_t low = bits & (~bits + 1);
        done |= low;
        const std::uint32_t k = static_cast<std::uint32_t>(w * 64) + std::countr_zero(low);
        Node& from = arena_[child + k];
        Node& to = arena_[count++];
        if (&to != &from) copy_node(to, from);
        if (to.expand_state.load(std::memory_order_relaxed) != Node::kExpanded) {
          to.expand_state.store(Node::kLeaf, std::memory_order_relaxed);
          to.num_children = 0;
          continue;
        }
        if (to.num_children == 0) continue;
        ARBOR_DCHECK_GT(to.first_child, child + k);
        for (std::uint32_t c = to.first_child - child, e = c + to.num_children; c < e; ++c)
          kept_[c / 64] |= std::uint64_t{1} << (c % 64);
      }
    }
    rank_.resize(words);
    for (std::uint32_t w = 0, below = 0; w < words; ++w) {
      rank_[w] = below;
      below += static_cast<std::uint32_t>(std::popcount(kept_[w]));
    }
    for (std::uint32_t i = 0; i < count; ++i) {
      Node& n = arena_[i];
      if (n.num_children == 0) continue;
      const std::uint32_t k = n.first_child - child;
      n.first_child = rank_[k / 64] + static_cast<std::uint32_t>(std::popcount(
                                          kept_[k / 64] & ((std::uint64_t{1} << (k % 64)) - 1)));
    }
    arena_.truncate(count);
    root_ = 0;
  }

  // Compaction runs between searches, on one thread: relaxed order is
  // enough. Sequentially consistent stores, a locked exchange each on x86,
  // made advance() cost tens of milliseconds on a big tree.
  static void copy_node(Node& to, const Node& from) {
    constexpr auto relaxed = std::memory_order_relaxed;
    to.stats.store(from.stats.load(relaxed), relaxed);
    to.prior = from.prior;
    to.first_child = from.first_child;
    to.action = from.action;
    to.num_children = from.num_children;
    to.virtual_loss.store(0, relaxed);
    to.expand_state.store(from.expand_state.load(relaxed), relaxed);
    to.proven.store(from.proven.load(relaxed), relaxed);
  }

  void report_full() {
    bool expected = false;
    if (arena_full_.compare_exchange_strong(expected, true)) {
      log::warn("search: node arena full (" + std::to_string(arena_.bytes_used() >> 20) +
                " MiB); the tree stops growing");
    }
  }

  SearchConfig config_;
  E evaluator_;
  NodeArena arena_;
  // Compaction's scratch, kept between moves: a bit for each node above the
  // new root (kept or not), and the kept nodes below each 64-bit word.
  std::vector<std::uint64_t> kept_;
  std::vector<std::uint32_t> rank_;
  Rng rng_;
  S root_state_{};
  std::uint32_t root_ = NodeArena::kFull;
  std::atomic<bool> arena_full_{false};
  bool root_noised_ = false;
  bool root_noise_ = true;          // config_.dirichlet_epsilon applies (see set_root_noise)
  bool root_tactics_done_ = false;  // prove_root_tactics ran for this root
  std::vector<char> root_checked_;  // root children refute_root_choice asked about
  // The evaluator's value of the root for its mover (Gumbel's v-hat).
  float root_value_ = 0.0f;
  bool root_value_known_ = false;
  // The Gumbel root of the last search, per root child (in child order).
  struct GumbelRoot {
    bool active = false;
    std::vector<float> base;       // noise + log prior
    std::vector<char> considered;  // among the m sampled
    std::vector<int> started;      // playouts of this search sent into it
    std::vector<int> schedule;
    std::size_t next = 0;  // playouts of this search so far
    std::mutex mutex;      // root selection under several threads
    GumbelView view;       // select_gumbel_child's buffers
  } gumbel_;
  std::vector<Worker> workers_;
};

}  // namespace arbor
