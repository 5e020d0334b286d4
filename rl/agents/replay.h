// Experience replay for the off-policy agents (DQN, DDPG).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/rng.h"
#include "rl/checkpoint.h"

namespace arbor::rl {

// A replay buffer of (s, a, r, s', terminated) in float: a discrete action
// is stored as its index. Only termination cuts the bootstrap: a truncated
// step stores its real final observation as s' and terminated = false.
class ReplayBuffer {
 public:
  ReplayBuffer(long capacity, int obs_size, int action_size = 1);
  void add(std::span<const float> obs, std::span<const float> action, double reward,
           std::span<const float> next, bool terminated);
  long size() const { return size_; }
  int obs_size() const { return obs_size_; }
  // Uniform with replacement.
  void sample(int n, Rng& rng, std::vector<long>& out) const;
  std::span<const float> obs(long i) const;
  std::span<const float> next(long i) const;
  std::span<const float> action(long i) const;
  float reward(long i) const { return rewards_[static_cast<std::size_t>(i)]; }
  bool terminated(long i) const { return terminated_[static_cast<std::size_t>(i)] != 0; }

  void save(Checkpoint& c, const std::string& prefix) const;
  void load(const Checkpoint& c, const std::string& prefix);

 private:
  long capacity_, size_ = 0, head_ = 0;
  int obs_size_, action_size_;
  std::vector<float> obs_, next_, rewards_, actions_;
  std::vector<std::uint8_t> terminated_;
};

}  // namespace arbor::rl
