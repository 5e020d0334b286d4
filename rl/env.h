// The environment API a Gymnasium user recognises:
//   reset(seed) -> (observation, info)
//   step(action) -> (observation, reward, terminated, truncated, info)
// Terminated means the MDP reached a terminal state (no bootstrapping from
// it); truncated means the episode was cut (a time limit) and the final
// observation is still a state to bootstrap from. Environments are typed
// by their spaces, so an agent for Box observations cannot be handed a
// grid world by mistake; wrappers keep the spaces of what they wrap.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rl/checkpoint.h"
#include "rl/space.h"

namespace arbor::rl {

using Info = std::map<std::string, double>;

template <class Space>
using ValueOf = decltype(std::declval<const Space&>().sample(std::declval<Rng&>()));

template <class Obs>
struct StepResult {
  Obs observation;
  double reward = 0;
  bool terminated = false;
  bool truncated = false;
  Info info;
};

template <class ObsSpace, class ActSpace>
class Env {
 public:
  using ObservationSpace = ObsSpace;
  using ActionSpace = ActSpace;
  using Observation = ValueOf<ObsSpace>;
  using Action = ValueOf<ActSpace>;

  virtual ~Env() = default;
  // A seed restarts the environment's random stream; without one the
  // stream goes on from the last episode.
  virtual std::pair<Observation, Info> reset(std::optional<std::uint64_t> seed = std::nullopt) = 0;
  // Throws SpaceError for an action outside action_space(), and
  // std::logic_error for a step after the episode ended.
  virtual StepResult<Observation> step(const Action& action) = 0;
  virtual const ObsSpace& observation_space() const = 0;
  virtual const ActSpace& action_space() const = 0;
  // The whole state (the episode under way, the random stream) under
  // `prefix`, so that an agent's run stops and resumes exactly; restore()
  // puts it back. Throw CheckpointError for an environment without them.
  virtual void save(Checkpoint& /*c*/, const std::string& /*prefix*/) const {
    throw CheckpointError("this environment cannot be checkpointed");
  }
  virtual void restore(const Checkpoint& /*c*/, const std::string& /*prefix*/) {
    throw CheckpointError("this environment cannot be checkpointed");
  }
};

// Guards the episode protocol for environments: no step before reset or
// after the end.
class EpisodeGuard {
 public:
  void started() { live_ = true; }
  void check() const {
    if (!live_) throw std::logic_error("step() before reset() or after the episode ended");
  }
  void ended(bool done) { live_ = live_ && !done; }
  bool live() const { return live_; }
  void set_live(bool live) { live_ = live; }

 private:
  bool live_ = false;
};

// Forwards everything to the wrapped environment; wrappers override what
// they change.
template <class E>
class Wrapper : public Env<typename E::ObservationSpace, typename E::ActionSpace> {
 public:
  using Base = Env<typename E::ObservationSpace, typename E::ActionSpace>;
  using typename Base::Action;
  using typename Base::Observation;
  explicit Wrapper(E env) : env_(std::move(env)) {}
  std::pair<Observation, Info> reset(std::optional<std::uint64_t> seed = std::nullopt) override {
    return env_.reset(seed);
  }
  StepResult<Observation> step(const Action& a) override { return env_.step(a); }
  const typename E::ObservationSpace& observation_space() const override {
    return env_.observation_space();
  }
  const typename E::ActionSpace& action_space() const override { return env_.action_space(); }
  void save(Checkpoint& c, const std::string& prefix) const override { env_.save(c, prefix); }
  void restore(const Checkpoint& c, const std::string& prefix) override { env_.restore(c, prefix); }
  E& inner() { return env_; }
  const E& inner() const { return env_; }

 protected:
  E env_;
};

// Truncates an episode after max_steps steps (unless it terminated first).
template <class E>
class TimeLimit : public Wrapper<E> {
 public:
  using typename Wrapper<E>::Observation;
  TimeLimit(E env, int max_steps) : Wrapper<E>(std::move(env)), max_steps_(max_steps) {}
  std::pair<Observation, Info> reset(std::optional<std::uint64_t> seed = std::nullopt) override {
    steps_ = 0;
    return this->env_.reset(seed);
  }
  StepResult<Observation> step(const typename Wrapper<E>::Action& a) override {
    StepResult<Observation> r = this->env_.step(a);
    if (++steps_ >= max_steps_ && !r.terminated) r.truncated = true;
    return r;
  }
  int max_steps() const { return max_steps_; }
  int elapsed_steps() const { return steps_; }
  void save(Checkpoint& c, const std::string& prefix) const override {
    this->env_.save(c, prefix);
    c.put(prefix + "time_limit.steps", static_cast<std::uint64_t>(steps_));
  }
  void restore(const Checkpoint& c, const std::string& prefix) override {
    this->env_.restore(c, prefix);
    steps_ = static_cast<int>(c.word(prefix + "time_limit.steps"));
  }

 private:
  int max_steps_, steps_ = 0;
};

// At the end of each episode: info["episode_return"], ["episode_length"]
// and ["episode_seconds"], and the same kept in returns()/lengths().
template <class E>
class RecordEpisodeStatistics : public Wrapper<E> {
 public:
  using typename Wrapper<E>::Observation;
  explicit RecordEpisodeStatistics(E env) : Wrapper<E>(std::move(env)) {}
  std::pair<Observation, Info> reset(std::optional<std::uint64_t> seed = std::nullopt) override {
    ret_ = 0;
    len_ = 0;
    start_ = std::chrono::steady_clock::now();
    return this->env_.reset(seed);
  }
  StepResult<Observation> step(const typename Wrapper<E>::Action& a) override {
    StepResult<Observation> r = this->env_.step(a);
    ret_ += r.reward;
    ++len_;
    if (r.terminated || r.truncated) {
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      r.info["episode_return"] = ret_;
      r.info["episode_length"] = len_;
      r.info["episode_seconds"] = secs;
      returns_.push_back(ret_);
      lengths_.push_back(len_);
    }
    return r;
  }
  const std::vector<double>& returns() const { return returns_; }
  const std::vector<int>& lengths() const { return lengths_; }
  // The episode under way (its return and length so far); the finished
  // episodes' lists are statistics, not state, and are not carried.
  void save(Checkpoint& c, const std::string& prefix) const override {
    this->env_.save(c, prefix);
    c.put(prefix + "statistics.return", std::span<const double>(&ret_, 1));
    c.put(prefix + "statistics.length", static_cast<std::uint64_t>(len_));
  }
  void restore(const Checkpoint& c, const std::string& prefix) override {
    this->env_.restore(c, prefix);
    ret_ = c.doubles(prefix + "statistics.return", 1)[0];
    len_ = static_cast<int>(c.word(prefix + "statistics.length"));
  }

 private:
  double ret_ = 0;
  int len_ = 0;
  std::chrono::steady_clock::time_point start_{};
  std::vector<double> returns_;
  std::vector<int> lengths_;
};

// Rewards through a function (scaling, clipping).
template <class E>
class TransformReward : public Wrapper<E> {
 public:
  using typename Wrapper<E>::Observation;
  TransformReward(E env, std::function<double(double)> f)
      : Wrapper<E>(std::move(env)), f_(std::move(f)) {}
  StepResult<Observation> step(const typename Wrapper<E>::Action& a) override {
    StepResult<Observation> r = this->env_.step(a);
    r.reward = f_(r.reward);
    return r;
  }

 private:
  std::function<double(double)> f_;
};

// Observations through a function that keeps them in the same space
// (normalising, clipping).
template <class E>
class TransformObservation : public Wrapper<E> {
 public:
  using typename Wrapper<E>::Observation;
  TransformObservation(E env, std::function<Observation(const Observation&)> f)
      : Wrapper<E>(std::move(env)), f_(std::move(f)) {}
  std::pair<Observation, Info> reset(std::optional<std::uint64_t> seed = std::nullopt) override {
    auto [o, info] = this->env_.reset(seed);
    return {f_(o), info};
  }
  StepResult<Observation> step(const typename Wrapper<E>::Action& a) override {
    StepResult<Observation> r = this->env_.step(a);
    r.observation = f_(r.observation);
    return r;
  }

 private:
  std::function<Observation(const Observation&)> f_;
};

// N copies stepped together. An episode that ends is reset in the same
// step: observations[i] is then the new episode's first observation, and
// final_observations[i] the last one of the episode that ended (what a
// truncated episode bootstraps from).
template <class E>
class VectorEnv {
 public:
  using Observation = typename E::Observation;
  using Action = typename E::Action;
  struct Steps {
    std::vector<Observation> observations;
    std::vector<double> rewards;
    std::vector<bool> terminated, truncated;
    std::vector<std::optional<Observation>> final_observations;
  };

  explicit VectorEnv(std::vector<E> envs) : envs_(std::move(envs)) {}
  std::size_t size() const { return envs_.size(); }
  E& at(std::size_t i) { return envs_[i]; }

  // Copy i is seeded with seed + i.
  std::vector<Observation> reset(std::optional<std::uint64_t> seed = std::nullopt) {
    std::vector<Observation> out;
    for (std::size_t i = 0; i < envs_.size(); ++i)
      out.push_back(
          envs_[i].reset(seed ? std::optional<std::uint64_t>(*seed + i) : std::nullopt).first);
    return out;
  }

  Steps step(const std::vector<Action>& actions) {
    if (actions.size() != envs_.size())
      throw SpaceError("VectorEnv: " + std::to_string(actions.size()) + " actions for " +
                       std::to_string(envs_.size()) + " environments");
    Steps s;
    for (std::size_t i = 0; i < envs_.size(); ++i) {
      StepResult<Observation> r = envs_[i].step(actions[i]);
      s.rewards.push_back(r.reward);
      s.terminated.push_back(r.terminated);
      s.truncated.push_back(r.truncated);
      if (r.terminated || r.truncated) {
        s.final_observations.emplace_back(r.observation);
        s.observations.push_back(envs_[i].reset().first);
      } else {
        s.final_observations.emplace_back(std::nullopt);
        s.observations.push_back(std::move(r.observation));
      }
    }
    return s;
  }

 private:
  std::vector<E> envs_;
};

}  // namespace arbor::rl
