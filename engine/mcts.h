// The MCTS core shared by every search in Arbor: selection (UCB1 or PUCT),
// expansion into the node arena, leaf evaluation through an Evaluator, and
// backup of one value per player. Templated on the game, so the playout loop
// has no virtual calls.
//
// Not thread-safe: one Mcts is driven by one thread at a time.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/check.h"
#include "core/log.h"
#include "engine/evaluator.h"
#include "engine/node.h"
#include "engine/search_config.h"

namespace arbor {

struct ChildInfo {
  Action action = kNoAction;
  int visits = 0;
  float q = 0.0f;  // mean value for the player to move at the root, in [-1, 1]
  float prior = 0.0f;
};

struct SearchSummary {
  int playouts = 0;  // playouts run by the last call
  std::uint32_t nodes = 0;
  bool arena_full = false;
  std::vector<ChildInfo> children;  // root children, most visited first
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
  }

  // Start a fresh tree at `state`.
  void set_root(const S& state) {
    arena_.clear();
    root_state_ = state;
    root_ = arena_.allocate(1);
    ARBOR_CHECK_NE(root_, NodeArena::kFull);
    arena_full_ = false;
  }

  const S& root_state() const { return root_state_; }

  SearchSummary search(int playouts) {
    ARBOR_CHECK(root_ != NodeArena::kFull);
    for (int i = 0; i < playouts; ++i) playout();
    return summary(playouts);
  }

  SearchSummary summary(int playouts = 0) const {
    SearchSummary s;
    s.playouts = playouts;
    s.nodes = arena_.used();
    s.arena_full = arena_full_;
    const Node& root = arena_[root_];
    if (!root.expanded()) return s;
    for (std::uint32_t i = 0; i < root.num_children; ++i) {
      const Node& c = arena_[root.first_child + i];
      s.children.push_back({c.action, c.visits.load(), c.mean_value(), c.prior});
    }
    std::stable_sort(s.children.begin(), s.children.end(),
                     [](const ChildInfo& a, const ChildInfo& b) {
                       return a.visits != b.visits ? a.visits > b.visits : a.q > b.q;
                     });
    return s;
  }

  const Node& root() const { return arena_[root_]; }
  const NodeArena& arena() const { return arena_; }

 private:
  struct Step {
    std::uint32_t node;
    int mover;  // the player who chose this node
  };

  void playout() {
    S state = root_state_;
    path_.clear();
    path_.push_back({root_, 1 - state.to_move()});
    std::uint32_t index = root_;
    Returns value{};
    while (true) {
      Node& node = arena_[index];
      if (state.is_terminal()) {
        value = state.returns();
        break;
      }
      if (!node.expanded()) {
        const bool wants_expansion =
            index == root_ || node.visits.load(std::memory_order_relaxed) >= config_.expand_visits;
        if (wants_expansion) {
          if constexpr (E::kGivesPriors) {
            if (expand(node, state, &value)) break;
          } else {
            if (expand(node, state, nullptr)) continue;
          }
        }
        state.legal_actions(actions_);
        value = evaluator_.evaluate(state, actions_, std::span<float>{}, rng_);
        break;
      }
      const int mover = state.to_move();
      index = select_child(node);
      state.apply(arena_[index].action);
      path_.push_back({index, mover});
    }
    for (const Step& step : path_) {
      Node& n = arena_[step.node];
      n.visits.fetch_add(1, std::memory_order_relaxed);
      n.value_sum.fetch_add(value[step.mover], std::memory_order_relaxed);
    }
  }

  // Creates the children of `node`. With a priors-giving evaluator the leaf
  // value is stored in *value. Returns false when the arena is full.
  bool expand(Node& node, const S& state, Returns* value) {
    state.legal_actions(actions_);
    const auto count = static_cast<std::uint32_t>(actions_.size());
    const std::uint32_t first = arena_.allocate(count);
    if (first == NodeArena::kFull) {
      if (!arena_full_) {
        log::warn("search: node arena full (" + std::to_string(arena_.bytes_used() >> 20) +
                  " MiB); the tree stops growing");
        arena_full_ = true;
      }
      return false;
    }
    priors_.resize(count);
    if (value != nullptr) {
      *value = evaluator_.evaluate(state, actions_, std::span<float>(priors_.data(), count), rng_);
    } else {
      // Unvisited children are tried in random order, not move-generator order.
      for (std::uint32_t i = count; i > 1; --i)
        std::swap(actions_[i - 1], actions_[rng_.uniform(i)]);
      std::fill(priors_.begin(), priors_.end(), count ? 1.0f / static_cast<float>(count) : 0.0f);
    }
    for (std::uint32_t i = 0; i < count; ++i) {
      Node& c = arena_[first + i];
      c.action = actions_[i];
      c.prior = priors_[i];
    }
    node.first_child = first;
    node.num_children = static_cast<std::uint16_t>(count);
    node.expand_state.store(Node::kExpanded, std::memory_order_release);
    return true;
  }

  std::uint32_t select_child(const Node& node) const {
    const int parent_visits = std::max(1, node.visits.load(std::memory_order_relaxed));
    std::uint32_t best = node.first_child;
    float best_score = -std::numeric_limits<float>::infinity();
    if (config_.rule == SelectionRule::kUcb1) {
      const float log_n = std::log(static_cast<float>(parent_visits));
      for (std::uint32_t i = 0; i < node.num_children; ++i) {
        const Node& c = arena_[node.first_child + i];
        const int n = c.visits.load(std::memory_order_relaxed);
        if (n == 0) return node.first_child + i;
        const float q01 = 0.5f * (c.mean_value() + 1.0f);
        const float score = q01 + config_.c_uct * std::sqrt(log_n / static_cast<float>(n));
        if (score > best_score) best_score = score, best = node.first_child + i;
      }
      return best;
    }
    // PUCT. The parent's Q is from the view of its own chooser; its children
    // are chosen by the other player, hence the minus sign.
    const float fpu = -node.mean_value() - config_.fpu_reduction;
    const float sqrt_n = std::sqrt(static_cast<float>(parent_visits));
    for (std::uint32_t i = 0; i < node.num_children; ++i) {
      const Node& c = arena_[node.first_child + i];
      const int n = c.visits.load(std::memory_order_relaxed);
      const float q = n > 0 ? c.mean_value() : fpu;
      const float score = q + config_.c_puct * c.prior * sqrt_n / static_cast<float>(1 + n);
      if (score > best_score) best_score = score, best = node.first_child + i;
    }
    return best;
  }

  SearchConfig config_;
  E evaluator_;
  NodeArena arena_;
  Rng rng_;
  S root_state_{};
  std::uint32_t root_ = NodeArena::kFull;
  bool arena_full_ = false;
  // Reused across playouts so the loop does not allocate.
  std::vector<Step> path_;
  std::vector<float> priors_;
  ActionList actions_;
};

}  // namespace arbor
