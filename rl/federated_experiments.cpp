// The federated chapter's result: K CartPole clients whose poles and carts
// differ, learning by DQN three ways with the same samples per client and
// the same gradient steps per sample: alone (each on its own environment),
// federated (FedAvg of the Q-nets every round, McMahan et al. 2017), and one
// central learner that sees every client's environment in turn (the data
// pooled, which federated learning is not allowed to do). Each is measured
// greedily on every client's environment.
#include <algorithm>
#include <cstdio>
#include <thread>

#include "rl/agents/fedavg.h"
#include "rl/envs/classic_control.h"
#include "rl/experiment_helpers.h"

namespace arbor::rl {
namespace {

// The clients' environments taken episode by episode in turn: the central
// learner's view of the pooled data.
class RoundRobinEnv : public DiscreteControlEnv {
 public:
  explicit RoundRobinEnv(std::vector<std::unique_ptr<DiscreteControlEnv>> envs)
      : envs_(std::move(envs)) {}
  std::pair<std::vector<double>, Info> reset(std::optional<std::uint64_t> seed) override {
    current_ = next_;
    next_ = (next_ + 1) % envs_.size();
    return envs_[current_]->reset(seed);
  }
  StepResult<std::vector<double>> step(const std::int64_t& action) override {
    return envs_[current_]->step(action);
  }
  const Box& observation_space() const override { return envs_[0]->observation_space(); }
  const Discrete& action_space() const override { return envs_[0]->action_space(); }

 private:
  std::vector<std::unique_ptr<DiscreteControlEnv>> envs_;
  std::size_t current_ = 0, next_ = 0;
};

struct Client {
  CartPole::Physics physics;
  EnvMaker<DiscreteControlEnv> make;
};

// Pole half-lengths 0.3-0.7 m (Gymnasium's is 0.5), pole masses 0.05-0.15
// kg (0.1), carts 0.8-1.2 kg (1.0), drawn from the experiment's seed: the
// same clients for every learning seed.
std::vector<Client> draw_clients(int k, std::uint64_t seed) {
  Rng rng(seed ^ 0xC11E475ULL);
  std::vector<Client> out;
  for (int i = 0; i < k; ++i) {
    CartPole::Physics p;
    p.length = 0.3 + 0.4 * rng.uniform_double();
    p.mass_pole = 0.05 + 0.1 * rng.uniform_double();
    p.mass_cart = 0.8 + 0.4 * rng.uniform_double();
    out.push_back({p, [p] { return std::make_unique<TimeLimit<CartPole>>(make_cartpole(p)); }});
  }
  return out;
}

constexpr int kClients = 4;
constexpr int kCurveEpisodes = 5;   // a client's episodes for each point of a curve
constexpr int kFinalEpisodes = 20;  // a client's episodes for the table
constexpr std::uint64_t kEvalSeed = 424242;

// What one learning seed gives: curves by round (mean over the clients'
// environments) and the final greedy returns, [agent][environment].
struct SeedOutcome {
  std::vector<double> federated, local_own, local_others, central;
  std::vector<double> federated_final, central_final;
  std::vector<std::vector<double>> local_final;
};

// The Q-net's greedy mean return on each client's environment.
std::vector<double> returns_of(const nn::Mlp<float>& q, const std::vector<Client>& clients,
                               int episodes) {
  std::vector<double> out;
  for (const Client& c : clients) {
    auto env = c.make();
    out.push_back(evaluate_q_net(q, *env, episodes, kEvalSeed).mean);
  }
  return out;
}

double mean(const std::vector<double>& v) { return mean_of(v, 0, v.size()); }

// The mean of v without its entry k: a client's learner on the others'
// environments.
double mean_without(const std::vector<double>& v, std::size_t k) {
  double sum = 0;
  for (std::size_t j = 0; j < v.size(); ++j)
    if (j != k) sum += v[j];
  return sum / static_cast<double>(v.size() - 1);
}

SeedOutcome run_seed(const DqnConfig& base, const std::vector<Client>& clients, int rounds,
                     long local_steps, std::uint64_t seed, ClientTransport transport) {
  SeedOutcome o;
  std::vector<EnvMaker<DiscreteControlEnv>> makers;
  for (const Client& c : clients) makers.push_back(c.make);
  const auto of_net = [&](const nn::Mlp<float>& q, int episodes) {
    return returns_of(q, clients, episodes);
  };
  // Federated: the clients' DQN learners averaged every round.
  FedAvgConfig fc;
  fc.dqn = base;
  fc.local_steps = local_steps;
  fc.rounds = rounds;
  fc.threads = 1;  // seeds run side by side instead
  fc.transport = transport;
  const FedAvgResult fed = fedavg_dqn(fc, makers, seed, [&](int, const nn::Mlp<float>& q) {
    o.federated.push_back(mean(of_net(q, kCurveEpisodes)));
  });
  o.federated_final = of_net(*fed.global, kFinalEpisodes);
  // Local only: the same learners (the same seeds) never averaged.
  DqnConfig local = base;
  local.total_steps = local_steps * rounds;
  std::vector<std::unique_ptr<Dqn>> alone;
  for (std::size_t k = 0; k < clients.size(); ++k)
    alone.push_back(std::make_unique<Dqn>(local, makers[k], seed + 7919 * k));
  for (int round = 1; round <= rounds; ++round) {
    double own = 0, others = 0;
    for (std::size_t k = 0; k < alone.size(); ++k) {
      alone[k]->train_until(local_steps * round);
      const std::vector<double> r = of_net(alone[k]->q_net(), kCurveEpisodes);
      own += r[k] / static_cast<double>(alone.size());
      others += mean_without(r, k) / static_cast<double>(alone.size());
    }
    o.local_own.push_back(own);
    o.local_others.push_back(others);
  }
  for (const auto& a : alone) o.local_final.push_back(of_net(a->q_net(), kFinalEpisodes));
  // Central: one learner on every client's environment in turn, with all
  // the clients' samples: the synchronous data-parallel SGD that FedAvg
  // approximates (one local step each, averaged, is one step on the union
  // of the batches), so K times the batch, the same gradient steps as a
  // client, and every interval counted in K times the steps.
  DqnConfig central = base;
  const long k = static_cast<long>(clients.size());
  const long total = local_steps * rounds * k;
  central.total_steps = total;
  central.batch = base.batch * static_cast<int>(k);
  central.buffer = base.buffer * k;
  central.learning_starts = base.learning_starts * k;
  central.target_update_interval = base.target_update_interval * k;
  central.train_freq = base.train_freq * static_cast<int>(k);
  Dqn pooled(
      central,
      [&] {
        std::vector<std::unique_ptr<DiscreteControlEnv>> envs;
        for (const Client& c : clients) envs.push_back(c.make());
        return std::make_unique<RoundRobinEnv>(std::move(envs));
      },
      seed);
  for (int round = 1; round <= rounds; ++round) {
    pooled.train_until(total / rounds * round);
    o.central.push_back(mean(of_net(pooled.q_net(), kCurveEpisodes)));
  }
  o.central_final = of_net(pooled.q_net(), kFinalEpisodes);
  return o;
}

std::string physics_name(const CartPole::Physics& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "pole %.2f m, %.3f kg, cart %.2f kg", p.length, p.mass_pole,
                p.mass_cart);
  return buf;
}

}  // namespace

ExperimentReport fedavg_cartpole(const ExperimentConfig& c, int rounds, long local_steps) {
  const int runs = runs_or(c, 10);
  const std::vector<Client> clients = draw_clients(kClients, c.seed);
  DqnConfig dqn;
  dqn.hidden = {64, 64};
  // Seeds side by side, each run on one thread: the same figures whatever
  // the thread count. Client processes are forked from this thread alone
  // (a fork copies only the calling thread), so their seeds run in turn.
  std::vector<SeedOutcome> outcomes(static_cast<std::size_t>(runs));
  const ClientTransport transport =
      c.client_processes ? ClientTransport::kProcesses : ClientTransport::kThreads;
  if (c.client_processes) {
    for (int run = 0; run < runs; ++run)
      outcomes[static_cast<std::size_t>(run)] =
          run_seed(dqn, clients, rounds, local_steps,
                   c.seed + 1000 * static_cast<std::uint64_t>(run), transport);
  } else {
    const int threads = std::max(1, std::min(c.threads, runs));
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        for (int run = t; run < runs; run += threads)
          outcomes[static_cast<std::size_t>(run)] =
              run_seed(dqn, clients, rounds, local_steps,
                       c.seed + 1000 * static_cast<std::uint64_t>(run), transport);
      });
    for (auto& th : pool) th.join();
  }
  if (c.progress) c.progress(1.0);
  ExperimentReport r;
  r.summary =
      "Federated DQN (FedAvg, McMahan et al. 2017) on " + std::to_string(kClients) +
      " CartPole clients whose poles and carts differ, against the same learners alone and one "
      "central learner on the pooled environments;\n" +
      std::to_string(rounds) + " rounds of " + std::to_string(local_steps) +
      " steps a client (the central learner: all the clients' steps, " + std::to_string(kClients) +
      " times the batch), clients as " + (c.client_processes ? "processes" : "threads") +
      ", DQN 64x64 with rl-zoo's CartPole settings otherwise; " + std::to_string(runs) +
      " seeds, each net evaluated greedily over " + std::to_string(kFinalEpisodes) +
      " episodes on every client's environment.";
  r.chart = {"FedAvg on CartPole clients: greedy return, mean over the clients' environments",
             "environment steps a client",
             "mean return (mean of seeds)",
             {},
             0,
             510,
             720,
             420};
  const auto average_curve = [&](std::vector<double> SeedOutcome::*curve) {
    std::vector<double> out(static_cast<std::size_t>(rounds), 0.0);
    for (const SeedOutcome& o : outcomes)
      for (int i = 0; i < rounds; ++i)
        out[static_cast<std::size_t>(i)] += (o.*curve)[static_cast<std::size_t>(i)] / runs;
    return out;
  };
  std::vector<double> x;
  for (int i = 1; i <= rounds; ++i) x.push_back(static_cast<double>(local_steps * i));
  r.chart.series = {
      {"federated (the average)", x, average_curve(&SeedOutcome::federated), {}, {}, false},
      {"local only, own environment", x, average_curve(&SeedOutcome::local_own), {}, {}, false},
      {"local only, the other clients' environments",
       x,
       average_curve(&SeedOutcome::local_others),
       {},
       {},
       false},
      {"central (pooled data)", x, average_curve(&SeedOutcome::central), {}, {}, false}};
  curves_to_csv(r, "steps a client");
  // The table: each arm's greedy return on each client's environment.
  constexpr double kAny = 1e9;
  for (std::size_t k = 0; k < clients.size(); ++k) {
    double fed = 0, own = 0, others = 0, central = 0;
    for (const SeedOutcome& o : outcomes) {
      fed += o.federated_final[k] / runs;
      central += o.central_final[k] / runs;
      own += o.local_final[k][k] / runs;
      for (std::size_t j = 0; j < clients.size(); ++j)
        if (j != k) others += o.local_final[j][k] / runs / static_cast<double>(clients.size() - 1);
    }
    const std::string env =
        "client " + std::to_string(k + 1) + " (" + physics_name(clients[k].physics) + ")";
    r.checks.push_back({env + ": federated (reported)", fed, -kAny, kAny});
    r.checks.push_back({env + ": its own local learner (reported)", own, -kAny, kAny});
    r.checks.push_back(
        {env + ": the other clients' local learners (reported)", others, -kAny, kAny});
    r.checks.push_back({env + ": central (reported)", central, -kAny, kAny});
  }
  double fed_all = 0, central_all = 0, own_all = 0, others_all = 0;
  int fed_solved = 0, central_solved = 0, local_solved = 0;
  double first_round = 0;
  int reached = 0;
  for (const SeedOutcome& o : outcomes) {
    fed_all += mean(o.federated_final) / runs;
    central_all += mean(o.central_final) / runs;
    fed_solved += mean(o.federated_final) >= 475;
    central_solved += mean(o.central_final) >= 475;
    for (std::size_t k = 0; k < clients.size(); ++k) {
      own_all += o.local_final[k][k] / runs / static_cast<double>(clients.size());
      others_all += mean_without(o.local_final[k], k) / static_cast<double>(clients.size()) / runs;
      local_solved += mean(o.local_final[k]) >= 475;
    }
    const auto hit =
        std::find_if(o.federated.begin(), o.federated.end(), [](double v) { return v >= 475; });
    if (hit != o.federated.end()) {
      first_round += static_cast<double>(hit - o.federated.begin() + 1);
      ++reached;
    }
  }
  r.checks.push_back({"all clients: federated (reported)", fed_all, -kAny, kAny});
  r.checks.push_back(
      {"all clients: local learners, own environment (reported)", own_all, -kAny, kAny});
  r.checks.push_back({"all clients: local learners, the others' environments (reported)",
                      others_all, -kAny, kAny});
  r.checks.push_back({"all clients: central (reported)", central_all, -kAny, kAny});
  r.checks.push_back({"seeds whose federated net averages >= 475 on all clients (reported)",
                      static_cast<double>(fed_solved), -kAny, kAny});
  r.checks.push_back({"local learners averaging >= 475 on all clients, of " +
                          std::to_string(runs * kClients) + " (reported)",
                      static_cast<double>(local_solved), -kAny, kAny});
  r.checks.push_back({"seeds whose central net averages >= 475 on all clients (reported)",
                      static_cast<double>(central_solved), -kAny, kAny});
  r.checks.push_back({"federated: first round with a curve point >= 475, mean over the " +
                          std::to_string(reached) + " seeds that had one (reported)",
                      reached > 0 ? first_round / reached : 0.0, -kAny, kAny});
  return r;
}

std::vector<Experiment> federated_experiments() {
  return {{"fedavg-cartpole",
           "Federated DQN on CartPole clients with different physics, against local-only and "
           "central learners",
           [](const ExperimentConfig& c) { return fedavg_cartpole(c, 40, 1000); }}};
}

}  // namespace arbor::rl
