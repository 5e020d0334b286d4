#include "rl/agents/fedavg.h"

#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>

namespace arbor::rl {

void federated_average(std::span<const nn::Mlp<float>* const> nets, std::span<const double> weights,
                       nn::Mlp<float>& out) {
  if (nets.empty() || nets.size() != weights.size())
    throw std::invalid_argument("federated_average: one weight a net, at least one net");
  double total = 0;
  for (double w : weights) {
    if (!(w > 0)) throw std::invalid_argument("federated_average: weights must be positive");
    total += w;
  }
  auto& tensors = out.tensors();
  for (const nn::Mlp<float>* net : nets) {
    if (net->tensors().size() != tensors.size())
      throw std::invalid_argument("federated_average: nets of another architecture");
    for (std::size_t i = 0; i < tensors.size(); ++i)
      if (net->tensors()[i].shape != tensors[i].shape)
        throw std::invalid_argument("federated_average: nets of another architecture");
  }
  for (std::size_t i = 0; i < tensors.size(); ++i) {
    auto& value = tensors[i].value;
    // Summed in double, in client order: the same result on every run.
    std::vector<double> sum(value.size(), 0.0);
    for (std::size_t k = 0; k < nets.size(); ++k) {
      const auto& theirs = nets[k]->tensors()[i].value;
      const double w = weights[k] / total;
      for (std::size_t j = 0; j < sum.size(); ++j) sum[j] += w * static_cast<double>(theirs[j]);
    }
    for (std::size_t j = 0; j < sum.size(); ++j) value[j] = static_cast<float>(sum[j]);
  }
}

namespace {

// The clients as the server sees them: each round every client starts
// from the average, trains until its step count reaches `until`, and
// hands back its net and its step count.
class ClientPool {
 public:
  virtual ~ClientPool() = default;
  virtual void train_round(const nn::Mlp<float>& average, long until, int round) = 0;
  virtual const nn::Mlp<float>& net(std::size_t k) const = 0;
  virtual long steps(std::size_t k) const = 0;
  virtual std::size_t size() const = 0;
};

class ThreadClients : public ClientPool {
 public:
  ThreadClients(const DqnConfig& dqn, const std::vector<EnvMaker<DiscreteControlEnv>>& clients,
                std::uint64_t seed, int threads)
      : threads_(static_cast<std::size_t>(threads)) {
    for (std::size_t k = 0; k < clients.size(); ++k)
      learners_.push_back(std::make_unique<Dqn>(dqn, clients[k], client_seed(seed, k)));
  }
  void train_round(const nn::Mlp<float>& average, long until, int) override {
    for (auto& l : learners_) l->set_q_weights(average);
    // Clients k, k + threads, ... on thread k: each client's run is its own.
    std::vector<std::thread> pool;
    const std::size_t threads = std::min(threads_, learners_.size());
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        for (std::size_t k = t; k < learners_.size(); k += threads)
          learners_[k]->train_until(until);
      });
    for (auto& th : pool) th.join();
  }
  const nn::Mlp<float>& net(std::size_t k) const override { return learners_[k]->q_net(); }
  long steps(std::size_t k) const override { return learners_[k]->steps(); }
  std::size_t size() const override { return learners_.size(); }
  static std::uint64_t client_seed(std::uint64_t seed, std::size_t k) { return seed + 7919 * k; }

 private:
  std::size_t threads_;
  std::vector<std::unique_ptr<Dqn>> learners_;
};

// The wire between the server and a client process: a header, then the
// net's weights, tensor after tensor, as raw floats (both ends are the same
// binary on the same machine).
struct WireHeader {
  std::uint32_t magic = 0;
  std::int64_t steps = 0;  // server to client: train until; < 0: stop. Back: steps taken
  std::uint64_t count = 0;
};
constexpr std::uint32_t kWireMagic = 0x46415647;  // "FAVG"

bool send_all(int fd, const void* data, std::size_t bytes) {
  const char* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::send(fd, p, bytes, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    bytes -= static_cast<std::size_t>(n);
  }
  return true;
}

bool recv_all(int fd, void* data, std::size_t bytes) {
  char* p = static_cast<char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::recv(fd, p, bytes, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    bytes -= static_cast<std::size_t>(n);
  }
  return true;
}

std::size_t weight_count(const nn::Mlp<float>& net) {
  std::size_t n = 0;
  for (const auto& t : net.tensors()) n += t.value.size();
  return n;
}

bool send_net(int fd, std::int64_t steps, const nn::Mlp<float>& net) {
  const WireHeader h{kWireMagic, steps, weight_count(net)};
  if (!send_all(fd, &h, sizeof h)) return false;
  for (const auto& t : net.tensors())
    if (!send_all(fd, t.value.data(), t.value.size() * sizeof(float))) return false;
  return true;
}

// Reads a net of `into`'s shape; false on a closed or malformed stream.
bool recv_net(int fd, std::int64_t& steps, nn::Mlp<float>& into) {
  WireHeader h;
  if (!recv_all(fd, &h, sizeof h) || h.magic != kWireMagic) return false;
  steps = h.steps;
  if (steps < 0) return true;
  if (h.count != weight_count(into)) return false;
  for (auto& t : into.tensors())
    if (!recv_all(fd, t.value.data(), t.value.size() * sizeof(float))) return false;
  return true;
}

// A client process: its learner lives here for the whole run; only nets
// cross the socket. Exit codes: 0 stopped by the server, 1 the learner
// threw, 2 a malformed message.
[[noreturn]] void client_main(int fd, const DqnConfig& dqn, const EnvMaker<DiscreteControlEnv>& env,
                              std::uint64_t seed) {
  int status = 0;
  try {
    Dqn learner(dqn, env, seed);
    nn::Mlp<float> average(learner.q_net().config());
    for (;;) {
      std::int64_t until = 0;
      if (!recv_net(fd, until, average)) {
        status = 2;
        break;
      }
      if (until < 0) break;
      learner.set_q_weights(average);
      learner.train_until(until);
      if (!send_net(fd, learner.steps(), learner.q_net())) break;  // the server is gone
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "federated client: %s\n", e.what());
    status = 1;
  }
  ::close(fd);
  std::fflush(stderr);
  // No exit handlers: they belong to the server's process.
  ::_exit(status);
}

class ProcessClients : public ClientPool {
 public:
  ProcessClients(const DqnConfig& dqn, const std::vector<EnvMaker<DiscreteControlEnv>>& clients,
                 std::uint64_t seed, const nn::MlpConfig& net_config) {
    std::fflush(nullptr);  // no buffered output duplicated into the children
    for (std::size_t k = 0; k < clients.size(); ++k) {
      int pair[2];
      if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, pair) != 0)
        fail("socketpair: " + std::string(std::strerror(errno)));
      const pid_t pid = ::fork();
      if (pid < 0) {
        ::close(pair[0]);
        ::close(pair[1]);
        fail("fork: " + std::string(std::strerror(errno)));
      }
      if (pid == 0) {
        // The earlier clients' server ends must not stay open here, or
        // those clients would never see the server close them.
        for (int fd : fds_) ::close(fd);
        ::close(pair[0]);
        client_main(pair[1], dqn, clients[k], ThreadClients::client_seed(seed, k));
      }
      ::close(pair[1]);
      pids_.push_back(pid);
      fds_.push_back(pair[0]);
      nets_.push_back(std::make_unique<nn::Mlp<float>>(net_config));
      steps_.push_back(0);
    }
  }
  ~ProcessClients() override { stop(false); }

  void train_round(const nn::Mlp<float>& average, long until, int round) override {
    // Every client gets the average first, so all train at once.
    for (std::size_t k = 0; k < fds_.size(); ++k)
      if (!send_net(fds_[k], until, average)) lost(k, round);
    for (std::size_t k = 0; k < fds_.size(); ++k) {
      std::int64_t steps = -1;
      if (!recv_net(fds_[k], steps, *nets_[k]) || steps < 0) lost(k, round);
      steps_[k] = steps;
    }
  }
  const nn::Mlp<float>& net(std::size_t k) const override { return *nets_[k]; }
  long steps(std::size_t k) const override { return steps_[k]; }
  std::size_t size() const override { return fds_.size(); }

  // Asks every client to stop and reaps it; `kill` for the error path,
  // where a client may be in the middle of a round.
  void stop(bool kill) {
    for (std::size_t k = 0; k < fds_.size(); ++k) {
      if (kill) {
        ::kill(pids_[k], SIGKILL);
      } else {
        const WireHeader h{kWireMagic, -1, 0};
        send_all(fds_[k], &h, sizeof h);
      }
      ::close(fds_[k]);
    }
    for (pid_t pid : pids_) reap(pid);
    fds_.clear();
    pids_.clear();
  }

 private:
  static int reap(pid_t pid) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    return status;
  }
  [[noreturn]] void fail(const std::string& what) {
    stop(true);
    throw std::runtime_error("fedavg_dqn: " + what);
  }
  [[noreturn]] void lost(std::size_t k, int round) {
    // The client's own end is closed or it sent garbage: say how it ended.
    ::close(fds_[k]);
    const int status = reap(pids_[k]);
    fds_.erase(fds_.begin() + static_cast<std::ptrdiff_t>(k));
    pids_.erase(pids_.begin() + static_cast<std::ptrdiff_t>(k));
    std::string how = WIFEXITED(status)     ? "exit status " + std::to_string(WEXITSTATUS(status))
                      : WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                            : "status " + std::to_string(status);
    fail("client " + std::to_string(k + 1) + "'s process ended in round " + std::to_string(round) +
         " (" + how + ")");
  }

  std::vector<pid_t> pids_;
  std::vector<int> fds_;
  std::vector<std::unique_ptr<nn::Mlp<float>>> nets_;
  std::vector<long> steps_;
};

}  // namespace

FedAvgResult fedavg_dqn(
    const FedAvgConfig& config, const std::vector<EnvMaker<DiscreteControlEnv>>& clients,
    std::uint64_t seed,
    const std::function<void(int round, const nn::Mlp<float>& average)>& on_round) {
  if (clients.empty()) throw std::invalid_argument("fedavg_dqn: no clients");
  if (config.local_steps < 1 || config.rounds < 1 || config.threads < 1)
    throw std::invalid_argument("fedavg_dqn: local_steps, rounds and threads must be positive");
  const auto start = std::chrono::steady_clock::now();
  DqnConfig dqn = config.dqn;
  dqn.total_steps = config.local_steps * config.rounds;
  FedAvgResult r;
  // Every client starts from the same weights, as FedAvg does: client 1's.
  {
    const Dqn first(dqn, clients[0], ThreadClients::client_seed(seed, 0));
    r.global = std::make_unique<nn::Mlp<float>>(first.q_net().config());
    r.global->copy_weights_from(first.q_net());
  }
  std::unique_ptr<ClientPool> pool;
  if (config.transport == ClientTransport::kProcesses)
    pool = std::make_unique<ProcessClients>(dqn, clients, seed, r.global->config());
  else
    pool = std::make_unique<ThreadClients>(dqn, clients, seed, config.threads);
  std::vector<long> before(pool->size(), 0);
  for (int round = 1; round <= config.rounds; ++round) {
    pool->train_round(*r.global, config.local_steps * round, round);
    std::vector<const nn::Mlp<float>*> nets;
    std::vector<double> weights;
    for (std::size_t k = 0; k < pool->size(); ++k) {
      nets.push_back(&pool->net(k));
      // A client that took no step this round (its budget spent) still counts once.
      weights.push_back(static_cast<double>(std::max(1L, pool->steps(k) - before[k])));
      before[k] = pool->steps(k);
    }
    federated_average(nets, weights, *r.global);
    r.rounds = round;
    if (on_round) on_round(round, *r.global);
  }
  for (std::size_t k = 0; k < pool->size(); ++k) r.client_steps.push_back(pool->steps(k));
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

Evaluation evaluate_q_net(const nn::Mlp<float>& q, DiscreteControlEnv& env, int episodes,
                          std::uint64_t seed) {
  const int actions = static_cast<int>(env.action_space().n());
  std::vector<float> x(env.observation_space().size()), out(static_cast<std::size_t>(actions));
  return evaluate<DiscreteControlEnv>(
      env,
      [&](const std::vector<double>& obs) {
        to_input(obs, x);
        q.predict(x, out);
        return static_cast<std::int64_t>(argmax(out));
      },
      episodes, seed);
}

}  // namespace arbor::rl
