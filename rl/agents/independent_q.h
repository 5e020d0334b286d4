// Independent Q-learners (Tan 1993; Claus & Boutilier 1998): in a parallel
// multi-agent environment each agent learns its own table Q_i(o_i, a_i)
// from its own observations and rewards by Q-learning, treating the other
// agents as part of the environment, which then moves under it as they
// learn. The joint-action learner it is measured against is Q-learning on
// the joint MDP (td_control on, e.g., CorridorSwapJoint).
#pragma once

#include <functional>
#include <vector>

#include "core/rng.h"
#include "rl/agents/tabular.h"
#include "rl/multi_agent.h"

namespace arbor::rl {

using DiscreteParallelEnv = ParallelEnv<Discrete, Discrete>;

struct IndependentQResult {
  std::vector<std::vector<double>> q;  // per agent, [observation * actions + action]
  std::vector<double> returns;         // agent 0's online return, per episode
};

// cfg.max_steps is not used: the environment truncates its own episodes.
IndependentQResult independent_q_learning(DiscreteParallelEnv& env, const ControlConfig& cfg,
                                          Rng& rng);

// One episode with every agent acting by `act(agent, observation)`;
// agent 0's return.
double play_episode(DiscreteParallelEnv& env,
                    const std::function<std::int64_t(int, std::int64_t)>& act);

}  // namespace arbor::rl
