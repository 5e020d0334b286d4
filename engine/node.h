// Search tree nodes and the arena that owns them.
//
// A Node is 24 bytes: it is the unit the memory cap counts, and a 9x9 search
// creates millions of them. Children of a node are created together, in one
// contiguous block of the arena, when the node is expanded.
#pragma once

#include <algorithm>
#include <atomic>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>

#include "games/game.h"

namespace arbor {

struct Node {
  // Visits (low half) and the sum of backed-up values from the view of the
  // player who chose this node (high half, float bits), in one word so a
  // backup is one atomic update and readers see a matching pair.
  std::atomic<std::uint64_t> stats{0};
  float prior = 0.0f;
  std::uint32_t first_child = 0;
  std::int16_t action = static_cast<std::int16_t>(kNoAction);
  std::uint16_t num_children = 0;
  // Playouts now below this node (each counts as a loss while in flight),
  // so threads spread over the tree instead of following each other.
  std::atomic<std::uint16_t> virtual_loss{0};
  // kLeaf -> kExpanding (one thread owns it) -> kExpanded.
  std::atomic<std::uint8_t> expand_state{0};
  // MCTS-solver: +1 the chooser of this node wins with best play, -1 loses,
  // 0 unknown.
  std::atomic<std::int8_t> proven{0};

  static constexpr std::uint8_t kLeaf = 0;
  static constexpr std::uint8_t kExpanding = 1;
  static constexpr std::uint8_t kExpanded = 2;

  bool expanded() const { return expand_state.load(std::memory_order_acquire) == kExpanded; }

  static int visits_of(std::uint64_t word) { return static_cast<std::int32_t>(word & 0xFFFFFFFFu); }
  static float sum_of(std::uint64_t word) {
    return std::bit_cast<float>(static_cast<std::uint32_t>(word >> 32));
  }
  static std::uint64_t pack(int visits, float sum) {
    return (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(sum)) << 32) |
           static_cast<std::uint32_t>(visits);
  }

  int visits() const { return visits_of(stats.load(std::memory_order_relaxed)); }
  float value_sum() const { return sum_of(stats.load(std::memory_order_relaxed)); }
  float mean_value() const {
    const std::uint64_t w = stats.load(std::memory_order_relaxed);
    const int n = visits_of(w);
    return n > 0 ? sum_of(w) / static_cast<float>(n) : 0.0f;
  }
  // One more visit with value v.
  void add_visit(float v) {
    std::uint64_t old = stats.load(std::memory_order_relaxed);
    while (!stats.compare_exchange_weak(old, pack(visits_of(old) + 1, sum_of(old) + v),
                                        std::memory_order_relaxed)) {
    }
  }
};
static_assert(sizeof(Node) == 24, "Node size is part of the memory contract");
static_assert(kMaxActions <= 32767, "actions are stored as int16");

// A bump arena with a hard cap. allocate() fails (returns kFull) instead of
// growing: the search then stops expanding and says so. The storage is
// reserved up front but nodes are constructed only when handed out, so
// untouched pages of a large cap cost no memory.
class NodeArena {
 public:
  static constexpr std::uint32_t kFull = 0xFFFFFFFFu;

  explicit NodeArena(std::size_t max_bytes)
      : capacity_(
            static_cast<std::uint32_t>(std::min<std::size_t>(max_bytes / sizeof(Node), kFull - 1))),
        nodes_(static_cast<Node*>(::operator new(sizeof(Node) * capacity_))) {}
  ~NodeArena() { ::operator delete(nodes_); }
  NodeArena(const NodeArena&) = delete;
  NodeArena& operator=(const NodeArena&) = delete;

  // Thread-safe. Returns the index of the first of `count` fresh nodes.
  std::uint32_t allocate(std::uint32_t count) {
    std::uint32_t start = used_.load(std::memory_order_relaxed);
    do {
      if (count > capacity_ - start) return kFull;
    } while (!used_.compare_exchange_weak(start, start + count, std::memory_order_relaxed));
    for (std::uint32_t i = 0; i < count; ++i) new (&nodes_[start + i]) Node();
    return start;
  }

  // Forget every node; the memory stays reserved. Not thread-safe.
  void clear() { used_.store(0); }
  // Keep only nodes [0, count) (after a compaction). Not thread-safe.
  void truncate(std::uint32_t count) { used_.store(count); }

  Node& operator[](std::uint32_t i) { return nodes_[i]; }
  const Node& operator[](std::uint32_t i) const { return nodes_[i]; }
  std::uint32_t used() const { return used_.load(std::memory_order_relaxed); }
  std::uint32_t capacity() const { return capacity_; }
  std::size_t bytes_used() const { return static_cast<std::size_t>(used()) * sizeof(Node); }

 private:
  std::uint32_t capacity_;
  Node* nodes_;
  std::atomic<std::uint32_t> used_{0};
};

}  // namespace arbor
