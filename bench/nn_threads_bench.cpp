// Does Eigen's multi-threaded GEMM pay for this network on two cores?
// This binary links a copy of nn/ built with OpenMP (Eigen threads its
// matrix products only then) and with Eigen's GEMM in the convolutions
// (ARBOR_NN_EIGEN_GEMM) in place of Arbor's own small-GEMM kernel, and
// measures, side by side in one run:
//   one net, Eigen on 1 thread;   one net, Eigen on 2 threads;
//   two nets on two threads, Eigen on 1 thread each (Arbor's default shape).
//   arbor_nn_threads_bench [seconds per figure]
#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "core/rng.h"
#include "nn/inference.h"
#include "nn/training.h"

namespace {

using namespace arbor;
using Clock = std::chrono::steady_clock;

nn::NetConfig go9() {
  nn::NetConfig c;
  c.input_planes = 17;
  c.height = c.width = 9;
  c.num_actions = 82;
  return nn::with_preset(c, "small");
}

double forward_rate(int batch, double seconds, std::uint64_t seed) {
  const nn::NetConfig c = go9();
  Rng rng(seed);
  nn::PolicyValueNet<float> net(c);
  net.init(rng);
  nn::InferenceNet inf(net, batch);
  std::vector<float> in(static_cast<std::size_t>(batch) * c.input_size());
  for (float& v : in) v = static_cast<float>(rng.uniform(2));
  std::vector<float> logits(static_cast<std::size_t>(batch) * c.num_actions), values(batch);
  inf.evaluate(in.data(), batch, logits.data(), values.data());
  long done = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    inf.evaluate(in.data(), batch, logits.data(), values.data());
    done += batch;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return static_cast<double>(done) / elapsed;
}

double train_rate(int batch, double seconds) {
  const nn::NetConfig c = go9();
  Rng rng(1);
  nn::PolicyValueNet<float> net(c);
  net.init(rng);
  nn::Optimizer opt(nn::OptimizerConfig{}, net);
  nn::TrainingBatch b;
  b.resize(c, batch, false);
  for (float& v : b.inputs) v = static_cast<float>(rng.uniform(2));
  for (int s = 0; s < batch; ++s) b.policy[static_cast<std::size_t>(s) * 82 + rng.uniform(82)] = 1;
  nn::train_step(net, opt, b, 1e-4);
  long done = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    nn::train_step(net, opt, b, 1e-4);
    done += batch;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return static_cast<double>(done) / elapsed;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 1.0;
  std::printf("small 6x64 net, 9x9, 17 planes; %.1f s per figure; positions/s\n", seconds);
  std::printf("%-8s %14s %14s %16s %10s %10s\n", "batch", "eigen 1 thr", "eigen 2 thr",
              "2 nets x 1 thr", "2thr/1", "2nets/1");
  for (int batch : {1, 8, 32, 128, 256}) {
    Eigen::setNbThreads(1);
    const double one = forward_rate(batch, seconds, 1);
    Eigen::setNbThreads(2);
    const double two = forward_rate(batch, seconds, 1);
    Eigen::setNbThreads(1);
    double rates[2];
    std::thread other([&] { rates[1] = forward_rate(batch, seconds, 2); });
    rates[0] = forward_rate(batch, seconds, 1);
    other.join();
    std::printf("%-8d %14.0f %14.0f %16.0f %10.2f %10.2f\n", batch, one, two, rates[0] + rates[1],
                two / one, (rates[0] + rates[1]) / one);
  }
  Eigen::setNbThreads(1);
  const double t1 = train_rate(256, seconds * 2);
  Eigen::setNbThreads(2);
  const double t2 = train_rate(256, seconds * 2);
  std::printf("training, batch 256, samples/s: eigen 1 thread %.0f, 2 threads %.0f (ratio %.2f)\n",
              t1, t2, t2 / t1);
  return 0;
}
