// Federated averaging (McMahan et al. 2017) for deep Q-learning: K clients,
// each with its own copy of an environment whose dynamics differ a little
// from the others', learn locally; every `local_steps` environment steps a
// server averages their Q-nets, weighted by the samples each collected in
// the round, and sends the average back. Only weights travel: no
// transition leaves a client. The clients of a round run on threads or,
// as an option, each in its own process that talks to the server only in
// weights over a socket; each has its own seed, so a run is the same
// whatever the thread count and whichever the transport.
#pragma once

#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "nn/mlp.h"
#include "rl/agents/dqn.h"

namespace arbor::rl {

// out = sum_k w_k nets[k] / sum_k w_k, tensor by tensor. Throws
// std::invalid_argument for no nets, weights not positive, or nets of
// another architecture than out's.
void federated_average(std::span<const nn::Mlp<float>* const> nets, std::span<const double> weights,
                       nn::Mlp<float>& out);

enum class ClientTransport {
  kThreads,    // the clients' learners in this process, on `threads` threads
  kProcesses,  // one forked process a client: its learner, environment and replay stay there
};

struct FedAvgConfig {
  DqnConfig dqn;            // every client's learner (dqn.total_steps is set from the rounds)
  long local_steps = 1000;  // environment steps a client takes between averagings
  int rounds = 50;
  int threads = 2;  // kThreads only
  ClientTransport transport = ClientTransport::kThreads;
};

struct FedAvgResult {
  std::unique_ptr<nn::Mlp<float>> global;  // the last average
  std::vector<long> client_steps;          // samples each client collected
  int rounds = 0;
  double seconds = 0;
};

// `on_round`, when set, sees each round's average as the clients get it
// (for learning curves; it must not keep the reference). With kProcesses a
// client process that fails or dies ends the run with std::runtime_error
// naming the client and the round; the other processes are stopped. Fork
// from a single-threaded caller: a child gets only the forking thread.
FedAvgResult fedavg_dqn(
    const FedAvgConfig& config, const std::vector<EnvMaker<DiscreteControlEnv>>& clients,
    std::uint64_t seed,
    const std::function<void(int round, const nn::Mlp<float>& average)>& on_round = {});

// The greedy policy of a Q-net over `episodes` episodes of `env`.
Evaluation evaluate_q_net(const nn::Mlp<float>& q, DiscreteControlEnv& env, int episodes,
                          std::uint64_t seed);

}  // namespace arbor::rl
