// Search tree nodes and the arena that owns them.
//
// A Node is 24 bytes: it is the unit the memory cap counts, and a 9x9 search
// creates millions of them. Children of a node are created together, in one
// contiguous block of the arena, when the node is expanded.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>

#include "games/game.h"

namespace arbor {

struct Node {
  // Sum of backed-up values from the view of the player who chose this node.
  std::atomic<float> value_sum{0.0f};
  std::atomic<std::int32_t> visits{0};
  float prior = 0.0f;
  std::uint32_t first_child = 0;
  Action action = kNoAction;
  std::uint16_t num_children = 0;
  // kLeaf -> kExpanding (one thread owns it) -> kExpanded.
  std::atomic<std::uint8_t> expand_state{0};
  std::int8_t reserved = 0;

  static constexpr std::uint8_t kLeaf = 0;
  static constexpr std::uint8_t kExpanding = 1;
  static constexpr std::uint8_t kExpanded = 2;

  bool expanded() const { return expand_state.load(std::memory_order_acquire) == kExpanded; }
  float mean_value() const {
    const int n = visits.load(std::memory_order_relaxed);
    return n > 0 ? value_sum.load(std::memory_order_relaxed) / static_cast<float>(n) : 0.0f;
  }
};
static_assert(sizeof(Node) == 24, "Node size is part of the memory contract");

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
