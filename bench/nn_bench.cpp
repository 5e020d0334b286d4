// Network throughput: the inference forward by batch size and the training
// step, on the 9x9 Go input shape (17 planes, 82 actions).
#include <benchmark/benchmark.h>

#include "core/rng.h"
#include "nn/inference.h"
#include "nn/training.h"

namespace arbor::nn {
namespace {

NetConfig go9(const char* preset) {
  NetConfig c;
  c.input_planes = 17;
  c.height = c.width = 9;
  c.num_actions = 82;
  return with_preset(c, preset);
}

void BM_Forward(benchmark::State& state, const char* preset) {
  const NetConfig c = go9(preset);
  Rng rng(1);
  PolicyValueNet<float> net(c);
  net.init(rng);
  const int batch = static_cast<int>(state.range(0));
  InferenceNet inf(net, batch);
  std::vector<float> in(static_cast<std::size_t>(batch) * c.input_size());
  for (float& v : in) v = static_cast<float>(rng.uniform(2));
  std::vector<float> logits(static_cast<std::size_t>(batch) * c.num_actions), values(batch);
  for (auto _ : state) {
    inf.evaluate(in.data(), batch, logits.data(), values.data());
    benchmark::DoNotOptimize(values.data());
  }
  state.counters["pos/s"] = benchmark::Counter(static_cast<double>(batch) * state.iterations(),
                                               benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_Forward, small, "small")->Arg(1)->Arg(8)->Arg(32)->Arg(128);
BENCHMARK_CAPTURE(BM_Forward, medium, "medium")->Arg(1)->Arg(32);

void BM_TrainStep(benchmark::State& state, const char* preset) {
  const NetConfig c = go9(preset);
  Rng rng(1);
  PolicyValueNet<float> net(c);
  net.init(rng);
  OptimizerConfig oc;
  Optimizer opt(oc, net);
  const int batch = static_cast<int>(state.range(0));
  TrainingBatch b;
  b.resize(c, batch, false);
  for (float& v : b.inputs) v = static_cast<float>(rng.uniform(2));
  for (int s = 0; s < batch; ++s) {
    b.policy[static_cast<std::size_t>(s) * c.num_actions + rng.uniform(82)] = 1;
    b.value[s] = rng.uniform(2) ? 1.0f : -1.0f;
  }
  train_step(net, opt, b, 1e-4);  // first touch of every buffer
  for (auto _ : state) benchmark::DoNotOptimize(train_step(net, opt, b, 1e-4));
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(batch) * state.iterations(),
                                                   benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_TrainStep, small, "small")->Arg(256)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace arbor::nn
