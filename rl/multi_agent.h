// Multi-agent environments, in the two shapes a PettingZoo user knows:
//   ParallelEnv: every agent acts at once; step(actions) gives each agent
//     its observation, reward, termination, truncation and info.
//   TurnEnv (the agent-environment cycle): one agent acts at a time, the
//     one agent_selection() names; observe(agent) and rewards() say what
//     each agent sees and got from the last step.
// Agents are numbered 0..num_agents()-1 and have names; each has its own
// observation and action space. Every agent of these games lives for the
// whole episode, so the per-agent terminations and truncations agree.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rl/env.h"

namespace arbor::rl {

template <class Obs>
struct ParallelStep {
  std::vector<Obs> observations;
  std::vector<double> rewards;
  std::vector<char> terminations, truncations;
  std::vector<Info> infos;
};

template <class ObsSpace, class ActSpace>
class ParallelEnv {
 public:
  using ObservationSpace = ObsSpace;
  using ActionSpace = ActSpace;
  using Observation = ValueOf<ObsSpace>;
  using Action = ValueOf<ActSpace>;

  virtual ~ParallelEnv() = default;
  virtual int num_agents() const = 0;
  virtual std::string agent_name(int agent) const = 0;
  virtual std::pair<std::vector<Observation>, std::vector<Info>> reset(
      std::optional<std::uint64_t> seed = std::nullopt) = 0;
  // One action an agent, in agent order. Throws SpaceError for a wrong
  // count or an action outside an agent's space, std::logic_error after
  // the episode ended.
  virtual ParallelStep<Observation> step(const std::vector<Action>& actions) = 0;
  virtual const ObsSpace& observation_space(int agent) const = 0;
  virtual const ActSpace& action_space(int agent) const = 0;
};

template <class ObsSpace, class ActSpace>
class TurnEnv {
 public:
  using ObservationSpace = ObsSpace;
  using ActionSpace = ActSpace;
  using Observation = ValueOf<ObsSpace>;
  using Action = ValueOf<ActSpace>;

  virtual ~TurnEnv() = default;
  virtual int num_agents() const = 0;
  virtual std::string agent_name(int agent) const = 0;
  virtual void reset(std::optional<std::uint64_t> seed = std::nullopt) = 0;
  // The agent to act next (meaningless once the episode is over).
  virtual int agent_selection() const = 0;
  // What `agent` sees now: its own information, never another's secret.
  virtual Observation observe(int agent) const = 0;
  // The legal actions of the agent to act, as a mask over its space.
  virtual std::vector<char> action_mask() const = 0;
  // The selected agent's action. Throws SpaceError for an illegal action,
  // std::logic_error after the episode ended.
  virtual void step(const Action& action) = 0;
  // Each agent's reward from the last step, and summed over the episode.
  virtual const std::vector<double>& rewards() const = 0;
  virtual const std::vector<double>& cumulative_rewards() const = 0;
  virtual bool terminated() const = 0;
  virtual bool truncated() const = 0;
  virtual const ObsSpace& observation_space(int agent) const = 0;
  virtual const ActSpace& action_space(int agent) const = 0;
};

}  // namespace arbor::rl
