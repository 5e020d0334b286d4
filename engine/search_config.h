// Settings of one search. Plain data; range checks live where the values are
// read from the user (cli/), and in validate() for programmatic use.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace arbor {

enum class SelectionRule { kUcb1, kPuct };

struct SearchConfig {
  SelectionRule rule = SelectionRule::kUcb1;
  // UCB1 exploration on values mapped to [0, 1]: sqrt(2) is the textbook
  // constant for rewards in that range.
  float c_uct = 1.41421356f;
  float c_puct = 1.5f;
  // A leaf is expanded once it has been visited this many times (the root
  // always is). Rollout searches save memory with a few visits first.
  int expand_visits = 1;
  // First-play urgency for PUCT: unvisited children are valued at the
  // parent's Q minus this (a value of 2 or more means "init to loss").
  float fpu_reduction = 0.25f;
  std::size_t max_memory = std::size_t{1} << 30;
  std::uint64_t seed = 1;

  // Empty when valid, otherwise the first problem found.
  std::string validate() const;
};

inline std::string SearchConfig::validate() const {
  if (!(c_uct >= 0.0f)) return "c_uct must be >= 0";
  if (!(c_puct >= 0.0f)) return "c_puct must be >= 0";
  if (expand_visits < 0) return "expand_visits must be >= 0";
  if (max_memory < 1024) return "max_memory must be at least 1 KiB";
  return {};
}

}  // namespace arbor
