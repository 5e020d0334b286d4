#include "rl/agents/replay.h"

#include <algorithm>

#include "core/check.h"

namespace arbor::rl {

ReplayBuffer::ReplayBuffer(long capacity, int obs_size, int action_size)
    : capacity_(capacity), obs_size_(obs_size), action_size_(action_size) {
  ARBOR_CHECK(capacity > 0 && obs_size > 0 && action_size > 0);
}

void ReplayBuffer::add(std::span<const float> obs, std::span<const float> action, double reward,
                       std::span<const float> next, bool terminated) {
  ARBOR_CHECK_EQ(obs.size(), static_cast<std::size_t>(obs_size_));
  ARBOR_CHECK_EQ(action.size(), static_cast<std::size_t>(action_size_));
  if (size_ < capacity_) {
    obs_.insert(obs_.end(), obs.begin(), obs.end());
    next_.insert(next_.end(), next.begin(), next.end());
    actions_.insert(actions_.end(), action.begin(), action.end());
    rewards_.push_back(static_cast<float>(reward));
    terminated_.push_back(terminated);
    ++size_;
  } else {
    const auto at = static_cast<std::size_t>(head_);
    std::copy(obs.begin(), obs.end(), obs_.begin() + static_cast<long>(at) * obs_size_);
    std::copy(next.begin(), next.end(), next_.begin() + static_cast<long>(at) * obs_size_);
    std::copy(action.begin(), action.end(),
              actions_.begin() + static_cast<long>(at) * action_size_);
    rewards_[at] = static_cast<float>(reward);
    terminated_[at] = terminated;
  }
  head_ = (head_ + 1) % capacity_;
}

void ReplayBuffer::sample(int n, Rng& rng, std::vector<long>& out) const {
  ARBOR_CHECK(size_ > 0);
  out.resize(static_cast<std::size_t>(n));
  for (long& i : out) i = rng.uniform(static_cast<std::uint32_t>(size_));
}

std::span<const float> ReplayBuffer::obs(long i) const {
  return {obs_.data() + i * obs_size_, static_cast<std::size_t>(obs_size_)};
}
std::span<const float> ReplayBuffer::next(long i) const {
  return {next_.data() + i * obs_size_, static_cast<std::size_t>(obs_size_)};
}
std::span<const float> ReplayBuffer::action(long i) const {
  return {actions_.data() + i * action_size_, static_cast<std::size_t>(action_size_)};
}

void ReplayBuffer::save(Checkpoint& c, const std::string& prefix) const {
  c.put(prefix + "counters", std::vector<std::uint64_t>{static_cast<std::uint64_t>(capacity_),
                                                        static_cast<std::uint64_t>(size_),
                                                        static_cast<std::uint64_t>(head_),
                                                        static_cast<std::uint64_t>(obs_size_),
                                                        static_cast<std::uint64_t>(action_size_)});
  c.put(prefix + "obs", obs_);
  c.put(prefix + "next", next_);
  c.put(prefix + "rewards", rewards_);
  c.put(prefix + "actions", actions_);
  c.put(prefix + "terminated", std::vector<std::uint64_t>(terminated_.begin(), terminated_.end()));
}

void ReplayBuffer::load(const Checkpoint& c, const std::string& prefix) {
  const auto counters = c.words(prefix + "counters", 5);
  if (static_cast<long>(counters[0]) != capacity_ || static_cast<int>(counters[3]) != obs_size_ ||
      static_cast<int>(counters[4]) != action_size_)
    throw CheckpointError("the checkpoint's replay buffer has another capacity or shape");
  size_ = static_cast<long>(counters[1]);
  head_ = static_cast<long>(counters[2]);
  if (size_ > capacity_ || head_ >= capacity_)
    throw CheckpointError("the checkpoint's replay buffer counters are inconsistent");
  const auto n = static_cast<std::size_t>(size_);
  obs_ = c.floats(prefix + "obs", n * obs_size_);
  next_ = c.floats(prefix + "next", n * obs_size_);
  rewards_ = c.floats(prefix + "rewards", n);
  actions_ = c.floats(prefix + "actions", n * action_size_);
  const auto terminated = c.words(prefix + "terminated", n);
  terminated_.assign(terminated.begin(), terminated.end());
}

}  // namespace arbor::rl
