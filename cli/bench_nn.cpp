#include "cli/bench_nn.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <thread>
#include <vector>

#include "cli/options.h"
#include "core/rng.h"
#include "nn/inference.h"
#include "nn/training.h"

namespace arbor::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<int> parse_batches(const std::string& text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      const int b = std::stoi(item);
      if (b < 1 || b > 4096) throw std::out_of_range("batch");
      out.push_back(b);
    } catch (const std::exception&) {
      throw ConfigError("batches: '" + item + "' is not a batch size in [1, 4096]");
    }
  }
  if (out.empty()) throw ConfigError("batches: empty list");
  return out;
}

nn::NetConfig net_config(const NnBenchConfig& cfg, const std::string& preset, int size) {
  nn::NetConfig c;
  c.input_planes = cfg.planes;
  c.height = c.width = size;
  c.num_actions = size * size + 1;
  try {
    return nn::with_preset(c, preset);
  } catch (const nn::NnError& e) {
    throw ConfigError(std::string("preset: ") + e.what());
  }
}

// Positions per second of `threads` nets running at once, each on its own thread.
double forward_rate(const nn::NetConfig& c, int batch, const NnBenchConfig& cfg) {
  std::vector<double> rates(static_cast<std::size_t>(cfg.threads));
  auto work = [&](int t) {
    Rng rng(static_cast<std::uint64_t>(cfg.seed) + static_cast<std::uint64_t>(t));
    nn::PolicyValueNet<float> net(c);
    net.init(rng);
    nn::InferenceNet inf(net, batch);
    std::vector<float> in(static_cast<std::size_t>(batch) * c.input_size());
    for (float& v : in) v = static_cast<float>(rng.uniform(2));
    std::vector<float> logits(static_cast<std::size_t>(batch) * c.num_actions), values(batch);
    inf.evaluate(in.data(), batch, logits.data(), values.data());  // warm-up
    long done = 0;
    const auto t0 = Clock::now();
    double elapsed = 0;
    while (elapsed < cfg.seconds) {
      inf.evaluate(in.data(), batch, logits.data(), values.data());
      done += batch;
      elapsed = seconds_since(t0);
    }
    rates[static_cast<std::size_t>(t)] = static_cast<double>(done) / elapsed;
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < cfg.threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  double total = 0;
  for (double r : rates) total += r;
  return total;
}

double training_rate(const nn::NetConfig& c, const NnBenchConfig& cfg) {
  Rng rng(static_cast<std::uint64_t>(cfg.seed));
  nn::PolicyValueNet<float> net(c);
  net.init(rng);
  nn::OptimizerConfig oc;
  nn::Optimizer opt(oc, net);
  nn::TrainingBatch b;
  b.resize(c, cfg.train_batch, false);
  for (float& v : b.inputs) v = static_cast<float>(rng.uniform(2));
  for (int s = 0; s < cfg.train_batch; ++s) {
    b.policy[static_cast<std::size_t>(s) * c.num_actions +
             rng.uniform(static_cast<std::uint32_t>(c.num_actions))] = 1;
    b.value[s] = rng.uniform(2) ? 1.0f : -1.0f;
  }
  nn::train_step(net, opt, b, 1e-4);  // warm-up: first touch of every buffer
  long done = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < cfg.seconds) {
    nn::train_step(net, opt, b, 1e-4);
    done += cfg.train_batch;
    elapsed = seconds_since(t0);
  }
  return static_cast<double>(done) / elapsed;
}

}  // namespace

int run_nn_bench(const NnBenchConfig& cfg) {
  const std::vector<int> batches = parse_batches(cfg.batches);
  std::vector<std::string> presets;
  if (cfg.preset == "all")
    for (const auto& p : nn::net_presets()) presets.emplace_back(p.name);
  else
    presets.push_back(cfg.preset);
  const std::vector<int> sizes =
      cfg.size == 0 ? std::vector<int>{9, 15, 19} : std::vector<int>{cfg.size};
  std::printf("%d thread(s), %d planes, %.1f s per figure\n", cfg.threads, cfg.planes, cfg.seconds);
  std::printf("%-8s %-6s %-10s %8s %14s\n", "preset", "board", "work", "batch", "per second");
  for (const std::string& preset : presets)
    for (int size : sizes) {
      nn::NetConfig plain = net_config(cfg, preset, size), pooled = plain;
      pooled.global_pool_every = cfg.global_pool;
      if (cfg.global_pool > plain.blocks)
        throw ConfigError("global-pool: " + std::to_string(cfg.global_pool) +
                          " is longer than the " + preset + " preset's " +
                          std::to_string(plain.blocks) + " blocks");
      std::vector<std::pair<std::string, nn::NetConfig>> nets{{preset, plain}};
      if (cfg.global_pool) nets.emplace_back(preset + "+gp", pooled);
      char board[16];
      std::snprintf(board, sizeof board, "%dx%d", size, size);
      for (int batch : batches)
        for (const auto& [name, c] : nets)
          std::printf("%-8s %-6s %-10s %8d %14.0f\n", name.c_str(), board, "forward", batch,
                      forward_rate(c, batch, cfg));
      if (cfg.train_batch > 0)
        for (const auto& [name, c] : nets)
          std::printf("%-8s %-6s %-10s %8d %14.0f\n", name.c_str(), board, "train", cfg.train_batch,
                      training_rate(c, cfg));
    }
  return 0;
}

}  // namespace arbor::cli
